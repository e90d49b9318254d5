//! Clock alignment: the instants the tool's IMU saw the string stop and start, against the
//! instants the depth log shows, give the rig clock as `t_rig = offset + (1 + drift)·t_tool` by
//! least squares.
//!
//! The IMU side works on the along-hole specific force only: the tool's lateral vibration while
//! drilling (5 mm/s RMS in the shipped tuning) does not enter it, and its axial vibration at rest
//! (1 mm/s) is a velocity that stays bounded, so it shrinks under integration. Two steps:
//!
//! 1. detection: the 0.1 s block means averaged over [`SMOOTH`] blocks (1.1 s) against the mean
//!    of the blocks 3–15 s either side (gravity's along-hole component, its drilling trend
//!    cancelling); a speed change `ΔV` is a pulse of area `ΔV`, a vibration of velocity `σ_v` moves
//!    the 1.1 s mean by `~σ_v/1.1 s` only. Blocks above the threshold are grouped;
//! 2. timing: the along-hole specific force minus its window mean integrated twice to a distance
//!    along the hole over up to 12 s either side, the ramp left out; the rest side fitted by a
//!    quadratic (a residual gravity or bias), the drilling side by the same quadratic plus a line
//!    and a cubic term (the speed `V` and gravity turning with the build). The ramp's centre is
//!    where the drilling side's line meets the rest side: a speed change symmetric about its
//!    centre travels the same distance as a step there, so outside the ramp the step model is
//!    exact and the fit needs neither the ramp's length nor its shape. The depth side
//!    ([`super::depth`]) finds the same centre from the drilling line and the stop's depth.

use crate::scenario::Trip;
use nalgebra::{DMatrix, DVector, Vector3};

/// Samples per block of the statistic (0.1 s at 100 Hz).
pub const BLOCK: usize = 10;
/// Blocks in the detection's moving average (1.1 s, about a speed ramp's half-length).
const SMOOTH: usize = 11;
/// Blocks between a block and the near end of its baseline windows, and the windows' far end.
const BASE_NEAR: usize = 30;
const BASE_FAR: usize = 150;
/// Most of the distance fit on the drilling and the rest side of a speed change (s). The rest
/// side is the longer: its vibration averages out over it, while the drilling side's gravity
/// trend and integrated sensor noise grow.
const FIT_DRILLING_S: f64 = 6.0;
const FIT_REST_S: f64 = 12.0;
/// Left out beyond the flagged blocks, which already span the ramp (s); a wider gap only made
/// the extrapolation noisier (1 s: 10 ms RMS residual against 6.5 ms, seed 1).
const FIT_MARGIN_S: f64 = 0.0;

/// What a speed change did to the string.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Change {
    Stop,
    Start,
}

/// A speed change the IMU saw (tool time).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ImuTransition {
    pub tool_s: f64,
    pub half_width_s: f64,
    pub change: Change,
    /// Peak deviation of the smoothed along-hole specific force from its baseline (m/s²).
    pub peak_m_s2: f64,
    /// The distance fit timed it (`false`: the pulse's centroid, the fit being impossible).
    pub fitted: bool,
}

/// Block means of the specific force, pushed sample by sample.
#[derive(Debug, Clone, Default)]
pub struct Blocks {
    /// Middle of each block's sample intervals, and the block's end (its last sample's stamp).
    pub time: Vec<f64>,
    pub end: Vec<f64>,
    /// Summed sample intervals of each block (s).
    pub duration: Vec<f64>,
    pub accel: Vec<Vector3<f64>>,
    sum_t: f64,
    sum_dt: f64,
    sum_a: Vector3<f64>,
    n: usize,
}

impl Blocks {
    /// A sample stamped at the end of its interval `dt`: its mean stands for the interval's middle.
    pub fn push(&mut self, time: f64, dt: f64, accel: &Vector3<f64>) {
        self.sum_t += time - 0.5 * dt;
        self.sum_dt += dt;
        self.sum_a += accel;
        self.n += 1;
        if self.n == BLOCK {
            self.time.push(self.sum_t / BLOCK as f64);
            self.end.push(time);
            self.duration.push(self.sum_dt);
            self.accel.push(self.sum_a / BLOCK as f64);
            (self.sum_t, self.sum_dt, self.sum_a, self.n) = (0.0, 0.0, Vector3::zeros(), 0);
        }
    }
}

