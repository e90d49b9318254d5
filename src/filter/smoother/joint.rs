//! The RTS recursion of the joint error `z = [x; a]`, the 21 states and the field states
//! ([`crate::filter::augmented`]), for a run with the field states on.
//!
//! The 21 states' marginal is not a Markov process once the field states enter the updates:
//! the displacement states `d`, `d_prev` change every epoch (`d_prev ← d`) and the aids observe
//! their difference with the 21 states, so the error at epoch `k` is correlated with the later
//! measurements through `d` beyond what `e⁻_{k+1}` carries, and the random constants (the
//! misalignment, the g-sensitivity, the sag) link all epochs. The joint error is Markov:
//!
//! ```text
//! z⁻_{k+1} = F_{k+1} z_k + w,   F = (the epoch's linear steps in order: the prediction
//!            [[Φ, Γ], [0, I]], the displacement's shift T, a stand's δc += G δa)
//! A_k   = P⁺_k F_{k+1}ᵀ (P⁻_{k+1})⁻¹
//! ẑ_k   = A_k (ẑ_{k+1} + c_{k+1})          c: the epoch's feedback of both parts
//! P^s_k = P⁺_k + A_k (P^s_{k+1} − P⁻_{k+1}) A_kᵀ
//! ```
//!
//! `P⁻` is the joint covariance before the epoch's first update (its end when it has none), so
//! the lockout's scaling and the chain's noise, which the steps add, are process noise.
//!
//! The history stays compact: each epoch keeps the steps its joint covariance was made of, not
//! the covariance. The prediction's `Γ` (its 6 × 9 non-zero block), the displacement's
//! correlation and 1σ, a stand's `G`, and each update's non-zero columns of `H_x` and `H_a`, its
//! `R` and its field feedback; the joint covariance every [`CHECKPOINT_EPOCHS`] epochs. The
//! backward pass replays one segment at a time with the filter's own functions
//! ([`Augmented::predict`], [`Augmented::update`], [`Augmented::next_displacement`],
//! [`Augmented::chain_transition`]), so `P⁻` and `P⁺` are the filter's to the bit.

use super::{
    backward, solve_gain, History, SmoothedEpoch, SmootherError, CHECKPOINT_EPOCHS, OP_CHAIN_NOISE,
    OP_NAV_SCALE,
};
use crate::filter::augmented::{
    joint, Augmented, CrossMat, FieldMat, FieldVec, A, COUPLED, DISP, DISP_PREV, GYRO_G,
};
use crate::filter::error_state::{scale_navigation_block, SensorEstimates};
use crate::filter::kalman::{Kalman, Observation};
use crate::filter::model::{self, ProcessNoise, StateMat, StateVec, Transition, CHAIN, N, VEL};
use crate::nav::NavState;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// The joint error's dimension.
pub const Z: usize = N + A;
pub type ZMat = SMatrix<f64, Z, Z>;
pub type ZVec = SVector<f64, Z>;
/// The non-zero block of the prediction's `Γ`: the velocity and attitude rows, the
/// g-sensitivity columns.
type GammaBlock = SMatrix<f64, COUPLED, 9>;

/// The field states' prediction: `[7, 0]`, or `[7, 1, Γ's block (54)]`.
const OP_FIELD_PREDICT: f64 = 7.0;
/// A joint update: `[8, M, n_x, its columns, n_a, its columns, H_x (M × n_x, by row), H_a
/// (M × n_a, by row), R (M × M), the field feedback (A)]`.
const OP_FIELD_UPDATE: f64 = 8.0;
/// The displacement's shift: `[9, φ (3), σ (3)]`.
const OP_DISPLACEMENT: f64 = 9.0;
/// A stand's `δc += G δa`: `[10, G (3 × A)]`.
const OP_FIELD_STAND: f64 = 10.0;

/// What the joint replay needs besides the 21 states' record.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FieldRecord {
    random_walk: FieldVec,
    /// `P_xa`, `P_aa` at each checkpoint (with [`History::checkpoints`]).
    checkpoints: Vec<(CrossMat, FieldMat)>,
}

/// A linear step of the joint error between two epochs' covariances.
#[derive(Debug, Clone)]
enum Step {
    Predict {
        phi: Box<StateMat>,
        gamma: Option<GammaBlock>,
    },
    Displacement(Vector3<f64>),
    Stand(SMatrix<f64, 3, A>),
}

/// One epoch replayed.
struct Replayed {
    /// The steps from the previous epoch's `P⁺` to this epoch's `P⁻`, in order.
    steps: Vec<Step>,
    p_predicted: ZMat,
    p_updated: ZMat,
    correction: ZVec,
}

