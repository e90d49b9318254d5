//! Tests of the smoother: the replay reproduces the filter to the bit, the smoothed covariance
//! is bounded by the filter's, and the history stays compact.

use super::*;
use crate::filter::model::{ProcessNoise, POS, VEL};
use crate::nav::angles::SurveyAngles;
use crate::nav::earth::Position;

fn noise() -> ProcessNoise {
    ProcessNoise {
        gyro_arw: 1e-5,
        accel_vrw: 1e-4,
        gyro_bias_rw: 1e-8,
        accel_bias_rw: 1e-6,
        gyro_axis_scale: [1.0, 0.8, 0.6],
        accel_axis_scale: [1.0; 3],
        gyro_gm_sigma: [1e-6; 3],
        gyro_gm_time_s: [100.0; 3],
    }
}

/// A filter run by hand (propagations, updates, chain noise) recorded into a history, and
/// the covariances it had, to compare the replay with.
/// Opens an epoch of 0.1 s propagated at `nav` with `f_n`, the end's attitude coupling the
/// sensor errors (no mean attitude).
fn open_tenth(
    h: &mut History,
    nav: &NavState,
    f_n: &Vector3<f64>,
    p: &StateMat,
    est: &SensorEstimates,
) {
    let propagation = Propagation {
        nav: *nav,
        f_n: *f_n,
        dt: 0.1,
        c_bn_mean: None,
    };
    h.open_epoch(propagation, p, nav, est);
}

fn recorded_run(epochs: usize) -> (History, Vec<StateMat>, Vec<StateMat>) {
    let mut nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::new(0.0, -0.03, -0.01),
        attitude: SurveyAngles::from_degrees(30.0, 180.0, 0.0).q_bn(),
    };
    let mut p0 = StateMat::from_diagonal_element(1e-6);
    p0[(POS, POS)] = 1e-14;
    p0[(POS + 1, POS + 1)] = 1e-14;
    let mut kf = Kalman::new(p0);
    let est = SensorEstimates::default();
    let mut h = History::new(noise(), &kf.p, &nav, &est);
    let (mut pred, mut upd) = (vec![kf.p], vec![kf.p]);
    let f_n = Vector3::new(0.0, 0.0, 9.8);
    for k in 1..epochs {
        nav.time += 0.1;
        let (phi, c_bn) = Transition::at(&nav, &f_n, &noise(), 0.1);
        kf.predict_trapezoid(&phi, &model::half_noise(&noise(), &c_bn, 0.1));
        open_tenth(&mut h, &nav, &f_n, &kf.p, &est);
        if k % 50 == 0 {
            let q = Matrix3::from_diagonal_element(1e-4);
            let mut block = kf.p.fixed_view_mut::<3, 3>(CHAIN, CHAIN);
            block += q;
            h.chain_noise(&q);
        }
        pred.push(kf.p);
        if k % 3 != 0 {
            let mut hm = SMatrix::<f64, 2, N>::zeros();
            hm[(0, VEL)] = 1.0;
            hm[(1, VEL + 2)] = 0.9;
            hm[(1, VEL + 1)] = 0.1;
            let obs = Observation {
                z: nalgebra::Vector2::new(1e-3, -2e-3),
                h: hm,
                r: SMatrix::<f64, 2, 2>::from_diagonal_element(1e-6),
            };
            let (_, x) = kf.update(&obs, f64::INFINITY);
            h.update(&obs, &x.unwrap(), &nav, &est);
        }
        upd.push(kf.p);
    }
    (h, pred, upd)
}

#[test]
fn the_replay_gives_the_filters_covariances_to_the_bit() {
    let n = 3 * CHECKPOINT_EPOCHS + 7;
    let (h, pred, upd) = recorded_run(n);
    let mut kf = Kalman::new(StateMat::zeros());
    for k in 0..n {
        let (_, p_predicted, _) = h.replay(k, &mut kf);
        assert_eq!(p_predicted, pred[k], "P⁻ at epoch {k}");
        assert_eq!(kf.p, upd[k], "P⁺ at epoch {k}");
    }
}

