//! The out-of-hole run: the tool tripped out along the hole it drilled, from TD back up to the
//! tie-in, with a stop at every stand's break-out.
//!
//! The string's joints are where they were while drilling, so the break-outs come at the
//! in-run's connection depths: the tool is pulled from TD to the deepest whole stand, then a
//! stand at a time up to MD 0 (the tie-in), where the run ends at rest. The pull is the drilling
//! profile's shape ([`SpeedProfile`]: quintic ramps centred on the nominal instants, the stops'
//! duration) at the trip speed, run backwards in measured depth: `MD(t) = top − s(t + shift)`
//! with `s` the profile's distance. Like the in-run, which starts drilling at full speed at
//! `t = 0`, the out-run starts pulling at full speed at `t = 0`, at least [`FIRST_PULL_MIN_S`]
//! before its first break-out (a first pull longer than a stand runs at full speed before the
//! profile's start: `shift < 0`).
//!
//! Everything else goes through the same kinematics ([`super::kinematics`]): the angles and the
//! height are functions of MD (the same hole), velocity `ṡ u(MD)` with `ṡ < 0`, the body rates
//! `(build, turn)·ṡ`. The string is pulled without rotation and without indexing: the toolface is
//! held at its value at TD. Latitude and longitude start from the in-run's at TD.

use super::profile::{DepthState, SpeedProfile};
use super::{Connection, Trajectory};
use crate::error::{check_range, ParamError};

/// Which way the tool travels along the hole.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Trip {
    /// Down the hole: drilling (MD increasing).
    #[default]
    In,
    /// Up the hole: tripping out (MD decreasing).
    Out,
}

impl Trip {
    /// +1 down the hole, −1 up it: the sign of the speed along the hole while moving.
    pub fn sign(self) -> f64 {
        match self {
            Trip::In => 1.0,
            Trip::Out => -1.0,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Trip::In => "in",
            Trip::Out => "out",
        }
    }
}

impl std::str::FromStr for Trip {
    type Err = ParamError;
    fn from_str(s: &str) -> Result<Self, ParamError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "in" => Ok(Trip::In),
            "out" => Ok(Trip::Out),
            _ => Err(ParamError::new("trip", f64::NAN, "in or out")),
        }
    }
}

/// The trip's speed along the hole by default (m/min): 600 m/h, the slow end of the usual
/// tripping speeds for a string with a gyro in it (it keeps a 10 m stand's pull at 60 s, long
/// enough for the depth log's and the IMU's speed-change fits, docs/process.md).
pub const TRIP_SPEED_DEFAULT_M_PER_MIN: f64 = 10.0;
/// Accepted trip speeds (m/min).
pub const TRIP_SPEED_RANGE_M_PER_MIN: [f64; 2] = [0.5, 60.0];

/// Shortest first pull (s): the IMU's speed-change detection needs 15 s before a change and the
/// depth log's line fit 30 s ([`crate::recorded`]).
pub const FIRST_PULL_MIN_S: f64 = 30.0;

/// The out-run's motion, kept by the [`Trajectory`] that makes it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct TripOut {
    /// The pull: distance from a virtual start `shift_s` before `t = 0`, one stand per cycle.
    profile: SpeedProfile,
    shift_s: f64,
    /// MD where the pull's distance is zero: `stops · stand`.
    top_md: f64,
    /// Break-outs, the last at MD 0.
    stops: usize,
    /// MD at the start (TD).
    td: f64,
    /// Latitude and longitude at TD (rad).
    latitude: f64,
    longitude: f64,
    end_s: f64,
}