impl History {
    /// [`History::new`] with the field states: the joint covariance is `kf`'s and `aug`'s.
    pub fn new_joint(
        noise: ProcessNoise,
        p: &StateMat,
        aug: &Augmented,
        nav: &NavState,
        estimates: &SensorEstimates,
    ) -> Self {
        let mut h = History::new(noise, p, nav, estimates);
        h.field = Some(FieldRecord {
            random_walk: aug.random_walk,
            checkpoints: vec![(aug.p_xa, aug.p_aa)],
        });
        h
    }

    /// The field states' prediction of the epoch just opened ([`History::open_epoch`]): their
    /// drive `gamma` of the 21 states (`None`: none), `aug` after it.
    pub fn field_predict(&mut self, aug: &Augmented, gamma: Option<&CrossMat>) {
        let k = self.epochs.len() - 1;
        if let Some(f) = self.field.as_mut() {
            if k % CHECKPOINT_EPOCHS == 0 && f.checkpoints.len() == k / CHECKPOINT_EPOCHS {
                f.checkpoints.push((aug.p_xa, aug.p_aa));
            }
        }
        self.ops.push(OP_FIELD_PREDICT);
        match gamma {
            Some(g) => {
                self.ops.push(1.0);
                self.ops
                    .extend(g.fixed_view::<COUPLED, 9>(VEL, GYRO_G).iter());
            }
            None => self.ops.push(0.0),
        }
    }

    /// The displacement's shift ([`Augmented::next_displacement`]) of the current epoch.
    pub fn displacement(&mut self, phi: &Vector3<f64>, sigma: &Vector3<f64>) {
        self.ops.push(OP_DISPLACEMENT);
        self.ops.extend(phi.iter());
        self.ops.extend(sigma.iter());
    }

    /// A stand's field-state transition `δc += G δa` ([`Augmented::chain_transition`]).
    pub fn field_stand(&mut self, g: &SMatrix<f64, 3, A>) {
        self.ops.push(OP_FIELD_STAND);
        self.ops.extend(g.iter());
    }

    /// An accepted joint update ([`Augmented::update`]): its rows, its feedback `x` and `da`,
    /// and the corrected state after it.
    pub fn field_update<const M: usize>(
        &mut self,
        obs: &Observation<M>,
        h_a: &SMatrix<f64, M, A>,
        (x, da): (&StateVec, &FieldVec),
        nav: &NavState,
        estimates: &SensorEstimates,
    ) {
        let cols_x: Vec<usize> = (0..N)
            .filter(|&j| obs.h.column(j).iter().any(|v| *v != 0.0))
            .collect();
        let cols_a: Vec<usize> = (0..A)
            .filter(|&j| h_a.column(j).iter().any(|v| *v != 0.0))
            .collect();
        self.ops.push(OP_FIELD_UPDATE);
        self.ops.push(M as f64);
        for cols in [&cols_x, &cols_a] {
            self.ops.push(cols.len() as f64);
            self.ops.extend(cols.iter().map(|&j| j as f64));
        }
        for i in 0..M {
            self.ops.extend(cols_x.iter().map(|&j| obs.h[(i, j)]));
        }
        for i in 0..M {
            self.ops.extend(cols_a.iter().map(|&j| h_a[(i, j)]));
        }
        self.ops.extend(obs.r.iter());
        self.ops.extend(da.iter());
        let last = self.epochs.last_mut().expect("epoch 0 is always present");
        last.correction += x;
        last.nav = *nav;
        last.estimates = *estimates;
    }

