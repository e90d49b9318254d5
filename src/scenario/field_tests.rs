//! Tests of the field effects in the generated well: depth, vibration levels, shocks and the
//! epochs' mean-square vibration.

use super::field::{FieldEffect, FieldParams};
use super::shock::{Shock, DURATION_S};
use super::*;

fn short(duration_s: f64) -> TrajectoryParams {
    TrajectoryParams {
        duration_s,
        ..TrajectoryParams::default()
    }
}

fn field_only(effects: &[FieldEffect]) -> FieldParams {
    FieldParams::field().only(effects)
}

/// The tally differs from the truth by exactly the drawn terms at every connection: reference,
/// scale × MD, stretch × MD × TVD (the truth's own vertical depth), and the stands summed.
#[test]
fn the_tally_is_the_truth_plus_exactly_the_drawn_terms() {
    let tr = Trajectory::new(short(1900.0))
        .unwrap()
        .with_field(field_only(&[FieldEffect::Depth]), 9)
        .unwrap();
    let h0 = tr.initial().position.height;
    let tie_in = 100.0;
    let mut tally = PipeTally::for_trajectory(&tr, tie_in);
    let d = tally.errors().unwrap().clone();
    assert!(d.scale != 0.0 && d.reference_m != 0.0 && d.stretch_per_m != 0.0);
    let mut k = 0;
    let mut stands = 0.0;
    for e in tr.epochs() {
        let t = e.truth;
        let Some(md) = tally.advance(&t) else {
            continue;
        };
        k += 1;
        stands += d.stand_error_m(k);
        let tvd = h0 - t.position.height;
        let want = tie_in
            + t.md
            + (d.reference_m + d.scale * t.md + d.stretch_per_m * t.md * tvd + stands);
        assert!((md - want).abs() < 1e-12, "connection {k}: {md} vs {want}");
        assert!((md - tie_in - t.md).abs() > 1e-6, "the error is there");
        assert_eq!(tally.md(), md);
    }
    assert_eq!(k, 5);
    // The ideal hole's tally is the exact one, bit for bit.
    let ideal = Trajectory::new(short(700.0)).unwrap();
    let mut exact = PipeTally::for_trajectory(&ideal, tie_in);
    assert!(exact.errors().is_none());
    for e in ideal.epochs() {
        assert_eq!(exact.advance(&e.truth), connection_md(tie_in, &e.truth));
    }
}

#[test]
fn field_vibration_levels_drive_the_vibration_model() {
    let p = short(100.0);
    let plain = Trajectory::new(p).unwrap();
    let f = field_only(&[FieldEffect::Vibration]);
    let tr = plain.with_field(f, 3).unwrap();
    let v = tr.vibration().unwrap();
    assert_eq!(v.drilling_lateral_m_s, f.vibration_lateral_m_s);
    assert_eq!(v.rest_m_s, f.vibration_rest_m_s);
    assert_eq!((v.band_low_hz, v.band_high_hz, v.seed), (2.0, 20.0, 3));
    // The same tool as the explicit flags make, and reseeded per run.
    let explicit = Trajectory::with_vibration(
        p,
        VibrationParams {
            drilling_lateral_m_s: f.vibration_lateral_m_s,
            rest_m_s: f.vibration_rest_m_s,
            seed: 3,
            ..VibrationParams::none()
        },
    )
    .unwrap();
    assert_eq!(explicit.vibration(), tr.vibration());
    assert_eq!(tr.with_vibration_seed(8).vibration().unwrap().seed, 8);
    // An explicit band is kept; no field vibration keeps the explicit tool.
    let banded = Trajectory::with_vibration(
        p,
        VibrationParams {
            drilling_lateral_m_s: 0.02,
            band_high_hz: 10.0,
            ..VibrationParams::none()
        },
    )
    .unwrap();
    assert_eq!(
        banded
            .with_field(f, 1)
            .unwrap()
            .vibration()
            .unwrap()
            .band_high_hz,
        10.0
    );
    let kept = banded
        .with_field(field_only(&[FieldEffect::Depth]), 1)
        .unwrap();
    assert_eq!(kept.vibration(), banded.vibration());
    assert!(plain
        .with_field(FieldParams::ideal(), 1)
        .unwrap()
        .vibration()
        .is_none());
}

