//! The definitive survey: a Rauch–Tung–Striebel fixed-interval smoother over the filter's
//! recorded epochs ([`History`]).
//!
//! The filter runs closed loop: after each epoch's updates the estimated error is fed back and the
//! error state restarts at zero. With `e_k` the error of the corrected state at epoch `k`
//! (covariance `P⁺_k`), `e⁻_{k+1} = Φ_{k+1} e_k + w` is the error of the predicted state
//! (covariance `P⁻_{k+1}`), and epoch `k+1`'s feedback `c_{k+1}` leaves
//! `e_{k+1} = e⁻_{k+1} − c_{k+1}`. The RTS recursion, backwards from `ê_N = 0`, `P^s_N = P⁺_N`:
//!
//! ```text
//! A_k   = P⁺_k Φ_{k+1}ᵀ (P⁻_{k+1})⁻¹
//! ê_k   = A_k (ê_{k+1} + c_{k+1})          (the filter's own estimate of e_k is 0)
//! P^s_k = P⁺_k + A_k (P^s_{k+1} − P⁻_{k+1}) A_kᵀ
//! ```
//!
//! and the smoothed state is the corrected state with `ê_k` removed
//! ([`ErrorState::remove_from`], the filter's own feedback). `P⁻` spans some twenty decades
//! (latitude in radians against velocity in m/s), so it is equilibrated by its diagonal before
//! the Cholesky solve.
//!
//! The history is compact, so its memory grows by a few hundred bytes per epoch, not by three
//! 21 × 21 matrices: each epoch keeps what its covariance was made of (the state `Φ` and `Q_d`
//! were built at, and each accepted update's non-zero `H` columns and `R`), the feedback and the
//! corrected state; the covariance itself only every [`CHECKPOINT_EPOCHS`] epochs. The backward
//! pass replays one such segment at a time with the filter's own functions, so `Φ`, `P⁻` and
//! `P⁺` are those the filter had, to the bit.
//!
//! With the field states ([`super::augmented`]) the recursion is over the joint error, the 21
//! states and the field states together ([`joint`]): the displacement states change every
//! epoch and the aids observe them with the 21 states, so the 21 states' marginal is not
//! Markov and its recursion would not be the RTS smoother (docs/algorithms.md §10.5).

use super::error_state::{scale_navigation_block, ErrorState, SensorEstimates};
use super::kalman::{Kalman, Observation};
use super::model::{self, ProcessNoise, StateMat, StateVec, Transition, CHAIN, N};
use crate::nav::NavState;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use std::fmt;

/// Epochs between stored covariances; the backward pass holds one segment's at a time.
pub const CHECKPOINT_EPOCHS: usize = 64;

/// One smoothed epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothedEpoch {
    pub nav: NavState,
    pub accel_bias: Vector3<f64>,
    pub gyro_bias: Vector3<f64>,
    pub gyro_gm: Vector3<f64>,
    /// Covariance of the smoothed error.
    pub p: StateMat,
}

/// The stored history cannot be smoothed.
#[derive(Debug, Clone, PartialEq)]
pub enum SmootherError {
    Empty,
    /// The predicted covariance at this epoch is not positive definite.
    NotPositiveDefinite {
        epoch: usize,
        time: f64,
    },
    /// A non-finite number appeared at this epoch.
    NotFinite {
        epoch: usize,
        time: f64,
    },
}

/// One RTS step back with the gain `a`: from the later epoch's smoothed error plus its
/// feedback `e_c`, its smoothed and predicted covariances, to this epoch's smoothed error and
/// covariance (symmetrised; any non-finite value refused, naming `epoch` and `time`). Shared by
/// the 21-state recursion and the joint one ([`joint`]).
fn backward<const M: usize>(
    a: &SMatrix<f64, M, M>,
    p_updated: &SMatrix<f64, M, M>,
    (e_c, p_next, p_predicted): (SVector<f64, M>, &SMatrix<f64, M, M>, &SMatrix<f64, M, M>),
    epoch: usize,
    time: f64,
) -> Result<(SVector<f64, M>, SMatrix<f64, M, M>), SmootherError> {
    let e = a * e_c;
    let p = p_updated + a * (p_next - p_predicted) * a.transpose();
    let p = 0.5 * (p + p.transpose());
    if !(e.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite())) {
        return Err(SmootherError::NotFinite { epoch, time });
    }
    Ok((e, p))
}

