//! The definitive survey: a Rauch–Tung–Striebel fixed-interval smoother over the filter's stored
//! epochs ([`crate::survey::Engine::record_history`]).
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
//! and the smoothed state is the corrected state with `ê_k` removed ([`crate::survey::correct`],
//! the filter's own feedback). All matrices are 21 × 21: nalgebra's fixed-size stack matrices
//! beat a general dense library at that size, so `faer` is not used here. `P⁻` spans some twenty
//! decades (latitude in radians against velocity in m/s), so it is equilibrated by its diagonal
//! before the Cholesky solve.

use crate::filter::model::{StateMat, StateVec};
use crate::nav::NavState;
use crate::survey::{correct, FilterEpoch};
use nalgebra::Vector3;
use std::fmt;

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

/// `P⁺ Φᵀ (P⁻)⁻¹`, solved through the Cholesky factor of the diagonally equilibrated `P⁻`. A
/// state of zero variance (the `β` of a gyro without bias instability) is uncorrelated with
/// everything, so its gain column is zero; a unit diagonal there keeps the factor defined.
fn gain(p_updated: &StateMat, phi: &StateMat, p_predicted: &StateMat) -> Option<StateMat> {
    let diag = p_predicted.diagonal();
    let d = diag.map(|v| if v > 0.0 { 1.0 / v.sqrt() } else { 1.0 });
    let mut scaled = StateMat::from_fn(|i, j| p_predicted[(i, j)] * d[i] * d[j]);
    for (i, v) in diag.iter().enumerate() {
        if *v <= 0.0 {
            scaled[(i, i)] = 1.0;
        }
    }
    let chol = scaled.cholesky()?;
    // Aᵀ = (P⁻)⁻¹ Φ P⁺ = D (D P⁻ D)⁻¹ D Φ P⁺.
    let m = phi * p_updated;
    let rhs = StateMat::from_fn(|i, j| d[i] * m[(i, j)]);
    let at = chol.solve(&rhs);
    Some(StateMat::from_fn(|i, j| at[(j, i)] * d[j]))
}

/// Smooths a whole run's filter history; one output per stored epoch, in order.
pub fn smooth(history: &[FilterEpoch]) -> Result<Vec<SmoothedEpoch>, SmootherError> {
    let last = history.last().ok_or(SmootherError::Empty)?;
    let n = history.len();
    let mut out = vec![
        SmoothedEpoch {
            nav: last.nav,
            accel_bias: last.accel_bias,
            gyro_bias: last.gyro_bias,
            gyro_gm: last.gyro_gm,
            p: last.p_updated,
        };
        n
    ];
    let mut e_next = StateVec::zeros();
    let mut p_next = last.p_updated;
    for k in (0..n - 1).rev() {
        let (cur, next) = (&history[k], &history[k + 1]);
        let a = gain(&cur.p_updated, &next.phi, &next.p_predicted).ok_or(
            SmootherError::NotPositiveDefinite {
                epoch: k + 1,
                time: next.nav.time,
            },
        )?;
        let e = a * (e_next + next.correction);
        let p = cur.p_updated + a * (p_next - next.p_predicted) * a.transpose();
        let p = 0.5 * (p + p.transpose());
        if !(e.iter().all(|v| v.is_finite()) && p.iter().all(|v| v.is_finite())) {
            return Err(SmootherError::NotFinite {
                epoch: k,
                time: cur.nav.time,
            });
        }
        let mut s = SmoothedEpoch {
            nav: cur.nav,
            accel_bias: cur.accel_bias,
            gyro_bias: cur.gyro_bias,
            gyro_gm: cur.gyro_gm,
            p,
        };
        correct(
            &mut s.nav,
            &mut s.accel_bias,
            &mut s.gyro_bias,
            &mut s.gyro_gm,
            &e,
        );
        out[k] = s;
        e_next = e;
        p_next = p;
    }
    Ok(out)
}
