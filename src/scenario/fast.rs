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

use super::cruise::{CruisePoint, CruiseSteps};
use super::profile::{Piece, SpeedProfile};
use super::{Epoch, Trajectory};

/// Which path an interval takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(super) enum Path {
    Rest,
    Cruise,
    #[default]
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
    /// Whether the series cover the cruise's fixed turns, once asked; `cruise_steps` are they.
    cruise: Option<bool>,
    cruise_steps: CruiseSteps,
    /// The sample indices `(first, last)` of the piece (a cruise, or a stop's zero-speed part
    /// with the toolface still throughout) the last such interval lay in, and its path: an
    /// interval between two of them takes that path without asking the profile.
    span: (usize, usize, Path),
    /// The last cruise sample ([`super::cruise`]).
    pub(super) cruise_point: CruisePoint,
    /// The profile's piece at the last sample index asked for (an interval's end is the next
    /// one's start, `k dt` both).
    piece: Option<(usize, (Piece, f64))>,
    /// Whether the trajectory is [`Trajectory::field_free`], once asked (every sample asks).
    field_free: Option<bool>,
    /// The next stop's index and the start of its zero-speed part (every sample compares).
    stop_start: Option<(usize, f64)>,
}

impl PartialEq for FastMemo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl FastMemo {
    /// Whether the last interval at rest ended at sample `k`.
    #[inline]
    pub(super) fn rest_ends_at(&self, k: usize) -> bool {
        matches!(self.rest, Some((j, _)) if j == k)
    }

    /// The epoch of the last interval at rest ([`Self::rest_ends_at`]) repeated in place for the
    /// interval ending at sample `k` at `t1`, with its `connection` flag.
    #[inline]
    pub(super) fn repeat_rest(&mut self, k: usize, t1: f64, connection: bool) -> Epoch {
        let (j, epoch) = self.rest.as_mut().expect("an interval at rest before");
        *j = k;
        epoch.truth.time = t1;
        epoch.imu.time = t1;
        epoch.truth.connection = connection;
        *epoch
    }

    pub(super) fn set_rest(&mut self, k: usize, epoch: Epoch) {
        self.rest = Some((k, epoch));
    }

    /// [`Trajectory::field_free`] of `tr`, taken once.
    #[inline]
    pub(super) fn field_free(&mut self, tr: &Trajectory) -> bool {
        *self.field_free.get_or_insert_with(|| tr.field_free())
    }

    /// The start of the zero-speed part of `profile`'s stop `k` ([`SpeedProfile::stop_window`]),
    /// kept while `k` is the one asked for.
    #[inline]
    pub(super) fn stop_start(&mut self, profile: &SpeedProfile, k: usize) -> f64 {
        match self.stop_start {
            Some((j, start)) if j == k => start,
            _ => {
                let start = profile.stop_window(k).0;
                self.stop_start = Some((k, start));
                start
            }
        }
    }

    /// Whether the series cover the cruise's fixed turns for `tr` ([`CruiseSteps::new`], taken
    /// once and kept for [`Self::cruise_parts`]).
    pub(super) fn has_cruise_steps(&mut self, tr: &Trajectory) -> bool {
        *self
            .cruise
            .get_or_insert_with(|| match CruiseSteps::new(tr) {
                Some(steps) => {
                    self.cruise_steps = steps;
                    true
                }
                None => false,
            })
    }

    /// The cruise's fixed turns (once [`Self::has_cruise_steps`] said so) and its last point,
    /// borrowed together: the turns are not copied each sample.
    #[inline]
    pub(super) fn cruise_parts(&mut self) -> (&CruiseSteps, &mut CruisePoint) {
        (&self.cruise_steps, &mut self.cruise_point)
    }
}

impl Trajectory {
    /// The path of the interval `[t0, t1]` of a field-free trajectory.
    pub(super) fn interval_path(&self, t0: f64, t1: f64) -> Path {
        self.interval_path_memo(t0, t1, &mut FastMemo::default(), 0)
    }

    /// [`Self::interval_path`] of the interval ending at sample `k` (`t1 = k dt`), with the
    /// piece of its start from `memo` when the interval before it was asked for.
    ///
    /// Inside the cruise or the rest of the interval before (most samples) the answer is two
    /// comparisons, taken inline; the profile is asked out of line.
    #[inline]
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
        let (first, last, path) = memo.span;
        if first < k && k <= last {
            return path;
        }
        self.interval_path_asked(t0, t1, memo, k)
    }

    /// [`Self::interval_path_memo`] outside the last cruise's span: from the profile's pieces.
    #[inline(never)]
    fn interval_path_asked(&self, t0: f64, t1: f64, memo: &mut FastMemo, k: usize) -> Path {
        let (p0, c0) = match memo.piece {
            Some((j, piece)) if j + 1 == k => piece,
            _ => self.profile.piece(t0),
        };
        let (p1, c1) = self.profile.piece(t1);
        memo.piece = Some((k, (p1, c1)));
        if p0 != p1 || c0 != c1 {
            return Path::General;
        }
        let p = &self.profile;
        match p0 {
            Piece::Rest if self.toolface_still(t0, t1) => {
                // Without indexing turns the toolface is still throughout (no string rotation
                // here): every interval of this zero-speed part is at rest.
                if self.tool_index == 0.0 {
                    let end = (c1 + 1.0) * p.cycle() - 0.5 * p.ramp;
                    memo.span = (
                        k - 1,
                        self.piece_last(k, (Piece::Rest, c1), end),
                        Path::Rest,
                    );
                }
                Path::Rest
            }
            // No indexing turn happens in a cruise (it is inside the stop's zero-speed part).
            Piece::Cruise => {
                let end = c1 * p.cycle() + p.move_duration() - 0.5 * p.ramp;
                memo.span = (
                    k - 1,
                    self.piece_last(k, (Piece::Cruise, c1), end),
                    Path::Cruise,
                );
                Path::Cruise
            }
            _ => Path::General,
        }
    }

    /// The last sample index at or after `k` (in `piece` of its cycle) still in that piece:
    /// from the piece's `end` time, then checked against the profile's own test, which is
    /// monotone in time within a cycle.
    fn piece_last(&self, k: usize, piece: (Piece, f64), end: f64) -> usize {
        let p = &self.profile;
        let inside = |j: usize| p.piece(j as f64 * self.dt) == piece;
        let mut last = ((end / self.dt).max(0.0) as usize).max(k);
        while last > k && !inside(last) {
            last -= 1;
        }
        while inside(last + 1) {
            last += 1;
        }
        last
    }
}
