//! Where a run's sensor errors come from, and the filter tuning that matches them: one choice for
//! the simulation, the survey listing, the bench's frames and turntable programs and the FMU.
//!
//! A [`SensorSource`] is the choice (no errors, fixed biases, the synthetic model, or a recorded
//! record with its window); [`SensorSource::sensor`] makes one realisation of it (a [`Sensor`],
//! one call [`Sensor::apply`] per sample) and [`SensorSource::tuning`] the filter's assumptions.
//! The filter assumes the noise it is fed: the synthetic model's own figures, or the record's.

use crate::engine::FilterTuning;
use crate::error::ParamError;
use crate::scenario::VibrationParams;
use crate::sensor::{FixedBias, ImuSample, RecordedNoise, SensorErrorParams, SensorModel};

/// The sensor errors put on the ideal samples.
// One source per run (or per Monte Carlo): the variants' size difference costs nothing worth
// a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum SensorSource {
    /// Error-free samples.
    Ideal,
    /// Fixed biases only.
    Bias(FixedBias),
    /// The synthetic error model (its sample rate is the run's); with `random_constant_biases`
    /// every seed draws its own constant biases from their 1σ (the consistency set-up).
    Synthetic {
        params: SensorErrorParams,
        random_constant_biases: bool,
    },
    /// A static record replayed from its first row, its mean removed, the fixed biases added
    /// (paper §4.2).
    Recorded {
        record: RecordedNoise,
        bias: FixedBias,
    },
}

/// The part of a record to replay: seconds from its first row (`None`: its start or its end).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RecordWindow {
    pub from_s: Option<f64>,
    pub to_s: Option<f64>,
}

impl RecordWindow {
    /// Whether a bound is given.
    pub fn is_set(&self) -> bool {
        self.from_s.is_some() || self.to_s.is_some()
    }

    /// The record cut to the window and the window's bounds (`None` when no bound is given: the
    /// whole record).
    pub fn apply(
        &self,
        record: RecordedNoise,
    ) -> Result<(RecordedNoise, Option<[f64; 2]>), ParamError> {
        if !self.is_set() {
            return Ok((record, None));
        }
        let from = self.from_s.unwrap_or(0.0);
        let to = self.to_s.unwrap_or(record.duration_s());
        Ok((record.window(from, to)?, Some([from, to])))
    }
}

impl SensorSource {
    /// The paper's sensor (§4.2): Table 3's synthetic noise plus the fixed biases.
    pub fn paper_synthetic() -> Self {
        SensorSource::Synthetic {
            params: SensorErrorParams::paper(),
            random_constant_biases: false,
        }
    }

    /// The paper's fixed biases only.
    pub fn paper_bias() -> Self {
        SensorSource::Bias(FixedBias::paper())
    }

    /// A record (cut to `window`) plus the paper's fixed biases.
    pub fn paper_recorded(
        record: RecordedNoise,
        window: RecordWindow,
    ) -> Result<(Self, Option<[f64; 2]>), ParamError> {
        let (record, bounds) = window.apply(record)?;
        let bias = FixedBias::paper();
        Ok((SensorSource::Recorded { record, bias }, bounds))
    }

    /// The record replayed, if this is one.
    pub fn record(&self) -> Option<&RecordedNoise> {
        match self {
            SensorSource::Recorded { record, .. } => Some(record),
            _ => None,
        }
    }

    /// One realisation at `rate_hz` from `seed` (a record ignores the seed: every realisation
    /// replays it from its first row).
    pub fn sensor(&self, rate_hz: f64, seed: u64) -> Result<Sensor, String> {
        Ok(match self {
            SensorSource::Ideal => Sensor::Ideal,
            SensorSource::Bias(b) => Sensor::Bias(*b),
            SensorSource::Synthetic {
                params,
                random_constant_biases,
            } => {
                let mut p = if *random_constant_biases {
                    params.with_random_constant_biases(seed)
                } else {
                    *params
                };
                p.sample_rate_hz = rate_hz;
                Sensor::Model(Box::new(
                    SensorModel::new(p, seed).map_err(|e| e.to_string())?,
                ))
            }
            SensorSource::Recorded { record, bias } => Sensor::Model(Box::new(
                SensorModel::recorded(record, *bias, rate_hz).map_err(|e| e.to_string())?,
            )),
        })
    }

    /// The filter tuning that assumes this source's noise: the synthetic model's own figures
    /// ([`FilterTuning::for_sensor`]; error-free and bias-only samples keep the paper's sensor,
    /// the shipped tuning), or the record's ([`FilterTuning::for_recording`]). With `tool`, the
    /// ZUPT and NHC noise are the simulated tool's vibration ([`FilterTuning::for_tool`]), which
    /// a record cannot be told (it sets its own tuning).
    pub fn tuning(&self, tool: Option<&VibrationParams>) -> Result<FilterTuning, ParamError> {
        match (self, tool) {
            (SensorSource::Recorded { .. }, Some(_)) => Err(ParamError::new(
                "tune_to_tool",
                "true",
                "false with recorded noise (the record sets the tuning)",
            )),
            (SensorSource::Recorded { record, bias }, None) => {
                Ok(FilterTuning::for_recording(record, bias))
            }
            (SensorSource::Synthetic { params, .. }, Some(v)) => {
                Ok(FilterTuning::for_tool(params, v))
            }
            (SensorSource::Synthetic { params, .. }, None) => Ok(FilterTuning::for_sensor(params)),
            (SensorSource::Ideal | SensorSource::Bias(_), Some(v)) => {
                Ok(FilterTuning::for_tool(&SensorErrorParams::paper(), v))
            }
            (SensorSource::Ideal | SensorSource::Bias(_), None) => Ok(FilterTuning::default()),
        }
    }
}

