//! The RTS recursion of the joint error `z = [x; a]`: the 21 states and the field states
//! ([`crate::filter::augmented`]). The field states are random constants, and all that the
//! later epochs tell of them (the g-sensitivity, the misalignment, the sag) reaches the earlier
//! epochs only through them: the 21-state marginal's recursion ([`super::smooth_each`] without
//! the field blocks) loses it, since given `e⁻_{k+1}` the error `e_k` is not independent of the
//! later measurements while `a` links them (docs/algorithms.md §10.5).
//!
//! With the joint transition `F = T [[Φ, Γ], [0, I]]` (`T` a stand's `δc += G δa`, else `I`),
//! the covariance of the predicted joint error with the previous one is
//!
//! ```text
//! C = T [[Φ P⁺ + Γ P_xa⁺ᵀ,  Φ P_xa⁺ + Γ P_aa⁺],      Φ P_xa⁺ + Γ P_aa⁺ = P_xa⁻ before T
//!        [P_xa⁺ᵀ,           P_aa⁺]]
//! ```
//!
//! and `A_k = Cᵀ (P⁻_z)⁻¹`, `ẑ_k = A_k (ẑ_{k+1} + c_{k+1})`, `P^s_k = P⁺_z + A_k (P^s_{k+1} −
//! P⁻_z) A_kᵀ`, `c` the epoch's feedback of both parts. The 21-state blocks are replayed as the
//! marginal smoother replays them (to the bit); the field blocks after each prediction are
//! stored, and each joint update's step on them is replayed from its `U`, `S` and `U_a`.

use super::{
    History, SmoothedEpoch, SmootherError, CHECKPOINT_EPOCHS, OP_CHAIN_NOISE, OP_CHAIN_ROWS,
    OP_FIELD_COUPLING, OP_FIELD_PRIOR, OP_FIELD_STAND, OP_JOINT_UPDATE, OP_UPDATE,
};
use crate::filter::augmented::{CouplingRows, CrossMat, FieldMat, FieldVec, A, COUPLED};
use crate::filter::error_state::ErrorState;
use crate::filter::kalman::Kalman;
use crate::filter::model::{StateMat, StateVec, CHAIN, N, VEL};
use nalgebra::{SMatrix, SVector};

const Z: usize = N + A;
type ZMat = SMatrix<f64, Z, Z>;
type ZVec = SVector<f64, Z>;

/// One epoch's field blocks, replayed.
#[derive(Clone, Copy)]
struct FieldEpoch {
    /// `P_xa` right after the prediction (before a stand's `T`): `Φ P_xa⁺ + Γ P_aa⁺`.
    p_xa_open: CrossMat,
    /// Before the epoch's first update (after `T`), and after its updates.
    p_xa_pred: CrossMat,
    p_aa_pred: FieldMat,
    p_xa: CrossMat,
    p_aa: FieldMat,
    /// The stand's `G`, when the epoch has one.
    stand: Option<SMatrix<f64, 3, A>>,
    /// The field-state feedback summed over the epoch.
    correction: FieldVec,
}

