//! The hole's geometric field effects (scenario::hole, docs/field.md): misalignment and sag,
//! tortuosity, rotary drilling. Each is checked for the ideal hole's bit-identity when its
//! magnitudes are 0, for its truth (the tool against the hole), and for the mechanization of its
//! error-free samples against that truth.

use fogmwd::scenario::field::{FieldEffect, FieldParams};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::simulation::free_inertial;

fn well(duration_s: f64) -> Trajectory {
    Trajectory::new(TrajectoryParams {
        duration_s,
        ..Default::default()
    })
    .unwrap()
}

fn with(effect: FieldEffect, set: &[(&str, f64)], seed: u64, duration_s: f64) -> Trajectory {
    let mut field = FieldParams::field().only(&[effect]);
    for (name, value) in set {
        field.set(name, *value).unwrap();
    }
    well(duration_s).with_field(field, seed).unwrap()
}

#[test]
fn zero_magnitudes_give_the_ideal_hole_bit_for_bit() {
    let ideal = well(700.0);
    // Every effect present in the parameters but at 0, with a seed: the same epochs.
    let zero = ideal.with_field(FieldParams::ideal(), 11).unwrap();
    assert!(zero.epochs().eq(ideal.epochs()));
    assert_eq!(zero.initial(), ideal.initial());
    assert_eq!(zero.field_draws(), &Default::default());
    for e in ideal.epochs().step_by(997) {
        assert_eq!(e.truth.angles, e.truth.hole);
    }
}

#[test]
fn a_misaligned_sagging_tool_turns_the_sensors_not_the_hole() {
    // Large angles (2° each, 2° sag) so second-order slips would show.
    let set = [("misalignment_sigma_deg", 2.0), ("sag_sigma_deg", 2.0)];
    let tr = with(FieldEffect::Misalignment, &set, 5, 1100.0);
    let d = *tr.field_draws();
    println!("draws: {d:?}");
    assert!(d.misalignment_x_rad != 0.0 && d.misalignment_z_rad != 0.0 && d.sag_rad != 0.0);
    let ideal = well(1100.0);
    let mut lateral_worst = 0.0f64;
    let mut axis_offset = 0.0f64;
    for (a, b) in tr.epochs().zip(ideal.epochs()) {
        // The hole (position, velocity, its axis) is the plan's, to rounding: the ideal well's
        // cruise advances its end by fixed turns (an ulp or so a step, 16 steps at most) where
        // the field hole evaluates every sample in full.
        let (p, q) = (a.truth.position, b.truth.position);
        assert!((p.latitude - q.latitude).abs() + (p.longitude - q.longitude).abs() < 1e-15);
        assert!((p.height - q.height).abs() < 1e-11);
        assert!((a.truth.velocity - b.truth.velocity).norm() < 1e-15);
        let (h, g) = (a.truth.hole, b.truth.angles);
        assert!((h.inclination - g.inclination).abs() + (h.azimuth - g.azimuth).abs() < 1e-14);
        assert!((h.toolface - g.toolface).abs() < 1e-14);
        assert_ne!(a.truth.angles, a.truth.hole);
        assert_ne!(a.imu.accel, b.imu.accel);
        // The velocity in the tool's axes has lateral parts of angle × speed: with the sag
        // `s sin I` in the hole's vertical plane and the misalignment δ in the body,
        // v_b ≈ speed·[δz − (s sin I) sin T, 1, −δx + (s sin I) cos T] to first order (the hole
        // axis is above the drooping tool: toward its high side, [−sin T, 0, cos T] in body axes).
        let speed = a.truth.velocity.norm();
        if speed > 0.0 {
            let v_b = a.truth.angles.c_nb() * a.truth.velocity / speed;
            let (s, c) = a.truth.hole.toolface.sin_cos();
            let sag = d.sag_rad * a.truth.hole.inclination.sin();
            let expected_x = d.misalignment_z_rad - sag * s;
            let expected_z = -d.misalignment_x_rad + sag * c;
            lateral_worst = lateral_worst
                .max((v_b.x - expected_x).abs())
                .max((v_b.z - expected_z).abs());
        }
        let axis = a.truth.angles.tool_axis_enu();
        let hole_axis = a.truth.hole.tool_axis_enu();
        axis_offset = axis_offset.max((axis - hole_axis).norm());
    }
    // Second order in 2° angles: (0.035)² ≈ 1.2e-3; the first-order model within 2e-3.
    assert!(
        lateral_worst < 2e-3,
        "lateral velocity model off by {lateral_worst}"
    );
    // The tool axis is off the hole's by about √(δx² + δz² + (s sin I)²) (≤ 0.1 rad here).
    assert!(axis_offset > 0.01 && axis_offset < 0.1, "{axis_offset}");
}

