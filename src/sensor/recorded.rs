//! The recorded-noise file format (owned by this project) and its reader and writer.
//!
//! A text file, UTF-8:
//!
//! ```text
//! # fogmwd recorded-noise v1
//! # sample_rate_hz: 100
//! # source: free text (optional; any other `# key: value` lines are kept as comments)
//! time_s,gyro_x_deg_h,gyro_y_deg_h,gyro_z_deg_h,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2
//! 0.01,1.23e0,-4.5e-1,...
//! ```
//!
//! Every row is one sample in the convention of [`ImuSample`](super::ImuSample): the mean body
//! rate (°/h) and mean specific force (m/s²) over `(time_s − 1/rate, time_s]`. Rows are uniform at
//! the header's rate; `time_s` must step by `1/sample_rate_hz` (checked to 1 ppm of the step).
//! Static data may contain Earth rate and gravity: the replay removes each column's mean.

use crate::error::{check_positive, ParamError};
use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

/// The first line of a recorded-noise file.
pub const MAGIC: &str = "# fogmwd recorded-noise v1";
/// The column header line.
pub const COLUMNS: &str =
    "time_s,gyro_x_deg_h,gyro_y_deg_h,gyro_z_deg_h,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2";

/// rad/s per °/h (owned by [`crate::units`]).
pub use crate::units::RAD_S_PER_DEG_H;

/// The largest gyro reading a record may hold (rad/s; about 57,000 °/s): every physical FOG
/// reads far less, and a bound keeps every figure computed from a record (means, Allan
/// deviations) finite.
pub const MAX_GYRO_RAD_S: f64 = 1.0e3;
/// The largest accelerometer reading a record may hold (m/s²; about 1000 g).
pub const MAX_ACCEL_M_S2: f64 = 1.0e4;
/// The largest start time of a record (s; about 30 years): the row times keep their step.
pub const MAX_START_TIME_S: f64 = 1.0e9;

/// A static record: rows of gyro (rad/s) and accelerometer (m/s²) interval means.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedNoise {
    /// Output rate (Hz).
    pub sample_rate_hz: f64,
    /// Time of the first row (s).
    pub start_time_s: f64,
    /// Free-text description of the origin.
    pub source: String,
    /// Mean body rate per row (rad/s).
    pub gyro_rad_s: Vec<[f64; 3]>,
    /// Mean specific force per row (m/s²).
    pub accel_m_s2: Vec<[f64; 3]>,
}

impl RecordedNoise {
    /// What every record must satisfy, whatever file it came from (so that what one reader
    /// accepts, [`RecordedNoise::write`] writes and [`RecordedNoise::parse`] reads back): a rate
    /// of 0 to 1e5 Hz, a finite start within ±[`MAX_START_TIME_S`], at least one row, as many
    /// accelerometer as gyro rows, every reading finite and within [`MAX_GYRO_RAD_S`] and
    /// [`MAX_ACCEL_M_S2`]. The error names the row and column (1-based, as in the file).
    pub fn validate(&self) -> Result<(), String> {
        check_positive("sample_rate_hz", self.sample_rate_hz, 1.0e5, "Hz")
            .map_err(|e| e.to_string())?;
        let t = self.start_time_s;
        if !(t.is_finite() && t.abs() <= MAX_START_TIME_S) {
            return Err(format!(
                "invalid start time: {t} s (accepted: finite, -{MAX_START_TIME_S} to {MAX_START_TIME_S} s)"
            ));
        }
        if self.gyro_rad_s.is_empty() || self.accel_m_s2.len() != self.gyro_rad_s.len() {
            return Err(format!(
                "{} gyro and {} accelerometer rows (accepted: at least 1, as many of each)",
                self.gyro_rad_s.len(),
                self.accel_m_s2.len()
            ));
        }
        let rows = self.gyro_rad_s.iter().zip(&self.accel_m_s2).enumerate();
        for (i, (g, a)) in rows {
            for (j, (x, max, unit)) in g
                .iter()
                .map(|x| (x, MAX_GYRO_RAD_S, "rad/s"))
                .chain(a.iter().map(|x| (x, MAX_ACCEL_M_S2, "m/s^2")))
                .enumerate()
            {
                if !(x.is_finite() && x.abs() <= max) {
                    return Err(format!(
                        "row {}: column {} is {x} {unit} (accepted: finite, -{max} to {max} {unit})",
                        i + 1,
                        j + 2
                    ));
                }
            }
        }
        Ok(())
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.gyro_rad_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.gyro_rad_s.is_empty()
    }

    /// Duration covered (s).
    pub fn duration_s(&self) -> f64 {
        self.len() as f64 / self.sample_rate_hz
    }

    /// Column `k` (0–2 gyro x/y/z in rad/s, 3–5 accelerometer x/y/z in m/s²).
    pub fn column(&self, k: usize) -> Vec<f64> {
        if k < 3 {
            self.gyro_rad_s.iter().map(|r| r[k]).collect()
        } else {
            self.accel_m_s2.iter().map(|r| r[k - 3]).collect()
        }
    }

