//! A recorded run processed: the tool's memory log (FPGA frames, tool clock) and the rig's
//! depth log (rig clock) in, the station listing out. Two passes over the frames: the first finds
//! the speed changes the IMU saw (for the clock alignment, [`clock`]); the second feeds the engine
//! the decoded samples with the stops, connections and drilling speed the depth log gives, mapped
//! to tool time.

pub mod clock;
pub mod depth;
mod frames;
pub mod inout;

use crate::engine::{DrillingInput, Engine, FilterTuning, Method};
use crate::frame::{FrameScales, TimingCounts, TimingLimits};
use crate::listing::StationEstimate;
use crate::nav::angles::{hole_direction_enu, SurveyAngles};
use crate::nav::earth::Position;
use crate::nav::NavState;
use crate::scenario::Trip;
use clock::{Blocks, Change, ClockFit, ImuTransition, RigTransition};
use depth::{DepthQc, DepthRow, DepthStop};
use frames::{decode, FrameTimes};
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

/// The body axis along the hole, down-hole positive (the survey-angle convention of
/// [`crate::nav::angles`]: at rest `f_y = −g cos I`).
const HOLE_AXIS: usize = 1;

/// Where the survey starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TieIn {
    pub position: Position,
    /// A reference survey's angles at the tie-in (ignored with `gyrocompass`).
    pub angles: SurveyAngles,
    pub md_m: f64,
    /// Start at the first stop instead, with the angles from levelling and gyrocompassing there
    /// (`nav::alignment`), their σ entering `P₀`; the position is then that of the first stop.
    pub gyrocompass: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    pub method: Method,
    pub smooth: bool,
    pub tuning: FilterTuning,
    pub tie_in: TieIn,
    /// Per-stand pipe lengths: connection MDs from the tally instead of the depth log's depth.
    pub tally: Option<Vec<f64>>,
    /// The rig-minus-tool offset the clocks were nominally set to (breaks the tie between offsets
    /// a stand cycle apart).
    pub clock_guess_s: f64,
    /// Another survey's stations (an in-run's definitive listing): tie in at the first stop to
    /// the one at its MD instead of at tool time 0 ([`TieInStation`]).
    pub tie_in_stations: Option<Vec<TieInStation>>,
}

/// A station of another survey to tie in to: the out-run starts at its first break-out from the
/// in-run's station there (position, inclination and azimuth; the toolface by levelling at the
/// stop, or all angles by gyrocompassing there with [`TieIn::gyrocompass`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TieInStation {
    pub md_m: f64,
    #[serde(skip)]
    pub position: Position,
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
    /// The largest 1σ axis of the station's position covariance (m): the tie-in's position σ.
    pub position_sigma_m: f64,
}

/// MDs of a stop and another survey's station agree to this for a tie-in (m).
pub const TIE_IN_MD_MATCH_M: f64 = 0.5;

/// A rest interval of the tool (tool time) and the connection taken in it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stop {
    pub from_s: f64,
    pub to_s: f64,
    /// The depth-log stop it matched (`None`: the depth log shows no stop there).
    pub depth_stop: Option<usize>,
    pub connection_md_m: Option<f64>,
}

/// What the checks found; nothing is left out without a line here.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Qc {
    pub frames: TimingCounts,
    /// Tool times of rejected frames (the first 1000) and of repaired gaps.
    pub rejected_frame_times_s: Vec<f64>,
    pub repaired_gap_times_s: Vec<f64>,
    /// Frames whose status flagged the accelerometer (the last good reading held over each).
    pub accel_flagged_frames: u64,
    pub depth: DepthQc,
    /// Depth-log times converted to tool time, for the timeline.
    pub spike_tool_times_s: Vec<f64>,
    pub rollback_tool_times_s: Vec<f64>,
    pub imu_speed_changes: usize,
    /// Stops the IMU saw without a depth-log stop (a connection missing from the log): rest
    /// is used, no connection is taken.
    pub missing_connections_tool_s: Vec<f64>,
    /// Depth-log stops the IMU did not see (rig time): reported, not used.
    pub unmatched_depth_stops_rig_s: Vec<f64>,
    /// Samples before the tie-in that were not processed (gyrocompassing starts at a stop;
    /// samples before the tool's first stop when the depth log starts mid-stand are processed).
    pub samples_before_tie_in: u64,
    pub samples_processed: u64,
    pub engine_samples_rejected: u64,
    pub connections: usize,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Processed {
    /// The tie-in first, then one per connection.
    pub stations: Vec<StationEstimate>,
    pub clock: ClockFit,
    pub qc: Qc,
    pub stops: Vec<Stop>,
    /// Gyrocompassing at the first stop: the angles found and their 1σ (tilt, heading; rad).
    pub alignment: Option<(SurveyAngles, [f64; 2])>,
    /// Which way the tool travelled (from the depth log); the stations are in the run's order.
    pub trip: Trip,
    /// The other survey's station tied in to, and the toolface levelled there (rad).
    pub tie_in_station: Option<(TieInStation, f64)>,
}

