//! The epoch cursor's fast paths for the pieces of a field-free, still (non-vibrating) well where
//! the motion is simple: the cruise at constant speed and the zero-speed part of a stop.
//!
//! - **Rest.** An interval inside a stop's zero-speed part with the toolface still (no string
//!   rotation, no indexing turn in progress) has every input of the general path equal to those
//!   of the interval before it when that one was at rest too: the same depth and angles at every
//!   node, zero velocity, so the latitude does not move. Its epoch is the one before it with the
//!   new instant (and connection flag), bit for bit what the general path computes.
//! - **Cruise.** Inside a cruise the depth is linear in time and so are the three angles: every
//!   quadrature node lies a fixed time before its interval's end, at fixed angle and MD offsets.
//!   The nodes' sines and cosines are then the end's turned by fixed small angles
//!   ([`NearStep`], taken once per run) and their vertical depths the end's plus fixed series
//!   ([`TvdStep`]), instead of a speed profile, a toolface and series in new differences per node.
//!   The three nodes share the middle one's Earth quantities but gravity ([`CruiseNodes::earth`]).
//!   Everything after (the hole's motion, the sensors) is the general path's own functions. The
//!   offsets differ from the general path's differences of rounded depths and angles by their
//!   rounding (an ulp of the MD is 3e-14 m), so the samples agree to a few ulps (tested against
//!   the general path over whole wells).

use super::kinematics::{hole_motion, sensors_at, Kinematics, TvdStep};
use super::profile::Piece;
use super::{Epoch, Trajectory, GAUSS_NODES};
use crate::nav::angles::AngleTrig;
use crate::nav::earth;
use crate::nav::trig::{NearStep, NEAR_LIMIT_RAD};
use nalgebra::Vector3;

/// Which path an interval takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Path {
    Rest,
    Cruise,
    General,
}

/// Which fast paths an epoch may take (the tests compare them with the general path).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct FastPaths {
    pub(super) rest: bool,
    pub(super) cruise: bool,
}

impl FastPaths {
    pub(super) const ALL: Self = FastPaths {
        rest: true,
        cruise: true,
    };
    pub(super) const NONE: Self = FastPaths {
        rest: false,
        cruise: false,
    };
}

/// The fast paths' state: the last interval at rest and the cruise's node offsets. A cache (not
/// saved with a cursor: a restored one takes the general path once and continues bit for bit;
/// no part of a cursor's equality).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct FastMemo {
    /// The sample index an interval at rest ended at, and its epoch.
    rest: Option<(usize, Epoch)>,
    /// The cruise's node offsets, once taken (`Some(None)`: too large for the series).
    cruise: Option<Option<CruiseNodes>>,
    /// The profile's piece at the last sample index asked for (an interval's end is the next
    /// one's start, `k dt` both).
    piece: Option<(usize, (Piece, f64))>,
}

impl PartialEq for FastMemo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl FastMemo {
    /// The epoch of the interval at rest that ended at sample `k`, if the last one did.
    pub(super) fn rest_ending_at(&self, k: usize) -> Option<Epoch> {
        match self.rest {
            Some((j, e)) if j == k => Some(e),
            _ => None,
        }
    }

    pub(super) fn set_rest(&mut self, k: usize, epoch: Epoch) {
        self.rest = Some((k, epoch));
    }

    /// Takes the cruise's node offsets for `tr` if not yet taken.
    pub(super) fn prepare_cruise(&mut self, tr: &Trajectory) {
        if self.cruise.is_none() {
            self.cruise = Some(CruiseNodes::new(tr));
        }
    }

    /// The cruise's node offsets ([`Self::prepare_cruise`]), if the series cover them.
    pub(super) fn cruise_nodes(&self) -> Option<&CruiseNodes> {
        self.cruise.as_ref().and_then(Option::as_ref)
    }
}

/// The Earth quantities of a cruise interval ([`CruiseNodes::earth`]).
pub(super) struct CruiseEarth {
    local: earth::Local,
    /// Normal gravity at each node's height.
    gravity: [f64; 3],
}

/// One quadrature node's offsets from its interval's end in a cruise.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CruiseNode {
    inclination: NearStep,
    azimuth: NearStep,
    toolface: NearStep,
    tvd: TvdStep,
}

/// The three nodes' offsets ([`GAUSS_NODES`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct CruiseNodes {
    nodes: [CruiseNode; 3],
}

