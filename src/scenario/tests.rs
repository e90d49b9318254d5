//! Tests of the trajectory generator.

use super::fast::{FastPaths, Path};
use super::kinematics::{tvd_step, TrigMemo};
use super::*;
use crate::nav::angles::angle_difference;

#[test]
fn standard_trajectory_matches_the_papers_description() {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    assert_eq!(tr.len(), 510_000);
    let conns = tr.connections();
    assert_eq!(conns.len(), 14);
    assert!((conns[0].time - 301.0).abs() < 1e-9 && conns[0].md == 10.0);
    let mut last = tr.initial();
    let mut stopped = 0usize;
    let mut flagged = 0usize;
    for e in tr.epochs() {
        if !e.truth.moving {
            stopped += 1;
        }
        if e.truth.connection {
            flagged += 1;
            assert!(!e.truth.moving);
            assert!((e.truth.md / 10.0 - (e.truth.md / 10.0).round()).abs() < 1e-12);
        }
        last = e.truth;
    }
    assert_eq!(flagged, 14);
    // 14 stops at exactly zero speed from 301 s to 359 s inclusive (5801 samples; the ramps take the rest of each minute).
    assert_eq!(stopped, 14 * 5801);
    assert!((last.md - 142.0).abs() < 1e-9);
    let [inc, azi, tool] = last.angles.to_degrees();
    assert!((inc - 50.0).abs() < 1e-9 && (azi - 180.0).abs() < 1e-12 && tool.abs() < 1e-12);
}

#[test]
fn toolface_indexing_turns_once_per_stop_and_only_at_rest() {
    let tr = Trajectory::new(TrajectoryParams {
        toolface_index_deg: 90.0,
        toolface_index_duration_s: 20.0,
        ..Default::default()
    })
    .unwrap();
    let mut turned_while_moving = false;
    let mut after_stop = Vec::new();
    let mut last = tr.initial();
    for e in tr.epochs() {
        let dtool = angle_difference(e.truth.angles.toolface, last.angles.toolface);
        if e.truth.moving && dtool != 0.0 {
            turned_while_moving = true;
        }
        if e.truth.moving && !last.moving {
            after_stop.push(e.truth.angles.toolface.to_degrees());
        }
        last = e.truth;
    }
    assert!(!turned_while_moving);
    assert_eq!(after_stop.len(), 14);
    for (k, t) in after_stop.iter().enumerate() {
        let expected = wrap_pi((90.0 * (k + 1) as f64).to_radians()).to_degrees();
        assert!(
            (t - expected).abs() < 1e-9,
            "stop {}: {t} vs {expected}",
            k + 1
        );
    }
    // A turn longer than the zero-speed part of a stop is refused by name.
    let e = Trajectory::new(TrajectoryParams {
        toolface_index_deg: 90.0,
        toolface_index_duration_s: 59.0,
        ..Default::default()
    })
    .unwrap_err();
    assert_eq!(e.name, "toolface_index_duration_s", "{e}");
}

#[test]
fn node_kinematics_from_the_interval_end_equal_the_full_ones() {
    let wells = [
        TrajectoryParams::default(),
        TrajectoryParams {
            build_rate_deg_per_30m: 0.0,
            turn_rate_deg_per_30m: -4.0,
            toolface_rate_deg_per_s: 30.0,
            ..Default::default()
        },
        TrajectoryParams {
            start_inclination_deg: 88.0,
            build_rate_deg_per_30m: -9.0,
            turn_rate_deg_per_30m: 6.0,
            toolface_index_deg: 90.0,
            ..Default::default()
        },
    ];
    for p in wells {
        let tr = Trajectory::new(p).unwrap();
        let dt = tr.dt();
        // Drilling, a ramp, at rest (with an indexing turn in the third well), drilling late.
        for t1 in [0.01, 150.0, 300.5, 330.0, 4000.37] {
            let end = tr.kinematics(t1);
            for x in GAUSS_NODES {
                let t = t1 - (1.0 - x) * dt;
                let near = tr.kinematics_near::<true>(t, &end, &mut Default::default(), None);
                let full = tr.kinematics(t);
                let at = format!("{p:?} t {t}");
                assert!((near.tvd - full.tvd).abs() < 1e-12, "{at}");
                assert!(
                    (near.trig.c_nb() - full.trig.c_nb()).abs().max() < 1e-15,
                    "{at}"
                );
                assert!((near.velocity - full.velocity).norm() < 1e-17, "{at}");
                assert!((near.accel - full.accel).norm() < 1e-17, "{at}");
            }
        }
    }
    // The series step against the closed form over a long step and as b → 0.
    let (i, b) = (0.4f64, 3.7e-3);
    let step = 2.0;
    let closed = ((i + b * step).sin() - i.sin()) / b;
    assert!((tvd_step(i, i.sin(), i.cos(), b, step) - closed).abs() < 1e-14);
    assert_eq!(tvd_step(i, i.sin(), i.cos(), 0.0, step), step * i.cos());
}

