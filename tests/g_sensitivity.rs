//! The g-sensitivity states' drive of the navigation errors (docs/algorithms.md §10.6) against the
//! nonlinear mechanization: a gyro triad with a g-sensitivity `G` (rate error `G f^b`) is
//! integrated beside the error-free one for 30 s, and the difference is compared with the
//! filter's linear model, epoch by epoch as the engine forms it: `x ← Φ x + Γ δG` with `Φ` the
//! 21-state transition ([`model::Transition::at`]) and `Γ` the sum over the epoch's samples
//! ([`GCoupling`]), `δG = Ĝ − G = −G` (nothing estimated).

use fogmwd::filter::augmented::{FieldVec, GCoupling, GYRO_G};
use fogmwd::filter::model::{self, StateVec, ATT, VEL};
use fogmwd::filter::ProcessNoise;
use fogmwd::nav::{NavState, Strapdown};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::simulation::initial_state;
use nalgebra::{Matrix3, Vector3};

/// 20 to 50 °/h per g (rad/s per m/s²): large enough to stand above the mechanization's own
/// rounding over 30 s, small enough to stay linear (a few mrad).
fn sensitivity() -> Matrix3<f64> {
    let deg_h_per_g = 1.0_f64.to_radians() / 3600.0 / 9.80665;
    Matrix3::new(40.0, -25.0, 30.0, 20.0, -50.0, 35.0, -30.0, 45.0, 25.0) * deg_h_per_g
}

/// The attitude and velocity errors `[φ, δv]` after `span_s` from `start_s`, by the mechanization
/// and by the linear model; with `per_sample` false, `Γ` from the epoch's end attitude and mean
/// specific force instead (what `F` at the end of the epoch would give).
fn window(
    params: TrajectoryParams,
    start_s: f64,
    span_s: f64,
    per_sample: bool,
) -> [Vector3<f64>; 4] {
    let tr = Trajectory::new(params).unwrap();
    let mut epochs = tr.epochs().peekable();
    let mut init = initial_state(&tr.initial());
    while epochs.peek().is_some_and(|e| e.imu.time <= start_s + 1e-9) {
        init = initial_state(&epochs.next().unwrap().truth);
    }
    let g = sensitivity();
    let mut dg = FieldVec::zeros();
    for i in 0..3 {
        for j in 0..3 {
            dg[GYRO_G + 3 * i + j] = -g[(i, j)];
        }
    }
    let noise = ProcessNoise {
        gyro_arw: 0.0,
        accel_vrw: 0.0,
        gyro_bias_rw: 0.0,
        accel_bias_rw: 0.0,
        gyro_axis_scale: [1.0; 3],
        accel_axis_scale: [1.0; 3],
        gyro_gm_sigma: [1e-6; 3],
        gyro_gm_time_s: [100.0; 3],
    };
    let mut nominal = Strapdown::new(init);
    let mut perturbed = Strapdown::new(init);
    let mut x = StateVec::zeros();
    let mut coupling = GCoupling::default();
    let (mut sum_f_n_dt, mut dt, mut pending) = (Vector3::zeros(), 0.0, 0);
    let steps = (span_s / tr.dt()).round() as usize;
    for e in epochs.take(steps) {
        let c_bn = nominal.state().attitude.to_rotation_matrix().into_inner();
        let dv = e.imu.delta_velocity();
        sum_f_n_dt += c_bn * dv;
        dt += e.imu.dt;
        pending += 1;
        nominal.step(&e.imu);
        let c_end = nominal.state().attitude.to_rotation_matrix().into_inner();
        coupling.sample(&(0.5 * (c_bn + c_end)), &dv);
        let mut biased = e.imu;
        biased.gyro += g * e.imu.accel;
        perturbed.step(&biased);
        if pending == 10 {
            let nav: NavState = *nominal.state();
            let f_n = sum_f_n_dt / dt;
            let (phi, c_end) = model::Transition::at(&nav, &f_n, &noise, dt);
            let gamma = if per_sample {
                coupling.gamma(&phi)
            } else {
                let mut end = GCoupling::default();
                end.sample(&c_end, &(c_end.transpose() * f_n * dt));
                end.gamma(&phi)
            };
            x = phi.full() * x + gamma * dg;
            coupling = GCoupling::default();
            (sum_f_n_dt, dt, pending) = (Vector3::zeros(), 0.0, 0);
        }
    }
    let (p, n) = (perturbed.state(), nominal.state());
    // C' = exp(−φ×) C  ⇒  φ = −log(C' Cᵀ).
    let phi = -(p.attitude * n.attitude.inverse()).scaled_axis();
    [
        phi,
        x.fixed_rows::<3>(ATT).into(),
        p.velocity - n.velocity,
        x.fixed_rows::<3>(VEL).into(),
    ]
}

fn relative(actual: &Vector3<f64>, predicted: &Vector3<f64>) -> f64 {
    (actual - predicted).norm() / actual.norm()
}