/// The rig's speed changes: each stop's stop and start instants, where the lines give them.
fn rig_transitions(stops: &[DepthStop]) -> Vec<RigTransition> {
    let mut out = Vec::new();
    for (k, s) in stops.iter().enumerate() {
        if let Some(t) = s.stopped_s {
            out.push(RigTransition {
                rig_s: t,
                change: Change::Stop,
                stop: k,
            });
        }
        if let Some(t) = s.started_s {
            out.push(RigTransition {
                rig_s: t,
                change: Change::Start,
                stop: k,
            });
        }
    }
    out
}

/// The tool's rest intervals: each stop pulse with the start pulse after it.
fn imu_stops(tr: &[ImuTransition], end_s: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for (k, t) in tr.iter().enumerate() {
        if t.change != Change::Stop {
            continue;
        }
        let from = t.tool_s + t.half_width_s;
        let to = match tr.get(k + 1) {
            Some(n) if n.change == Change::Start => n.tool_s - n.half_width_s,
            Some(_) => continue,
            None => end_s,
        };
        if to > from {
            out.push((from, to));
        }
    }
    out
}

/// Processes a run. Errors name the file, line and field (depth log) or the reason the clocks
/// cannot be aligned.
pub fn process(
    frames: &Path,
    depth_rows: &[DepthRow],
    opts: &Options,
) -> Result<Processed, String> {
    let mut qc = Qc::default();
    // Pass 1: block means for the speed changes.
    let mut blocks = Blocks::default();
    let mut end_s = 0.0;
    let mut n_samples = 0u64;
    decode(
        frames,
        |s| {
            blocks.push(s.time, s.dt, &s.accel);
            end_s = s.time;
            n_samples += 1;
        },
        None,
    )?;
    if n_samples < 1000 {
        return Err(format!(
            "{}: {n_samples} usable frames (at least 1000, 10 s, needed)",
            frames.display()
        ));
    }
    let floor = 4.0 * FrameScales::prototype().accel_lsb_m_s2;
    let trip = depth::trip(depth_rows);
    let sign = trip.sign();
    let (dqc, dstops) = depth::analyse(depth_rows, trip);
    qc.depth = dqc;
    // The depth log's typical drilling speed sets the size of pulse a speed change makes.
    let mut speeds: Vec<f64> = dstops
        .iter()
        .flat_map(|d| [d.speed_in, d.speed_out])
        .flatten()
        .filter(|v| v.is_finite())
        .collect();
    speeds.sort_by(f64::total_cmp);
    let speed = speeds.get(speeds.len() / 2).copied();
    let imu = clock::transitions(&blocks, HOLE_AXIS, trip, floor, speed);
    drop(blocks);
    qc.imu_speed_changes = imu.len();
    let clock = clock::fit(&rig_transitions(&dstops), &imu, opts.clock_guess_s)?;
    qc.spike_tool_times_s = qc.depth.spikes.iter().map(|t| clock.to_tool(*t)).collect();
    qc.rollback_tool_times_s = qc
        .depth
        .rollbacks
        .iter()
        .map(|t| clock.to_tool(*t))
        .collect();
    let first_depth = depth_rows[0].bit_depth_m;
    qc.depth.starts_mid_stand = match trip {
        Trip::In => first_depth > opts.tie_in.md_m + 0.05,
        // Out of the hole the log's first bit depth is short of the hole's (TD) by what the
        // pull covers before the first row (up to two row periods at the trip's speed).
        Trip::Out => {
            let slack = 2.0 * qc.depth.row_period_s * speed.map_or(0.0, f64::abs);
            depth_rows[0].hole_depth_m - first_depth > 0.05 + slack
        }
    };

    // Rest intervals from the IMU, each matched to the depth-log stop it contains.
    let scale = 1.0 + clock.drift_ppm * 1e-6;
    let mut stops: Vec<Stop> = imu_stops(&imu, end_s)
        .into_iter()
        .map(|(from_s, to_s)| Stop {
            from_s,
            to_s,
            depth_stop: None,
            connection_md_m: None,
        })
        .collect();
    let mut used = vec![false; dstops.len()];
    for s in &mut stops {
        let hit = dstops.iter().enumerate().find(|(_, d)| {
            let mid = clock.to_tool(0.5 * (d.first_still_s + d.last_still_s));
            mid > s.from_s && mid < s.to_s
        });
        match hit {
            Some((k, d)) => {
                s.depth_stop = Some(k);
                s.connection_md_m = Some(d.bit_depth_m);
                used[k] = true;
            }
            None => qc.missing_connections_tool_s.push(s.from_s),
        }
    }
    for (k, d) in dstops.iter().enumerate() {
        if !used[k] {
            qc.unmatched_depth_stops_rig_s.push(d.first_still_s);
        }
    }
    if let Some(tally) = &opts.tally {
        let mut md = opts.tie_in.md_m;
        let mut stand = tally.iter();
        for s in stops.iter_mut().filter(|s| s.depth_stop.is_some()) {
            md += sign
                * stand.next().ok_or_else(|| {
                    "the tally lists fewer stands than the run has connections".to_string()
                })?;
            s.connection_md_m = Some(md);
        }
    }
    // Drilling speed per tool second: the next stop's line in, else the last line out.
    let speeds: Vec<(f64, f64)> = stops
        .iter()
        .filter_map(|s| {
            let d = &dstops[s.depth_stop?];
            d.speed_in.or(d.speed_out).map(|v| (s.from_s, v * scale))
        })
        .collect();
    let rop_at = |t: f64| {
        speeds
            .iter()
            .find(|(from, _)| *from >= t)
            .or(speeds.last())
            .map(|s| s.1)
    };

    // Pass 2: the engine.
    let tie = &opts.tie_in;
    let mut tuning = opts.tuning;
    if trip == Trip::Out {
        tuning.axial_speed_sigma_m_s =
            trip_axial_sigma(&stops, speed, tuning.axial_speed_sigma_m_s);
    }
    let mut alignment = None;
    let first_stop = stops.first().copied();
    let (mut start_s, mut tie_md) = (f64::NEG_INFINITY, tie.md_m);
    let mut tie_position = tie.position;
    let mut tie_in_station = None;
    if tie.gyrocompass || opts.tie_in_stations.is_some() {
        let s = first_stop.ok_or("tying in at the first stop: the tool never stopped")?;
        start_s = s.to_s;
        tie_md = s.connection_md_m.unwrap_or(tie.md_m);
    }
    if let Some(list) = &opts.tie_in_stations {
        let md = tie_md;
        let st = list
            .iter()
            .filter(|r| (r.md_m - md).abs() <= TIE_IN_MD_MATCH_M)
            .min_by(|a, b| (a.md_m - md).abs().total_cmp(&(b.md_m - md).abs()))
            .ok_or_else(|| {
                format!(
                    "tie-in: the other survey has no station within {TIE_IN_MD_MATCH_M} m of \
                     the first stop's MD {md:.3} m"
                )
            })?;
        tie_position = st.position;
        tuning.initial.position_m = tuning.initial.position_m.max(st.position_sigma_m);
        tie_in_station = Some(*st);
    }
    let mut tie_in_toolface = 0.0;
    // Sums over the first stop for the gyrocompass.
    let (mut sum_f, mut sum_w, mut sq_w, mut sq_f, mut n_rest) = (
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        Vector3::zeros(),
        0usize,
    );
    let mut engine: Option<Engine> = None;
    let mut next_stop = 0usize;
    let mut real_time = Vec::new();
    let mut epochs: Vec<(Option<f64>, SurveyAngles)> = Vec::new();
    let rate_hz = 1e6 / TimingLimits::default().nominal_period_us as f64;
    let mut setup_error = None;
    let mut frame_times = FrameTimes::default();
    let counts = decode(
        frames,
        |s| {
            if engine.is_none() {
                if s.time <= start_s {
                    qc.samples_before_tie_in += 1;
                    if first_stop.is_some_and(|f| s.time > f.from_s) {
                        sum_f += s.accel;
                        sum_w += s.gyro;
                        sq_f += s.accel.component_mul(&s.accel);
                        sq_w += s.gyro.component_mul(&s.gyro);
                        n_rest += 1;
                    }
                    return;
                }
                let (angles, velocity) =
                    if let (Some(st), false) = (tie_in_station, tie.gyrocompass) {
                        // The reference's inclination and azimuth; the toolface from levelling.
                        let f = sum_f / n_rest.max(1) as f64;
                        let (_, toolface) = crate::nav::alignment::level(&f);
                        tie_in_toolface = toolface;
                        let a = SurveyAngles::new(
                            st.inclination_deg.to_radians(),
                            st.azimuth_deg.to_radians(),
                            toolface,
                        );
                        (a, Vector3::zeros())
                    } else if tie.gyrocompass {
                        let n = n_rest.max(1) as f64;
                        let (f, w) = (sum_f / n, sum_w / n);
                        let var = |sq: Vector3<f64>, m: Vector3<f64>| {
                            (sq / n - m.component_mul(&m)).map(|x| x.max(0.0) / n)
                        };
                        let sig_w = var(sq_w, w)
                            .map(|v| (v + tuning.initial.gyro_bias_rad_s.powi(2)).sqrt());
                        let sig_f = var(sq_f, f)
                            .map(|v| (v + tuning.initial.accel_bias_m_s2.powi(2)).sqrt());
                        let a = crate::nav::alignment::static_survey(&f, &w);
                        let sig = alignment_sigma(&f, &w, &sig_f, &sig_w);
                        tuning.initial.tilt_rad = sig[0];
                        tuning.initial.heading_rad = sig[1];
                        alignment = Some((a, sig));
                        (a, Vector3::zeros())
                    } else {
                        let v = if stops.iter().any(|r| s.time > r.from_s && s.time <= r.to_s) {
                            Vector3::zeros()
                        } else {
                            hole_direction_enu(tie.angles.inclination, tie.angles.azimuth)
                                * rop_at(s.time).unwrap_or(0.0)
                        };
                        (tie.angles, v)
                    };
                let initial = NavState {
                    time: s.time - s.dt,
                    position: tie_position,
                    velocity,
                    attitude: angles.q_bn(),
                };
                match Engine::new(initial, tie_md, opts.method, tuning, rate_hz) {
                    Ok(mut e) => {
                        e.set_tripping_out(trip == Trip::Out);
                        if opts.smooth {
                            e.record_history();
                            epochs.push((
                                None,
                                SurveyAngles::from_q_bn(&e.solution().nav.attitude, 0.0),
                            ));
                        }
                        real_time.push(StationEstimate {
                            md: tie_md,
                            position: tie_position,
                            angles,
                            position_covariance: tuning
                                .initial_covariance(&tie_position)
                                .fixed_view::<3, 3>(0, 0)
                                .into_owned(),
                        });
                        engine = Some(e);
                    }
                    Err(e) => {
                        setup_error = Some(e.to_string());
                        return;
                    }
                }
            }
            let Some(e) = engine.as_mut() else { return };
            while next_stop < stops.len() && stops[next_stop].to_s < s.time {
                next_stop += 1;
            }
            let rest = stops
                .get(next_stop)
                .copied()
                .filter(|r| s.time >= r.from_s && s.time < r.to_s);
            let mut connection_md = None;
            if let Some(r) = rest {
                if r.connection_md_m.is_some() && r.from_s > start_s {
                    // The first sample at rest in the stop.
                    connection_md = r.connection_md_m;
                    stops[next_stop].connection_md_m = None;
                }
            }
            let input = DrillingInput {
                drilling: rest.is_none(),
                connection_md,
                rop_m_s: rop_at(s.time),
            };
            let sol = e.step(s, &input);
            qc.samples_processed += 1;
            if opts.smooth {
                if e.history_len() > epochs.len() {
                    epochs.push((connection_md, sol.angles));
                } else if connection_md.is_some() {
                    if let Some(last) = epochs.last_mut() {
                        *last = (connection_md, sol.angles);
                    }
                }
            }
            if let Some(md) = connection_md {
                qc.connections += 1;
                real_time.push(StationEstimate {
                    md,
                    position: sol.nav.position,
                    angles: sol.angles,
                    position_covariance: e.covariance().fixed_view::<3, 3>(0, 0).into_owned(),
                });
            }
        },
        Some(&mut frame_times),
    )?;
    qc.rejected_frame_times_s = frame_times.rejected;
    qc.repaired_gap_times_s = frame_times.repaired;
    if let Some(e) = setup_error {
        return Err(format!("tie-in: {e}"));
    }
    qc.frames = counts.0;
    qc.accel_flagged_frames = counts.1;
    let mut engine = engine.ok_or("no sample after the tie-in")?;
    qc.engine_samples_rejected = engine.counts().samples_rejected;

    let stations = if opts.smooth {
        let history = engine.take_history().ok_or("the engine kept no history")?;
        let mut out = Vec::new();
        crate::smoother::smooth_each(&history, |k, s| {
            if let Some((Some(md), filter_angles)) = epochs.get(k) {
                out.push(StationEstimate {
                    md: *md,
                    position: s.nav.position,
                    angles: SurveyAngles::from_q_bn(&s.nav.attitude, filter_angles.azimuth),
                    position_covariance: s.p.fixed_view::<3, 3>(0, 0).into_owned(),
                });
            }
        })
        .map_err(|e| format!("smoother: {e}"))?;
        out.push(real_time[0]);
        out.reverse();
        out
    } else {
        real_time
    };
    // Restore the stops' connection depths for the report (the pass consumed them).
    for s in &mut stops {
        if let Some(k) = s.depth_stop {
            s.connection_md_m = Some(dstops[k].bit_depth_m);
        }
    }
    Ok(Processed {
        stations,
        clock,
        qc,
        stops,
        alignment,
        trip,
        tie_in_station: tie_in_station.map(|s| (s, tie_in_toolface)),
    })
}