#[test]
fn a_restored_cursor_continues_bit_for_bit() {
    // The cursor's trigonometry memo is not saved: a restored cursor refills it and must give
    // exactly the epochs the uninterrupted one gives. Restored before the first stop (with
    // indexing) and inside its rest (the standard well: the rest's span in the memo).
    for (index, at) in [(45.0, 30_050), (0.0, 30_500)] {
        let tr = Trajectory::new(TrajectoryParams {
            toolface_index_deg: index,
            ..Default::default()
        })
        .unwrap();
        let mut cursor = tr.cursor();
        for _ in 0..at {
            cursor.next_epoch(&tr);
        }
        // What restoring does to the skipped memo (serde's `Default`), without a text format's
        // rounding of the saved numbers.
        let mut restored = EpochCursor {
            memo: TrigMemo::default(),
            ..cursor
        };
        assert_eq!(restored, cursor);
        assert!(restored.memo.latitude.is_empty() && !cursor.memo.latitude.is_empty());
        for _ in 0..6_000 {
            let a = cursor.next_epoch(&tr).unwrap();
            let b = restored.next_epoch(&tr).unwrap();
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
    }
}

#[test]
fn height_follows_the_closed_form_arc() {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    let b = tr.build;
    let i0 = tr.inc0;
    let md = 142.0;
    let tvd = ((i0 + b * md).sin() - i0.sin()) / b;
    assert!((tr.tvd(md, &mut TrigMemo::default()) - tvd).abs() < 1e-10);
}

#[test]
fn bad_parameters_name_the_parameter_and_range() {
    let cases: Vec<(&str, TrajectoryParams)> = vec![
        (
            "speed_m_per_min",
            TrajectoryParams {
                speed_m_per_min: -1.0,
                ..Default::default()
            },
        ),
        (
            "sample_rate_hz",
            TrajectoryParams {
                sample_rate_hz: 0.0,
                ..Default::default()
            },
        ),
        (
            "start_latitude_deg",
            TrajectoryParams {
                start_latitude_deg: f64::NAN,
                ..Default::default()
            },
        ),
        (
            "start_inclination_deg",
            TrajectoryParams {
                start_inclination_deg: 181.0,
                ..Default::default()
            },
        ),
        (
            "duration_s",
            TrajectoryParams {
                duration_s: f64::INFINITY,
                ..Default::default()
            },
        ),
        (
            "ramp_duration_s",
            TrajectoryParams {
                ramp_duration_s: 0.0,
                ..Default::default()
            },
        ),
        (
            "build_rate_deg_per_30m",
            TrajectoryParams {
                start_inclination_deg: 170.0,
                build_rate_deg_per_30m: 10.0,
                ..Default::default()
            },
        ),
    ];
    for (name, p) in cases {
        let e = Trajectory::new(p).unwrap_err();
        assert_eq!(e.name, name, "{e}");
        assert!(e.to_string().contains("accepted"), "{e}");
    }
}

#[test]
fn the_field_free_path_equals_the_general_one_bit_for_bit() {
    // The cursor takes the path compiled without the field's terms when they are absent; with
    // every field magnitude 0 the general path must give the very same epochs.
    let wells = [
        Trajectory::new(TrajectoryParams::default()).unwrap(),
        Trajectory::new(TrajectoryParams {
            turn_rate_deg_per_30m: -4.0,
            toolface_rate_deg_per_s: 30.0,
            toolface_index_deg: 90.0,
            ..Default::default()
        })
        .unwrap(),
        Trajectory::with_vibration(
            TrajectoryParams::default(),
            VibrationParams {
                drilling_lateral_m_s: 5e-3,
                rest_m_s: 1e-3,
                seed: 3,
                ..VibrationParams::none()
            },
        )
        .unwrap(),
        Trajectory::new(TrajectoryParams::default())
            .unwrap()
            .with_field(field::FieldParams::ideal(), 9)
            .unwrap(),
    ];
    for tr in wells {
        assert!(tr.field_free());
        let (mut plain, mut general) = (tr.cursor(), tr.cursor());
        // Drilling, the first stop's ramps and rest, the restart.
        for _ in 0..36_000 {
            let a = plain.step::<false>(&tr, FastPaths::NONE);
            let b = general.step::<true>(&tr, FastPaths::NONE);
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
        assert_eq!(plain, general);
    }
    // A field hole is not field-free.
    let field = Trajectory::new(TrajectoryParams::default())
        .unwrap()
        .with_field(field::FieldParams::field(), 1)
        .unwrap();
    assert!(!field.field_free());
}

/// The wells of the fast paths' tests: the standard one, one turning with string rotation and
/// indexing (cruise with all three angles moving, no rest path), one indexing without rotation
/// (rest around the turns), and a fast build at a low sample rate.
pub(super) fn fast_path_wells() -> Vec<Trajectory> {
    [
        TrajectoryParams::default(),
        TrajectoryParams {
            turn_rate_deg_per_30m: -4.0,
            toolface_rate_deg_per_s: 30.0,
            toolface_index_deg: 90.0,
            duration_s: 1500.0,
            ..Default::default()
        },
        TrajectoryParams {
            turn_rate_deg_per_30m: 3.0,
            toolface_index_deg: -120.0,
            duration_s: 1500.0,
            ..Default::default()
        },
        TrajectoryParams {
            build_rate_deg_per_30m: 12.0,
            start_inclination_deg: 5.0,
            sample_rate_hz: 20.0,
            speed_m_per_min: 6.0,
            ..Default::default()
        },
    ]
    .into_iter()
    .map(|p| Trajectory::new(p).unwrap())
    .collect()
}

#[test]
fn the_rest_path_is_the_general_one_bit_for_bit() {
    let rest_only = FastPaths {
        rest: true,
        cruise: false,
    };
    for (w, tr) in fast_path_wells().into_iter().enumerate() {
        let (mut fast, mut general) = (tr.cursor(), tr.cursor());
        let mut rests = 0;
        for k in 0..tr.len() {
            let (t0, t1) = (k as f64 * tr.dt, (k + 1) as f64 * tr.dt);
            rests += usize::from(tr.interval_path(t0, t1) == Path::Rest);
            let a = fast.step::<false>(&tr, rest_only);
            let b = general.step::<false>(&tr, FastPaths::NONE);
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "well {w}, sample {k}");
        }
        assert_eq!(fast, general);
        // Every stop's zero-speed part (16 % of the standard well's samples) but for the
        // indexing turns' samples in well 2; none in well 1, whose string rotates.
        if w == 1 {
            assert_eq!(rests, 0);
        } else {
            assert!(rests > tr.len() / 10, "well {w}: {rests} samples at rest");
        }
    }
}

#[test]
fn every_epoch_carries_its_truth_latitudes_fine_sine_and_cosine() {
    // On every path (rest, cruise, general; a field hole's shocks move the latitude after the
    // quadrature) the sine and cosine are those of the truth's latitude, bit for bit.
    let field = Trajectory::new(TrajectoryParams {
        duration_s: 1200.0,
        ..Default::default()
    })
    .unwrap()
    .with_field(field::FieldParams::field(), 9)
    .unwrap();
    for (w, tr) in fast_path_wells().into_iter().chain([field]).enumerate() {
        for (k, e) in tr.epochs().enumerate().take(150_000) {
            let fresh = crate::nav::trig::FineSinCos::default().sin_cos(e.truth.position.latitude);
            assert_eq!(e.truth_latitude_trig, fresh, "well {w}, sample {k}");
        }
    }
}

/// Simpson's overstatement of an interval's mean for a component turning at `ω`:
/// `(ω dt)⁴ / 2880` relative ([`super::cruise`]).
fn simpson_excess(omega: f64, dt: f64) -> f64 {
    (omega * dt).powi(4) / 2880.0
}

#[test]
fn the_cruise_path_agrees_with_the_general_one_within_simpsons_error() {
    for (w, tr) in fast_path_wells().into_iter().enumerate() {
        let (mut fast, mut general) = (tr.cursor(), tr.cursor());
        let (mut cruises, mut boundaries) = (0, 0);
        let mut worst = [0.0f64; 7];
        let mut was_cruise = false;
        // The fastest turn of C_n^b's entries: the sum of the three angles' rates.
        let v = tr.profile.speed;
        let omega = (tr.build * v).abs() + (tr.turn * v).abs() + tr.tool_rate.abs();
        for k in 0..tr.len() {
            let (t0, t1) = (k as f64 * tr.dt, (k + 1) as f64 * tr.dt);
            let cruise = tr.interval_path(t0, t1) == Path::Cruise;
            cruises += usize::from(cruise);
            boundaries += usize::from(cruise != was_cruise);
            was_cruise = cruise;
            let a = fast.step::<false>(&tr, FastPaths::ALL);
            let b = general.step::<false>(&tr, FastPaths::NONE);
            // Relative to each quantity's scale: the body rate's (the Earth's rate, the angle
            // rates), the specific force's (gravity), the position's (rad, m).
            let rate_scale = 7.3e-5 + b.imu.gyro.norm();
            // Simpson's leading error on the specific force: its components across the tool
            // (body x and z; the tool axis is y) turn with the toolface at `ω_T`.
            let across = Vector3::new(b.imu.accel.x, 0.0, b.imu.accel.z);
            let predicted = b.imu.accel + simpson_excess(tr.tool_rate, tr.dt) * across;
            let (ha, hb) = (a.truth.angles, b.truth.angles);
            let errors = [
                (a.imu.gyro - b.imu.gyro).norm() / rate_scale,
                (a.imu.accel - b.imu.accel).norm() / 9.8,
                (a.imu.accel - predicted).norm() / 9.8,
                (a.truth.position.latitude - b.truth.position.latitude).abs()
                    + (a.truth.position.longitude - b.truth.position.longitude).abs(),
                (a.truth.position.height - b.truth.position.height).abs(),
                (a.truth.velocity - b.truth.velocity).norm(),
                (ha.inclination - hb.inclination).abs()
                    + (ha.azimuth - hb.azimuth).abs()
                    + angle_difference(ha.toolface, hb.toolface).abs(),
            ];
            for (w, e) in worst.iter_mut().zip(errors) {
                *w = w.max(e);
            }
            assert_eq!(a.truth.connection, b.truth.connection);
            assert_eq!(a.truth.moving, b.truth.moving);
        }
        assert!(cruises > tr.len() / 2, "well {w}: {cruises} cruise samples");
        assert!(boundaries >= 4, "well {w}: {boundaries} boundaries");
        let bound = simpson_excess(omega, tr.dt);
        println!("well {w}: {worst:?}, Simpson's bound {bound:e}");
        // Rounding, as between any two evaluations of the same samples: the general path's
        // angle differences against the fixed turns, an ulp of the angle (1e-16 rad) or of the
        // rotating toolface, which reaches `ω_T t` (785 rad in well 1, an ulp of 1.1e-13 rad).
        let toolface_ulp = f64::EPSILON * (tr.tool_rate * tr.len() as f64 * tr.dt).abs();
        let rounding = 10.0 * (2e-16 + toolface_ulp);
        // Simpson's excess on top: each entry of C_n^b is a sum of sinusoids of frequencies up
        // to `ω` whose amplitudes sum to at most 2, so a component of `C_n^b x` moves by at most
        // `2 |x|₁ (ω dt)⁴/2880` (`|x|₁ ≤ √3 |x|`), the norm of three such by `√3` times that.
        assert!(
            worst[0] < rounding + 6.0 * bound,
            "well {w}: body rate {}",
            worst[0]
        );
        assert!(
            worst[1] < rounding + 6.0 * bound,
            "well {w}: specific force {}",
            worst[1]
        );
        assert!(
            worst[3] < 1e-17,
            "well {w}: latitude and longitude {} rad",
            worst[3]
        );
        assert!(worst[4] < 1e-11, "well {w}: height {} m", worst[4]);
        // The end's direction is advanced by up to `ANCHOR_SAMPLES` fixed turns from the last
        // full evaluation, each rounding by an ulp or two.
        let direction = super::cruise::ANCHOR_SAMPLES as f64 * 4.0 * f64::EPSILON;
        assert!(
            worst[5] < direction * tr.profile.speed,
            "well {w}: velocity {} m/s",
            worst[5]
        );
        assert!(worst[6] < rounding, "well {w}: angles {} rad", worst[6]);
    }
}

#[test]
fn simpsons_excess_is_the_leading_error_of_the_cruise() {
    // A string rotating at 50°/s for 200 s: the toolface stays below 175 rad, so the general
    // path's rounding (an ulp of it, 3e-14 rad) stays below the rule's excess, which is the
    // component across the tool (body x and z) times `(ω_T dt)⁴/2880` (2.0e-12 here).
    let tr = Trajectory::new(TrajectoryParams {
        toolface_rate_deg_per_s: 50.0,
        duration_s: 200.0,
        ..Default::default()
    })
    .unwrap();
    let excess = simpson_excess(tr.tool_rate, tr.dt);
    let (mut fast, mut general) = (tr.cursor(), tr.cursor());
    let (mut expected, mut difference, mut residual) = (0.0f64, 0.0f64, 0.0f64);
    let mut cruises = 0;
    for k in 0..tr.len() {
        let cruise = tr.interval_path(k as f64 * tr.dt, (k + 1) as f64 * tr.dt) == Path::Cruise;
        let a = fast.step::<false>(&tr, FastPaths::ALL);
        let b = general.step::<false>(&tr, FastPaths::NONE);
        if !cruise {
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "sample {k}");
            continue;
        }
        cruises += 1;
        let across = excess * Vector3::new(b.imu.accel.x, 0.0, b.imu.accel.z);
        expected = expected.max(across.norm());
        difference = difference.max((a.imu.accel - b.imu.accel).norm());
        residual = residual.max((a.imu.accel - b.imu.accel - across).norm());
    }
    println!("expected {expected:e}, difference {difference:e}, residual {residual:e}");
    assert!(cruises > tr.len() / 2, "{cruises} cruise samples");
    assert!(expected > 1e-12, "{expected:e}");
    assert!(
        difference > 0.5 * expected,
        "{difference:e} against {expected:e}"
    );
    assert!(
        residual < 0.1 * expected,
        "{residual:e} against {expected:e}"
    );
}

