//! The turntable analysis' report: per static position, per rate step, the calibration, the
//! timing and saturation counts, and each limit exceeded as a typed [`Violation`]. Serialized as
//! JSON (a violation as its text) and as the text table of `fogmwd turntable --analyse`.

use super::{Description, Injected, AXES};
use crate::frame::{JitterStats, TimingCounts};
use serde::{Serialize, Serializer};
use std::fmt;
use std::fmt::Write as _;

/// What a step is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum StepKind {
    Static,
    Rate,
}

/// Where the gyro bias of the gyrocompass limit comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BiasSource {
    /// The description's injected bias (a program of this project).
    Injected,
    /// The log's own multi-position calibration (a real turntable's log).
    Calibration,
    None,
}

/// A static step: levelling and gyrocompassing against the commanded angles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PositionReport {
    pub step: usize,
    pub kind: StepKind,
    /// Frames averaged, and frames excluded (saturated or A/D fault).
    pub frames: usize,
    pub excluded_frames: usize,
    /// Inclination, azimuth, toolface (deg).
    pub commanded_deg: [f64; 3],
    pub estimated_deg: [f64; 3],
    pub inclination_error_deg: f64,
    pub toolface_error_deg: f64,
    pub azimuth_error_deg: f64,
    /// The gyrocompass limit `ε_h/(Ω cos L)`: the horizontal part of the gyro bias at this
    /// attitude over the horizontal Earth rate (deg).
    pub azimuth_limit_deg: Option<f64>,
    pub azimuth_limit_source: BiasSource,
    /// The noise term: the east component of the dwell-averaged gyro noise, 1σ, over the
    /// horizontal Earth rate (deg).
    pub azimuth_noise_deg: Option<f64>,
    /// Whether the inclination and toolface limits apply (inclination 5° to 175°).
    pub checked: bool,
    pub pass: bool,
}

/// A rate step: the mean rate about the turning axis against the commanded one.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RateReport {
    pub step: usize,
    pub kind: StepKind,
    /// The turning body axis (0 x, 1 y, 2 z).
    #[serde(serialize_with = "axis_name")]
    pub axis: usize,
    pub frames: usize,
    pub excluded_frames: usize,
    pub table_rate_deg_s: f64,
    pub commanded_axis_rate_deg_s: f64,
    pub measured_axis_rate_deg_s: f64,
    /// The calibration's bias taken off the measured rate (0 without a calibration).
    pub bias_removed_deg_h: f64,
    pub scale_factor_ppm: f64,
    pub injected_scale_factor_ppm: Option<f64>,
    pub scale_factor_error_ppm: Option<f64>,
}

fn axis_name<S: Serializer>(axis: &usize, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(AXES[*axis])
}

/// The calibration errors against the injected values (µg, ppm, °/h).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CalibrationErrors {
    pub accel_bias_ug: [f64; 3],
    pub accel_scale_factor_ppm: [f64; 3],
    pub gyro_bias_deg_h: [f64; 3],
}

/// The multi-position calibration of the static steps.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CalibrationReport {
    pub accel_bias_m_s2: [f64; 3],
    pub accel_bias_ug: [f64; 3],
    pub accel_scale_factor_ppm: [f64; 3],
    pub gyro_bias_deg_h: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub injected: Option<Injected>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub errors: Option<CalibrationErrors>,
}

/// Frames flagged saturated per accelerometer axis, with an A/D fault, and all excluded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SaturationReport {
    pub x: u64,
    pub y: u64,
    pub z: u64,
    pub adc_fault: u64,
    pub excluded: u64,
}

/// The calibrated quantities a limit applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Calibrated {
    AccelBias,
    AccelScaleFactor,
    GyroBias,
}

/// A limit exceeded. Its text (and its JSON form) names the value, the flag of the limit and
/// the limit.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// A static step's inclination (`Inclination`), toolface or azimuth error.
    Accuracy {
        step: usize,
        inclination_deg: f64,
        angle: Angle,
        error_deg: f64,
        limit_deg: f64,
    },
    /// A rate step's gyro scale factor, off the injected one.
    GyroScaleFactor {
        step: usize,
        axis: usize,
        scale_factor_ppm: f64,
        error_ppm: f64,
        limit_ppm: f64,
    },
    /// A calibration error against the injected value.
    Calibration {
        quantity: Calibrated,
        axis: usize,
        error: f64,
        limit: f64,
    },
    Rejected {
        counts: TimingCounts,
        limit: u64,
    },
    Repaired {
        repaired: u64,
        missing: u64,
        limit: u64,
    },
    Jitter {
        max_abs_us: f64,
        limit_us: f64,
    },
    Saturated {
        saturation: SaturationReport,
        limit: u64,
    },
}