/// The speed changes in the block means. `hole_axis` is the body axis along the hole (down-hole
/// positive), which with `trip` (a start accelerates down the hole in, up it out) tells a start
/// from a stop; `floor_m_s2` the smallest threshold (a few counts
/// of the accelerometer words, for noise-free logs); `speed_m_s` the drilling speed the depth
/// log shows, which sets the threshold at 0.3 of a full speed change's smoothed pulse.
pub fn transitions(
    b: &Blocks,
    hole_axis: usize,
    trip: Trip,
    floor_m_s2: f64,
    speed_m_s: Option<f64>,
) -> Vec<ImuTransition> {
    let sign = trip.sign();
    let m = b.accel.len();
    if m < 2 * BASE_FAR + 50 {
        return Vec::new();
    }
    let a: Vec<f64> = b.accel.iter().map(|v| v[hole_axis]).collect();
    let mut prefix = vec![0.0; m + 1];
    for (k, x) in a.iter().enumerate() {
        prefix[k + 1] = prefix[k] + x;
    }
    let mean = |from: usize, to: usize| (prefix[to] - prefix[from]) / (to - from) as f64;
    let h = SMOOTH / 2;
    let first = BASE_FAR;
    let dev: Vec<f64> = (first..m - BASE_FAR)
        .map(|j| {
            let base = 0.5
                * (mean(j - BASE_FAR, j - BASE_NEAR) + mean(j + BASE_NEAR + 1, j + BASE_FAR + 1));
            mean(j - h, j + h + 1) - base
        })
        .collect();
    let mut sorted: Vec<f64> = dev.iter().map(|x| x.abs()).collect();
    sorted.sort_by(f64::total_cmp);
    let block_s = b.time[1] - b.time[0];
    let window_s = SMOOTH as f64 * block_s;
    let expected = speed_m_s.map_or(0.0, |v| 0.3 * v.abs() / window_s);
    let threshold = (10.0 * sorted[sorted.len() / 2])
        .max(floor_m_s2)
        .max(expected);
    // Flagged blocks, merged across gaps up to 1 s.
    let mut groups: Vec<(usize, usize)> = Vec::new();
    for (k, d) in dev.iter().enumerate() {
        if d.abs() <= threshold {
            continue;
        }
        let j = k + first;
        match groups.last_mut() {
            Some(g) if j <= g.1 + 10 => g.1 = j,
            _ => groups.push((j, j)),
        }
    }
    let mut out = Vec::new();
    for (g, &(j0, j1)) in groups.iter().enumerate() {
        let span = j0.saturating_sub(h).max(first)..(j1 + h + 1).min(m - BASE_FAR);
        let p: Vec<(f64, f64)> = span.map(|j| (b.time[j], dev[j - first])).collect();
        let w: f64 = p.iter().map(|x| x.1).sum();
        if w == 0.0 {
            continue;
        }
        let change = if w * sign > 0.0 {
            Change::Start
        } else {
            Change::Stop
        };
        let tc0 = p.iter().map(|x| x.0 * x.1).sum::<f64>() / w;
        // The pulse's extent: the flagged blocks' span, each end widened by half the moving
        // average (its second moment is too noisy under vibration to give the ramp's length).
        let half_width_s = (tc0 - b.time[j0]).max(b.time[j1] - tc0) + 0.5 * window_s;
        let peak = p.iter().map(|x| x.1.abs()).fold(0.0, f64::max);
        // The fit's window stops short of the neighbouring pulses.
        let lo = g
            .checked_sub(1)
            .map_or(b.time[0], |k| b.time[groups[k].1] + FIT_MARGIN_S);
        let hi = groups
            .get(g + 1)
            .map_or(b.time[m - 1], |n| b.time[n.0] - FIT_MARGIN_S);
        let gap = (b.time[j0] - FIT_MARGIN_S, b.time[j1] + FIT_MARGIN_S);
        let fitted = distance_fit(b, &a, change, sign, tc0, gap, (lo, hi))
            .filter(|t| *t > gap.0 && *t < gap.1);
        out.push(ImuTransition {
            tool_s: fitted.unwrap_or(tc0),
            half_width_s,
            change,
            peak_m_s2: peak,
            fitted: fitted.is_some(),
        });
    }
    out
}

