//! Tests of the smoother: the replay reproduces the filter to the bit, the smoothed covariance
//! is bounded by the filter's, and the history stays compact.

use super::joint::{ZMat, ZVec};
use super::*;
use crate::filter::augmented::A;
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
        let (_, p_predicted) = h.replay(k, &mut kf);
        assert_eq!(p_predicted, pred[k], "P⁻ at epoch {k}");
        assert_eq!(kf.p, upd[k], "P⁺ at epoch {k}");
    }
}

/// A joint run by hand: the prediction with the g-sensitivity's drive, the displacement's
/// shift, a stand every 40 epochs, an update on the velocity, the misalignment and the
/// displacement's difference (none every seventh epoch); the filter's joint `P⁻`, `P⁺` and the
/// dense `F` of each epoch beside the history.
fn recorded_joint_run(n: usize) -> (History, Vec<(ZMat, ZMat, ZMat)>) {
    use crate::filter::augmented::{joint, Augmented, FieldVec, GCoupling, DISP, DISP_PREV};
    let mut nav = NavState {
        time: 0.0,
        position: Position::from_degrees(35.0, 116.0, -1000.0),
        velocity: Vector3::new(0.0, -0.03, -0.01),
        attitude: SurveyAngles::from_degrees(30.0, 180.0, 0.0).q_bn(),
    };
    let mut kf = Kalman::new(StateMat::from_diagonal_element(1e-6));
    let sigma = FieldVec::from_fn(|i, _| match i {
        0 | 1 => 2e-3,
        2 => 5e-4,
        12 => 1e-3,
        13..=18 => [1e-4, 1e-2, 1e-4][(i - 13) % 3],
        _ => 1e-7,
    });
    let mut aug = Augmented::new(
        sigma,
        FieldVec::from_fn(|i, _| if i < 3 { 1e-6 } else { 0.0 }),
    );
    let est = SensorEstimates::default();
    let mut h = History::new_joint(noise(), &kf.p, &aug, &nav, &est);
    let p0 = joint(&kf, &aug);
    let mut out = vec![(p0, p0, ZMat::identity())];
    let f_n = Vector3::new(0.0, 0.0, 9.8);
    let (phi_d, sigma_d) = (Vector3::new(0.0, 0.9, 0.0), Vector3::new(1e-4, 1e-2, 1e-4));
    for k in 1..n {
        nav.time += 0.1;
        let (phi, c_bn) = Transition::at(&nav, &f_n, &noise(), 0.1);
        kf.predict_trapezoid(&phi, &model::half_noise(&noise(), &c_bn, 0.1));
        let mut coupling = GCoupling::default();
        for _ in 0..10 {
            coupling.sample(&c_bn, &(0.01 * c_bn.transpose() * f_n));
        }
        let gamma = coupling.gamma(&phi);
        aug.predict(&mut kf, &phi, Some(&gamma), 0.1);
        open_tenth(&mut h, &nav, &f_n, &kf.p, &est);
        h.field_predict(&aug, Some(&gamma));
        let mut f = ZMat::identity();
        f.fixed_view_mut::<N, N>(0, 0).copy_from(&phi.full());
        f.fixed_view_mut::<N, A>(0, N).copy_from(&gamma);
        aug.next_displacement(&phi_d, &sigma_d);
        h.displacement(&phi_d, &sigma_d);
        let mut t = ZMat::identity();
        for i in 0..3 {
            let (d, prev) = (N + DISP + i, N + DISP_PREV + i);
            t[(prev, prev)] = 0.0;
            t[(prev, d)] = 1.0;
            t[(d, d)] = phi_d[i];
        }
        f = t * f;
        if k % 40 == 0 {
            let g = SMatrix::<f64, 3, A>::from_fn(|i, j| match (i, j) {
                (_, 0..=2) => [5.0, 0.0, -3.0, 0.0, 5.0, -8.0, 1.0, 0.0, -2.0][3 * i + j],
                (_, 12) => 4.0,
                _ => 0.0,
            });
            aug.chain_transition(&mut kf, &g);
            h.field_stand(&g);
            let mut s = ZMat::identity();
            s.fixed_view_mut::<3, A>(CHAIN, N).copy_from(&g);
            f = s * f;
        }
        let p_predicted = joint(&kf, &aug);
        if k % 7 != 0 {
            let mut hm = SMatrix::<f64, 2, N>::zeros();
            hm[(0, VEL)] = 1.0;
            hm[(1, VEL + 2)] = 0.9;
            let mut h_a = SMatrix::<f64, 2, A>::zeros();
            h_a[(0, 0)] = -0.03;
            h_a[(1, 1)] = -0.03;
            h_a[(0, DISP)] = 10.0;
            h_a[(0, DISP_PREV)] = -10.0;
            h_a[(1, DISP + 2)] = 10.0;
            h_a[(1, DISP_PREV + 2)] = -10.0;
            let obs = Observation {
                z: nalgebra::Vector2::new(1e-3, -2e-3),
                h: hm,
                r: SMatrix::<f64, 2, 2>::from_diagonal_element(1e-6),
            };
            let upd = aug.update(&mut kf, &obs, &h_a, f64::INFINITY);
            let (x, da) = upd.x.unwrap();
            aug.feed_back(&da);
            h.field_update(&obs, &h_a, (&x, &da), &nav, &est);
        }
        out.push((p_predicted, joint(&kf, &aug), f));
    }
    (h, out)
}