#[test]
fn the_replay_of_joint_updates_and_chain_rows_is_the_filters_to_the_bit() {
    use crate::filter::augmented::{Augmented, FieldVec, GCoupling, A, GYRO_G};
    let mut nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::new(0.0, -0.03, -0.01),
        attitude: SurveyAngles::from_degrees(30.0, 180.0, 0.0).q_bn(),
    };
    let mut kf = Kalman::new(StateMat::from_diagonal_element(1e-6));
    // Misalignment, scale and g-sensitivity states, the last driving the attitude.
    let sigma = FieldVec::from_fn(|i, _| match i {
        0 | 1 => 2e-3,
        2 => 5e-4,
        _ => 1e-7,
    });
    let mut aug = Augmented::new(sigma, FieldVec::repeat(1e-6));
    let est = SensorEstimates::default();
    let mut h = History::new(noise(), &kf.p, &nav, &est);
    let mut upd = vec![kf.p];
    let f_n = Vector3::new(0.0, 0.0, 9.8);
    let n = 2 * CHECKPOINT_EPOCHS + 5;
    for k in 1..n {
        nav.time += 0.1;
        let (phi, c_bn) = Transition::at(&nav, &f_n, &noise(), 0.1);
        kf.predict_trapezoid(&phi, &model::half_noise(&noise(), &c_bn, 0.1));
        let mut coupling = GCoupling::default();
        for _ in 0..10 {
            coupling.sample(&c_bn, &(0.01 * c_bn.transpose() * f_n));
        }
        let gamma = coupling.gamma(&phi);
        assert!(gamma.fixed_columns::<9>(GYRO_G).abs().max() > 0.0);
        let coupling = aug.predict(&mut kf, &phi, Some(&gamma), 0.1).unwrap();
        open_tenth(&mut h, &nav, &f_n, &kf.p, &est);
        h.field_coupling(&coupling);
        if k % 40 == 0 {
            let g = SMatrix::<f64, 3, A>::from_fn(|i, j| match (i, j) {
                (_, 0..=2) => [5.0, 0.0, -3.0, 0.0, 5.0, -8.0, 1.0, 0.0, -2.0][3 * i + j],
                _ => 0.0,
            });
            let rows = aug.chain_transition(&mut kf, &g);
            h.chain_rows(&rows);
        }
        let mut hm = SMatrix::<f64, 2, N>::zeros();
        hm[(0, VEL)] = 1.0;
        hm[(1, VEL + 2)] = 0.9;
        let mut h_a = SMatrix::<f64, 2, A>::zeros();
        h_a[(0, 0)] = -0.03;
        h_a[(1, 1)] = -0.03;
        let obs = Observation {
            z: nalgebra::Vector2::new(1e-3, -2e-3),
            h: hm,
            r: SMatrix::<f64, 2, 2>::from_diagonal_element(1e-6),
        };
        let out = aug.update(&mut kf, &obs, &h_a, f64::INFINITY);
        let (x, _) = out.x.unwrap();
        h.joint_update(&out.u, &out.s, &x, &nav, &est);
        upd.push(kf.p);
    }
    let mut replay = Kalman::new(StateMat::zeros());
    for (k, p) in upd.iter().enumerate() {
        h.replay(k, &mut replay);
        assert_eq!(replay.p, *p, "P⁺ at epoch {k}");
    }
    // With the field states' drive the smoothed covariance is still no larger than the
    // filter's.
    let out = smooth(&h).unwrap();
    for (k, s) in out.iter().enumerate() {
        for i in 0..N {
            assert!(
                s.p[(i, i)] <= upd[k][(i, i)] * (1.0 + 1e-9) + 1e-30,
                "epoch {k} state {i}: {} > {}",
                s.p[(i, i)],
                upd[k][(i, i)]
            );
        }
    }
}

#[test]
fn smoothed_covariance_is_no_larger_than_the_filters_and_equal_at_the_end() {
    let n = 2 * CHECKPOINT_EPOCHS + 3;
    let (h, _, upd) = recorded_run(n);
    let out = smooth(&h).unwrap();
    assert_eq!(out.len(), n);
    assert_eq!(out[n - 1].p, upd[n - 1]);
    for (k, s) in out.iter().enumerate() {
        for i in 0..N {
            assert!(
                s.p[(i, i)] <= upd[k][(i, i)] * (1.0 + 1e-9) + 1e-30,
                "epoch {k} state {i}"
            );
        }
    }
}

#[test]
fn history_memory_is_a_few_hundred_bytes_per_epoch() {
    let n = 10 * CHECKPOINT_EPOCHS;
    let (h, _, _) = recorded_run(n);
    let bytes = h.epochs.len() * std::mem::size_of::<EpochRecord>()
        + h.ops.len() * 8
        + h.checkpoints.len() * std::mem::size_of::<StateMat>();
    assert!(bytes / n < 800, "{} bytes per epoch", bytes / n);
}