    /// Replays epoch `k`'s joint covariance on `kf` and `aug` (which hold `P⁺_{k−1}`, or
    /// anything when `k` starts a segment: the checkpoint is loaded).
    fn replay_joint(&self, k: usize, kf: &mut Kalman, aug: &mut Augmented) -> Replayed {
        let field = self.field.as_ref().expect("a joint history");
        let e = &self.epochs[k];
        let checkpoint = k % CHECKPOINT_EPOCHS == 0;
        let mut steps = Vec::new();
        let mut transition = None;
        if let Some(pr) = &e.propagation {
            let (phi, c_bn) =
                Transition::over(&pr.nav, &pr.f_n, pr.c_bn_mean.as_ref(), &self.noise, pr.dt);
            if !checkpoint {
                let half = model::half_noise(&self.noise, &c_bn, pr.dt);
                kf.predict_trapezoid(&phi, &half);
            }
            steps.push(Step::Predict {
                phi: Box::new(phi.full()),
                gamma: None,
            });
            transition = Some((phi, pr.dt));
        }
        if checkpoint {
            kf.p = self.checkpoints[k / CHECKPOINT_EPOCHS];
            (aug.p_xa, aug.p_aa) = field.checkpoints[k / CHECKPOINT_EPOCHS];
        }
        aug.random_walk = field.random_walk;
        let ops = &self.ops;
        let end = self.epochs.get(k + 1).map_or(ops.len(), |n| n.ops_start);
        let mut i = e.ops_start;
        let mut p_predicted = None;
        let mut correction = ZVec::zeros();
        correction.fixed_rows_mut::<N>(0).copy_from(&e.correction);
        while i < end {
            let op = ops[i];
            if op == OP_FIELD_PREDICT {
                let gamma = (ops[i + 1] != 0.0)
                    .then(|| GammaBlock::from_column_slice(&ops[i + 2..i + 2 + COUPLED * 9]));
                i += 2 + gamma.map_or(0, |_| COUPLED * 9);
                let Some((phi, dt)) = transition.take() else {
                    unreachable!("a field prediction follows a propagation")
                };
                if !checkpoint {
                    let full = gamma.map(|g| {
                        let mut c = CrossMat::zeros();
                        c.fixed_view_mut::<COUPLED, 9>(VEL, GYRO_G).copy_from(&g);
                        c
                    });
                    aug.predict(kf, &phi, full.as_ref(), dt);
                }
                if let Some(Step::Predict { gamma: slot, .. }) = steps.first_mut() {
                    *slot = gamma;
                }
            } else if op == OP_CHAIN_NOISE {
                let q = Matrix3::from_column_slice(&ops[i + 1..i + 10]);
                let mut block = kf.p.fixed_view_mut::<3, 3>(CHAIN, CHAIN);
                block += q;
                i += 10;
            } else if op == OP_NAV_SCALE {
                scale_navigation_block(&mut kf.p, ops[i + 1]);
                i += 2;
            } else if op == OP_DISPLACEMENT {
                let phi = Vector3::from_column_slice(&ops[i + 1..i + 4]);
                let sigma = Vector3::from_column_slice(&ops[i + 4..i + 7]);
                aug.next_displacement(&phi, &sigma);
                debug_assert!(p_predicted.is_none(), "no step after an update");
                steps.push(Step::Displacement(phi));
                i += 7;
            } else if op == OP_FIELD_STAND {
                let g = SMatrix::<f64, 3, A>::from_column_slice(&ops[i + 1..i + 1 + 3 * A]);
                aug.chain_transition(kf, &g);
                debug_assert!(p_predicted.is_none(), "no step after an update");
                steps.push(Step::Stand(g));
                i += 1 + 3 * A;
            } else if op == OP_FIELD_UPDATE {
                p_predicted.get_or_insert_with(|| joint(kf, aug));
                let m = ops[i + 1] as usize;
                let (len, da) = match m {
                    1 => replay_update::<1>(&ops[i..], kf, aug),
                    2 => replay_update::<2>(&ops[i..], kf, aug),
                    3 => replay_update::<3>(&ops[i..], kf, aug),
                    _ => unreachable!("updates of 1 to 3 rows are recorded"),
                };
                let mut c = correction.fixed_rows_mut::<A>(N);
                c += da;
                i += len;
            } else {
                unreachable!("a joint history records only joint updates")
            }
        }
        let p_updated = joint(kf, aug);
        Replayed {
            steps,
            p_predicted: p_predicted.unwrap_or(p_updated),
            p_updated,
            correction,
        }
    }
}

/// Replays the joint update recorded at `ops[0]` on `kf` and `aug`: its length in the ops and
/// its field feedback.
fn replay_update<const M: usize>(
    ops: &[f64],
    kf: &mut Kalman,
    aug: &mut Augmented,
) -> (usize, FieldVec) {
    let nx = ops[2] as usize;
    let cols_x = &ops[3..3 + nx];
    let na = ops[3 + nx] as usize;
    let cols_a = &ops[4 + nx..4 + nx + na];
    let mut at = 4 + nx + na;
    let mut h = SMatrix::<f64, M, N>::zeros();
    for r in 0..M {
        for (c, j) in cols_x.iter().enumerate() {
            h[(r, *j as usize)] = ops[at + r * nx + c];
        }
    }
    at += M * nx;
    let mut h_a = SMatrix::<f64, M, A>::zeros();
    for r in 0..M {
        for (c, j) in cols_a.iter().enumerate() {
            h_a[(r, *j as usize)] = ops[at + r * na + c];
        }
    }
    at += M * na;
    let r = SMatrix::<f64, M, M>::from_column_slice(&ops[at..at + M * M]);
    at += M * M;
    let da = FieldVec::from_column_slice(&ops[at..at + A]);
    let obs = Observation {
        z: SVector::<f64, M>::zeros(),
        h,
        r,
    };
    // The filter accepted it: with a zero innovation the gate passes and the covariance
    // changes as then.
    let out = aug.update(kf, &obs, &h_a, f64::INFINITY);
    debug_assert!(out.outcome.accepted);
    (at + A, da)
}

