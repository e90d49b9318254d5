//! Clock alignment: the instants the tool's IMU saw the string stop and start, against the
//! instants the depth log shows, give the rig clock as `t_rig = offset + (1 + drift)·t_tool` by
//! least squares.
//!
//! The IMU side: 0.1 s means of the specific force; a block belongs to a speed change when it
//! is off both the line through the blocks 2.5 s and 5 s before it and that through those after (a change of speed is a pulse
//! of acceleration along the hole; a steady speed, like rest, is not). Each pulse's instant is its
//! centroid above a baseline drawn between the levels before and after it; its extent is `±√7`
//! of its second moment (exact for the generator's quintic speed ramp, whose acceleration is
//! `30x²(1−x)²`). The depth side ([`super::depth`]): the steady drilling line extrapolated to
//! the stop's depth. Both find the ramp's centre, so neither needs the ramp's length.

use nalgebra::Vector3;

/// Samples per block of the stationarity statistic (0.1 s at 100 Hz).
pub const BLOCK: usize = 10;
/// Blocks between a block and the two it is compared with.
const LAG: usize = 25;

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
    /// Peak deviation of the block means from the baseline (m/s²).
    pub peak_m_s2: f64,
}

/// Block means of the specific force, pushed sample by sample.
#[derive(Debug, Clone, Default)]
pub struct Blocks {
    pub time: Vec<f64>,
    pub accel: Vec<Vector3<f64>>,
    sum_t: f64,
    sum_a: Vector3<f64>,
    n: usize,
}

impl Blocks {
    /// A sample stamped at the end of its interval `dt`: its mean stands for the interval's middle.
    pub fn push(&mut self, time: f64, dt: f64, accel: &Vector3<f64>) {
        self.sum_t += time - 0.5 * dt;
        self.sum_a += accel;
        self.n += 1;
        if self.n == BLOCK {
            self.time.push(self.sum_t / BLOCK as f64);
            self.accel.push(self.sum_a / BLOCK as f64);
            (self.sum_t, self.sum_a, self.n) = (0.0, Vector3::zeros(), 0);
        }
    }
}

/// The speed changes in the block means. `hole_axis` is the body axis along the hole (down-hole
/// positive), which tells a start from a stop; `floor_m_s2` the smallest threshold (a count or
/// two of the accelerometer words, for noise-free logs).
pub fn transitions(b: &Blocks, hole_axis: usize, floor_m_s2: f64) -> Vec<ImuTransition> {
    let m = b.accel.len();
    if m < 4 * LAG + 50 {
        return Vec::new();
    }
    let a = &b.accel;
    // Each block against the line through the two blocks `LAG` and `2·LAG` before it, and the
    // two after it: a steady speed (its specific force turning slowly with the hole) fits both
    // lines, a speed change fits neither.
    let stat: Vec<f64> = (2 * LAG..m - 2 * LAG)
        .map(|j| {
            let left = a[j] - (2.0 * a[j - LAG] - a[j - 2 * LAG]);
            let right = a[j] - (2.0 * a[j + LAG] - a[j + 2 * LAG]);
            left.norm().min(right.norm())
        })
        .collect();
    let mut sorted = stat.clone();
    sorted.sort_by(f64::total_cmp);
    let threshold = (10.0 * sorted[sorted.len() / 2]).max(floor_m_s2);
    // Flagged blocks, merged across gaps up to 1 s.
    let mut groups: Vec<(usize, usize)> = Vec::new();
    for (k, s) in stat.iter().enumerate() {
        if *s <= threshold {
            continue;
        }
        let j = k + 2 * LAG;
        match groups.last_mut() {
            Some(g) if j <= g.1 + 10 => g.1 = j,
            _ => groups.push((j, j)),
        }
    }
    let mut out = Vec::new();
    for (j0, j1) in groups {
        if j0 < 25 || j1 + 25 >= m {
            continue;
        }
        let mean = |r: std::ops::Range<usize>| -> (f64, Vector3<f64>) {
            let n = r.len() as f64;
            let t = r.clone().map(|j| b.time[j]).sum::<f64>() / n;
            let v = r.map(|j| a[j]).sum::<Vector3<f64>>() / n;
            (t, v)
        };
        let (tp, pre) = mean(j0 - 25..j0 - 10);
        let (tq, post) = mean(j1 + 11..j1 + 26);
        let baseline = |t: f64| pre + (post - pre) * ((t - tp) / (tq - tp));
        let window = j0 - 10..j1 + 11;
        let sum_dev: Vector3<f64> = window.clone().map(|j| a[j] - baseline(b.time[j])).sum();
        let Some(u) = sum_dev.try_normalize(0.0) else {
            continue;
        };
        let p: Vec<(f64, f64)> = window
            .map(|j| (b.time[j], (a[j] - baseline(b.time[j])).dot(&u)))
            .collect();
        let w: f64 = p.iter().map(|x| x.1).sum();
        if w <= 0.0 {
            continue;
        }
        let tc = p.iter().map(|x| x.0 * x.1).sum::<f64>() / w;
        let block_s = b.time[j0 + 1] - b.time[j0];
        let var =
            p.iter().map(|x| (x.0 - tc).powi(2) * x.1).sum::<f64>() / w - block_s * block_s / 12.0;
        let peak = p.iter().map(|x| x.1).fold(0.0, f64::max);
        out.push(ImuTransition {
            tool_s: tc,
            half_width_s: (7.0 * var.max(0.0)).sqrt(),
            change: if u[hole_axis] > 0.0 {
                Change::Start
            } else {
                Change::Stop
            },
            peak_m_s2: peak,
        });
    }
    out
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