/// The instant of one speed change from the along-hole distance (see the module's notes):
/// `None` when either side has too few blocks or the fit shows no drilling speed.
fn distance_fit(
    b: &Blocks,
    a: &[f64],
    change: Change,
    sign: f64,
    tc0: f64,
    gap: (f64, f64),
    limits: (f64, f64),
) -> Option<f64> {
    let (before, after) = match change {
        Change::Stop => (FIT_DRILLING_S, FIT_REST_S),
        Change::Start => (FIT_REST_S, FIT_DRILLING_S),
    };
    let from_t = (tc0 - before).max(limits.0);
    let to_t = (tc0 + after).min(limits.1);
    let j_from = b.end.partition_point(|t| *t < from_t);
    let j_to = b.end.partition_point(|t| *t <= to_t);
    if j_to < j_from + 20 {
        return None;
    }
    let range = j_from..j_to;
    let mean = range.clone().map(|j| a[j]).sum::<f64>() / range.len() as f64;
    // Velocity and distance at each block's end, from the block's start.
    let (mut v, mut s) = (0.0, 0.0);
    let mut rows: Vec<(f64, f64)> = Vec::with_capacity(range.len());
    for j in range {
        let dv = (a[j] - mean) * b.duration[j];
        s += (v + 0.5 * dv) * b.duration[j];
        v += dv;
        let t = b.end[j];
        if t < gap.0 || t > gap.1 {
            rows.push((t, s));
        }
    }
    let drilling = |t: f64| match change {
        Change::Stop => t < tc0,
        Change::Start => t > tc0,
    };
    let n_drill = rows.iter().filter(|r| drilling(r.0)).count();
    if n_drill < 10 || rows.len() - n_drill < 10 {
        return None;
    }
    // Columns: 1, τ, τ² (both sides); τ, 1, τ³ (drilling side); τ in units of 10 s.
    const SCALE_S: f64 = 10.0;
    let mut x = DMatrix::<f64>::zeros(rows.len(), 6);
    let mut y = DVector::<f64>::zeros(rows.len());
    for (k, (t, d)) in rows.iter().enumerate() {
        let tau = (t - tc0) / SCALE_S;
        let on = if drilling(*t) { 1.0 } else { 0.0 };
        let row = [1.0, tau, tau * tau, on * tau, on, on * tau.powi(3)];
        for (c, value) in row.iter().enumerate() {
            x[(k, c)] = *value;
        }
        y[k] = *d;
    }
    let coef = x.svd(true, true).solve(&y, 1e-12).ok()?;
    let (slope, step) = (coef[3] / SCALE_S, coef[4]);
    // A drilling side moving slower than 1 mm/s (down the hole in, up it out) is no speed change.
    if slope * sign <= 1e-3 {
        return None;
    }
    Some(tc0 - step / slope)
}

/// A speed change the depth log shows (rig time).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigTransition {
    pub rig_s: f64,
    pub change: Change,
    /// The depth-log stop it belongs to.
    pub stop: usize,
}

/// The fitted clock relation and what it rests on.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClockFit {
    pub offset_s: f64,
    pub drift_ppm: f64,
    pub offset_sigma_s: f64,
    pub drift_sigma_ppm: f64,
    /// Speed changes matched (pairs) and the depth-log stops they cover.
    pub pairs: usize,
    pub stops_matched: usize,
    pub rms_residual_s: f64,
    /// Other offsets that matched as many speed changes (the stops' pattern repeats): the fit
    /// took the one nearest the clocks' nominal agreement.
    pub equally_good_offsets: usize,
    /// `(rig_s, tool_s)` of each pair.
    #[serde(skip)]
    pub matched: Vec<(RigTransition, ImuTransition)>,
}

impl ClockFit {
    pub fn to_tool(&self, rig_s: f64) -> f64 {
        (rig_s - self.offset_s) / (1.0 + self.drift_ppm * 1e-6)
    }
    pub fn to_rig(&self, tool_s: f64) -> f64 {
        self.offset_s + (1.0 + self.drift_ppm * 1e-6) * tool_s
    }
}

fn matches(
    rig: &[RigTransition],
    imu: &[ImuTransition],
    map: impl Fn(f64) -> f64,
    tolerance_s: f64,
) -> Vec<(RigTransition, ImuTransition)> {
    let mut out = Vec::new();
    for r in rig {
        let t = map(r.rig_s);
        let best = imu
            .iter()
            .filter(|i| i.change == r.change)
            .min_by(|a, b| (a.tool_s - t).abs().total_cmp(&(b.tool_s - t).abs()));
        if let Some(i) = best.filter(|i| (i.tool_s - t).abs() <= tolerance_s) {
            out.push((*r, *i));
        }
    }
    out
}