impl fmt::Display for SmootherError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SmootherError::Empty => {
                f.write_str("no filter history to smooth (record_history was not called)")
            }
            SmootherError::NotPositiveDefinite { epoch, time } => write!(
                f,
                "predicted covariance not positive definite at epoch {epoch} (t = {time} s)"
            ),
            SmootherError::NotFinite { epoch, time } => {
                write!(
                    f,
                    "non-finite smoothed value at epoch {epoch} (t = {time} s)"
                )
            }
        }
    }
}

impl std::error::Error for SmootherError {}

/// What a covariance propagation was built from: the navigation state at the end of the interval,
/// the interval's mean navigation-frame specific force, and its length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Propagation {
    pub nav: NavState,
    pub f_n: Vector3<f64>,
    pub dt: f64,
    /// The interval's mean `C_b^n` the sensor errors couple through
    /// ([`Transition::over`]); `None`: the end's.
    pub c_bn_mean: Option<Matrix3<f64>>,
}

/// One recorded filter epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
struct EpochRecord {
    /// The propagation into this epoch (`None` at the first: `Φ = I`).
    propagation: Option<Propagation>,
    /// Where this epoch's covariance operations start in [`History::ops`].
    ops_start: usize,
    /// The sum of the error estimates fed back at this epoch.
    correction: StateVec,
    /// The corrected state and estimates at this epoch (what the filter reports).
    nav: NavState,
    estimates: SensorEstimates,
}

impl EpochRecord {
    /// This epoch's filter solution with the smoothed error `e` removed (`None` at the last
    /// epoch, where the smoother is the filter), and the smoothed covariance `p`.
    fn smoothed(&self, e: Option<StateVec>, p: StateMat) -> SmoothedEpoch {
        let mut nav = self.nav;
        let mut estimates = self.estimates;
        if let Some(e) = e {
            ErrorState(e).remove_from(&mut nav, &mut estimates);
        }
        SmoothedEpoch {
            nav,
            accel_bias: estimates.accel,
            gyro_bias: estimates.gyro,
            gyro_gm: estimates.gyro_gm,
            p,
        }
    }
}

/// Tags of the covariance operations in [`History::ops`].
const OP_CHAIN_NOISE: f64 = 1.0;
const OP_UPDATE: f64 = 2.0;
/// The navigation block scaled after a gate lockout ([`scale_navigation_block`]; never part of
/// the epoch's checkpoint).
const OP_NAV_SCALE: f64 = 6.0;

/// The filter's epochs as the smoother needs them, compact (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct History {
    noise: ProcessNoise,
    epochs: Vec<EpochRecord>,
    /// Each epoch's covariance operations after its propagation, in order, flat: chain noise
    /// `[1, q (9)]`; an update `[2, M, n, n column indices, H's n columns (M × n, by row),
    /// R (M × M)]`.
    ops: Vec<f64>,
    /// The covariance right after the propagation of every [`CHECKPOINT_EPOCHS`]-th epoch.
    checkpoints: Vec<StateMat>,
    /// With the field states: what the joint replay needs besides ([`joint`]).
    field: Option<joint::FieldRecord>,
}

impl History {
    /// Starts at the filter's current covariance and corrected state (epoch 0, `Φ = I`).
    pub fn new(
        noise: ProcessNoise,
        p: &StateMat,
        nav: &NavState,
        estimates: &SensorEstimates,
    ) -> Self {
        let mut h = History {
            noise,
            epochs: Vec::new(),
            ops: Vec::new(),
            checkpoints: Vec::new(),
            field: None,
        };
        h.push(None, p, nav, estimates);
        h
    }

    fn push(
        &mut self,
        propagation: Option<Propagation>,
        p: &StateMat,
        nav: &NavState,
        estimates: &SensorEstimates,
    ) {
        if self.epochs.len() % CHECKPOINT_EPOCHS == 0 {
            self.checkpoints.push(*p);
        }
        self.epochs.push(EpochRecord {
            propagation,
            ops_start: self.ops.len(),
            correction: StateVec::zeros(),
            nav: *nav,
            estimates: *estimates,
        });
    }

    /// A new epoch: the filter has just propagated its covariance to `p_predicted`.
    pub fn open_epoch(
        &mut self,
        propagation: Propagation,
        p_predicted: &StateMat,
        nav: &NavState,
        estimates: &SensorEstimates,
    ) {
        self.push(Some(propagation), p_predicted, nav, estimates);
    }

    /// Process noise `q` added to the chain's block of the current epoch's covariance.
    pub fn chain_noise(&mut self, q: &Matrix3<f64>) {
        self.ops.push(OP_CHAIN_NOISE);
        self.ops.extend(q.iter());
    }

    /// The current epoch's navigation block scaled by `scale` (a gate lockout's recovery).
    pub fn scale_navigation(&mut self, scale: f64) {
        self.ops.push(OP_NAV_SCALE);
        self.ops.push(scale);
    }