/// The inverse of a covariance restricted to its states of non-zero variance (zero elsewhere),
/// equilibrated by its diagonal before a dense inverse.
fn live_inverse<const M: usize>(p: &SMatrix<f64, M, M>) -> SMatrix<f64, M, M> {
    let live: Vec<usize> = (0..M).filter(|&i| p[(i, i)] > 0.0).collect();
    let d: Vec<f64> = live.iter().map(|&i| 1.0 / p[(i, i)].sqrt()).collect();
    let m = live.len();
    let scaled = nalgebra::DMatrix::from_fn(m, m, |i, j| p[(live[i], live[j])] * d[i] * d[j]);
    let inv = scaled
        .try_inverse()
        .expect("P⁻ invertible on its live states");
    let mut p_inv = SMatrix::<f64, M, M>::zeros();
    for i in 0..m {
        for j in 0..m {
            p_inv[(live[i], live[j])] = inv[(i, j)] * d[i] * d[j];
        }
    }
    p_inv
}

/// The dense RTS recursion of the joint error from each epoch's `P⁻`, `P⁺`, `F` and feedback,
/// through the inverse of `P⁻` restricted to its states of non-zero variance: each epoch's
/// smoothed error estimate and covariance.
fn dense_rts(epochs: &[(ZMat, ZMat, ZVec, ZMat)]) -> Vec<(ZVec, ZMat)> {
    let n = epochs.len();
    let mut out = vec![(ZVec::zeros(), epochs[n - 1].1); n];
    for k in (0..n - 1).rev() {
        let (p_pred, _, c, f) = &epochs[k + 1];
        let p_upd = &epochs[k].1;
        let gain = p_upd * f.transpose() * live_inverse(p_pred);
        let (e_next, p_next) = &out[k + 1];
        let e = gain * (e_next + c);
        let p = p_upd + gain * (p_next - p_pred) * gain.transpose();
        out[k] = (e, p);
    }
    out
}

/// The largest difference of `a` from `b`, each element against `√(b_ii b_jj)` (the states
/// span decades).
fn covariance_misfit(a: &StateMat, b: &StateMat) -> f64 {
    let mut worst = 0.0_f64;
    for i in 0..N {
        for j in 0..N {
            let scale = (b[(i, i)] * b[(j, j)]).sqrt().max(1e-300);
            worst = worst.max((a[(i, j)] - b[(i, j)]).abs() / scale);
        }
    }
    worst
}