#[test]
fn a_cursor_restored_inside_a_cruise_continues_bit_for_bit() {
    // Restored at a cruise sample that is not an anchor: the restored cursor advances from the
    // last anchor (a multiple of 16, or the cruise's first sample) as the uninterrupted one did.
    for (w, tr) in fast_path_wells().into_iter().enumerate() {
        let mut cursor = tr.cursor();
        let mut restores = 0;
        let cruise = |k: usize| {
            k >= 1 && tr.interval_path((k - 1) as f64 * tr.dt, k as f64 * tr.dt) == Path::Cruise
        };
        for _ in 0..tr.len().min(80_000) - 50 {
            let k = cursor.samples_done();
            // Inside a cruise, 3 samples after its start or at a sample 5 past an anchor.
            let early = k >= 3 && cruise(k) && cruise(k - 2) && !cruise(k - 3);
            let late =
                k >= 20 && cruise(k) && cruise(k - 20) && k % super::cruise::ANCHOR_SAMPLES == 5;
            if early || (late && restores % 2 == 1) {
                restores += 1;
                let mut restored = EpochCursor {
                    memo: TrigMemo::default(),
                    ..cursor
                };
                let mut going_on = cursor;
                for j in 0..40 {
                    let a = going_on.next_epoch(&tr).unwrap();
                    let b = restored.next_epoch(&tr).unwrap();
                    assert_eq!(format!("{a:?}"), format!("{b:?}"), "well {w}, {k} + {j}");
                }
            }
            cursor.next_epoch(&tr);
        }
        assert!(restores >= 4, "well {w}: {restores} restores");
    }
}