/// Matches the depth log's speed changes to the IMU's and fits the clock; refuses when fewer than
/// two stops match (offset and drift need two) or the pairs leave no residual to judge them by.
/// `guess_offset_s` breaks the tie between offsets a whole stand cycle apart.
pub fn fit(
    rig: &[RigTransition],
    imu: &[ImuTransition],
    guess_offset_s: f64,
) -> Result<ClockFit, String> {
    const COARSE_S: f64 = 3.0;
    const FINE_S: f64 = 0.5;
    let mut candidates: Vec<(usize, f64)> = Vec::new();
    for r in rig.iter().take(4) {
        for i in imu.iter().filter(|i| i.change == r.change) {
            let c = r.rig_s - i.tool_s;
            let n = matches(rig, imu, |x| x - c, COARSE_S).len();
            candidates.push((n, c));
        }
    }
    let best_n = candidates.iter().map(|c| c.0).max().unwrap_or(0);
    let mut best: Vec<f64> = candidates
        .iter()
        .filter(|c| c.0 == best_n)
        .map(|c| c.1)
        .collect();
    best.sort_by(|a, b| {
        (a - guess_offset_s)
            .abs()
            .total_cmp(&(b - guess_offset_s).abs())
    });
    let Some(&coarse) = best.first() else {
        return Err(format!(
            "clock alignment: no speed change of the depth log ({} found) matches one the tool's \
             IMU saw ({} found); the clocks cannot be aligned",
            rig.len(),
            imu.len()
        ));
    };
    let mut distinct: Vec<f64> = Vec::new();
    for c in &best {
        if distinct.iter().all(|d| (d - c).abs() > COARSE_S) {
            distinct.push(*c);
        }
    }
    let mut fit = ClockFit {
        offset_s: coarse,
        drift_ppm: 0.0,
        offset_sigma_s: 0.0,
        drift_sigma_ppm: 0.0,
        pairs: 0,
        stops_matched: 0,
        rms_residual_s: 0.0,
        equally_good_offsets: distinct.len() - 1,
        matched: Vec::new(),
    };
    for tolerance in [COARSE_S, FINE_S, FINE_S] {
        let pairs = matches(rig, imu, |x| fit.to_tool(x), tolerance);
        let mut stops: Vec<usize> = pairs.iter().map(|p| p.0.stop).collect();
        stops.dedup();
        if stops.len() < 2 || pairs.len() < 3 {
            return Err(format!(
                "clock alignment: only {} stop(s) of the depth log ({} speed changes) match a \
                 stop the tool's IMU saw (at least 2 stops and 3 speed changes needed to fit the \
                 offset and the drift)",
                stops.len(),
                pairs.len()
            ));
        }
        // rig − tool = a + d·(tool − tm): the offset at the pairs' mean time and the drift.
        let n = pairs.len() as f64;
        let tm = pairs.iter().map(|p| p.1.tool_s).sum::<f64>() / n;
        let y = |p: &(RigTransition, ImuTransition)| p.0.rig_s - p.1.tool_s;
        let ym = pairs.iter().map(y).sum::<f64>() / n;
        let stt: f64 = pairs.iter().map(|p| (p.1.tool_s - tm).powi(2)).sum();
        if stt <= 0.0 {
            return Err("clock alignment: the matched speed changes are all at one instant".into());
        }
        let d = pairs
            .iter()
            .map(|p| (p.1.tool_s - tm) * (y(p) - ym))
            .sum::<f64>()
            / stt;
        let rss: f64 = pairs
            .iter()
            .map(|p| (y(p) - ym - d * (p.1.tool_s - tm)).powi(2))
            .sum();
        let s2 = rss / (n - 2.0);
        fit.offset_s = ym - d * tm;
        fit.drift_ppm = d * 1e6;
        fit.drift_sigma_ppm = (s2 / stt).sqrt() * 1e6;
        fit.offset_sigma_s = (s2 / n + tm * tm * s2 / stt).sqrt();
        fit.rms_residual_s = (rss / n).sqrt();
        fit.pairs = pairs.len();
        fit.stops_matched = stops.len();
        fit.matched = pairs;
    }
    Ok(fit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_known_offset_and_drift_are_recovered_from_exact_instants() {
        let imu: Vec<ImuTransition> = (0..10)
            .flat_map(|k| {
                let t = 300.0 + 360.0 * k as f64;
                [(t, Change::Stop), (t + 60.0, Change::Start)]
            })
            .map(|(t, c)| ImuTransition {
                tool_s: t,
                half_width_s: 1.0,
                change: c,
                peak_m_s2: 0.02,
                fitted: true,
            })
            .collect();
        // Offset and drift with a 1 ms alternating misfit.
        let rig: Vec<RigTransition> = imu
            .iter()
            .enumerate()
            .map(|(k, i)| RigTransition {
                rig_s: 37.3 + (1.0 + 20e-6) * i.tool_s + if k % 2 == 0 { 1e-3 } else { -1e-3 },
                change: i.change,
                stop: k / 2,
            })
            .collect();
        let f = fit(&rig, &imu, 0.0).unwrap();
        assert!((f.offset_s - 37.3).abs() < 2e-3, "{f:?}");
        assert!((f.drift_ppm - 20.0).abs() < 1.0, "{f:?}");
        assert!(f.offset_sigma_s > 0.0 && f.offset_sigma_s < 2e-3, "{f:?}");
        assert_eq!((f.pairs, f.stops_matched), (20, 10));
        // One stop is not enough.
        let e = fit(&rig[..2], &imu, 0.0).unwrap_err();
        assert!(e.contains("at least 2 stops"), "{e}");
    }
}