#[test]
fn the_g_sensitivity_drive_matches_the_perturbed_mechanization() {
    // Sliding (the standard well: toolface fixed), through a stop and the drilling after it.
    for start in [0.0, 285.0, 2000.0] {
        let [phi, phi_lin, dv, dv_lin] = window(TrajectoryParams::default(), start, 30.0, true);
        let (ra, rv) = (relative(&phi, &phi_lin), relative(&dv, &dv_lin));
        println!("sliding {start} s: φ {phi:?} vs {phi_lin:?} ({ra:.1e}); δv ({rv:.1e})");
        assert!(phi.norm() > 1e-4, "the perturbation is felt: {phi:?}");
        assert!(ra < 1e-3, "window {start}: attitude relative error {ra}");
        assert!(rv < 2e-2, "window {start}: velocity relative error {rv}");
    }
}

#[test]
fn in_a_rotating_string_the_drive_is_summed_over_the_samples() {
    let rotating = |deg_per_s: f64| TrajectoryParams {
        toolface_rate_deg_per_s: deg_per_s,
        ..TrajectoryParams::default()
    };
    // 60 °/s about the tool axis (6° per filter epoch) for 30 s.
    let [phi, phi_lin, dv, dv_lin] = window(rotating(60.0), 100.0, 30.0, true);
    let (ra, rv) = (relative(&phi, &phi_lin), relative(&dv, &dv_lin));
    println!("60 °/s, 30 s: φ {phi:?} vs {phi_lin:?} ({ra:.1e}); δv ({rv:.1e})");
    assert!(ra < 1e-3, "attitude relative error {ra}");
    assert!(rv < 5e-2, "velocity relative error {rv}");
    // 80 rpm (4.8° per sample, 48° per epoch) over half a second: `F` at each epoch's end
    // instead of the samples' sum misses what turns within the epoch (over many turns both
    // average out).
    let [phi, phi_lin, _, _] = window(rotating(480.0), 100.0, 0.5, true);
    let [_, phi_end, _, _] = window(rotating(480.0), 100.0, 0.5, false);
    let (ra, r_end) = (relative(&phi, &phi_lin), relative(&phi, &phi_end));
    println!("80 rpm, 0.5 s: summed {ra:.1e}, at the epoch's end {r_end:.1e}");
    assert!(ra < 2e-3, "attitude relative error {ra}");
    assert!(r_end > 20.0 * ra, "{r_end} against {ra}");
}

/// The rectification of the vibration under string rotation (docs/field.md, "The g-sensitivity
/// states"): a tool vibrating laterally in a rotating string, sensors error-free, the field
/// states on. With the vibration's specific force in `Φ`'s velocity–attitude block the NHC's
/// updates drifted the heading (at 15 mm/s, the NHC's σ with it: M4 azimuth 0.078°, against
/// 0.003° for the still tool; with the g-sensitivity states at 5 mm/s, 1.2° in the CLI's same
/// run); with the low-passed specific force (`FieldFilter::phi_specific_force`) it is what the
/// vibration-free tool has.
fn rotating_vibrating_tool(sensor_vibration: bool, lateral_m_s: f64) -> f64 {
    use fogmwd::scenario::field::{FieldEffect, FieldParams};
    use fogmwd::simulation::run_method;
    use fogmwd::survey::{FilterTuning, Method};
    let mut effects = vec![FieldEffect::Vibration, FieldEffect::Rotation];
    if sensor_vibration {
        effects.push(FieldEffect::SensorVibration);
    }
    let mut field = FieldParams::field().only(&effects);
    field.vibration_lateral_m_s = lateral_m_s;
    field.accel_vre_ug_per_g2 = 0.0;
    let tr = Trajectory::new(TrajectoryParams::default())
        .unwrap()
        .with_field(field, 1)
        .unwrap();
    let tuning = FilterTuning::default().with_field_states(&field, &tr);
    let run = run_method(&tr, Method::M4, &tuning, |s| *s, None).unwrap();
    run.maxima.whole_run.azimuth_deg
}

#[test]
fn a_rotating_vibrating_tool_keeps_its_heading() {
    let still = rotating_vibrating_tool(false, 0.0);
    let vibrating = rotating_vibrating_tool(false, 0.015);
    println!("M4 azimuth, rotation: still {still:.4}°, vibrating at 15 mm/s {vibrating:.4}°");
    assert!(
        vibrating < 0.02,
        "{vibrating}° (0.078° with the vibration in Φ)"
    );
    // The g-sensitivity states: error-free but for `G f`, at the preset's vibration.
    let g_states = rotating_vibrating_tool(true, 0.005);
    println!("with the g-sensitivity: {g_states:.4}°");
    assert!(
        g_states < 0.15,
        "{g_states}° (1.2° with the vibration in Φ)"
    );
}
