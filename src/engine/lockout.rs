//! Recovery from an innovation-gate lockout.
//!
//! The gate ([`super::Engine::apply`]) rejects an update whose normalised innovation is beyond
//! the χ² quantile at 1 − 1e-4. Once the navigation error has outgrown the covariance (a shock
//! the model does not describe, an effect the filter has no state for), every aiding update is
//! rejected from then on: the filter runs free and its error grows without bound while its 1σ
//! stays small (one seed of the field preset with the ideal hole's filter reached 80 km). After
//! [`LOCKOUT_REJECTIONS`] rejections in a row the covariance's navigation block (position,
//! velocity, attitude) is scaled by the last rejection's NIS over its degrees of freedom (at
//! least [`MIN_SCALE`], at most [`MAX_SCALE`]) at the next propagation: process noise of the
//! size the innovations ask for, so the next updates pass and correct. Scaling the one block
//! adds `(λ − 1)·P_nav`, positive semi-definite: the covariance stays one. It is an operation
//! of the epoch's prediction, recorded for the smoother like the chain's process noise.

use super::guard::EngineEvent;
use super::Engine;

/// Rejected updates in a row (of any kind, none accepted between) that make a lockout: two
/// seconds of the 10 Hz aiding. No run of the standard well or the field preset with its
/// field states rejects that many.
pub const LOCKOUT_REJECTIONS: u32 = 20;
/// Bounds of the navigation block's scale at a lockout.
pub const MIN_SCALE: f64 = 2.0;
pub const MAX_SCALE: f64 = 1e4;

/// Rejections since the last accepted update, and the scale owed to the next propagation.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct GateWatch {
    rejected_in_a_row: u32,
    pending_scale: Option<f64>,
}

impl GateWatch {
    pub fn accepted(&mut self) {
        self.rejected_in_a_row = 0;
    }

    /// A rejected update of `dof` rows and normalised innovation `nis`: the scale to apply at
    /// the next propagation when this makes a lockout.
    pub fn rejected(&mut self, nis: f64, dof: usize) -> Option<f64> {
        self.rejected_in_a_row += 1;
        if self.rejected_in_a_row < LOCKOUT_REJECTIONS {
            return None;
        }
        self.rejected_in_a_row = 0;
        // NaN (an innovation the gate could not judge) takes the smallest scale.
        let ratio = nis / dof.max(1) as f64;
        let scale = if ratio.is_nan() {
            MIN_SCALE
        } else {
            ratio.clamp(MIN_SCALE, MAX_SCALE)
        };
        self.pending_scale = Some(scale);
        Some(scale)
    }

    /// The scale owed to this propagation, if any (taken once).
    pub fn take_scale(&mut self) -> Option<f64> {
        self.pending_scale.take()
    }
}

impl Engine {
    /// Notes a rejected update for the lockout watch (logged when it makes a lockout).
    pub(super) fn note_rejection(&mut self, nis: f64, dof: usize) {
        if let Some(scale) = self.gate_watch.rejected(nis, dof) {
            self.counts.gate_lockouts += 1;
            let time = self.ins.state().time;
            self.events.push(EngineEvent::GateLockout {
                time,
                rejected: LOCKOUT_REJECTIONS,
                scale,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lockout_is_the_rejections_in_a_row() {
        let mut w = GateWatch::default();
        for _ in 0..LOCKOUT_REJECTIONS - 1 {
            assert_eq!(w.rejected(100.0, 2), None);
        }
        w.accepted();
        for _ in 0..LOCKOUT_REJECTIONS - 1 {
            assert_eq!(w.rejected(100.0, 2), None);
        }
        assert_eq!(w.take_scale(), None);
        assert_eq!(w.rejected(100.0, 2), Some(50.0));
        assert_eq!(w.take_scale(), Some(50.0));
        assert_eq!(w.take_scale(), None);
        // The count starts again after a lockout; the scale keeps to its bounds.
        for _ in 0..LOCKOUT_REJECTIONS - 1 {
            assert_eq!(w.rejected(1e12, 1), None);
        }
        assert_eq!(w.rejected(1e12, 1), Some(MAX_SCALE));
        for _ in 0..LOCKOUT_REJECTIONS - 1 {
            w.rejected(f64::NAN, 3);
        }
        assert_eq!(w.rejected(f64::NAN, 3), Some(MIN_SCALE));
    }
}