/// The pulse's velocity and acceleration are the derivatives of its displacement, its peak is
/// the drawn one, and it leaves no velocity and no displacement behind.
#[test]
fn the_shock_pulse_is_smooth_bounded_and_leaves_nothing_behind() {
    let shock = Shock {
        onset: 1.0,
        peak: Vector3::new(30.0, -50.0, 80.0),
    };
    let h = 1e-7;
    for s in [0.1, 0.33, 0.5, 0.77, 0.95] {
        let t = 1.0 + s * DURATION_S;
        let [x0, v0, _] = shock.at(t - h);
        let [_, v, a] = shock.at(t);
        let [x1, v1, _] = shock.at(t + h);
        let v_scale = shock.peak.norm() * DURATION_S;
        assert!(((x1 - x0) / (2.0 * h) - v).norm() < 1e-7 * v_scale, "s {s}");
        assert!(
            ((v1 - v0) / (2.0 * h) - a).norm() < 1e-5 * shock.peak.norm(),
            "s {s}"
        );
    }
    let [_, _, mid] = shock.at(1.0 + 0.5 * DURATION_S);
    assert!((mid - shock.peak).norm() < 1e-12 * shock.peak.norm());
    let bound = shock.peak.norm() * DURATION_S.powi(2) / (4.0 * std::f64::consts::PI.powi(2));
    let mut largest: f64 = 0.0;
    for j in 0..=1000 {
        let [x, _, _] = shock.at(1.0 + j as f64 * DURATION_S / 1000.0);
        largest = largest.max(x.norm());
    }
    assert!(largest <= bound * (1.0 + 1e-12) && largest > 0.999 * bound);
    for t in [1.0, 1.0 + DURATION_S, 0.5, 2.0] {
        let [x, v, a] = shock.at(t);
        assert!(
            x.norm() < 1e-18 && v.norm() < 1e-15 && a.norm() < 1e-9,
            "t {t}"
        );
    }
}

fn shocky(seed: u64, rate_per_h: f64, toolface_rate: f64) -> Trajectory {
    let mut f = field_only(&[FieldEffect::Shocks]);
    f.shock_rate_per_h = rate_per_h;
    Trajectory::new(TrajectoryParams {
        toolface_rate_deg_per_s: toolface_rate,
        ..short(700.0)
    })
    .unwrap()
    .with_field(f, seed)
    .unwrap()
}

/// Arrivals: Poisson at the rate while the string moves, none at rest, fixed by the seed, and
/// the peaks' parts with their 1σ.
#[test]
fn shocks_arrive_at_the_rate_while_drilling_only() {
    let rate = 3600.0;
    let (mut count, mut moving_s) = (0usize, 0.0);
    let (mut axial2, mut lateral2) = (0.0, 0.0);
    let g = crate::sensor::params::STANDARD_GRAVITY_M_S2;
    for seed in 0..6 {
        let tr = shocky(seed, rate, 0.0);
        let end = tr.params().duration_s;
        let mut first = Vec::new();
        tr.shocks_between(0.0, end, |s| {
            assert!(tr.profile().at(s.onset).speed > 0.0, "a shock at rest");
            let u = hole_direction_at(&tr, s.onset);
            let axial = s.peak.dot(&u);
            axial2 += axial * axial;
            lateral2 += (s.peak - axial * u).norm_squared();
            first.push(s);
        });
        count += first.len();
        let mut again = Vec::new();
        tr.shocks_between(0.0, end, |s| again.push(s));
        assert_eq!(first, again);
        if seed == 0 {
            let mut other = Vec::new();
            shocky(1, rate, 0.0).shocks_between(0.0, end, |s| other.push(s));
            assert_ne!(first, other);
        }
        moving_s += (0..7000)
            .filter(|j| tr.profile().at((*j as f64 + 0.5) * 0.1).speed > 0.0)
            .count() as f64
            * 0.1;
    }
    let expected = rate / 3600.0 * moving_s;
    // Poisson: 1σ of the count is its square root (≈ 60 of ≈ 3600).
    assert!(
        (count as f64 - expected).abs() < 4.0 * expected.sqrt(),
        "{count} shocks, {expected} expected"
    );
    let f = field_only(&[FieldEffect::Shocks]);
    let n = count as f64;
    let axial_rms = (axial2 / n).sqrt() / g;
    let lateral_rms = (lateral2 / n).sqrt() / g;
    assert!(
        (axial_rms / f.shock_axial_g - 1.0).abs() < 0.05,
        "{axial_rms}"
    );
    assert!(
        (lateral_rms / f.shock_lateral_g - 1.0).abs() < 0.05,
        "{lateral_rms}"
    );
}