    /// An accepted update of the current epoch: its `H` (non-zero columns) and `R`, its
    /// feedback `x`, and the corrected state after it.
    pub fn update<const M: usize>(
        &mut self,
        obs: &Observation<M>,
        x: &StateVec,
        nav: &NavState,
        estimates: &SensorEstimates,
    ) {
        let cols: Vec<usize> = (0..N)
            .filter(|&j| obs.h.column(j).iter().any(|v| *v != 0.0))
            .collect();
        self.ops.push(OP_UPDATE);
        self.ops.push(M as f64);
        self.ops.push(cols.len() as f64);
        self.ops.extend(cols.iter().map(|&j| j as f64));
        for i in 0..M {
            self.ops.extend(cols.iter().map(|&j| obs.h[(i, j)]));
        }
        self.ops.extend(obs.r.iter());
        let last = self.epochs.last_mut().expect("epoch 0 is always present");
        last.correction += x;
        last.nav = *nav;
        last.estimates = *estimates;
    }

    /// Filter epochs recorded.
    pub fn len(&self) -> usize {
        self.epochs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.epochs.is_empty()
    }

    /// The corrected (filter) state at epoch `k`.
    pub fn filter_nav(&self, k: usize) -> &NavState {
        &self.epochs[k].nav
    }

    /// Replays epoch `k`'s covariance on `kf` (which holds `P⁺_{k−1}`, or anything when `k`
    /// starts a segment: the checkpoint is loaded). Returns `Φ_k` and `P⁻_k`; `kf` then holds
    /// `P⁺_k`.
    fn replay(&self, k: usize, kf: &mut Kalman) -> (StateMat, StateMat) {
        let e = &self.epochs[k];
        let checkpoint = k % CHECKPOINT_EPOCHS == 0;
        let phi = match &e.propagation {
            Some(pr) => {
                let (phi, c_bn) =
                    Transition::over(&pr.nav, &pr.f_n, pr.c_bn_mean.as_ref(), &self.noise, pr.dt);
                if checkpoint {
                    kf.p = self.checkpoints[k / CHECKPOINT_EPOCHS];
                } else {
                    let half = model::half_noise(&self.noise, &c_bn, pr.dt);
                    kf.predict_trapezoid(&phi, &half);
                }
                phi.full()
            }
            None => {
                kf.p = self.checkpoints[k / CHECKPOINT_EPOCHS];
                StateMat::identity()
            }
        };
        let end = self
            .epochs
            .get(k + 1)
            .map_or(self.ops.len(), |n| n.ops_start);
        let mut i = e.ops_start;
        let mut p_predicted = None;
        while i < end {
            if self.ops[i] == OP_CHAIN_NOISE {
                let q = Matrix3::from_column_slice(&self.ops[i + 1..i + 10]);
                let mut block = kf.p.fixed_view_mut::<3, 3>(CHAIN, CHAIN);
                block += q;
                i += 10;
            } else if self.ops[i] == OP_NAV_SCALE {
                scale_navigation_block(&mut kf.p, self.ops[i + 1]);
                i += 2;
            } else {
                // P⁻ is the covariance before the epoch's first update.
                p_predicted.get_or_insert(kf.p);
                let m = self.ops[i + 1] as usize;
                i += match m {
                    1 => self.replay_update::<1>(i, kf),
                    2 => self.replay_update::<2>(i, kf),
                    3 => self.replay_update::<3>(i, kf),
                    _ => unreachable!("updates of 1 to 3 rows are recorded"),
                };
            }
        }
        (phi, p_predicted.unwrap_or(kf.p))
    }

    /// Replays the update recorded at `ops[i]` on `kf`; returns its length in `ops`.
    fn replay_update<const M: usize>(&self, i: usize, kf: &mut Kalman) -> usize {
        let ops = &self.ops;
        let n = ops[i + 2] as usize;
        let cols = &ops[i + 3..i + 3 + n];
        let values = &ops[i + 3 + n..i + 3 + n + M * n];
        let mut h = SMatrix::<f64, M, N>::zeros();
        for r in 0..M {
            for (c, j) in cols.iter().enumerate() {
                h[(r, *j as usize)] = values[r * n + c];
            }
        }
        let r_start = i + 3 + n + M * n;
        let r = SMatrix::<f64, M, M>::from_column_slice(&ops[r_start..r_start + M * M]);
        let obs = Observation {
            z: SVector::<f64, M>::zeros(),
            h,
            r,
        };
        // The filter accepted it: with a zero innovation the gate passes and P changes as then.
        let (outcome, _) = kf.update(&obs, f64::INFINITY);
        debug_assert!(outcome.accepted);
        3 + n + M * n + M * M
    }
}