impl Trajectory {
    /// The out-of-hole run along this well: the tool pulled from where this run ends (TD) back
    /// up to MD 0 at `speed_m_per_min`, stopping at each stand's break-out for the stop
    /// duration, with this run's ramps, vibration and field effects.
    pub fn trip_out(&self, speed_m_per_min: f64) -> Result<Trajectory, ParamError> {
        let [lo, hi] = TRIP_SPEED_RANGE_M_PER_MIN;
        check_range("trip_speed_m_per_min", speed_m_per_min, lo, hi, "m/min")?;
        if self.trip.is_some() {
            return Err(ParamError::new(
                "trip",
                f64::NAN,
                "a trip out of an in-run (this trajectory is an out-run already)",
            ));
        }
        let p = &self.params;
        let speed = crate::units::m_per_min_to_m_s(speed_m_per_min);
        let profile = SpeedProfile {
            speed,
            pipe_length: p.pipe_length_m,
            stop: p.stop_duration_s,
            ramp: p.ramp_duration_s,
        };
        if p.ramp_duration_s >= profile.move_duration() {
            return Err(ParamError::new(
                "trip_speed_m_per_min",
                speed_m_per_min,
                format!(
                    "a speed that pulls a stand ({} m) in more than the ramp duration ({} s)",
                    p.pipe_length_m, p.ramp_duration_s
                ),
            ));
        }
        // TD and the in-run's latitude and longitude there: its last epoch's truth.
        let mut last = self.initial();
        for e in self.epochs() {
            last = e.truth;
        }
        let td = last.md;
        // The first pull ends at the deepest whole stand at least FIRST_PULL_MIN_S of pulling
        // above TD: the tool is at full speed at t = 0, and the first break-out has the pull
        // before it that the speed-change fits need (a joint closer to TD stays made up).
        let min_pull = speed * FIRST_PULL_MIN_S.max(p.ramp_duration_s);
        let first_stand = ((td - min_pull) / p.pipe_length_m).floor();
        if first_stand < 0.0 {
            return Err(ParamError::new(
                "duration_s",
                p.duration_s,
                format!(
                    "a run that drills more than the shortest first pull ({min_pull:.3} m) for a trip out \
                     (it drills {td:.3} m)"
                ),
            ));
        }
        let stops = first_stand as usize + 1;
        let first_pull = td - first_stand * p.pipe_length_m;
        let shift_s = (p.pipe_length_m - first_pull) / speed;
        let end_s = profile.stop_window(stops).1 - shift_s;
        let mut out = *self;
        out.trip = Some(TripOut {
            profile,
            shift_s,
            top_md: stops as f64 * p.pipe_length_m,
            stops,
            td,
            latitude: last.position.latitude,
            longitude: last.position.longitude,
            end_s,
        });
        // Pulled without rotation or indexing: the toolface stays at TD's.
        out.tool0 = self.toolface(self.samples as f64 * self.dt).0;
        out.tool_rate = 0.0;
        out.tool_index = 0.0;
        out.samples = (end_s / self.dt + 1e-9).floor() as usize;
        Ok(out)
    }

    /// Which way this run travels.
    pub fn trip(&self) -> Trip {
        if self.trip.is_some() {
            Trip::Out
        } else {
            Trip::In
        }
    }

    /// Measured depth from the tie-in and its rates at `t` (the speed negative on the out-run).
    pub fn depth_at(&self, t: f64) -> DepthState {
        match &self.trip {
            None => self.profile.at(t),
            Some(o) => {
                let tp = t + o.shift_s;
                if tp < 0.0 {
                    // A first pull longer than a stand: full speed before the profile's start.
                    return DepthState {
                        md: o.top_md - o.profile.speed * tp,
                        speed: -o.profile.speed,
                        accel: 0.0,
                        jerk: 0.0,
                    };
                }
                let s = o.profile.at(tp);
                DepthState {
                    md: o.top_md - s.md,
                    speed: -s.speed,
                    accel: -s.accel,
                    jerk: -s.jerk,
                }
            }
        }
    }

    /// The hole's depth at `t`: the bit's while drilling, TD while tripping out.
    pub fn hole_depth_at(&self, t: f64) -> f64 {
        match &self.trip {
            None => self.depth_at(t).md,
            Some(o) => o.td,
        }
    }

    /// Start and end of the zero-speed part of stop `k` (k = 1, 2, …) of this run.
    pub fn stop_window(&self, k: usize) -> (f64, f64) {
        match &self.trip {
            None => self.profile.stop_window(k),
            Some(o) => {
                let (a, b) = o.profile.stop_window(k);
                (a - o.shift_s, b - o.shift_s)
            }
        }
    }

    /// The middle of the move that ends at stop `k` (k = 1: the run's first move).
    pub fn mid_stand(&self, k: usize) -> f64 {
        match &self.trip {
            None => (k - 1) as f64 * self.profile.cycle() + 0.5 * self.profile.move_duration(),
            Some(o) if k == 1 => 0.5 * (o.profile.move_duration() - o.shift_s),
            Some(o) => {
                (k - 1) as f64 * o.profile.cycle() + 0.5 * o.profile.move_duration() - o.shift_s
            }
        }
    }

    /// The run's length (s): the well's duration in, the last break-out's end out.
    pub fn run_duration_s(&self) -> f64 {
        match &self.trip {
            None => self.params.duration_s,
            Some(o) => o.end_s,
        }
    }

    /// Speed along the hole while moving (m/s), signed as [`Trip::sign`].
    pub(super) fn cruise_speed(&self) -> f64 {
        match &self.trip {
            None => self.profile.speed,
            Some(o) => -o.profile.speed,
        }
    }

    pub(super) fn is_moving(&self, depth: &DepthState) -> bool {
        match &self.trip {
            None => depth.speed > 0.0,
            Some(_) => depth.speed < 0.0,
        }
    }

    /// Latitude and longitude where the run starts (rad).
    pub(super) fn start_latitude_longitude(&self) -> (f64, f64) {
        match &self.trip {
            None => (self.start.latitude, self.start.longitude),
            Some(o) => (o.latitude, o.longitude),
        }
    }

