//! The rig's depth log: the CSV format (read and written here, one owner), its quality checks
//! (spikes, rollbacks, gaps, a start mid-stand) and the stops it shows, with the instants the
//! string stopped and started found to a fraction of the row period.
//!
//! Format: `#` lines are comments; the first other line is the header
//! `rig_time_s,bit_depth_m,hole_depth_m,in_slips`; then one row per rig sample, the rig's clock
//! in seconds (strictly increasing), bit and hole depth in metres of measured depth, and the
//! in-slips flag 0/1. A per-stand tally (`stand,length_m`) is read by [`read_tally`].

use crate::scenario::Trip;
use std::fmt;

pub const HEADER: &str = "rig_time_s,bit_depth_m,hole_depth_m,in_slips";

/// One row of the depth log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepthRow {
    pub rig_time_s: f64,
    pub bit_depth_m: f64,
    pub hole_depth_m: f64,
    pub in_slips: bool,
}

/// A depth log or tally that cannot be read, with the line (1-based) and field it failed on.
#[derive(Debug, Clone, PartialEq)]
pub struct DepthLogError {
    pub file: String,
    pub line: usize,
    pub field: String,
    pub message: String,
}

impl fmt::Display for DepthLogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} line {}, field {}: {}",
            self.file, self.line, self.field, self.message
        )
    }
}

impl std::error::Error for DepthLogError {}

/// Writes one row in the log's format (depths to the millimetre, as a rig's log holds them).
pub fn format_row(r: &DepthRow) -> String {
    format!(
        "{:.3},{:.3},{:.3},{}",
        r.rig_time_s,
        r.bit_depth_m,
        r.hole_depth_m,
        u8::from(r.in_slips)
    )
}

fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
}

/// Reads a depth log. Times must increase strictly; depths must be finite, in 0–20 000 m.
pub fn read_depth_log(file: &str, text: &str) -> Result<Vec<DepthRow>, DepthLogError> {
    let err = |line, field: &str, message: String| DepthLogError {
        file: file.into(),
        line,
        field: field.into(),
        message,
    };
    let mut lines = data_lines(text);
    let Some((hl, header)) = lines.next() else {
        return Err(err(
            1,
            "header",
            format!("empty file (expected the header {HEADER})"),
        ));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names != HEADER.split(',').collect::<Vec<_>>() {
        return Err(err(
            hl,
            "header",
            format!("got {header:?} (expected {HEADER})"),
        ));
    }
    let mut rows: Vec<DepthRow> = Vec::new();
    for (n, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != 4 {
            return Err(err(
                n,
                "row",
                format!("{} fields (expected 4: {HEADER})", cells.len()),
            ));
        }
        let num = |k: usize, lo: f64, hi: f64| -> Result<f64, DepthLogError> {
            let v: f64 = cells[k]
                .parse()
                .map_err(|_| err(n, names[k], format!("{:?} is not a number", cells[k])))?;
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(err(
                    n,
                    names[k],
                    format!("{v} out of range (accepted: {lo} to {hi})"),
                ));
            }
            Ok(v)
        };
        let t = num(0, -1e9, 1e9)?;
        let bit = num(1, 0.0, 20_000.0)?;
        let hole = num(2, 0.0, 20_000.0)?;
        let in_slips = match cells[3] {
            "0" => false,
            "1" => true,
            other => return Err(err(n, "in_slips", format!("{other:?} (accepted: 0 or 1)"))),
        };
        if let Some(last) = rows.last() {
            if t <= last.rig_time_s {
                return Err(err(
                    n,
                    "rig_time_s",
                    format!(
                        "{t} s is not after the previous row's {} s (times must increase)",
                        last.rig_time_s
                    ),
                ));
            }
        }
        rows.push(DepthRow {
            rig_time_s: t,
            bit_depth_m: bit,
            hole_depth_m: hole,
            in_slips,
        });
    }
    if rows.len() < 2 {
        return Err(err(
            hl,
            "rows",
            format!("{} data rows (at least 2 needed)", rows.len()),
        ));
    }
    Ok(rows)
}

