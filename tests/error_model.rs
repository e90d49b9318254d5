//! The linearised error model against the nonlinear mechanization (docs/algorithms.md §3): perturb the
//! state by δx, propagate the perturbed and the nominal INS for 30 s along the standard
//! trajectory, and compare the difference with Φ δx. The gyro error includes a decaying
//! bias-instability part `β(t) = β₀ e^{−t/T}`, the filter's Gauss–Markov states.

use fogmwd::filter::model::{self, StateMat, StateVec, ACC, ATT, GM, GYR, POS, VEL};
use fogmwd::filter::ProcessNoise;
use fogmwd::nav::earth;
use fogmwd::nav::{NavState, Strapdown};
use fogmwd::scenario::{Trajectory, TrajectoryParams};
use fogmwd::simulation::initial_state;
use nalgebra::{UnitQuaternion, Vector3};

/// The error state of `computed` relative to `nominal`, in the filter's definitions.
fn error_state(computed: &NavState, nominal: &NavState) -> [Vector3<f64>; 3] {
    let dp = Vector3::new(
        computed.position.latitude - nominal.position.latitude,
        computed.position.longitude - nominal.position.longitude,
        computed.position.height - nominal.position.height,
    );
    let dv = computed.velocity - nominal.velocity;
    // C' = exp(−φ×) C  ⇒  φ = −log(C' Cᵀ).
    let phi = -(computed.attitude * nominal.attitude.inverse()).scaled_axis();
    [dp, dv, phi]
}

/// Position error in metres (north, east, up) for norms.
fn pos_m(dp: &Vector3<f64>, nav: &NavState) -> Vector3<f64> {
    let lat = nav.position.latitude;
    Vector3::new(
        dp.x * (earth::meridian_radius(lat) + nav.position.height),
        dp.y * (earth::prime_vertical_radius(lat) + nav.position.height) * lat.cos(),
        dp.z,
    )
}

fn check_window(start_s: f64, span_s: f64) -> [f64; 3] {
    let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
    let mut epochs = tr.epochs().peekable();
    let mut nominal_init = initial_state(&tr.initial());
    while epochs.peek().is_some_and(|e| e.imu.time <= start_s + 1e-9) {
        let e = epochs.next().unwrap();
        nominal_init = initial_state(&e.truth);
    }
    let dp0 = Vector3::new(1e-7, -1.5e-7, 0.5);
    let dv0 = Vector3::new(0.01, -0.008, 0.005);
    let phi0 = Vector3::new(1e-4, -1.5e-4, 3e-4);
    let accel_bias = Vector3::new(1e-3, -1e-3, 2e-3);
    let gyro_bias = Vector3::new(1e-6, -1.5e-6, 2e-6);
    let mut x0 = StateVec::zeros();
    x0.fixed_rows_mut::<3>(POS).copy_from(&dp0);
    x0.fixed_rows_mut::<3>(VEL).copy_from(&dv0);
    x0.fixed_rows_mut::<3>(ATT).copy_from(&phi0);
    x0.fixed_rows_mut::<3>(ACC).copy_from(&accel_bias);
    x0.fixed_rows_mut::<3>(GYR).copy_from(&gyro_bias);
    let beta0 = Vector3::new(2e-6, 1e-6, -1.5e-6);
    let time_s = [30.0, 50.0, 20.0];
    x0.fixed_rows_mut::<3>(GM).copy_from(&beta0);
    let noise = ProcessNoise {
        gyro_arw: 0.0,
        accel_vrw: 0.0,
        gyro_bias_rw: 0.0,
        accel_bias_rw: 0.0,
        gyro_axis_scale: [1.0; 3],
        accel_axis_scale: [1.0; 3],
        gyro_gm_sigma: [1e-6; 3],
        gyro_gm_time_s: time_s,
    };

    let perturbed_init = NavState {
        position: fogmwd::nav::Position {
            latitude: nominal_init.position.latitude + dp0.x,
            longitude: nominal_init.position.longitude + dp0.y,
            height: nominal_init.position.height + dp0.z,
        },
        velocity: nominal_init.velocity + dv0,
        attitude: UnitQuaternion::from_scaled_axis(-phi0) * nominal_init.attitude,
        ..nominal_init
    };
    let mut nominal = Strapdown::new(nominal_init);
    let mut perturbed = Strapdown::new(perturbed_init);
    let mut phi = StateMat::identity();
    let steps = (span_s / tr.dt()).round() as usize;
    let mut elapsed = 0.0;
    for e in epochs.take(steps) {
        let before = *nominal.state();
        let c_bn = before.attitude.to_rotation_matrix().into_inner();
        let f_n = c_bn * e.imu.accel;
        let f = model::system_matrix(&before, &f_n, &noise);
        let fdt = f * e.imu.dt;
        phi = (StateMat::identity() + fdt + 0.5 * fdt * fdt) * phi;
        nominal.step(&e.imu);
        let mut biased = e.imu;
        biased.accel += accel_bias;
        // β over the sample interval: its mean there, as the INS integrates it.
        let beta = Vector3::from_fn(|k, _| {
            let t = time_s[k];
            beta0[k] * t * ((-elapsed / t).exp() - (-(elapsed + e.imu.dt) / t).exp()) / e.imu.dt
        });
        biased.gyro += gyro_bias + beta;
        perturbed.step(&biased);
        elapsed += e.imu.dt;
    }
    let predicted = phi * x0;
    let actual = error_state(perturbed.state(), nominal.state());
    let nav = nominal.state();
    let groups = [
        (
            pos_m(&actual[0], nav),
            pos_m(&predicted.fixed_rows::<3>(POS).into(), nav),
        ),
        (actual[1], predicted.fixed_rows::<3>(VEL).into()),
        (actual[2], predicted.fixed_rows::<3>(ATT).into()),
    ];
    let mut rel = [0.0; 3];
    for (i, (a, p)) in groups.iter().enumerate() {
        rel[i] = (a - p).norm() / a.norm();
        println!(
            "window {start_s} s + {span_s} s, group {}: actual {:?} predicted {:?} relative error {:.2e}",
            ["position (m)", "velocity (m/s)", "attitude (rad)"][i],
            a.as_slice(),
            p.as_slice(),
            rel[i]
        );
    }
    rel
}

#[test]
fn linear_error_model_matches_the_perturbed_mechanization_for_30_s() {
    for start in [0.0, 285.0, 2000.0] {
        let rel = check_window(start, 30.0);
        for (i, r) in rel.iter().enumerate() {
            assert!(*r < 0.05, "window {start}: group {i} relative error {r}");
        }
    }
}