#[test]
fn the_cruise_middles_earth_quantities_from_its_ends_give_its_own_sensors() {
    // The cruise's middle takes its interval's ends' Earth quantities averaged, gravity less the
    // excess from the height's curvature ([`super::cruise`]). Against the middle's own, at its
    // latitude and height, its sensors agree to rounding; without the gravity term the fast
    // build at 20 Hz (well 3) misses by several ulps of gravity.
    use super::cruise::{gravity_curvature, midway};
    use crate::nav::earth::Local;
    for (w, tr) in fast_path_wells().into_iter().enumerate() {
        let mut cursor = tr.cursor();
        let mut l0 = tr.start.latitude;
        let (mut checked, mut worst, mut uncorrected) = (0, [0.0f64; 2], 0.0f64);
        for k in 0..tr.len().min(60_000) {
            let (t0, t1) = (k as f64 * tr.dt, (k + 1) as f64 * tr.dt);
            let l1 = cursor
                .step::<false>(&tr, FastPaths::NONE)
                .truth
                .position
                .latitude;
            if k % 97 == 0 && tr.interval_path(t0, t1) == Path::Cruise {
                let (e0, e1) = (tr.kinematics(t0), tr.kinematics(t1));
                let m = tr.kinematics(t0 + 0.5 * tr.dt);
                let (loc0, loc1) = (Local::at(l0, e0.height), Local::at(l1, e1.height));
                // The latitude's own middle is the ends' average to `L̈ dt²/8` (below 1e-20 rad).
                let own = Local::at(0.5 * (l0 + l1), m.height);
                let mid = midway(&loc0, &loc1, gravity_curvature(&tr) * m.trig.si);
                let (gyro, accel) = tr.sensors(&m, &own);
                let (gyro_mid, accel_mid) = tr.sensors(&m, &mid);
                let rate_scale = 7.3e-5 + gyro.norm();
                worst[0] = worst[0].max((gyro_mid - gyro).norm() / rate_scale);
                worst[1] = worst[1].max((accel_mid - accel).norm() / 9.8);
                uncorrected = uncorrected.max((midway(&loc0, &loc1, 0.0).g - own.g).abs() / own.g);
                checked += 1;
            }
            l0 = l1;
        }
        println!("well {w}: {checked} middles, {worst:?}, gravity uncorrected {uncorrected:e}");
        assert!(checked > 100, "well {w}: {checked} middles");
        // Rounding: an ulp or two of each scale.
        let ulps = 4.0 * f64::EPSILON;
        assert!(worst[0] < ulps, "well {w}: body rate {:e}", worst[0]);
        assert!(worst[1] < ulps, "well {w}: specific force {:e}", worst[1]);
        if w == 3 {
            assert!(
                uncorrected > 2.0 * ulps,
                "well {w}: gravity {uncorrected:e}"
            );
        }
    }
}
