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
        // The hole (position, velocity, its axis) is the plan's, bit for bit.
        assert_eq!(a.truth.position, b.truth.position);
        assert_eq!(a.truth.velocity, b.truth.velocity);
        assert_eq!(a.truth.hole, b.truth.angles);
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