impl History {
    /// Epoch `k`'s field blocks, from its recorded prior and its updates' `U`, `S`, `U_a`.
    fn replay_field(&self, k: usize) -> FieldEpoch {
        let ops = &self.ops;
        let start = self.epochs[k].ops_start;
        let end = self.epochs.get(k + 1).map_or(ops.len(), |n| n.ops_start);
        let mut out = FieldEpoch {
            p_xa_open: CrossMat::zeros(),
            p_xa_pred: CrossMat::zeros(),
            p_aa_pred: FieldMat::zeros(),
            p_xa: CrossMat::zeros(),
            p_aa: FieldMat::zeros(),
            stand: None,
            correction: FieldVec::zeros(),
        };
        let mut predicted = false;
        let mut i = start;
        while i < end {
            let op = ops[i];
            if op == OP_FIELD_PRIOR {
                out.p_xa = CrossMat::from_column_slice(&ops[i + 1..i + 1 + N * A]);
                let at = i + 1 + N * A;
                out.p_aa = FieldMat::from_column_slice(&ops[at..at + A * A]);
                out.p_xa_open = out.p_xa;
                i += 1 + N * A + A * A;
            } else if op == OP_FIELD_STAND {
                let g = SMatrix::<f64, 3, A>::from_column_slice(&ops[i + 1..i + 1 + 3 * A]);
                let rows = g * out.p_aa;
                let mut chain = out.p_xa.fixed_rows_mut::<3>(CHAIN);
                chain += rows;
                out.stand = Some(g);
                i += 1 + 3 * A;
            } else if op == OP_JOINT_UPDATE {
                if !predicted {
                    (out.p_xa_pred, out.p_aa_pred, predicted) = (out.p_xa, out.p_aa, true);
                }
                let m = ops[i + 1] as usize;
                i += match m {
                    1 => joint_step::<1>(&ops[i..], &mut out),
                    2 => joint_step::<2>(&ops[i..], &mut out),
                    3 => joint_step::<3>(&ops[i..], &mut out),
                    _ => unreachable!("updates of 1 to 3 rows are recorded"),
                };
            } else if op == OP_FIELD_COUPLING {
                i += 1 + 2 * COUPLED * N;
            } else if op == OP_CHAIN_NOISE {
                i += 10;
            } else if op == OP_CHAIN_ROWS {
                i += 1 + 3 * N;
            } else {
                debug_assert_eq!(op, OP_UPDATE);
                let m = ops[i + 1] as usize;
                let n = ops[i + 2] as usize;
                i += 3 + n + m * n + m * m;
            }
        }
        if !predicted {
            (out.p_xa_pred, out.p_aa_pred) = (out.p_xa, out.p_aa);
        }
        out
    }
}

/// One joint update's step on the field blocks (as [`crate::filter::augmented::Augmented::update`]
/// took it); returns its length in the ops.
fn joint_step<const M: usize>(ops: &[f64], f: &mut FieldEpoch) -> usize {
    let u = SMatrix::<f64, N, M>::from_column_slice(&ops[2..2 + N * M]);
    let at = 2 + N * M;
    let s = SMatrix::<f64, M, M>::from_column_slice(&ops[at..at + M * M]);
    let at = at + M * M;
    let u_a = SMatrix::<f64, A, M>::from_column_slice(&ops[at..at + A * M]);
    let at = at + A * M;
    f.correction += FieldVec::from_column_slice(&ops[at..at + A]);
    if let Some(chol) = s.cholesky() {
        let k_x = chol.solve(&u.transpose()).transpose();
        let k_a = chol.solve(&u_a.transpose()).transpose();
        f.p_xa = f.p_xa - k_x * u_a.transpose() + (k_x * s - u) * k_a.transpose();
        let p_aa = f.p_aa - k_a * u_a.transpose() + (k_a * s - u_a) * k_a.transpose();
        f.p_aa = 0.5 * (p_aa + p_aa.transpose());
    }
    2 + N * M + M * M + A * M + A
}

fn compose(p: &StateMat, p_xa: &CrossMat, p_aa: &FieldMat) -> ZMat {
    let mut z = ZMat::zeros();
    z.fixed_view_mut::<N, N>(0, 0).copy_from(p);
    z.fixed_view_mut::<N, A>(0, N).copy_from(p_xa);
    z.fixed_view_mut::<A, N>(N, 0).copy_from(&p_xa.transpose());
    z.fixed_view_mut::<A, A>(N, N).copy_from(p_aa);
    z
}

/// `Cᵀ (P⁻)⁻¹` through the Cholesky factor of the diagonally equilibrated `P⁻` (a state of
/// zero variance, a field state not declared, gets a unit diagonal and a zero gain column), as
/// the marginal smoother's gain. Dense: the field states' prior spans decades from the 21
/// states' (1e-12 rad/s per m/s² against metres), which the equilibration takes out.
fn joint_gain(c: &ZMat, p_predicted: &ZMat) -> Option<ZMat> {
    let diag = p_predicted.diagonal();
    let d = diag.map(|v| if v > 0.0 { 1.0 / v.sqrt() } else { 1.0 });
    let mut scaled = ZMat::from_fn(|i, j| p_predicted[(i, j)] * d[i] * d[j]);
    for (i, v) in diag.iter().enumerate() {
        if *v <= 0.0 {
            scaled[(i, i)] = 1.0;
        }
    }
    let chol = scaled.cholesky()?;
    // Aᵀ = (P⁻)⁻¹ C = D (D P⁻ D)⁻¹ D C.
    let rhs = ZMat::from_fn(|i, j| d[i] * c[(i, j)]);
    let at = chol.solve(&rhs);
    Some(ZMat::from_fn(|i, j| at[(j, i)] * d[j]))
}