/// `P⁺ Φᵀ (P⁻)⁻¹` ([`solve_gain`] of `Φ P⁺`).
fn gain(p_updated: &StateMat, phi: &StateMat, p_predicted: &StateMat) -> Option<StateMat> {
    solve_gain(&(phi * p_updated), p_predicted)
}

/// `Cᵀ (P⁻)⁻¹`, solved through the Cholesky factor of the diagonally equilibrated `P⁻`: `P⁻`
/// spans some twenty decades. A state of zero variance (the `β` of a gyro without bias
/// instability, a field state not declared) is uncorrelated with everything, so its gain column
/// is zero; a unit diagonal there keeps the factor defined. The 21 states' and the joint
/// recursion's ([`joint`]).
fn solve_gain<const M: usize>(
    c: &SMatrix<f64, M, M>,
    p_predicted: &SMatrix<f64, M, M>,
) -> Option<SMatrix<f64, M, M>> {
    let diag = p_predicted.diagonal();
    let d = diag.map(|v| if v > 0.0 { 1.0 / v.sqrt() } else { 1.0 });
    let mut scaled = SMatrix::<f64, M, M>::from_fn(|i, j| p_predicted[(i, j)] * d[i] * d[j]);
    for (i, v) in diag.iter().enumerate() {
        if *v <= 0.0 {
            scaled[(i, i)] = 1.0;
        }
    }
    let chol = scaled.cholesky()?;
    // Aᵀ = (P⁻)⁻¹ C = D (D P⁻ D)⁻¹ D C.
    let rhs = SMatrix::<f64, M, M>::from_fn(|i, j| d[i] * c[(i, j)]);
    let at = chol.solve(&rhs);
    Some(SMatrix::<f64, M, M>::from_fn(|i, j| at[(j, i)] * d[j]))
}

/// What the recursion carries from epoch `k+1` down to `k`.
struct Later {
    phi: StateMat,
    p_predicted: StateMat,
    correction: StateVec,
    time: f64,
    e: StateVec,
    p: StateMat,
}

/// Smooths a whole run's history, handing each smoothed epoch to `visit` from the last to the
/// first (nothing of the output is kept here).
pub fn smooth_each(
    history: &History,
    mut visit: impl FnMut(usize, &SmoothedEpoch),
) -> Result<(), SmootherError> {
    let n = history.len();
    if n == 0 {
        return Err(SmootherError::Empty);
    }
    if history.field.is_some() {
        return joint::smooth_each(history, visit);
    }
    let mut later: Option<Later> = None;
    let mut kf = Kalman::new(StateMat::zeros());
    type Replayed = (StateMat, StateMat, StateMat);
    let mut segment: Vec<Replayed> = Vec::with_capacity(CHECKPOINT_EPOCHS);
    for start in (0..n).step_by(CHECKPOINT_EPOCHS).rev() {
        let end = (start + CHECKPOINT_EPOCHS).min(n);
        segment.clear();
        for k in start..end {
            let (phi, p_predicted) = history.replay(k, &mut kf);
            segment.push((phi, p_predicted, kf.p));
        }
        for k in (start..end).rev() {
            let cur = &history.epochs[k];
            let (phi, p_predicted, p_updated) = &segment[k - start];
            let (e, p) = match &later {
                None => (StateVec::zeros(), *p_updated),
                Some(l) => {
                    let a = gain(p_updated, &l.phi, &l.p_predicted).ok_or(
                        SmootherError::NotPositiveDefinite {
                            epoch: k + 1,
                            time: l.time,
                        },
                    )?;
                    let later = (l.e + l.correction, &l.p, &l.p_predicted);
                    backward(&a, p_updated, later, k, cur.nav.time)?
                }
            };
            visit(k, &cur.smoothed(later.as_ref().map(|_| e), p));
            later = Some(Later {
                phi: *phi,
                p_predicted: *p_predicted,
                correction: cur.correction,
                time: cur.nav.time,
                e,
                p,
            });
        }
    }
    Ok(())
}

/// Smooths a whole run's history; one output per stored epoch, in order (memory: one
/// [`SmoothedEpoch`] per epoch; [`smooth_each`] keeps none).
pub fn smooth(history: &History) -> Result<Vec<SmoothedEpoch>, SmootherError> {
    let mut out = Vec::with_capacity(history.len());
    smooth_each(history, |_, s| out.push(*s))?;
    out.reverse();
    Ok(out)
}

pub(crate) mod joint;
#[cfg(test)]
mod tests;
