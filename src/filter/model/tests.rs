//! The error model's discretization against its dense references.

use super::*;
use crate::nav::angles::SurveyAngles;
use crate::nav::earth::Position;

#[test]
fn block_discretization_equals_the_full_one() {
    let nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::new(0.01, -0.03, -0.02),
        attitude: SurveyAngles::from_degrees(33.0, 150.0, 20.0).q_bn(),
    };
    let f_n = Vector3::new(0.01, -0.02, 9.8);
    let noise = ProcessNoise {
        gyro_arw: 1e-5,
        accel_vrw: 1e-4,
        gyro_bias_rw: 1e-8,
        accel_bias_rw: 1e-6,
        gyro_axis_scale: [1.0; 3],
        accel_axis_scale: [1.0; 3],
        gyro_gm_sigma: [1e-6, 2e-6, 1.5e-6],
        gyro_gm_time_s: [30.0, 50.0, 20.0],
    };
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
        let noise = ProcessNoise {
            gyro_arw: 1e-5,
            accel_vrw: 1e-4,
            gyro_bias_rw: 1e-8,
            accel_bias_rw: 1e-6,
            gyro_axis_scale: gs,
            accel_axis_scale: [1.0; 3],
            gyro_gm_sigma: [1e-6, 2e-6, 1.5e-6],
            gyro_gm_time_s: [30.0, 50.0, 20.0],
        };
        let (phi, c_bn) = Transition::over(&nav, &f_n, Some(&c_mean), &noise, 0.1);
        let (phi_any, c_any) = Transition::over_any(&nav, &f_n, Some(&c_mean), &noise, 0.1);
        assert_eq!((phi, c_bn), (phi_any, c_any));
        assert_eq!(
            discrete_noise(&phi, &noise, &c_bn, 0.1),
            discrete_noise_any(&phi, &noise, &c_bn, 0.1)
        );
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