impl CruiseNodes {
    /// `None` if an offset is too large for the series (a very fast turn or a slow sample
    /// rate): the general path then takes the cruise too.
    fn new(tr: &Trajectory) -> Option<Self> {
        let v = tr.profile.speed;
        let node = |x: f64| {
            let back = (x - 1.0) * tr.dt;
            let md_step = v * back;
            let angles = [tr.build * md_step, tr.turn * md_step, tr.tool_rate * back];
            if angles.iter().any(|d| d.abs() >= NEAR_LIMIT_RAD) {
                return None;
            }
            Some(CruiseNode {
                inclination: NearStep::new(angles[0]),
                azimuth: NearStep::new(angles[1]),
                toolface: NearStep::new(angles[2]),
                tvd: TvdStep::new(tr.build, md_step)?,
            })
        };
        Some(CruiseNodes {
            nodes: [
                node(GAUSS_NODES[0])?,
                node(GAUSS_NODES[1])?,
                node(GAUSS_NODES[2])?,
            ],
        })
    }

    /// The Earth quantities of the cruise interval ending at `end`, shared by its three nodes:
    /// the middle node's (latitude `(sin_l, cos_l)` there), with each node's gravity moved to
    /// its height by the vertical gradient. At the outer nodes the height differs by
    /// `±0.39 v dt cos I` (1e-4 m in the standard well, 2e-3 m at 6 m/min and 20 Hz) and the
    /// latitude by as little; the gravity's change with height is taken to first order (its
    /// second-order term is below 1e-18 m/s²), the latitude's effect on the radii and the
    /// Earth's rate is left out: linear over the interval with symmetric weights, it moves the
    /// means only by its product with the attitude's turn over the interval (tested against the
    /// general path).
    #[inline]
    pub(super) fn earth(
        &self,
        tr: &Trajectory,
        end: &Kinematics,
        (sin_l, cos_l): (f64, f64),
    ) -> CruiseEarth {
        let (si, ci) = (end.trig.si, end.trig.ci);
        let tvd = self.nodes.map(|n| end.tvd + n.tvd.apply(si, ci));
        let height = tr.start.height - tvd[1];
        let local = earth::Local::with_trig(sin_l, cos_l, height);
        let gradient = local.gravity_height_gradient(height);
        CruiseEarth {
            local,
            gravity: tvd.map(|d| local.g + gradient * (tvd[1] - d)),
        }
    }

    /// Node `j` of the cruise interval ending at `end`, with the interval's Earth quantities
    /// ([`Self::earth`]): `(L̇, λ̇)`, `ω_ib^b` and `f^b` there.
    #[inline]
    pub(super) fn node(
        &self,
        j: usize,
        tr: &Trajectory,
        end: &Kinematics,
        earth: &CruiseEarth,
    ) -> ((f64, f64), Vector3<f64>, Vector3<f64>) {
        let n = &self.nodes[j];
        let loc = &earth::Local {
            g: earth.gravity[j],
            ..earth.local
        };
        let e = &end.trig;
        let trig = AngleTrig::from_sin_cos(
            n.inclination.apply(e.si, e.ci),
            n.azimuth.apply(e.sa, e.ca),
            n.toolface.apply(e.st, e.ct),
        );
        let (velocity, accel) = hole_motion(&trig, tr.build, tr.turn, &end.depth);
        let rate = loc.position_rate(&velocity);
        let speed = end.depth.speed;
        // (The general path's `· 1`, the sag's rate factor, changes no bit.)
        let rates = [tr.build * speed, tr.turn * speed, end.toolface_rate];
        let (gyro, f) = sensors_at(&trig, &velocity, &accel, rates, loc);
        ((rate.x, rate.y), gyro, f)
    }
}

impl Trajectory {
    /// The path of the interval `[t0, t1]` of a field-free trajectory.
    #[cfg(test)]
    pub(super) fn interval_path(&self, t0: f64, t1: f64) -> Path {
        self.interval_path_memo(t0, t1, &mut FastMemo::default(), 0)
    }

    /// [`Self::interval_path`] of the interval ending at sample `k` (`t1 = k dt`), with the
    /// piece of its start from `memo` when the interval before it was asked for.
    pub(super) fn interval_path_memo(
        &self,
        t0: f64,
        t1: f64,
        memo: &mut FastMemo,
        k: usize,
    ) -> Path {
        if self.vibration.is_some() {
            return Path::General;
        }
        let (p0, c0) = match memo.piece {
            Some((j, piece)) if j + 1 == k => piece,
            _ => self.profile.piece(t0),
        };
        let (p1, c1) = self.profile.piece(t1);
        memo.piece = Some((k, (p1, c1)));
        if p0 != p1 || c0 != c1 {
            return Path::General;
        }
        match p0 {
            Piece::Rest if self.toolface_still(t0, t1) => Path::Rest,
            // No indexing turn happens in a cruise (it is inside the stop's zero-speed part).
            Piece::Cruise => Path::Cruise,
            _ => Path::General,
        }
    }
}