fn hole_direction_at(tr: &Trajectory, t: f64) -> Vector3<f64> {
    let k = tr.kinematics(t);
    crate::nav::angles::hole_direction_enu(k.angles.inclination, k.angles.azimuth)
}

/// The per-interval mean specific force carries each pulse's exact integral (checked against a
/// brute-force 20000-point rule on the rotating string), which the 3-point rule would alias;
/// the truth's velocity is the smooth path's plus the pulse's.
#[test]
fn sensors_integrate_the_pulse_exactly_and_the_truth_carries_it() {
    // 80 rpm: the body frame turns 0.05 rad over a pulse.
    let tr = shocky(4, 3600.0, 480.0);
    let smooth = Trajectory::new(*tr.params()).unwrap();
    let dt = tr.dt();
    let mut checked = 0;
    let (mut aliased, mut worst): (f64, f64) = (0.0, 0.0);
    let (mut cursor, mut plain) = (tr.cursor(), smooth.cursor());
    while let (Some(e), Some(p)) = (cursor.next_epoch(&tr), plain.next_epoch(&smooth)) {
        let (t1, t0) = (e.imu.time, e.imu.time - dt);
        let mut pulses = Vec::new();
        tr.shocks_between(t0 - DURATION_S, t1, |s| pulses.push(s));
        if pulses.is_empty() {
            // The same sample, to the rounding a past pulse's displacement left in latitude.
            assert!((e.imu.accel - p.imu.accel).norm() < 1e-11);
            assert!((e.imu.gyro - p.imu.gyro).norm() < 1e-12);
            assert!((e.truth.velocity - p.truth.velocity).norm() < 1e-15);
            // A past pulse's displacement steps add up to zero, to rounding.
            let dp = e.truth.position.enu_offset_from(&p.truth.position);
            assert!(dp.norm() < 1e-9, "{dp}");
            continue;
        }
        if checked >= 150 {
            continue;
        }
        // Brute force: the pulses' part of f^b on a fine midpoint rule.
        let n = 20_000;
        let loc = earth::Local::at(p.truth.position.latitude, p.truth.position.height);
        let part = |t: f64| {
            let k = tr.kinematics(t);
            let (mut a, mut v) = (Vector3::zeros(), Vector3::zeros());
            for s in &pulses {
                let [_, vs, as_] = s.at(t);
                a += as_;
                v += vs;
            }
            let w = 2.0 * loc.earth_rate() + loc.transport_rate(&k.velocity);
            k.trig.c_nb() * (a + w.cross(&v))
        };
        let brute = (0..n)
            .map(|j| part(t0 + (j as f64 + 0.5) * dt / n as f64))
            .sum::<Vector3<f64>>()
            / n as f64;
        let got = e.imu.accel - p.imu.accel;
        let scale = pulses.iter().map(|s| s.peak.norm()).sum::<f64>();
        worst = worst.max((got - brute).norm() / scale);
        assert!(
            (got - brute).norm() < 1e-8 * scale,
            "t {t1}: {got} vs {brute} (peak {scale})"
        );
        let three: Vector3<f64> = GAUSS_NODES
            .iter()
            .zip(GAUSS_WEIGHTS)
            .map(|(x, w)| w * part(t0 + x * dt))
            .sum();
        aliased = aliased.max((three - brute).norm() / scale);
        let v_pulse: Vector3<f64> = pulses.iter().map(|s| s.at(t1)[1]).sum();
        assert!((e.truth.velocity - p.truth.velocity - v_pulse).norm() < 1e-12);
        checked += 1;
    }
    eprintln!("{checked} intervals: off the fine rule by {worst:e} of the peak; the 3-point rule by {aliased:e}");
    assert!(checked > 100, "{checked} intervals with a pulse");
    assert!(
        aliased > 0.05,
        "the 3-point rule would be off by {aliased} of the peak"
    );
}

