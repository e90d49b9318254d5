//! The turntable side of the bench: a program ([`crate::scenario::turntable`]) run through a
//! sensor error source into FPGA frames ([`run_program`]), with the per-frame inputs and the
//! program's description, and the analysis of a frame log against them ([`analysis`]): per-step
//! means with saturated frames excluded, levelling, gyrocompassing against its physical limit,
//! the rate steps' scale factor, the multi-position calibration, the timing, and a typed list of
//! the limits exceeded.
//!
//! Files are the caller's: this module reads and writes text and bytes only.

pub mod analysis;
pub mod report;
pub mod spec;
#[cfg(test)]
mod tests;

pub use analysis::{analyse, Limits};
pub use report::{AnalysisReport, Violation};
pub use spec::{commanded_angles, parse_positions, parse_rate_steps, program_steps};

use crate::error::{check_range, ParamError};
use crate::frame::{FrameEncoder, FrameScales, TimingLimits};
use crate::nav::angles::SurveyAngles;
use crate::nav::earth::Position;
use crate::scenario::turntable::{TurntableProgram, TurntableStep};
use crate::sensor::allan::std_of_averages;
use crate::sensor::{FixedBias, ImuSample, SensorErrorParams};
use crate::source::{Sensor, SensorSource};
use crate::units::{deg_h_to_rad_s, rad_s_to_deg_h, scale_factor};
use nalgebra::Vector3;

/// Sample rate of the programs and of the frames (the FPGA's 100 Hz).
pub const RATE_HZ: f64 = 100.0;
/// First line of the program description written beside the frames.
pub const DESCRIPTION_FORMAT: &str = "fogmwd turntable program v1";
/// The header of the per-frame inputs CSV.
pub const INPUTS_HEADER: &str =
    "time_s,step,inclination_deg,azimuth_deg,toolface_deg,rate_axis,rate_deg_s";
/// Body axis names, index 0 to 2.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// The lab's position in degrees and metres (as given; the analysis reports the latitude as
/// given, not as converted back from radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lab {
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub height_m: f64,
}

impl Lab {
    /// Latitude within ±89° (gyrocompassing needs a horizontal Earth rate), longitude and
    /// height finite and on the Earth.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("latitude_deg", self.latitude_deg, -89.0, 89.0, "deg")?;
        check_range("longitude_deg", self.longitude_deg, -360.0, 360.0, "deg")?;
        check_range("height_m", self.height_m, -1.0e4, 1.0e5, "m")
    }

    pub fn position(&self) -> Position {
        Position::from_degrees(self.latitude_deg, self.longitude_deg, self.height_m)
    }
}

/// The errors put on the ideal signals (the truth the calibration is compared with).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Injected {
    pub accel_bias_m_s2: [f64; 3],
    pub accel_scale_factor_ppm: [f64; 3],
    pub gyro_bias_deg_h: [f64; 3],
    pub gyro_scale_factor_ppm: [f64; 3],
}

impl Injected {
    /// Nothing injected.
    pub fn zero() -> Self {
        Injected {
            accel_bias_m_s2: [0.0; 3],
            accel_scale_factor_ppm: [0.0; 3],
            gyro_bias_deg_h: [0.0; 3],
            gyro_scale_factor_ppm: [0.0; 3],
        }
    }

    /// The paper's fixed biases (§4.2), as its sensor preset states them, and exact scale
    /// factors.
    pub fn paper() -> Self {
        let paper = SensorErrorParams::paper();
        Injected {
            accel_bias_m_s2: paper.accel.map(|a| a.constant_bias_m_s2),
            gyro_bias_deg_h: paper.gyro.map(|g| g.constant_bias_deg_per_h),
            ..Injected::zero()
        }
    }

    /// The accepted ranges (each axis): biases ±1 m/s² and ±1000 °/h, scale factors ±1e4 ppm.
    pub const ACCEL_BIAS_RANGE_M_S2: (f64, f64) = (-1.0, 1.0);
    pub const GYRO_BIAS_RANGE_DEG_H: (f64, f64) = (-1e3, 1e3);
    pub const SCALE_FACTOR_RANGE_PPM: (f64, f64) = (-1e4, 1e4);

    pub fn gyro_bias_rad_s(&self) -> Vector3<f64> {
        Vector3::from(self.gyro_bias_deg_h.map(deg_h_to_rad_s))
    }

    /// The fixed biases as added to every sample.
    pub fn bias(&self) -> FixedBias {
        FixedBias {
            gyro: self.gyro_bias_rad_s(),
            accel: self.accel_bias_m_s2.into(),
        }
    }