/// Share of a pull's mean speed that misses the speed on a trip out (no automatic driller holds
/// it): the two ramps and the rest intervals' margins, about 4 s of a 60 s pull.
const TRIP_SPEED_MISFIT: f64 = 0.05;

/// M4's axial-speed σ for a trip out: the tuning's rule (a persistent misfit of the stand's mean
/// speed as white noise at the reference rate, `σ_b·√(T·r)`, [`FilterTuning`]) with the trip's
/// speed, pull time `T` (the median time between rest intervals) and [`TRIP_SPEED_MISFIT`];
/// never below the drilling tuning's.
fn trip_axial_sigma(stops: &[Stop], speed_m_s: Option<f64>, drilling: f64) -> f64 {
    let mut pulls: Vec<f64> = stops.windows(2).map(|w| w[1].from_s - w[0].to_s).collect();
    pulls.sort_by(f64::total_cmp);
    match (pulls.get(pulls.len() / 2), speed_m_s) {
        (Some(t), Some(v)) => {
            let r = crate::engine::AIDING_REFERENCE_RATE_HZ;
            (TRIP_SPEED_MISFIT * v.abs() * (t * r).sqrt()).max(drilling)
        }
        _ => drilling,
    }
}

/// 1σ of the tilt and the heading from levelling and gyrocompassing, by propagating each axis'
/// σ of the mean specific force and rate through [`crate::nav::alignment::static_survey`]
/// (central differences).
fn alignment_sigma(
    f: &Vector3<f64>,
    w: &Vector3<f64>,
    sf: &Vector3<f64>,
    sw: &Vector3<f64>,
) -> [f64; 2] {
    let (mut tilt, mut head) = (0.0, 0.0);
    for k in 0..3 {
        for (which, s) in [(0, sf[k]), (1, sw[k])] {
            let h = s.max(1e-12);
            let dp = Matrix3::identity().column(k).into_owned() * h;
            let (fp, wp, fm, wm) = if which == 0 {
                (f + dp, *w, f - dp, *w)
            } else {
                (*f, w + dp, *f, w - dp)
            };
            let p = crate::nav::alignment::static_survey(&fp, &wp);
            let m = crate::nav::alignment::static_survey(&fm, &wm);
            let di = 0.5 * (p.inclination - m.inclination);
            let da = 0.5 * crate::nav::angles::angle_difference(p.azimuth, m.azimuth);
            tilt += di * di;
            head += da * da;
        }
    }
    [tilt.sqrt(), head.sqrt()]
}