/// `F P` for the steps `F` of one interval, applied to the rows in order: the covariance of
/// the predicted joint error with the previous epoch's.
fn cross_covariance(steps: &[Step], p: &ZMat) -> ZMat {
    let mut m = *p;
    for step in steps {
        match step {
            Step::Predict { phi, gamma } => {
                let mut top = **phi * m.fixed_rows::<N>(0);
                if let Some(g) = gamma {
                    let mut rows = top.fixed_rows_mut::<COUPLED>(VEL);
                    rows += g * m.fixed_rows::<9>(N + GYRO_G);
                }
                m.fixed_rows_mut::<N>(0).copy_from(&top);
            }
            Step::Displacement(phi) => {
                for i in 0..3 {
                    let d = m.row(N + DISP + i).into_owned();
                    m.set_row(N + DISP_PREV + i, &d);
                    m.set_row(N + DISP + i, &(d * phi[i]));
                }
            }
            Step::Stand(g) => {
                let shift = g * m.fixed_rows::<A>(N);
                let mut chain = m.fixed_rows_mut::<3>(CHAIN);
                chain += shift;
            }
        }
    }
    m
}

/// What the recursion carries from epoch `k+1` down to `k`.
struct Later {
    steps: Vec<Step>,
    p_predicted: ZMat,
    correction: ZVec,
    time: f64,
    e: ZVec,
    p: ZMat,
}

/// [`super::smooth_each`] of a joint history (module docs).
pub(super) fn smooth_each(
    history: &History,
    mut visit: impl FnMut(usize, &SmoothedEpoch),
) -> Result<(), SmootherError> {
    let n = history.len();
    let mut kf = Kalman::new(StateMat::zeros());
    let mut aug = Augmented::new(FieldVec::zeros(), FieldVec::zeros());
    let mut segment: Vec<Replayed> = Vec::with_capacity(CHECKPOINT_EPOCHS);
    let mut later: Option<Later> = None;
    for start in (0..n).step_by(CHECKPOINT_EPOCHS).rev() {
        let end = (start + CHECKPOINT_EPOCHS).min(n);
        segment.clear();
        for k in start..end {
            segment.push(history.replay_joint(k, &mut kf, &mut aug));
        }
        for k in (start..end).rev() {
            let cur = &history.epochs[k];
            let r = segment.pop().expect("one per epoch of the segment");
            let (e, p) = match &later {
                None => (ZVec::zeros(), r.p_updated),
                Some(l) => {
                    let c = cross_covariance(&l.steps, &r.p_updated);
                    let a = solve_gain(&c, &l.p_predicted).ok_or(
                        SmootherError::NotPositiveDefinite {
                            epoch: k + 1,
                            time: l.time,
                        },
                    )?;
                    let later = (l.e + l.correction, &l.p, &l.p_predicted);
                    backward(&a, &r.p_updated, later, k, cur.nav.time)?
                }
            };
            let e_nav = later.as_ref().map(|_| e.fixed_rows::<N>(0).into_owned());
            visit(
                k,
                &cur.smoothed(e_nav, p.fixed_view::<N, N>(0, 0).into_owned()),
            );
            later = Some(Later {
                steps: r.steps,
                p_predicted: r.p_predicted,
                correction: r.correction,
                time: cur.nav.time,
                e,
                p,
            });
        }
    }
    Ok(())
}

/// For tests: each epoch's replayed joint `P⁻`, `P⁺`, feedback, and the dense `F` of the steps
/// into it (built as matrices, apart from [`cross_covariance`]).
#[cfg(test)]
pub(crate) fn dense_record(history: &History) -> Vec<(ZMat, ZMat, ZVec, ZMat)> {
    let mut kf = Kalman::new(StateMat::zeros());
    let mut aug = Augmented::new(FieldVec::zeros(), FieldVec::zeros());
    (0..history.len())
        .map(|k| {
            let r = history.replay_joint(k, &mut kf, &mut aug);
            let mut f = ZMat::identity();
            for step in &r.steps {
                let mut s = ZMat::identity();
                match step {
                    Step::Predict { phi, gamma } => {
                        s.fixed_view_mut::<N, N>(0, 0).copy_from(&**phi);
                        if let Some(g) = gamma {
                            s.fixed_view_mut::<COUPLED, 9>(VEL, N + GYRO_G).copy_from(g);
                        }
                    }
                    Step::Displacement(phi) => {
                        for i in 0..3 {
                            let (d, prev) = (N + DISP + i, N + DISP_PREV + i);
                            s[(prev, prev)] = 0.0;
                            s[(prev, d)] = 1.0;
                            s[(d, d)] = phi[i];
                        }
                    }
                    Step::Stand(g) => {
                        s.fixed_view_mut::<3, A>(CHAIN, N).copy_from(g);
                    }
                }
                f = s * f;
            }
            (r.p_predicted, r.p_updated, r.correction, f)
        })
        .collect()
}