    /// The ideal sample through the scale-factor errors (`(1 + s)·x`).
    pub fn scaled(&self, s: &ImuSample) -> ImuSample {
        let k = |ppm: [f64; 3]| Vector3::from(ppm.map(scale_factor));
        ImuSample {
            gyro: s.gyro.component_mul(&k(self.gyro_scale_factor_ppm)),
            accel: s.accel.component_mul(&k(self.accel_scale_factor_ppm)),
            ..*s
        }
    }
}

/// The noise of a program: what is added to `(1 + s)·ideal + bias`.
#[derive(Debug, Clone)]
pub enum ProgramNoise {
    /// Nothing (the injected biases only, zero when nothing is injected).
    None,
    /// The paper's synthetic noise (Table 3), its constant biases replaced by the injected ones.
    Synthetic,
    /// A record (already cut to its window), mean removed.
    Recorded(crate::sensor::RecordedNoise),
}

impl ProgramNoise {
    /// The sensor source of a program with these injected errors (the scale factors are applied
    /// before it, on the ideal signal).
    pub fn source(&self, injected: &Injected) -> SensorSource {
        match self {
            ProgramNoise::None => SensorSource::Bias(injected.bias()),
            ProgramNoise::Synthetic => {
                let mut params = SensorErrorParams::paper();
                for k in 0..3 {
                    params.accel[k].constant_bias_m_s2 = injected.accel_bias_m_s2[k];
                    params.gyro[k].constant_bias_deg_per_h = injected.gyro_bias_deg_h[k];
                }
                SensorSource::Synthetic {
                    params,
                    random_constant_biases: false,
                }
            }
            ProgramNoise::Recorded(record) => SensorSource::Recorded {
                record: record.clone(),
                bias: injected.bias(),
            },
        }
    }
}

/// The program's description, written beside the frames and read by the analysis.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Description {
    pub format: String,
    pub latitude_deg: f64,
    pub longitude_deg: f64,
    pub height_m: f64,
    pub noise: String,
    /// Replay window of the record (s from its first row), its rows, and how often the replay
    /// came back to the record's first row (1 when the program is exactly as long as the record).
    pub record_window_s: Option<[f64; 2]>,
    pub recorded_rows: Option<usize>,
    pub recorded_wraps: usize,
    pub dwell_s: f64,
    pub frames: usize,
    pub injected: Injected,
    /// 1σ of the gyro noise averaged over one dwell, per axis (°/h): the standard deviation of
    /// the dwell-long moving averages of `reading − (1 + s)·ideal − bias` over the static steps.
    pub gyro_noise_over_dwell_deg_h: Option<[f64; 3]>,
    /// Mean of that residual over the whole program (°/h and m/s²): zero to rounding when the
    /// program replays a record exactly once (mean removed, the injected biases added).
    pub residual_mean_gyro_deg_h: [f64; 3],
    pub residual_mean_accel_m_s2: [f64; 3],
}

impl Description {
    /// Reads a description and checks its format line.
    pub fn parse(text: &str) -> Result<Description, String> {
        let d: Description =
            serde_json::from_str(text).map_err(|e| format!("not a program description ({e})"))?;
        if d.format != DESCRIPTION_FORMAT {
            return Err(format!(
                "format `{}` (accepted: `{DESCRIPTION_FORMAT}`)",
                d.format
            ));
        }
        Ok(d)
    }
}

/// What a program run wrote: the frames, the per-frame inputs CSV and the description.
#[derive(Debug, Clone)]
pub struct ProgramRun {
    pub frames: Vec<u8>,
    pub inputs_csv: String,
    pub description: Description,
}

/// What describes a program run beyond its samples.
#[derive(Debug, Clone)]
pub struct ProgramSetup<'a> {
    pub lab: Lab,
    pub injected: Injected,
    pub noise: &'a ProgramNoise,
    /// How the description names the noise.
    pub noise_label: String,
    pub record_window_s: Option<[f64; 2]>,
    pub dwell_s: f64,
    pub seed: u64,
}