#[test]
fn sag_alone_lowers_the_inclination_by_sag_sin_i() {
    let set = [("misalignment_sigma_deg", 0.0), ("sag_sigma_deg", 0.5)];
    let tr = with(FieldEffect::Misalignment, &set, 2, 1100.0);
    let sag = tr.field_draws().sag_rad;
    assert!(sag != 0.0 && tr.field_draws().misalignment_x_rad == 0.0);
    for e in tr.epochs().step_by(1237) {
        let h = e.truth.hole;
        let expected = h.inclination - sag * h.inclination.sin();
        assert!((e.truth.angles.inclination - expected).abs() < 1e-15);
        assert_eq!(e.truth.angles.azimuth, h.azimuth);
        assert_eq!(e.truth.angles.toolface, h.toolface);
    }
}

#[test]
fn the_misaligned_tools_samples_reproduce_its_truth() {
    let set = [("misalignment_sigma_deg", 2.0), ("sag_sigma_deg", 2.0)];
    let tr = with(FieldEffect::Misalignment, &set, 5, 5100.0);
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("misaligned, sagging tool, error-free, 5100 s: {w:#?}");
    // As the ideal hole (tests/mechanization.rs): the generator's sensors and truth agree.
    assert!(w.horizontal_m < 0.02 && w.vertical_m < 0.02, "{w:?}");
    assert!(
        w.inclination_deg < 1e-4 && w.azimuth_deg < 1e-4 && w.toolface_deg < 1e-4,
        "{w:?}"
    );
    assert!(w.velocity_m_s < 1e-5, "{w:?}");
}

/// Trapezoidal integral of the truth's vertical velocity against its height: an independent
/// rule (error ~dt²·v̈/12 per sample, below 1e-7 m over the run here) for the generator's
/// Gauss–Legendre height.
fn height_against_velocity(tr: &Trajectory) -> f64 {
    let mut last = tr.initial();
    let mut integral = last.position.height;
    let mut worst = 0.0f64;
    for e in tr.epochs() {
        integral += 0.5 * tr.dt() * (last.velocity.z + e.truth.velocity.z);
        worst = worst.max((integral - e.truth.position.height).abs());
        last = e.truth;
    }
    worst
}

#[test]
fn a_tortuous_hole_wanders_and_its_position_is_its_velocitys_integral() {
    // Ten times the field curvature, so the wander is well above the checks' tolerances.
    let set = [("tortuosity_rad_per_m", 5.73e-3)];
    let tr = with(FieldEffect::Tortuosity, &set, 4, 5100.0);
    let ideal = well(5100.0);
    let (mut angle_off, mut height_off, mut lateral) = (0.0f64, 0.0f64, 0.0f64);
    for (a, b) in tr.epochs().zip(ideal.epochs()) {
        angle_off = angle_off.max((a.truth.hole.inclination - b.truth.hole.inclination).abs());
        height_off = height_off.max((a.truth.position.height - b.truth.position.height).abs());
        // The velocity is along the real hole (and the tool, without misalignment, on it): the
        // NHC holds along the wandering hole, not along the arc.
        let v_b = a.truth.angles.c_nb() * a.truth.velocity;
        lateral = lateral.max(v_b.x.abs()).max(v_b.z.abs());
        assert_eq!(a.truth.angles, a.truth.hole);
        // The stations' MD stays the tally's (to the ideal well's rounding of its cruise MD,
        // the anchor's plus `i v dt`: ulps of 1e-13 m).
        assert!((a.truth.md - b.truth.md).abs() < 1e-10);
    }
    println!("wander: {angle_off} rad, height {height_off} m, lateral {lateral} m/s");
    assert!(angle_off > 1e-3, "{angle_off}");
    assert!(height_off > 1e-3, "{height_off}");
    assert!(lateral < 1e-16, "{lateral}");
    let closure = height_against_velocity(&tr);
    println!("height against the integrated velocity: {closure} m");
    assert!(closure < 1e-6, "{closure}");
    assert!(height_against_velocity(&ideal) < 1e-6);
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("tortuous hole, error-free, 5100 s: {w:#?}");
    assert!(w.horizontal_m < 0.02 && w.vertical_m < 0.02, "{w:?}");
    assert!(
        w.inclination_deg < 1e-4 && w.azimuth_deg < 1e-4 && w.toolface_deg < 1e-4,
        "{w:?}"
    );
    assert!(w.velocity_m_s < 1e-5, "{w:?}");
}

