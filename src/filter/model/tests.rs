//! The error model's discretization against its dense references.

use super::*;
use crate::nav::angles::SurveyAngles;
use crate::nav::earth::Position;

/// The tests' process noise: the prototype's orders of magnitude, per-axis scales as given.
fn test_noise(gyro_axis_scale: [f64; 3], accel_axis_scale: [f64; 3]) -> ProcessNoise {
    ProcessNoise {
        gyro_arw: 1e-5,
        accel_vrw: 1e-4,
        gyro_bias_rw: 1e-8,
        accel_bias_rw: 1e-6,
        gyro_axis_scale,
        accel_axis_scale,
        gyro_gm_sigma: [1e-6, 2e-6, 1.5e-6],
        gyro_gm_time_s: [30.0, 50.0, 20.0],
    }
}

#[test]
fn block_discretization_equals_the_full_one() {
    let nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::new(0.01, -0.03, -0.02),
        attitude: SurveyAngles::from_degrees(33.0, 150.0, 20.0).q_bn(),
    };
    let f_n = Vector3::new(0.01, -0.02, 9.8);
    let noise = test_noise([1.0; 3], [1.0; 3]);
    let f = system_matrix(&nav, &f_n, &noise);
    let c_bn = nav.attitude.to_rotation_matrix().into_inner();
    let t = Transition::from_system(&f, 0.1);
    // The engine's block construction equals the one from the dense F.
    let (at, at_c_bn) = Transition::at(&nav, &f_n, &noise, 0.1);
    assert!((at.full() - t.full()).abs().max() < 1e-18);
    assert_eq!(at_c_bn, c_bn);
    // Isotropic (the diagonal path) and per-axis densities (the rotated blocks).
    for (gs, acs) in [([1.0; 3], [1.0; 3]), ([0.8, 1.0, 0.6], [0.45, 0.8, 1.0])] {
        let noise = ProcessNoise {
            gyro_axis_scale: gs,
            accel_axis_scale: acs,
            ..noise
        };
        let (phi, qd) = discretize(&f, &noise_input(&nav), &noise, 0.1);
        assert!((t.full() - phi).abs().max() < 1e-15);
        let block = discrete_noise(&t, &noise, &c_bn, 0.1).full();
        assert!((block - qd).abs().max() < 1e-20, "{gs:?} {acs:?}");
        // Positive semidefinite, as a covariance must be (the ½(ΦD + DΦᵀ)Δt form is not:
        // it has position–velocity terms without position ones).
        let eig = block.symmetric_eigenvalues();
        let (min, max) = (eig.min(), eig.max());
        assert!(
            min >= -1e-12 * max,
            "{gs:?} {acs:?}: eigenvalues {min:e} … {max:e}"
        );
        let d = StateMat::from_diagonal(&noise_diagonal(&noise));
        let old = 0.5 * (t.full() * d + d * t.full().transpose()) * 0.1;
        assert!(old.symmetric_eigenvalues().min() < -1e-6 * max);
    }
}

#[test]
fn the_avx_builds_equal_the_portable_ones() {
    let nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::new(0.01, -0.03, -0.02),
        attitude: SurveyAngles::from_degrees(33.0, 150.0, 20.0).q_bn(),
    };
    let c_mean = SurveyAngles::from_degrees(33.1, 150.2, 40.0)
        .c_nb()
        .transpose();
    let f_n = Vector3::new(0.01, -0.02, 9.8);
    for gs in [[1.0; 3], [0.8, 1.0, 0.6]] {
        let noise = test_noise(gs, [1.0; 3]);
        let (phi, c_bn) = Transition::over(&nav, &f_n, Some(&c_mean), &noise, 0.1);
        let mut phi_any = Transition::zeros();
        let c_any = phi_any.over_any::<false>(&nav, &f_n, Some(&c_mean), &noise, 0.1);
        assert_eq!((phi, c_bn), (phi_any, c_any));
        assert_eq!(
            discrete_noise(&phi, &noise, &c_bn, 0.1),
            discrete_noise_any(&phi, &noise, &c_bn, 0.1)
        );
    }
}

