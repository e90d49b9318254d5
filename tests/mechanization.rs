//! The generator and the mechanization against each other over the full standard run.

use fogmwd::scenario::{Trajectory, TrajectoryParams, VibrationParams};
use fogmwd::sensor::FixedBias;
use fogmwd::simulation::free_inertial;

#[test]
fn error_free_samples_reproduce_the_truth_over_the_full_run() {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("error-free free-inertial maxima over 5100 s: {w:#?}");
    assert!(w.horizontal_m < 0.02, "horizontal {}", w.horizontal_m);
    assert!(w.vertical_m < 0.02, "vertical {}", w.vertical_m);
    assert!(w.inclination_deg < 1e-4 && w.azimuth_deg < 1e-4 && w.toolface_deg < 1e-4);
    assert!(w.velocity_m_s < 1e-5, "velocity {}", w.velocity_m_s);
}

#[test]
fn fixed_biases_alone_drive_free_inertial_errors_to_kilometres() {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    let run = free_inertial(&tr, Some(FixedBias::paper()));
    println!(
        "fixed-bias free-inertial maxima: {:#?}\nfinal error: {:#?}",
        run.maxima.whole_run, run.final_error
    );
    let w = run.maxima.whole_run;
    assert!(w.horizontal_m > 1000.0, "{}", w.horizontal_m);
    assert!(w.horizontal_m.is_finite() && w.vertical_m.is_finite());
    // The gyro bias enters the attitude, so the azimuth error grows to about ε·t.
    assert!(w.azimuth_deg > 0.05, "{}", w.azimuth_deg);
}

#[test]
fn a_turning_rotating_well_is_reproduced_too() {
    // Build, turn and string rotation together exercise coning and sculling.
    let params = TrajectoryParams {
        start_inclination_deg: 5.0,
        start_azimuth_deg: 350.0,
        build_rate_deg_per_30m: 10.0,
        turn_rate_deg_per_30m: 8.0,
        toolface_rate_deg_per_s: 60.0,
        duration_s: 1200.0,
        ..Default::default()
    };
    let tr = Trajectory::new(params).unwrap();
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("turning, rotating well, 1200 s: {w:#?}");
    // At 60 deg/s the two-sample coning algorithm leaves ~1e-6 deg of attitude error over
    // 1200 s (its O(dt^5) residual), which leaks gravity into a few centimetres: four orders of
    // magnitude below what the prototype's 0.2 deg/h FOG bias alone does in the same time.
    assert!(w.horizontal_m < 0.05 && w.vertical_m < 0.01, "{w:?}");
    assert!(
        w.inclination_deg < 1e-5 && w.azimuth_deg < 1e-5 && w.toolface_deg < 1e-5,
        "{w:?}"
    );
}

#[test]
fn toolface_indexing_at_connections_is_reproduced_too() {
    // The indexing turn (here 90° in 20 s at every stop) is generated analytically; the
    // mechanization integrating its samples must follow it as closely as the steady well.
    let params = TrajectoryParams {
        toolface_index_deg: 90.0,
        duration_s: 1100.0,
        ..Default::default()
    };
    let tr = Trajectory::new(params).unwrap();
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("indexed well, 1100 s (3 turns): {w:#?}");
    assert!(w.horizontal_m < 0.02 && w.vertical_m < 0.02, "{w:?}");
    assert!(
        w.inclination_deg < 1e-6 && w.azimuth_deg < 1e-6 && w.toolface_deg < 1e-6,
        "{w:?}"
    );
}

#[test]
fn a_vibrating_tool_is_reproduced_too() {
    // Vibration (scenario::vibration) is an analytic translation of up to 20 Hz in the hole
    // frame; integrating its error-free samples must follow the vibrating truth, velocity
    // included, as closely as the steady well (and a rotating string must not change that).
    let params = TrajectoryParams {
        toolface_rate_deg_per_s: 30.0,
        duration_s: 1100.0,
        ..Default::default()
    };
    let vibration = VibrationParams {
        drilling_lateral_m_s: 0.02,
        rest_m_s: 0.005,
        band_low_hz: 2.0,
        band_high_hz: 20.0,
        seed: 3,
    };
    let tr = Trajectory::with_vibration(params, vibration).unwrap();
    let w = free_inertial(&tr, None).maxima.whole_run;
    println!("vibrating tool, 1100 s: {w:#?}");
    assert!(w.horizontal_m < 0.02 && w.vertical_m < 0.02, "{w:?}");
    // 20 Hz tones are five samples a period at 100 Hz: the velocity integration's algorithmic
    // residual grows with frequency (1.6e-5 m/s here, 3.6e-6 m/s with the band cut to 2–5 Hz),
    // still three orders below the vibration (2e-2 m/s RMS).
    assert!(w.velocity_m_s < 5e-5, "{w:?}");
    assert!(
        w.inclination_deg < 1e-5 && w.azimuth_deg < 1e-5 && w.toolface_deg < 1e-5,
        "{w:?}"
    );
    // And the vibration is there: the truth's velocity differs from the steady well's.
    let steady = Trajectory::new(params).unwrap();
    let diff = tr
        .epochs()
        .zip(steady.epochs())
        .map(|(a, b)| (a.truth.velocity - b.truth.velocity).norm())
        .fold(0.0, f64::max);
    assert!(diff > 0.02, "largest vibration velocity {diff}");
}