/// `a` within `tol` of `b` ([`covariance_misfit`]).
fn assert_close_covariance(a: &StateMat, b: &StateMat, tol: f64, what: &str) {
    let err = covariance_misfit(a, b);
    assert!(err < tol, "{what}: {err:e}");
}

/// The recursion of the 21 states' marginal from the same record, as the smoother ran it
/// before the joint one: the gain `(F P⁺)_xx (P⁻_xx)⁻¹`, `Γ P_xaᵀ` included.
fn marginal_rts(epochs: &[(ZMat, ZMat, ZVec, ZMat)]) -> Vec<StateMat> {
    let n = epochs.len();
    let nav = |p: &ZMat| p.fixed_view::<N, N>(0, 0).into_owned();
    let mut out = vec![nav(&epochs[n - 1].1); n];
    for k in (0..n - 1).rev() {
        let (p_pred, _, _, f) = &epochs[k + 1];
        let p_upd = &epochs[k].1;
        let c = nav(&(f * p_upd));
        let p_pred = nav(p_pred);
        let gain = c.transpose() * live_inverse(&p_pred);
        out[k] = nav(p_upd) + gain * (out[k + 1] - p_pred) * gain.transpose();
    }
    out
}

#[test]
fn the_joint_replay_and_smoother_are_the_filters_and_the_dense_rts() {
    let n = 2 * CHECKPOINT_EPOCHS + 5;
    let (h, filter) = recorded_joint_run(n);
    let replayed = joint::dense_record(&h);
    let mut dense = Vec::new();
    for (k, ((pred, upd, f), (r_pred, r_upd, c, r_f))) in filter.iter().zip(&replayed).enumerate() {
        assert_eq!(r_pred, pred, "P⁻ at epoch {k}");
        assert_eq!(r_upd, upd, "P⁺ at epoch {k}");
        assert!(
            (r_f - f).abs().max() < 1e-15 * f.abs().max(),
            "F at epoch {k}"
        );
        dense.push((*pred, *upd, *c, *f));
    }
    let reference = dense_rts(&dense);
    let out = smooth(&h).unwrap();
    for (k, s) in out.iter().enumerate() {
        let (_, p) = &reference[k];
        assert_close_covariance(&s.p, &p.fixed_view::<N, N>(0, 0).into_owned(), 1e-7, "P^s");
        for i in 0..N {
            assert!(s.p[(i, i)] <= filter[k].1[(i, i)] * (1.0 + 1e-9) + 1e-30);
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

/// A short field run (the preset's effects, three stands, the field states on with both halves
/// of the displacement model): the engine's joint `P⁺` at every epoch is the replay's to the
/// bit, and the smoother's covariances and estimates are the dense RTS recursion's of the joint
/// error from the replayed `P⁻`, `P⁺` and the dense `F` of each epoch's steps.
#[test]
fn on_a_field_run_the_smoother_is_the_dense_rts_of_the_joint_error() {
    use crate::filter::augmented::{CrossMat, FieldMat};
    use crate::scenario::field::FieldParams;
    use crate::scenario::{PipeTally, Trajectory, TrajectoryParams};
    use crate::survey::{DrillingInput, Engine, FilterTuning, Method};
    let tr = Trajectory::new(TrajectoryParams {
        duration_s: 1100.0,
        ..Default::default()
    })
    .unwrap()
    .with_field(FieldParams::field(), 3)
    .unwrap();
    let mut tuning = FilterTuning::default().with_field_states(tr.field().0, &tr);
    let field = tuning.field.as_mut().unwrap();
    field.displacement_sigma_m[0] = field.vibration_displacement_m;
    assert!(field.displacement_sigma_m.iter().all(|s| *s > 0.0));
    let init = tr.initial();
    let mut engine = Engine::new(
        crate::simulation::initial_state(&init),
        init.md,
        Method::M4,
        tuning,
        tr.params().sample_rate_hz,
    )
    .unwrap();
    engine.record_history();
    let mut rig = PipeTally::for_trajectory(&tr, 0.0);
    let speed = crate::units::m_per_min_to_m_s(tr.params().speed_m_per_min);
    let mut filter_p = vec![engine.joint_covariance().unwrap()];
    let mut stations = 0;
    for epoch in tr.epochs() {
        let t = &epoch.truth;
        let input = DrillingInput {
            drilling: t.moving,
            connection_md: rig.advance(t),
            rop_m_s: Some(rig.rop_m_s(speed, t)),
        };
        stations += usize::from(input.connection_md.is_some());
        engine.advance(&epoch.imu, &input);
        let p = engine.joint_covariance().unwrap();
        let k = engine.history_len() - 1;
        if k < filter_p.len() {
            filter_p[k] = p;
        } else {
            filter_p.push(p);
        }
    }
    assert!(stations >= 3, "{stations} stands");
    let h = engine.take_history().unwrap();
    // Compact: the steps, not the covariances (the ideal hole's record is a few hundred bytes).
    let bytes = h.epochs.len() * std::mem::size_of::<EpochRecord>()
        + h.ops.len() * 8
        + h.checkpoints.len() * std::mem::size_of::<StateMat>()
        + h.checkpoints.len() * std::mem::size_of::<(CrossMat, FieldMat)>();
    eprintln!("joint history: {} bytes per epoch", bytes / h.len());
    assert!(
        bytes / h.len() < 2500,
        "{} bytes per epoch",
        bytes / h.len()
    );
    let replayed = joint::dense_record(&h);
    assert_eq!(replayed.len(), filter_p.len());
    for (k, (r, p)) in replayed.iter().zip(&filter_p).enumerate() {
        assert_eq!(r.1, *p, "P⁺ at epoch {k}");
    }
    let reference = dense_rts(&replayed);
    let marginal = marginal_rts(&replayed);
    let out = smooth(&h).unwrap();
    let (mut worst, mut worst_p, mut worst_marginal) = (0.0_f64, 0.0_f64, 0.0_f64);
    for (k, s) in out.iter().enumerate() {
        let (e, p) = &reference[k];
        let p = p.fixed_view::<N, N>(0, 0).into_owned();
        worst_p = worst_p.max(covariance_misfit(&s.p, &p));
        worst_marginal = worst_marginal.max(covariance_misfit(&marginal[k], &p));
        // The smoothed state is the filter's less the smoothed error estimate.
        let mut nav = h.epochs[k].nav;
        let mut est = h.epochs[k].estimates;
        if k + 1 < out.len() {
            ErrorState(e.fixed_rows::<N>(0).into_owned()).remove_from(&mut nav, &mut est);
        }
        let d = [
            (s.nav.position.latitude - nav.position.latitude, POS),
            (s.nav.position.longitude - nav.position.longitude, POS + 1),
            (s.nav.position.height - nav.position.height, POS + 2),
            (s.nav.velocity.x - nav.velocity.x, VEL),
            (s.nav.velocity.y - nav.velocity.y, VEL + 1),
            (s.nav.velocity.z - nav.velocity.z, VEL + 2),
        ];
        for (diff, i) in d {
            worst = worst.max(diff.abs() / p[(i, i)].sqrt());
        }
    }
    eprintln!(
        "against the dense joint RTS: smoothed covariance {worst_p:e}, estimate {worst:e} of its \
         1σ; the marginal's covariance {worst_marginal:e}"
    );
    // Two solvers of one recursion over 11,000 epochs agree to their rounding; the marginal's
    // recursion of the same record does not.
    assert!(worst_p < 1e-4, "{worst_p:e}");
    assert!(worst < 1e-3, "{worst:e}");
    assert!(
        worst_marginal > 100.0 * worst_p.max(1e-4),
        "{worst_marginal:e}"
    );
}