/// Reads a per-stand tally: header `stand,length_m`, one row per stand in order, lengths
/// 0.1–50 m.
pub fn read_tally(file: &str, text: &str) -> Result<Vec<f64>, DepthLogError> {
    let err = |line, field: &str, message: String| DepthLogError {
        file: file.into(),
        line,
        field: field.into(),
        message,
    };
    let mut lines = data_lines(text);
    match lines.next() {
        Some((_, "stand,length_m")) => {}
        Some((n, h)) => {
            return Err(err(
                n,
                "header",
                format!("got {h:?} (expected stand,length_m)"),
            ))
        }
        None => {
            return Err(err(
                1,
                "header",
                "empty file (expected stand,length_m)".into(),
            ))
        }
    }
    let mut out = Vec::new();
    for (n, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != 2 {
            return Err(err(
                n,
                "row",
                format!("{} fields (expected 2)", cells.len()),
            ));
        }
        let stand: usize = cells[0]
            .parse()
            .map_err(|_| err(n, "stand", format!("{:?} is not a stand number", cells[0])))?;
        if stand != out.len() + 1 {
            return Err(err(
                n,
                "stand",
                format!(
                    "{stand} (expected {} : stands in order from 1)",
                    out.len() + 1
                ),
            ));
        }
        let len: f64 = cells[1]
            .parse()
            .map_err(|_| err(n, "length_m", format!("{:?} is not a number", cells[1])))?;
        if !(len.is_finite() && (0.1..=50.0).contains(&len)) {
            return Err(err(
                n,
                "length_m",
                format!("{len} out of range (accepted: 0.1 to 50)"),
            ));
        }
        out.push(len);
    }
    Ok(out)
}

/// What the depth log's checks found (rig times).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct DepthQc {
    pub rows: usize,
    /// Single rows far off their neighbours' depth: left out of the fits.
    pub spikes: Vec<f64>,
    /// Rows where the bit depth went back up the hole, and the rows until it regained the depth it
    /// left: left out of the fits (the string did not move, or moved back: no stop is taken there).
    pub rollbacks: Vec<f64>,
    /// Intervals between rows longer than five row periods: `[from, to]`.
    pub gaps: Vec<[f64; 2]>,
    /// The log's first depth is past the tie-in's MD: it starts part-way through a stand (set by
    /// the processing, which knows the tie-in).
    pub starts_mid_stand: bool,
    /// Stops where the in-slips flag and a constant depth disagree.
    pub slips_flag_disagreements: usize,
    pub row_period_s: f64,
}

/// A stop the depth log shows: the string at rest between `stopped_s` and `started_s` (rig
/// time, the instants of the motion's change found by extrapolating the drilling lines to the
/// stop's depth), the still rows' extent, and the depth there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DepthStop {
    pub stopped_s: Option<f64>,
    pub started_s: Option<f64>,
    pub first_still_s: f64,
    pub last_still_s: f64,
    pub bit_depth_m: f64,
    /// Drilling speed on the line into the stop and out of it (m per rig second).
    pub speed_in: Option<f64>,
    pub speed_out: Option<f64>,
}

/// Depth steps below this are the string at rest (m): a depth encoder's count noise.
const STILL_STEP_M: f64 = 0.002;
/// A spike: a row this far from both neighbours, which agree with each other (m).
const SPIKE_M: f64 = 0.5;
/// Shortest stop taken (s): shorter pauses are not connections.
const MIN_STOP_S: f64 = 10.0;
/// The drilling line is fitted over `[edge − FIT_FAR, edge − FIT_NEAR]` of the still rows' edge
/// (rig s): clear of a speed change lasting up to `2·FIT_NEAR`.
const FIT_NEAR_S: f64 = 5.0;
const FIT_FAR_S: f64 = 30.0;