/// Runs `program` through the injected errors and the noise into frames (see [`ProgramRun`]).
pub fn run_program(program: &TurntableProgram, setup: &ProgramSetup) -> Result<ProgramRun, String> {
    let injected = setup.injected;
    let bias = injected.bias();
    let mut sensor: Sensor = setup.noise.source(&injected).sensor(RATE_HZ, setup.seed)?;
    let mut enc = FrameEncoder::new(FrameScales::prototype(), &TimingLimits::default());
    let mut frames = Vec::new();
    let mut csv = format!("{INPUTS_HEADER}\n");
    let mut noise_static: [Vec<f64>; 3] = Default::default();
    let (mut sum_g, mut sum_a, mut n) = (Vector3::zeros(), Vector3::zeros(), 0usize);
    for s in program.samples() {
        let ideal = injected.scaled(&s.imu);
        let reading = sensor.apply(&ideal);
        frames.extend_from_slice(&enc.encode(&reading, &[25.0; 6]));
        let rg = reading.gyro - ideal.gyro - bias.gyro;
        let ra = reading.accel - ideal.accel - bias.accel;
        sum_g += rg;
        sum_a += ra;
        n += 1;
        let (angles, axis, rate) = match program.steps[s.step] {
            TurntableStep::Static { angles, .. } => {
                for k in 0..3 {
                    noise_static[k].push(rg[k]);
                }
                (angles, -1, 0.0)
            }
            TurntableStep::Rate {
                axis, rate_deg_s, ..
            } => (s.angles, axis as i64, rate_deg_s),
        };
        let [i, a, t] = angles.to_degrees();
        csv.push_str(&format!(
            "{},{},{i},{a},{t},{axis},{rate}\n",
            s.imu.time, s.step
        ));
    }
    if n == 0 {
        return Err(
            "the program has no samples: --dwell-s and the rate durations must be at \
                    least 0.01 s"
                .into(),
        );
    }
    let sigma = (0..3)
        .map(|k| std_of_averages(&noise_static[k], 1.0 / RATE_HZ, setup.dwell_s))
        .collect::<Option<Vec<f64>>>()
        .map(|v| [v[0], v[1], v[2]].map(rad_s_to_deg_h));
    let description = Description {
        format: DESCRIPTION_FORMAT.into(),
        latitude_deg: setup.lab.latitude_deg,
        longitude_deg: setup.lab.longitude_deg,
        height_m: setup.lab.height_m,
        noise: setup.noise_label.clone(),
        record_window_s: setup.record_window_s,
        recorded_rows: match setup.noise {
            ProgramNoise::Recorded(r) => Some(r.len()),
            _ => None,
        },
        recorded_wraps: sensor.recorded_wraps(),
        dwell_s: setup.dwell_s,
        frames: n,
        injected,
        gyro_noise_over_dwell_deg_h: sigma,
        residual_mean_gyro_deg_h: (sum_g / n as f64).map(rad_s_to_deg_h).into(),
        residual_mean_accel_m_s2: (sum_a / n as f64).into(),
    };
    Ok(ProgramRun {
        frames,
        inputs_csv: csv,
        description,
    })
}

/// One row of the inputs CSV: the step, the angles at the frame, and the rate step's axis and
/// rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRow {
    pub step: usize,
    pub angles: SurveyAngles,
    pub rate: Option<(usize, f64)>,
}

/// Reads the inputs CSV (header line first); `name` is how errors name the file.
pub fn parse_inputs(text: &str, name: &str) -> Result<Vec<LogRow>, String> {
    let mut rows = Vec::new();
    for (n, line) in text.lines().enumerate().skip(1) {
        let at = || format!("{name} line {}", n + 1);
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("{}: {e}", at()))?;
        if !(v.len() == 5 || v.len() == 7) || v.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "{}: accepted: 5 or 7 finite columns time_s,step,inclination_deg,azimuth_deg,\
                 toolface_deg[,rate_axis,rate_deg_s]",
                at()
            ));
        }
        if v[1] < 0.0 || v[1].fract() != 0.0 || v[1] > 1e6 {
            return Err(format!(
                "{}: step {}: accepted: an integer 0 to 1e6",
                at(),
                v[1]
            ));
        }
        let angles = commanded_angles(&at(), &v[2..5])?;
        let rate = if v.len() == 7 && v[5] >= 0.0 {
            if !(v[5] == 0.0 || v[5] == 1.0 || v[5] == 2.0) {
                return Err(format!(
                    "{}: rate_axis {}: accepted: -1 (static), 0, 1, 2 (x, y, z)",
                    at(),
                    v[5]
                ));
            }
            Some((v[5] as usize, v[6]))
        } else {
            None
        };
        rows.push(LogRow {
            step: v[1] as usize,
            angles: SurveyAngles::from_degrees(angles.0, angles.1, angles.2),
            rate,
        });
    }
    Ok(rows)
}
