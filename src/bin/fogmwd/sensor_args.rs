//! The sensor flags shared by `simulate`, `survey`, `frames` and `turntable` (`--noise`,
//! `--record-from-s`, `--record-to-s`), turned into the core's [`SensorSource`].

use fogmwd::scenario::Trajectory;
use fogmwd::sensor::{RecordedNoise, SensorErrorParams};
use fogmwd::source::{RecordWindow, SensorSource};
use fogmwd::survey::FilterTuning;
use std::path::{Path, PathBuf};

/// Where the sensor errors come from (as the flag names it).
#[derive(Clone, Debug, PartialEq)]
pub enum Noise {
    /// Error-free samples.
    None,
    /// The paper's fixed biases only (FOG 0.2 °/h, accelerometer 1e-3 m/s²).
    Bias,
    /// The prototype's synthetic noise (Table 3) plus the fixed biases, from `--seed`.
    Synthetic,
    /// A recorded-noise file, mean removed, plus the fixed biases.
    Recorded(PathBuf),
}

pub fn parse_noise(s: &str) -> Result<Noise, String> {
    match s {
        "none" => Ok(Noise::None),
        "bias" => Ok(Noise::Bias),
        "synthetic" => Ok(Noise::Synthetic),
        _ => match s.strip_prefix("recorded:") {
            Some(path) if !path.is_empty() => Ok(Noise::Recorded(PathBuf::from(path))),
            _ => Err(format!(
                "`{s}`: accepted values are none, bias, synthetic, recorded:FILE"
            )),
        },
    }
}

#[derive(clap::Args)]
pub struct SensorArgs {
    /// Sensor errors: none | bias | synthetic | recorded:FILE
    #[arg(long, default_value = "synthetic", value_parser = parse_noise)]
    pub noise: Noise,
    /// With recorded noise: replay only the record from this time on (s, from its first row)
    #[arg(long)]
    pub record_from_s: Option<f64>,
    /// With recorded noise: replay only the record up to this time (s, from its first row)
    #[arg(long)]
    pub record_to_s: Option<f64>,
}

/// A record cut to its window, and the window's bounds (`None`: the whole record).
pub type Recording = (RecordedNoise, Option<[f64; 2]>);

impl SensorArgs {
    fn window(&self) -> RecordWindow {
        RecordWindow {
            from_s: self.record_from_s,
            to_s: self.record_to_s,
        }
    }

    /// The record of `--noise recorded:FILE` read by `load` and cut to the window (`None` for
    /// the other sources, which take no window).
    pub fn recording_with(
        &self,
        load: impl Fn(&Path) -> Result<RecordedNoise, String>,
    ) -> Result<Option<Recording>, String> {
        let Noise::Recorded(path) = &self.noise else {
            if self.window().is_set() {
                return Err("--record-from-s/--record-to-s need --noise recorded:FILE".into());
            }
            return Ok(None);
        };
        self.window()
            .apply(load(path)?)
            .map(Some)
            .map_err(|e| format!("{e} [flags --record-from-s/--record-to-s]"))
    }

    /// The paper's sensor of the flags: its errors, or the record (in this project's format).
    pub fn source(&self) -> Result<SensorSource, String> {
        let recording = self.recording_with(RecordedNoise::load)?;
        Ok(match (&self.noise, recording) {
            (Noise::Recorded(_), Some((record, _))) => SensorSource::Recorded {
                record,
                bias: fogmwd::sensor::FixedBias::paper(),
            },
            (Noise::None, _) => SensorSource::Ideal,
            (Noise::Bias, _) => SensorSource::paper_bias(),
            _ => SensorSource::paper_synthetic(),
        })
    }

    /// One realisation, the file named in its errors.
    pub fn sensor(
        &self,
        source: &SensorSource,
        rate_hz: f64,
        seed: u64,
    ) -> Result<fogmwd::source::Sensor, String> {
        source.sensor(rate_hz, seed).map_err(|e| match &self.noise {
            Noise::Recorded(path) => format!("{}: {e}", path.display()),
            _ => e,
        })
    }

    /// In words, for the reports.
    pub fn describe(&self) -> String {
        match &self.noise {
            Noise::None => "none (error-free samples)".into(),
            Noise::Bias => {
                "the paper's fixed biases only (FOG 0.2 deg/h, accelerometer 1.0e-3 m/s^2)".into()
            }
            Noise::Synthetic => {
                "synthetic prototype noise (paper Table 3) + the paper's fixed biases".into()
            }
            Noise::Recorded(p) => format!(
                "recorded noise from {} (mean removed) + the paper's fixed biases",
                p.display()
            ),
        }
    }
}

/// The filter tuning of a source; with `tune_to_tool`, told the trajectory's tool vibration.
pub fn tuning(
    source: &SensorSource,
    trajectory: &Trajectory,
    tune_to_tool: bool,
) -> Result<FilterTuning, String> {
    let vibration = trajectory.vibration().copied().unwrap_or_default();
    source
        .tuning(tune_to_tool.then_some(&vibration))
        .map_err(crate::well_args::flag_error)
}

/// The paper's sensor parameters with every seed's constant biases drawn (`--consistency`).
pub fn consistency_source() -> SensorSource {
    SensorSource::Synthetic {
        params: SensorErrorParams::paper(),
        random_constant_biases: true,
    }
}