/// The angle of an accuracy violation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Angle {
    Inclination,
    Toolface,
    Azimuth,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::Accuracy {
                step,
                inclination_deg: inc,
                angle,
                error_deg: e,
                limit_deg: m,
            } => {
                let at = format!("accuracy: step {step} (I {inc:.2} deg)");
                match angle {
                    Angle::Inclination => write!(
                        f,
                        "{at}: inclination error {e:.4} deg beyond --max-inclination-error-deg {m}"
                    ),
                    Angle::Toolface => write!(
                        f,
                        "{at}: toolface error {e:.4} deg beyond --max-toolface-error-deg {m}"
                    ),
                    Angle::Azimuth => write!(
                        f,
                        "{at}: azimuth error {e:.3} deg beyond --max-azimuth-error-deg {m}"
                    ),
                }
            }
            Violation::GyroScaleFactor {
                step,
                axis,
                scale_factor_ppm: sf,
                error_ppm: e,
                limit_ppm: m,
            } => write!(
                f,
                "calibration: step {step} gyro {} scale factor {sf:.1} ppm, {e:.1} ppm from the injected value, beyond --max-gyro-scale-factor-error-ppm {m}",
                AXES[*axis]
            ),
            Violation::Calibration {
                quantity,
                axis,
                error,
                limit,
            } => {
                let (what, flag, unit) = match quantity {
                    Calibrated::AccelBias => {
                        ("accelerometer bias", "max-accel-bias-error-ug", "ug")
                    }
                    Calibrated::AccelScaleFactor => (
                        "accelerometer scale factor",
                        "max-accel-scale-factor-error-ppm",
                        "ppm",
                    ),
                    Calibrated::GyroBias => ("gyro bias", "max-gyro-bias-error-deg-h", "deg/h"),
                };
                write!(
                    f,
                    "calibration: {what} {} error {error:.4} {unit} beyond --{flag} {limit}",
                    AXES[*axis]
                )
            }
            Violation::Rejected { counts: c, limit } => {
                let parts: Vec<String> = [
                    ("crc", c.crc_failures),
                    ("malformed", c.malformed),
                    ("duplicate", c.duplicates),
                    ("reordered", c.reordered),
                    ("timestamp", c.timestamp_faults),
                    ("mux skew", c.mux_skew),
                    ("gap too long", c.gaps_too_long),
                ]
                .iter()
                .filter(|p| p.1 > 0)
                .map(|p| format!("{} {}", p.0, p.1))
                .collect();
                write!(
                    f,
                    "timing: {} frames rejected ({}) beyond --max-rejected-frames {limit}",
                    c.rejected,
                    parts.join(", ")
                )
            }
            Violation::Repaired {
                repaired,
                missing,
                limit,
            } => write!(
                f,
                "timing: repaired {repaired} frames (gaps: {missing} frames missing) beyond --max-repaired-frames {limit}"
            ),
            Violation::Jitter {
                max_abs_us,
                limit_us,
            } => write!(
                f,
                "timing: jitter {max_abs_us} us beyond --max-jitter-us {limit_us}"
            ),
            Violation::Saturated { saturation: s, limit } => {
                let axes: Vec<String> = [s.x, s.y, s.z]
                    .iter()
                    .enumerate()
                    .filter(|(_, n)| **n > 0)
                    .map(|(k, n)| format!("{} {n}", AXES[k]))
                    .collect();
                let adc = if s.adc_fault > 0 {
                    format!(", A/D fault {}", s.adc_fault)
                } else {
                    String::new()
                };
                write!(
                    f,
                    "saturation: accelerometer saturated in {} frames ({}{adc}; excluded from the means) beyond --max-saturated-frames {limit}",
                    s.excluded,
                    axes.join(", ")
                )
            }
        }
    }
}

/// In JSON a violation is its text.
impl Serialize for Violation {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

/// The whole analysis.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisReport {
    pub positions: Vec<PositionReport>,
    pub rates: Vec<RateReport>,
    pub calibration: Option<CalibrationReport>,
    pub timing: TimingCounts,
    pub jitter: JitterStats,
    pub saturated_frames: SaturationReport,
    pub description: Option<Description>,
    pub latitude_deg: f64,
    pub violations: Vec<Violation>,
    pub pass: bool,
}

impl AnalysisReport {
    /// The report as a JSON value (its maps sorted by key).
    pub fn to_json(&self) -> serde_json::Value {
        json(self)
    }

    /// The text tables: one line per static position, per rate step, then timing, jitter and
    /// calibration as JSON.
    pub fn table(&self) -> String {
        let o = |x: Option<f64>| x.unwrap_or(f64::NAN);
        let mut out = String::from(
            "step   I cmd   A cmd   T cmd   I est   T est   A est     dI deg     dT deg     dA deg  limit deg  noise deg  pass\n",
        );
        for p in &self.positions {
            let (c, e) = (&p.commanded_deg, &p.estimated_deg);
            let _ = writeln!(
                out,
                "{} {:>7.1} {:>7.1} {:>7.1} {:>7.3} {:>7.3} {:>7.2} {:>10.4} {:>10.4} {:>10.3} {:>10.3} {:>10.3}  {}",
                p.step,
                c[0], c[1], c[2], e[0], e[2], e[1],
                p.inclination_error_deg,
                p.toolface_error_deg,
                p.azimuth_error_deg,
                o(p.azimuth_limit_deg),
                o(p.azimuth_noise_deg),
                if p.checked { p.pass.to_string() } else { "-".into() }
            );
        }
        for s in &self.rates {
            let _ = writeln!(
                out,
                "rate step {} about {}: commanded {:.6} deg/s, measured {:.6} deg/s, scale factor {:.1} ppm (injected {})",
                s.step, AXES[s.axis],
                s.commanded_axis_rate_deg_s, s.measured_axis_rate_deg_s,
                s.scale_factor_ppm, json(&s.injected_scale_factor_ppm)
            );
        }
        let _ = writeln!(out, "timing: {}", json(&self.timing));
        let _ = writeln!(out, "jitter: {}", json(&self.jitter));
        let _ = writeln!(out, "calibration: {}", json(&self.calibration));
        out
    }
}

/// A value's JSON form, for the table's lines.
fn json<T: Serialize>(x: &T) -> serde_json::Value {
    serde_json::to_value(x).expect("plain numbers")
}