    /// The out-run's break-outs (`None` for an in-run).
    pub(super) fn trip_connections(&self) -> Option<Vec<Connection>> {
        let o = self.trip.as_ref()?;
        let end = self.samples as f64 * self.dt;
        Some(
            (1..=o.stops)
                .map(|k| (k, self.stop_window(k).0))
                .take_while(|(_, t)| *t <= end)
                .map(|(k, time)| Connection {
                    time,
                    md: (o.stops - k) as f64 * o.profile.pipe_length,
                })
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::TrajectoryParams;
    use super::*;
    use crate::nav::angles::angle_difference;
    use crate::simulation::free_inertial;

    fn short() -> TrajectoryParams {
        TrajectoryParams {
            duration_s: 1500.0,
            ..Default::default()
        }
    }

    #[test]
    fn the_out_run_breaks_out_at_the_in_runs_connections_and_ends_at_the_tie_in() {
        let well = Trajectory::new(short()).unwrap();
        let out = well.trip_out(TRIP_SPEED_DEFAULT_M_PER_MIN).unwrap();
        assert_eq!(out.trip(), Trip::Out);
        // 42 m drilled: the joint at 40 m is 12 s of pulling above TD, too close (it stays made
        // up); pulls to 30, 20, 10 and 0 m.
        let mds: Vec<f64> = out.connections().iter().map(|c| c.md).collect();
        assert_eq!(mds, vec![30.0, 20.0, 10.0, 0.0]);
        let start = out.initial();
        assert!((start.md - 42.0).abs() < 1e-9, "{}", start.md);
        assert!((out.depth_at(0.0).speed + 10.0 / 60.0).abs() < 1e-15);
        let mut last = start;
        let mut flagged = Vec::new();
        for e in out.epochs() {
            assert!(e.truth.md <= last.md + 1e-12, "MD goes up the hole only");
            if e.truth.connection {
                assert!(!e.truth.moving);
                flagged.push(e.truth.md);
            }
            last = e.truth;
        }
        assert_eq!(flagged.len(), 4);
        for (a, b) in flagged.iter().zip(&mds) {
            assert!((a - b).abs() < 1e-9, "{a} {b}");
        }
        assert!(last.md.abs() < 1e-9 && !last.moving);
    }

    #[test]
    fn error_free_out_run_samples_reproduce_its_truth() {
        let well = Trajectory::new(TrajectoryParams {
            turn_rate_deg_per_30m: 6.0,
            toolface_rate_deg_per_s: 3.0,
            ..short()
        })
        .unwrap();
        let out = well.trip_out(15.0).unwrap();
        let w = free_inertial(&out, None).maxima.whole_run;
        println!("error-free out-run free-inertial maxima: {w:#?}");
        // Measured 0.9 µm horizontal, 1.8 µm vertical over the 816 s out-run.
        assert!(w.horizontal_m < 2e-5 && w.vertical_m < 2e-5, "{w:?}");
        assert!(w.inclination_deg < 1e-5 && w.azimuth_deg < 1e-5 && w.toolface_deg < 1e-5);
        assert!(w.velocity_m_s < 1e-7, "{w:?}");
    }

    #[test]
    fn the_out_runs_stations_are_the_in_runs_truth() {
        let well = Trajectory::new(TrajectoryParams {
            turn_rate_deg_per_30m: -4.0,
            ..short()
        })
        .unwrap();
        let at_connections = |tr: &Trajectory| {
            tr.epochs()
                .filter(|e| e.truth.connection)
                .map(|e| e.truth)
                .collect::<Vec<_>>()
        };
        let inn = at_connections(&well);
        let out = at_connections(&well.trip_out(10.0).unwrap());
        let mut compared = 0;
        for o in &out {
            let Some(i) = inn.iter().find(|i| (i.md - o.md).abs() < 1e-9) else {
                continue;
            };
            let d = o.position.enu_offset_from(&i.position).norm();
            println!(
                "MD {}: out-run station {d:.3e} m from the in-run truth",
                o.md
            );
            assert!(d < 1e-6, "MD {}: {d} m", o.md);
            assert!((o.angles.inclination - i.angles.inclination).abs() < 1e-12);
            assert!(angle_difference(o.angles.azimuth, i.angles.azimuth).abs() < 1e-12);
            compared += 1;
        }
        assert_eq!(compared, 3);
        // The last break-out is at the tie-in.
        let top = out.last().unwrap();
        assert!(
            top.position
                .enu_offset_from(&well.initial().position)
                .norm()
                < 1e-6
        );
    }

    #[test]
    fn a_bad_trip_speed_is_refused_by_name() {
        let well = Trajectory::new(short()).unwrap();
        let e = well.trip_out(100.0).unwrap_err();
        assert_eq!(e.name, "trip_speed_m_per_min", "{e}");
        let e = well.trip_out(10.0).unwrap().trip_out(10.0).unwrap_err();
        assert_eq!(e.name, "trip");
    }
}