/// Every bit of `Φ`'s blocks.
fn transition_bits(t: &Transition) -> Vec<u64> {
    let entries = t.a.iter().chain(t.b.iter()).chain(t.d.iter());
    entries.map(|x| x.to_bits()).collect()
}

#[cfg(target_arch = "x86_64")]
#[test]
fn the_avx_transition_is_the_portable_one_bit_for_bit_on_random_states() {
    use rand::{RngExt, SeedableRng};
    assert!(std::is_x86_feature_detected!("avx"), "not tested");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
    let mut u = move |a: f64| a * (2.0 * rng.random::<f64>() - 1.0);
    let noise = test_noise([0.8, 1.0, 0.6], [1.0; 3]);
    for k in 0..2_000 {
        // Latitudes to ±80°, velocities to 5 m/s (some components exactly zero, so exact
        // zeros and their signs pass through the products), any attitude, a mean attitude
        // or none, epochs of 10 ms to 1 s.
        let mut velocity = Vector3::new(u(5.0), u(5.0), u(1.0));
        if k % 3 == 0 {
            velocity[k % 3] = 0.0;
        }
        let nav = NavState {
            time: 0.0,
            position: Position {
                latitude: u(1.4),
                longitude: u(3.0),
                height: u(5000.0),
            },
            velocity,
            attitude: nalgebra::UnitQuaternion::from_scaled_axis(Vector3::new(
                u(3.0),
                u(3.0),
                u(3.0),
            )),
        };
        let mean = nalgebra::UnitQuaternion::from_scaled_axis(Vector3::new(u(3.0), u(3.0), u(3.0)))
            .to_rotation_matrix()
            .into_inner();
        let mut f_n = Vector3::new(u(30.0), u(30.0), 9.8 + u(20.0));
        if k % 5 == 0 {
            f_n[k % 3] = -0.0;
        }
        let c_mean = (k % 4 != 0).then_some(&mean);
        let dt = 0.01 + 0.99 * u(1.0).abs();
        let mut fast = Transition::zeros();
        // SAFETY: the CPU has AVX (asserted above).
        let c_fast = unsafe { fast.over_avx(&nav, &f_n, c_mean, &noise, dt) };
        let mut portable = Transition::zeros();
        let c_portable = portable.over_any::<false>(&nav, &f_n, c_mean, &noise, dt);
        assert_eq!(transition_bits(&fast), transition_bits(&portable), "{k}");
        assert_eq!(c_fast, c_portable);
    }
}

#[test]
fn bias_instability_states_settle_at_their_sigma_and_forget_at_their_time() {
    // Alone (no coupling in), a β state's variance from zero reaches σ² with time constant
    // T/2 and its correlation with its own past decays as e^(−t/T).
    let nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::zeros(),
        attitude: SurveyAngles::from_degrees(30.0, 180.0, 0.0).q_bn(),
    };
    let noise = ProcessNoise {
        gyro_arw: 0.0,
        accel_vrw: 0.0,
        gyro_bias_rw: 0.0,
        accel_bias_rw: 0.0,
        gyro_axis_scale: [1.0; 3],
        accel_axis_scale: [1.0; 3],
        gyro_gm_sigma: [1e-6, 2e-6, 1.5e-6],
        gyro_gm_time_s: [30.0, 50.0, 20.0],
    };
    let f = system_matrix(&nav, &Vector3::new(0.0, 0.0, 9.8), &noise);
    let t = Transition::from_system(&f, 0.1);
    let c_bn = nav.attitude.to_rotation_matrix().into_inner();
    let qd = discrete_noise(&t, &noise, &c_bn, 0.1);
    let mut p = crate::filter::Kalman::new(StateMat::zeros());
    for _ in 0..5000 {
        p.predict_blocks(&t, &qd);
    }
    for k in 0..3 {
        let v = p.p[(GM + k, GM + k)];
        let s2 = noise.gyro_gm_sigma[k].powi(2);
        assert!((v / s2 - 1.0).abs() < 0.01, "axis {k}: {v} against {s2}");
        let decay = t.gm_decay()[k].powi(10 * noise.gyro_gm_time_s[k] as i32);
        assert!((decay - (-1.0f64).exp()).abs() < 1e-3, "axis {k}: {decay}");
    }
}