/// What the recursion carries from epoch `k+1` down to `k`.
struct Later {
    phi: StateMat,
    cross: Option<CouplingRows>,
    p_predicted: StateMat,
    field: FieldEpoch,
    correction: StateVec,
    time: f64,
    e: ZVec,
    p: ZMat,
}

type Replayed = (
    StateMat,
    StateMat,
    StateMat,
    Option<CouplingRows>,
    FieldEpoch,
);

/// [`super::smooth_each`] with the field states: the joint recursion (module docs).
pub(super) fn smooth_each(
    history: &History,
    mut visit: impl FnMut(usize, &SmoothedEpoch),
) -> Result<(), SmootherError> {
    let n = history.len();
    let mut later: Option<Later> = None;
    let mut kf = Kalman::new(StateMat::zeros());
    let mut segment: Vec<Replayed> = Vec::with_capacity(CHECKPOINT_EPOCHS);
    for start in (0..n).step_by(CHECKPOINT_EPOCHS).rev() {
        let end = (start + CHECKPOINT_EPOCHS).min(n);
        segment.clear();
        for k in start..end {
            let (phi, p_predicted, cross) = history.replay(k, &mut kf);
            segment.push((phi, p_predicted, kf.p, cross, history.replay_field(k)));
        }
        for k in (start..end).rev() {
            let cur = &history.epochs[k];
            let (phi, p_predicted, p_updated, cross, field) = &segment[k - start];
            let p_now = compose(p_updated, &field.p_xa, &field.p_aa);
            let (e, p) = match &later {
                None => (ZVec::zeros(), p_now),
                Some(l) => {
                    let mut c = ZMat::zeros();
                    let mut xx = l.phi * p_updated;
                    if let Some(cr) = &l.cross {
                        let mut rows = xx.fixed_rows_mut::<COUPLED>(VEL);
                        rows += cr;
                    }
                    c.fixed_view_mut::<N, N>(0, 0).copy_from(&xx);
                    c.fixed_view_mut::<N, A>(0, N).copy_from(&l.field.p_xa_open);
                    c.fixed_view_mut::<A, N>(N, 0)
                        .copy_from(&field.p_xa.transpose());
                    c.fixed_view_mut::<A, A>(N, N).copy_from(&field.p_aa);
                    if let Some(g) = &l.field.stand {
                        let shift = g * c.fixed_rows::<A>(N);
                        let mut chain = c.fixed_rows_mut::<3>(CHAIN);
                        chain += shift;
                    }
                    let p_pred = compose(&l.p_predicted, &l.field.p_xa_pred, &l.field.p_aa_pred);
                    let a = joint_gain(&c, &p_pred).ok_or(SmootherError::NotPositiveDefinite {
                        epoch: k + 1,
                        time: l.time,
                    })?;
                    let mut ahead = l.e;
                    {
                        let mut x = ahead.fixed_rows_mut::<N>(0);
                        x += l.correction;
                    }
                    {
                        let mut f = ahead.fixed_rows_mut::<A>(N);
                        f += l.field.correction;
                    }
                    let e = a * ahead;
                    let p = p_now + a * (l.p - p_pred) * a.transpose();
                    let p = 0.5 * (p + p.transpose());
                    if !(e.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite())) {
                        return Err(SmootherError::NotFinite {
                            epoch: k,
                            time: cur.nav.time,
                        });
                    }
                    (e, p)
                }
            };
            let mut nav = cur.nav;
            let mut estimates = cur.estimates;
            if later.is_some() {
                ErrorState(e.fixed_rows::<N>(0).into_owned()).remove_from(&mut nav, &mut estimates);
            }
            visit(
                k,
                &SmoothedEpoch {
                    nav,
                    accel_bias: estimates.accel,
                    gyro_bias: estimates.gyro,
                    gyro_gm: estimates.gyro_gm,
                    p: p.fixed_view::<N, N>(0, 0).into_owned(),
                },
            );
            later = Some(Later {
                phi: *phi,
                cross: *cross,
                p_predicted: *p_predicted,
                field: *field,
                correction: cur.correction,
                time: cur.nav.time,
                e,
                p,
            });
        }
    }
    Ok(())
}