/// Which way the bit travels over the log: out of the hole when the median of the last rows'
/// bit depth is shallower than the first rows' by more than a spike (a single bad row cannot
/// turn it).
pub fn trip(rows: &[DepthRow]) -> Trip {
    let median = |r: &[DepthRow]| {
        let mut v: Vec<f64> = r.iter().map(|r| r.bit_depth_m).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let k = rows.len().min(11);
    if median(&rows[rows.len() - k..]) < median(&rows[..k]) - SPIKE_M {
        Trip::Out
    } else {
        Trip::In
    }
}

/// Checks the log and finds its stops; `trip` says which way the bit goes (a rollback goes the
/// other way, the drilling lines' speeds have its sign).
pub fn analyse(rows: &[DepthRow], trip: Trip) -> (DepthQc, Vec<DepthStop>) {
    let sign = trip.sign();
    let n = rows.len();
    let mut periods: Vec<f64> = rows
        .windows(2)
        .map(|w| w[1].rig_time_s - w[0].rig_time_s)
        .collect();
    periods.sort_by(f64::total_cmp);
    let period = periods[periods.len() / 2];
    let mut qc = DepthQc {
        rows: n,
        row_period_s: period,
        ..Default::default()
    };
    for w in rows.windows(2) {
        if w[1].rig_time_s - w[0].rig_time_s > 5.0 * period {
            qc.gaps.push([w[0].rig_time_s, w[1].rig_time_s]);
        }
    }
    // Usable rows: spikes and rollbacks out.
    let d: Vec<f64> = rows.iter().map(|r| r.bit_depth_m).collect();
    let mut usable = vec![true; n];
    for i in 1..n.saturating_sub(1) {
        if (d[i] - d[i - 1]).abs() > SPIKE_M
            && (d[i] - d[i + 1]).abs() > SPIKE_M
            && (d[i + 1] - d[i - 1]).abs() < SPIKE_M
        {
            usable[i] = false;
            qc.spikes.push(rows[i].rig_time_s);
        }
    }
    // The farthest along the trip so far (the deepest in, the shallowest out).
    let mut high = f64::NEG_INFINITY;
    let mut in_rollback = false;
    for i in 0..n {
        if !usable[i] {
            continue;
        }
        let along = sign * d[i];
        if along < high - STILL_STEP_M {
            if !in_rollback {
                qc.rollbacks.push(rows[i].rig_time_s);
                in_rollback = true;
            }
            usable[i] = false;
        } else {
            in_rollback = false;
            high = high.max(along);
        }
    }
    let good: Vec<usize> = (0..n).filter(|&i| usable[i]).collect();
    // Still runs: consecutive usable rows, no gap, depth steps below the encoder noise.
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut start = 0;
    for k in 1..=good.len() {
        let breaks = k == good.len() || {
            let (a, b) = (good[k - 1], good[k]);
            (d[b] - d[a]).abs() > STILL_STEP_M
                || rows[b].rig_time_s - rows[a].rig_time_s > 5.0 * period
        };
        if breaks {
            runs.push((good[start], good[k - 1]));
            start = k;
        }
    }
    let mut stops = Vec::new();
    for &(a, b) in &runs {
        if rows[b].rig_time_s - rows[a].rig_time_s < MIN_STOP_S {
            continue;
        }
        let level = {
            let mut v: Vec<f64> = good
                .iter()
                .filter(|&&i| i >= a && i <= b)
                .map(|&i| d[i])
                .collect();
            v.sort_by(f64::total_cmp);
            v[v.len() / 2]
        };
        let slips = good
            .iter()
            .filter(|&&i| i >= a && i <= b)
            .filter(|&&i| rows[i].in_slips)
            .count();
        if 2 * slips < (b - a + 1) {
            qc.slips_flag_disagreements += 1;
        }
        let (t0, t1) = (rows[a].rig_time_s, rows[b].rig_time_s);
        let fit_in = fit_line(rows, &good, t0 - FIT_FAR_S, t0 - FIT_NEAR_S);
        let fit_out = fit_line(rows, &good, t1 + FIT_NEAR_S, t1 + FIT_FAR_S);
        let cross = |f: Option<(f64, f64)>| {
            f.filter(|(_, s)| *s * sign > 1e-4)
                .map(|(c, s)| (level - c) / s)
        };
        stops.push(DepthStop {
            stopped_s: cross(fit_in),
            started_s: cross(fit_out),
            first_still_s: t0,
            last_still_s: t1,
            bit_depth_m: level,
            speed_in: fit_in.map(|f| f.1),
            speed_out: fit_out.map(|f| f.1),
        });
    }
    (qc, stops)
}

/// Least-squares line `depth = c + s·t` over the usable rows in `[from, to]` (time relative to
/// `from` inside, for conditioning); `None` under 5 rows or if the depth does not move.
fn fit_line(rows: &[DepthRow], good: &[usize], from: f64, to: f64) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = good
        .iter()
        .map(|&i| &rows[i])
        .filter(|r| r.rig_time_s >= from && r.rig_time_s <= to)
        .map(|r| (r.rig_time_s - from, r.bit_depth_m))
        .collect();
    if pts.len() < 5 {
        return None;
    }
    let m = pts.len() as f64;
    let (st, sd) = pts.iter().fold((0.0, 0.0), |a, p| (a.0 + p.0, a.1 + p.1));
    let (mt, md) = (st / m, sd / m);
    let (stt, std) = pts.iter().fold((0.0, 0.0), |a, p| {
        (a.0 + (p.0 - mt).powi(2), a.1 + (p.0 - mt) * (p.1 - md))
    });
    if stt <= 0.0 {
        return None;
    }
    let s = std / stt;
    // The line must be the string moving steadily: residuals within a few encoder counts.
    let worst = pts
        .iter()
        .map(|p| (p.1 - md - s * (p.0 - mt)).abs())
        .fold(0.0, f64::max);
    if worst > 0.05 {
        return None;
    }
    Some((md - s * mt - s * from, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(rows: &[(f64, f64)]) -> String {
        let mut s = format!("# test\n{HEADER}\n");
        for (t, d) in rows {
            s.push_str(&format!("{t},{d},{d},0\n"));
        }
        s
    }

    #[test]
    fn a_bad_row_is_named_by_line_and_field() {
        let e = read_depth_log(
            "d.csv",
            &log(&[(0.0, 1.0), (1.0, 2.0)]).replace("1,2,2,0", "1,x,2,0"),
        )
        .unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (4, "bit_depth_m"), "{e}");
        let e = read_depth_log("d.csv", &log(&[(0.0, 1.0), (0.0, 2.0)])).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (4, "rig_time_s"), "{e}");
        assert!(e.to_string().contains("not after"), "{e}");
        let e = read_depth_log("d.csv", "t,d\n1,2\n").unwrap_err();
        assert_eq!(e.field, "header");
    }

    #[test]
    fn the_stop_instants_come_from_the_drilling_lines_to_a_fraction_of_a_row() {
        // Drilling at 1/30 m/s, stopped exactly from 100.37 s to 160.37 s (no ramp), rows 1 s.
        let v = 1.0 / 30.0;
        let depth = |t: f64| {
            if t < 100.37 {
                v * t
            } else if t < 160.37 {
                v * 100.37
            } else {
                v * (t - 60.0)
            }
        };
        let rows: Vec<(f64, f64)> = (0..300)
            .map(|k| (k as f64, (depth(k as f64) * 1000.0).round() / 1000.0))
            .collect();
        let rows = read_depth_log("d.csv", &log(&rows)).unwrap();
        assert_eq!(trip(&rows), Trip::In);
        let (qc, stops) = analyse(&rows, Trip::In);
        assert_eq!(stops.len(), 1);
        assert!(qc.spikes.is_empty() && qc.rollbacks.is_empty());
        let s = stops[0];
        assert!((s.stopped_s.unwrap() - 100.37).abs() < 0.02, "{s:?}");
        assert!((s.started_s.unwrap() - 160.37).abs() < 0.02, "{s:?}");
    }
}