#[test]
fn a_restored_cursor_in_a_field_hole_continues_bit_for_bit() {
    // The integrated height and the stand memo: a cursor that went through a save (its memos
    // refilled) gives the same epochs.
    let tr = well(1200.0)
        .with_field(
            FieldParams::field().only(&[
                FieldEffect::Tortuosity,
                FieldEffect::Rotation,
                FieldEffect::Misalignment,
            ]),
            8,
        )
        .unwrap();
    let mut cursor = tr.cursor();
    for _ in 0..40_000 {
        cursor.next_epoch(&tr);
    }
    let text = serde_json::to_string(&cursor).unwrap();
    let mut restored: fogmwd::scenario::EpochCursor = serde_json::from_str(&text).unwrap();
    for _ in 0..20_000 {
        assert_eq!(cursor.next_epoch(&tr), restored.next_epoch(&tr));
    }
}

#[test]
fn rotary_drilling_turns_the_rotated_stands_at_the_rpm_with_smooth_ramps() {
    let tr = with(FieldEffect::Rotation, &[], 6, 5100.0);
    let rpm = FieldParams::field().rotary_rpm;
    let omega = rpm * 2.0 * std::f64::consts::PI / 60.0;
    let rotated: Vec<bool> = (0..15).map(|k| tr.stand_rotated(k)).collect();
    println!("rotated stands: {rotated:?}");
    assert!(rotated.contains(&true) && rotated.contains(&false));
    let mut last = tr.initial();
    // The run starts drilling (at cruise speed, paper §4.1): a rotated first stand turns from
    // t = 0 on.
    let mut last_rate = if rotated[0] { omega } else { 0.0 };
    let mut worst_jump = 0.0f64;
    let (mut cruise_checked, mut slid_checked) = (0, 0);
    let speed = tr.profile().speed;
    for e in tr.epochs() {
        let rate =
            fogmwd::nav::angles::angle_difference(e.truth.angles.toolface, last.angles.toolface)
                / tr.dt();
        let stand = (e.truth.md / 10.0).floor() as u64;
        let cruising = e.truth.velocity.norm() == speed && last.velocity.norm() == speed;
        if cruising && rotated[stand as usize] {
            assert!((rate - omega).abs() < 1e-6 * omega, "{rate} vs {omega}");
            cruise_checked += 1;
        }
        // Not turning over the whole interval: both of its ends slid or at rest.
        let still = |moving: bool, md: f64| !moving || !rotated[(md / 10.0).floor() as usize];
        if still(e.truth.moving, e.truth.md) && still(last.moving, last.md) {
            assert_eq!(rate, 0.0, "t {}", e.truth.time);
            slid_checked += 1;
        }
        worst_jump = worst_jump.max((rate - last_rate).abs());
        (last, last_rate) = (e.truth, rate);
    }
    assert!(cruise_checked > 10_000 && slid_checked > 10_000);
    // A smooth start: the largest change of rate in one sample is the ramp's peak angular
    // acceleration (1.875 ω / ramp) times dt, not a jump to ω.
    let bound = 1.875 * omega / tr.params().ramp_duration_s * tr.dt() * 1.01;
    assert!(worst_jump < bound, "{worst_jump} vs {bound}");
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("rotary drilling at {rpm} rpm, error-free, 5100 s: {w:#?}");
    // At 80 rpm (4.8° a sample) the two-sample coning and sculling leave an attitude drift
    // that grows as ω³ (the same for a constant --toolface-rate-deg-per-s 480 well; docs/field.md
    // "Rotary drilling"): 3.9e-4° of azimuth and 34 m horizontal, 104 m vertical free-inertial
    // over 5100 s, against kilometres from the sensors' biases. The bounds hold it there.
    assert!(w.horizontal_m < 100.0 && w.vertical_m < 300.0, "{w:?}");
    assert!(
        w.inclination_deg < 1e-4 && w.azimuth_deg < 2e-3 && w.toolface_deg < 1e-3,
        "{w:?}"
    );
}

#[test]
fn slow_rotary_drilling_is_reproduced_as_closely_as_the_ideal_hole() {
    // At 10 rpm the algorithm's residual is below the ideal hole's own: any slip of the
    // generator's rotation (angle against rate, the stands' switching) would show here.
    let set = [("rotary_rpm", 10.0), ("sliding_fraction", 0.0)];
    let tr = with(FieldEffect::Rotation, &set, 6, 1200.0);
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("rotary drilling at 10 rpm, error-free, 1200 s: {w:#?}");
    assert!(w.horizontal_m < 0.02 && w.vertical_m < 0.01, "{w:?}");
    assert!(
        w.inclination_deg < 1e-5 && w.azimuth_deg < 1e-5 && w.toolface_deg < 1e-5,
        "{w:?}"
    );
}