/// The prediction with the trapezoid folded in, `Φ (P + ½DΔt) Φᵀ + ½DΔt`, against the block
/// prediction with `Q_d` of [`discrete_noise`]: equal to rounding of the entries' scale, for
/// isotropic and per-axis densities, from a `P` spread over orders of magnitude as the
/// filter's is; and `½DΔt` is `½ G Q Gᵀ Δt` of the dense noise input.
#[test]
fn the_folded_trapezoid_equals_the_prediction_with_discrete_noise() {
    let nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::new(0.01, -0.03, -0.02),
        attitude: SurveyAngles::from_degrees(33.0, 150.0, 20.0).q_bn(),
    };
    let f_n = Vector3::new(0.01, -0.02, 9.8);
    let scale = StateVec::from_fn(|i, _| match i {
        0..=1 => 1e-7,
        2 => 1.0,
        3..=5 => 1e-2,
        6..=8 => 1e-3,
        9..=11 => 1e-3,
        12..=17 => 1e-7,
        _ => 1.0,
    });
    let l = StateMat::from_fn(|i, j| (((i * 7 + j * 13) % 11) as f64 - 5.0) * 0.1);
    let p = l * l.transpose() + StateMat::identity();
    let p0 = StateMat::from_fn(|i, j| {
        let (i, j) = (i.min(j), i.max(j));
        scale[i] * p[(i, j)] * scale[j]
    });
    for (gs, acs) in [([1.0; 3], [1.0; 3]), ([0.8, 1.0, 0.6], [0.45, 0.8, 1.0])] {
        let noise = test_noise(gs, acs);
        let (phi, c_bn) = Transition::over(&nav, &f_n, None, &noise, 0.1);
        let half = half_noise(&noise, &c_bn, 0.1);
        let g = noise_input(&nav);
        let q = noise_densities(&noise);
        let gqg = g * SMatrix::<f64, 15, 15>::from_diagonal(&q) * g.transpose() * 0.05;
        assert!((half.full() - gqg).abs().max() < 1e-24, "{gs:?} {acs:?}");
        assert_eq!(half.nav, half.nav.transpose());
        let mut folded = crate::filter::Kalman::new(p0);
        folded.predict_trapezoid(&phi, &half);
        let mut blocks = crate::filter::Kalman::new(p0);
        blocks.predict_blocks(&phi, &discrete_noise(&phi, &noise, &c_bn, 0.1));
        let d = blocks.p.diagonal().map(f64::sqrt);
        let err = StateMat::from_fn(|i, j| {
            (folded.p[(i, j)] - blocks.p[(i, j)]).abs() / (d[i] * d[j]).max(1e-300)
        })
        .max();
        assert!(err < 1e-14, "{gs:?} {acs:?}: {err:e}");
        assert_eq!(folded.p, folded.p.transpose());
    }
}

/// One [`HalfNoise`] taken at attitude after attitude gives each time what a fresh one gives
/// there (nothing of the earlier attitudes stays), bit for bit, isotropic or not.
#[test]
fn the_kept_half_noise_is_the_fresh_one_at_every_attitude() {
    for (gs, acs) in [([1.0; 3], [1.0; 3]), ([0.8, 1.0, 0.6], [0.45, 0.8, 1.0])] {
        let noise = test_noise(gs, acs);
        let mut kept = HalfNoise::new(&noise, 0.1);
        assert_eq!(kept.dt(), 0.1);
        for (inc, az, tf) in [
            (33.0, 150.0, 20.0),
            (89.0, 10.0, -170.0),
            (2.0, 300.0, 45.0),
        ] {
            let c_bn = SurveyAngles::from_degrees(inc, az, tf)
                .q_bn()
                .to_rotation_matrix()
                .into_inner();
            let fresh = half_noise(&noise, &c_bn, 0.1);
            assert_eq!(*kept.at(&c_bn), fresh, "{gs:?} {inc}");
            assert_eq!(fresh.nav, fresh.nav.transpose());
        }
    }
}