    /// The rows from `from_s` to `to_s` after the start (a calm stretch of a long record).
    pub fn window(&self, from_s: f64, to_s: f64) -> Result<RecordedNoise, ParamError> {
        let n = self.len();
        let duration = self.duration_s();
        if !(from_s.is_finite() && from_s >= 0.0 && from_s < duration) {
            return Err(ParamError::new(
                "from_s",
                from_s,
                format!("0 to {duration} s (the record's duration)"),
            ));
        }
        if !(to_s.is_finite() && to_s > from_s) {
            return Err(ParamError::new(
                "to_s",
                to_s,
                format!("greater than from_s = {from_s} s"),
            ));
        }
        let i0 = (from_s * self.sample_rate_hz).round() as usize;
        let i1 = ((to_s * self.sample_rate_hz).round() as usize).min(n);
        Ok(RecordedNoise {
            sample_rate_hz: self.sample_rate_hz,
            start_time_s: self.start_time_s + i0 as f64 / self.sample_rate_hz,
            source: format!("{} [{from_s} s to {to_s} s]", self.source),
            gyro_rad_s: self.gyro_rad_s[i0..i1].to_vec(),
            accel_m_s2: self.accel_m_s2[i0..i1].to_vec(),
        })
    }

    /// Reads a recorded-noise file.
    pub fn load(path: &Path) -> Result<RecordedNoise, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("reading {}: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parses the text of a recorded-noise file; errors name the line.
    pub fn parse(text: &str) -> Result<RecordedNoise, String> {
        let mut lines = text.lines().enumerate();
        match lines.next() {
            Some((_, l)) if l.trim_end() == MAGIC => {}
            _ => return Err(format!("line 1: expected `{MAGIC}`")),
        }
        let mut rate = None;
        let mut source = String::new();
        let mut header_seen = false;
        let mut gyro = Vec::new();
        let mut accel = Vec::new();
        let mut times = Vec::new();
        for (i, line) in lines {
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(meta) = line.strip_prefix('#') {
                if let Some((key, value)) = meta.split_once(':') {
                    match key.trim() {
                        "sample_rate_hz" => {
                            let r: f64 = value.trim().parse().map_err(|_| {
                                format!("line {}: sample_rate_hz `{}`", i + 1, value.trim())
                            })?;
                            check_positive("sample_rate_hz", r, 1.0e5, "Hz")
                                .map_err(|e| format!("line {}: {e}", i + 1))?;
                            rate = Some(r);
                        }
                        "source" => source = value.trim().to_string(),
                        _ => {}
                    }
                }
                continue;
            }
            if !header_seen {
                if line != COLUMNS {
                    return Err(format!("line {}: expected the header `{COLUMNS}`", i + 1));
                }
                header_seen = true;
                continue;
            }
            let mut v = [0.0f64; 7];
            let mut fields = line.split(',');
            for (j, slot) in v.iter_mut().enumerate() {
                let f = fields
                    .next()
                    .ok_or_else(|| format!("line {}: expected 7 columns", i + 1))?;
                *slot = f.trim().parse().map_err(|_| {
                    format!("line {}: column {} is not a number: `{f}`", i + 1, j + 1)
                })?;
                if !slot.is_finite() {
                    return Err(format!("line {}: column {} is not finite", i + 1, j + 1));
                }
            }
            if fields.next().is_some() {
                return Err(format!("line {}: expected 7 columns", i + 1));
            }
            times.push(v[0]);
            gyro.push([
                v[1] * RAD_S_PER_DEG_H,
                v[2] * RAD_S_PER_DEG_H,
                v[3] * RAD_S_PER_DEG_H,
            ]);
            accel.push([v[4], v[5], v[6]]);
        }
        let rate = rate.ok_or("missing `# sample_rate_hz: …` line")?;
        if !header_seen || times.is_empty() {
            return Err("no data rows".into());
        }
        let step = 1.0 / rate;
        for (k, w) in times.windows(2).enumerate() {
            if ((w[1] - w[0]) - step).abs() > 1e-6 * step + 1e-9 * w[1].abs() {
                return Err(format!(
                    "row {}: time step {} s differs from 1/sample_rate_hz = {step} s \
                     (rows must be uniform; resample the file first)",
                    k + 2,
                    w[1] - w[0]
                ));
            }
        }
        let noise = RecordedNoise {
            sample_rate_hz: rate,
            start_time_s: times[0],
            source,
            gyro_rad_s: gyro,
            accel_m_s2: accel,
        };
        noise.validate()?;
        Ok(noise)
    }

    /// Writes the file: numbers in the shortest form that reads back to the same value in file
    /// units (so rad/s ↔ °/h round trips to within one rounding); times are `start + k/rate`.
    pub fn write(&self, out: &mut impl Write) -> std::io::Result<()> {
        writeln!(out, "{MAGIC}")?;
        writeln!(out, "# sample_rate_hz: {}", self.sample_rate_hz)?;
        if !self.source.is_empty() {
            writeln!(out, "# source: {}", self.source.replace('\n', " "))?;
        }
        writeln!(out, "{COLUMNS}")?;
        let mut line = String::with_capacity(160);
        for (k, (g, a)) in self.gyro_rad_s.iter().zip(&self.accel_m_s2).enumerate() {
            line.clear();
            let t = self.start_time_s + k as f64 / self.sample_rate_hz;
            // Writing into a String cannot fail.
            let _ = write!(
                line,
                "{t},{:e},{:e},{:e},{:e},{:e},{:e}",
                g[0] / RAD_S_PER_DEG_H,
                g[1] / RAD_S_PER_DEG_H,
                g[2] / RAD_S_PER_DEG_H,
                a[0],
                a[1],
                a[2]
            );
            writeln!(out, "{line}")?;
        }
        Ok(())
    }
}