/// The epochs' mean square of the vibratory acceleration is the interval's (a fine rule on the
/// tones), per body axis, and zero for a still tool.
#[test]
fn epochs_carry_the_mean_square_vibration() {
    let tr = Trajectory::new(short(30.0))
        .unwrap()
        .with_field(field_only(&[FieldEffect::Vibration]), 2)
        .unwrap();
    for e in tr.epochs().step_by(97).take(20) {
        let (t1, dt) = (e.imu.time, e.imu.dt);
        let n = 4000;
        let fine = (0..n)
            .map(|j| {
                let k = tr.kinematics(t1 - dt + (j as f64 + 0.5) * dt / n as f64);
                let a = k.trig.c_nb() * k.vibration_accel;
                a.component_mul(&a)
            })
            .sum::<Vector3<f64>>()
            / n as f64;
        assert!(
            (e.vibration_mean_square - fine).norm() < 2e-3 * fine.norm(),
            "{} vs {fine}",
            e.vibration_mean_square
        );
        assert!(fine.norm() > 0.0);
    }
    let still = Trajectory::new(short(30.0)).unwrap();
    assert!(still
        .epochs()
        .all(|e| e.vibration_mean_square == Vector3::zeros()));
}

/// The vibrating well is the still one moved by the vibration model's displacement and a
/// constant offset: latitude and longitude are the velocity's integral from the common start
/// (so they miss the start's own horizontal displacement), the height is taken in closed form.
/// So the across-hole displacement the filter sees is the model's (RMS per axis
/// `VibrationParams::displacement_rms_m`), and a plain difference of the two wells' positions
/// carries that offset besides (of the displacement's own size).
#[test]
fn the_vibrating_well_is_the_still_one_plus_the_vibrations_displacement() {
    use super::vibration::HoleFrame;
    use crate::nav::angles::AngleTrig;
    let still = Trajectory::new(short(700.0)).unwrap();
    let f = field_only(&[FieldEffect::Vibration]);
    for seed in [1, 4] {
        let tr = still.with_field(f, seed).unwrap();
        let vib = tr.vibration.unwrap();
        let cruise = tr.cruise_speed();
        let (mut offset, mut checked, mut worst) = (None, 0, 0.0f64);
        for (a, b) in tr.epochs().zip(still.epochs()) {
            // At the cruise speed the envelope is the drilling level and nothing else moves it.
            if (b.truth.velocity.norm() - cruise).abs() > 1e-9 * cruise {
                continue;
            }
            let frame = HoleFrame::new(&AngleTrig::of(&a.truth.hole), 0.0, 0.0, 0.0, 0.0);
            let model = vib.at(a.truth.time, [1.0, 0.0, 0.0], &frame).displacement;
            let rest = a.truth.position.enu_offset_from(&b.truth.position) - model;
            let first = *offset.get_or_insert(rest);
            worst = worst.max((rest - first).norm());
            checked += 1;
        }
        let offset = offset.unwrap();
        assert!(checked > 40_000, "{checked}");
        // Within a micrometre (1 % of the displacement) over 700 s: the horizontal integral
        // takes the radii at the moved point.
        assert!(worst < 1e-6, "seed {seed}: {worst:e} m");
        assert!(offset.z.abs() < 1e-9, "the height has no offset: {offset}");
        assert!(
            offset.norm() > 1e-5,
            "the horizontal offset is there: {offset}"
        );
    }
}