/// One realisation of a [`SensorSource`] (saved with the FMU state, so serde).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub enum Sensor {
    /// Readings are the ideal samples.
    Ideal,
    Bias(FixedBias),
    Model(Box<SensorModel>),
}

impl Sensor {
    /// The reading of an ideal sample.
    pub fn apply(&mut self, s: &ImuSample) -> ImuSample {
        match self {
            Sensor::Ideal => *s,
            Sensor::Bias(b) => b.apply(s),
            Sensor::Model(m) => m.apply(s),
        }
    }

    /// How often a recorded replay came back to its record's first row (0 for the others).
    pub fn recorded_wraps(&self) -> usize {
        match self {
            Sensor::Model(m) => m.recorded_wraps(),
            Sensor::Ideal | Sensor::Bias(_) => 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn record(rows: usize) -> RecordedNoise {
        let f = |k: usize, w: f64, a: f64| a * (k as f64 * w).sin();
        RecordedNoise {
            sample_rate_hz: 100.0,
            start_time_s: 0.0,
            source: "test".into(),
            gyro_rad_s: (0..rows)
                .map(|k| [f(k, 0.7, 1e-6), f(k, 1.3, 1e-6), f(k, 0.3, 5e-7)])
                .collect(),
            accel_m_s2: (0..rows)
                .map(|k| [f(k, 0.9, 1e-4), f(k, 0.4, 1e-4), 9.8 + f(k, 2.1, 1e-4)])
                .collect(),
        }
    }

    #[test]
    fn the_window_cuts_the_record_and_names_its_bounds() {
        let rec = record(1000);
        let (whole, none) = RecordWindow::default().apply(rec.clone()).unwrap();
        assert_eq!((whole.len(), none), (1000, None));
        let w = RecordWindow {
            from_s: Some(2.0),
            to_s: None,
        };
        let (cut, bounds) = w.apply(rec.clone()).unwrap();
        assert_eq!(bounds, Some([2.0, rec.duration_s()]));
        assert!(cut.len() < 1000 && cut.len() > 700, "{}", cut.len());
        let bad = RecordWindow {
            from_s: Some(5.0),
            to_s: Some(1.0),
        };
        assert!(bad.apply(rec).is_err());
    }

    #[test]
    fn each_source_gets_the_tuning_of_its_noise() {
        let paper = FilterTuning::default();
        let synthetic = SensorSource::paper_synthetic();
        assert_eq!(
            format!("{:?}", synthetic.tuning(None).unwrap()),
            format!("{paper:?}")
        );
        assert_eq!(
            format!("{:?}", SensorSource::paper_bias().tuning(None).unwrap()),
            format!("{paper:?}")
        );
        let rec = record(2000);
        let (recorded, _) = SensorSource::paper_recorded(rec.clone(), RecordWindow::default())
            .expect("whole record");
        let from_record = FilterTuning::for_recording(&rec, &FixedBias::paper());
        assert_eq!(
            format!("{:?}", recorded.tuning(None).unwrap()),
            format!("{from_record:?}")
        );
        assert_ne!(format!("{from_record:?}"), format!("{paper:?}"));
        let still = VibrationParams::default();
        let tool = synthetic.tuning(Some(&still)).unwrap();
        assert_eq!(
            format!("{tool:?}"),
            format!(
                "{:?}",
                FilterTuning::for_tool(&SensorErrorParams::paper(), &still)
            )
        );
        let e = recorded.tuning(Some(&still)).unwrap_err();
        assert!(e.to_string().contains("tune_to_tool"), "{e}");
    }

    #[test]
    fn realisations_are_seeded_and_a_record_replays_the_same_for_every_seed() {
        let ideal = ImuSample {
            time: 0.01,
            dt: 0.01,
            gyro: Vector3::new(1e-5, 0.0, 7e-5),
            accel: Vector3::new(0.0, 0.0, 9.8),
        };
        let run = |src: &SensorSource, seed| {
            let mut s = src.sensor(100.0, seed).unwrap();
            (0..50).map(|_| s.apply(&ideal)).collect::<Vec<_>>()
        };
        let synthetic = SensorSource::paper_synthetic();
        assert_eq!(run(&synthetic, 3), run(&synthetic, 3));
        assert_ne!(run(&synthetic, 3), run(&synthetic, 4));
        let (recorded, _) =
            SensorSource::paper_recorded(record(200), RecordWindow::default()).unwrap();
        assert_eq!(run(&recorded, 3), run(&recorded, 4));
        let biased = run(&SensorSource::paper_bias(), 1);
        assert_eq!(biased[0], FixedBias::paper().apply(&ideal));
        assert_eq!(run(&SensorSource::Ideal, 1)[0], ideal);
        // The consistency set-up: the seed also draws the constant biases.
        let drawn = SensorSource::Synthetic {
            params: SensorErrorParams::paper(),
            random_constant_biases: true,
        };
        assert_ne!(run(&drawn, 3), run(&synthetic, 3));
    }
}
