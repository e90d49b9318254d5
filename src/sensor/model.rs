//! The sensor model: turns ideal samples into what the prototype would output.
//!
//! Per sample, in this order (each step cites its source):
//!
//! 1. temperatures of the six locations from the self-heating profile, and their noisy,
//!    quantized readings ([`TemperatureParams`]);
//! 2. FOG: `ω̃ = (I + M_g + diag(s_g + s_T·ΔT))·ω + b_0 + b_T·ΔT + b_GM + b_RRW + n_ARW`
//!    (IEEE Std 952-1997 §6 rate equation: scale factor, misalignment, bias, drift, noise), then
//!    the angle increment is quantized with the residual carried over, so quantization noise
//!    does not accumulate into angle (IEEE 952 Annex C, quantization noise, `σ_A ∝ 1/τ`);
//! 3. accelerometer: multiplexer skew (channel `k` read `(2 − k)·offset` before the frame time,
//!    linear interpolation between this and the previous interval mean), misalignment, the
//!    sensor equation `ã = (K_true(T)/K_cal)·(f + b)` with
//!    `b = b_0 + b_turn-on + b_T·ΔT + b_GM + b_RW + n_VRW`, clipping at the ±15 g range (flagged), then
//!    the chain of Fig. 3: current `I = K·a/g` → resistor → amplifier → A/D word → back to m/s²
//!    with the calibrated scale factor `K_cal`.
//!
//! Two noise sources share the [`SensorModel::apply`] shape: synthetic ([`SensorModel::new`],
//! every process on its own ChaCha8 stream of the seed) and recorded
//! ([`SensorModel::recorded`]: paper §4.2, the record's mean is removed, fixed biases are added,
//! the result is added to the ideal signals; the record is replayed from its start and wraps
//! around when the run is longer, see [`SensorModel::recorded_wraps`]).

use super::params::SensorErrorParams;
use super::process::{GaussMarkov, NormalStream, RandomWalk, WhiteNoise};
use super::recorded::RecordedNoise;
use super::temperature::TemperatureField;
use super::{FixedBias, ImuSample};
use crate::error::{check_positive, ParamError};
use crate::units::{self, deg_h_to_rad_s};
use nalgebra::{Matrix3, Vector3};
use std::sync::Arc;

// Stream ids: one per process, fixed forever so that adding a process never shifts another.
const STREAM_GYRO_WHITE: u64 = 0x10;
const STREAM_GYRO_GM: u64 = 0x20;
const STREAM_ACCEL_WHITE: u64 = 0x30;
const STREAM_ACCEL_GM: u64 = 0x40;
const STREAM_ACCEL_TURN_ON: u64 = 0x50;
pub(crate) const STREAM_TEMPERATURE: u64 = 0x60;
// 0x70 and 0x80 belong to the random constant biases and the simulation's perturbations.
const STREAM_GYRO_RANDOM_WALK: u64 = 0x90;
const STREAM_ACCEL_RANDOM_WALK: u64 = 0xA0;

/// What went wrong in the read-out of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub struct SampleFlags {
    /// The accelerometer input exceeded the ±range on this axis: the output is clipped.
    pub accel_saturated: [bool; 3],
    /// The amplified voltage exceeded the A/D full scale: the word is clipped.
    pub adc_clipped: [bool; 3],
}

impl SampleFlags {
    pub fn any(&self) -> bool {
        self.accel_saturated
            .iter()
            .chain(&self.adc_clipped)
            .any(|&f| f)
    }
}

mod terms;
use terms::Terms;

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Synthetic {
    gyro_white: [WhiteNoise; 3],
    gyro_gm: [GaussMarkov; 3],
    accel_white: [WhiteNoise; 3],
    accel_gm: [GaussMarkov; 3],
    gyro_random_walk: [RandomWalk; 3],
    accel_random_walk: [RandomWalk; 3],
    /// Constant plus turn-on accelerometer bias (m/s²).
    accel_fixed_bias: Vector3<f64>,
    gyro_fixed_bias: Vector3<f64>,
    temperature: Option<TemperatureField>,
    gyro_residual_rad: Vector3<f64>,
    prev_accel: Option<Vector3<f64>>,
    // Constant matrices, precomputed.
    gyro_misalignment: Matrix3<f64>,
    accel_misalignment: Matrix3<f64>,
    has_gyro_matrix: bool,
    has_accel_matrix: bool,
    // Last Δt and its inverse square root.
    dt_s: f64,
    inv_sqrt_dt: f64,
    // Truth of the last sample.
    gyro_bias: Vector3<f64>,
    accel_bias: Vector3<f64>,
    accel_scale_factor_error: Vector3<f64>,
    gyro_scale_factor_error: Vector3<f64>,
    #[serde(skip, default = "Terms::stale")]
    terms: Terms,
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
struct Recorded {
    gyro_rad_s: Arc<Vec<Vector3<f64>>>,
    accel_m_s2: Arc<Vec<Vector3<f64>>>,
    bias: FixedBias,
    next: usize,
    wraps: usize,
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
enum Source {
    Synthetic(Box<Synthetic>),
    Recorded(Recorded),
}

/// The sensor error model of the FOG MWD prototype (see the module docs). `Clone + Send`.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct SensorModel {
    params: SensorErrorParams,
    source: Source,
    flags: SampleFlags,
}

impl SensorModel {
    /// A synthetic model; everything random comes from `seed`.
    pub fn new(params: SensorErrorParams, seed: u64) -> Result<SensorModel, ParamError> {
        params.validate()?;
        let p = &params;
        let arr = |f: &dyn Fn(usize) -> WhiteNoise| [f(0), f(1), f(2)];
        let gyro_white = arr(&|k| {
            // °/√h → rad/√s: 1 √h = 60 √s.
            let n = units::deg_sqrt_h_to_rad_sqrt_s(p.gyro[k].arw_deg_per_sqrt_h);
            WhiteNoise::new(n, NormalStream::new(seed, STREAM_GYRO_WHITE + k as u64))
        });
        let accel_white = arr(&|k| {
            WhiteNoise::new(
                p.accel[k].vrw_m_per_s_per_sqrt_s,
                NormalStream::new(seed, STREAM_ACCEL_WHITE + k as u64),
            )
        });
        let gm = |k: usize, sigma: f64, t: f64, stream: u64| {
            GaussMarkov::new(sigma, t, NormalStream::new(seed, stream + k as u64))
        };
        let gyro_gm = [0, 1, 2].map(|k| {
            gm(
                k,
                deg_h_to_rad_s(p.gyro[k].bias_instability_sigma_deg_per_h),
                p.gyro[k].bias_correlation_time_s,
                STREAM_GYRO_GM,
            )
        });
        let accel_gm = [0, 1, 2].map(|k| {
            gm(
                k,
                p.accel[k].bias_instability_sigma_m_s2,
                p.accel[k].bias_correlation_time_s,
                STREAM_ACCEL_GM,
            )
        });
        // °/h/√h → rad/s/√s: 1 √h = 60 √s; m/s² per √h likewise.
        let gyro_random_walk = [0, 1, 2].map(|k| {
            RandomWalk::new(
                units::deg_h_sqrt_h_to_rad_s_sqrt_s(
                    p.gyro[k].rate_random_walk_deg_per_h_per_sqrt_h,
                ),
                NormalStream::new(seed, STREAM_GYRO_RANDOM_WALK + k as u64),
            )
        });
        let accel_random_walk = [0, 1, 2].map(|k| {
            RandomWalk::new(
                units::per_sqrt_h_to_per_sqrt_s(
                    p.accel[k].acceleration_random_walk_m_s2_per_sqrt_h,
                ),
                NormalStream::new(seed, STREAM_ACCEL_RANDOM_WALK + k as u64),
            )
        });
        let mut turn_on = NormalStream::new(seed, STREAM_ACCEL_TURN_ON);
        let accel_fixed_bias = Vector3::from_fn(|k, _| {
            // Drawn even when σ = 0, so the stream position never depends on the parameters.
            let z = turn_on.draw();
            p.accel[k].constant_bias_m_s2 + p.accel[k].turn_on_bias_sigma_m_s2 * z
        });
        let gyro_fixed_bias =
            Vector3::from_fn(|k, _| deg_h_to_rad_s(p.gyro[k].constant_bias_deg_per_h));
        let off_diagonal = |m: &Matrix3<f64>| {
            let mut m = *m;
            m.fill_diagonal(0.0);
            m
        };
        let gyro_misalignment = off_diagonal(&p.gyro_misalignment_rad);
        let accel_misalignment = off_diagonal(&p.accel_misalignment_rad);
        let temperature = p.temperature.map(|t| TemperatureField::new(t, seed));
        let synthetic = Synthetic {
            gyro_white,
            gyro_gm,
            accel_white,
            accel_gm,
            gyro_random_walk,
            accel_random_walk,
            accel_fixed_bias,
            gyro_fixed_bias,
            temperature,
            gyro_residual_rad: Vector3::zeros(),
            prev_accel: None,
            has_gyro_matrix: gyro_misalignment != Matrix3::zeros()
                || p.gyro.iter().any(|g| {
                    g.scale_factor_error_ppm != 0.0
                        || g.scale_factor_temperature_coefficient_ppm_per_c != 0.0
                }),
            has_accel_matrix: accel_misalignment != Matrix3::zeros(),
            gyro_misalignment,
            accel_misalignment,
            dt_s: f64::NAN,
            inv_sqrt_dt: f64::NAN,
            gyro_bias: gyro_fixed_bias,
            accel_bias: accel_fixed_bias,
            accel_scale_factor_error: Vector3::zeros(),
            gyro_scale_factor_error: Vector3::zeros(),
            terms: Terms::stale(),
        };
        Ok(SensorModel {
            params,
            source: Source::Synthetic(Box::new(synthetic)),
            flags: SampleFlags::default(),
        })
    }

    /// Replay of a recorded static file (paper §4.2): each column's mean is removed, `bias` is
    /// added, and the result is added to the ideal samples, row by row from the first; a run
    /// longer than the record wraps around to its start. The file's rate must equal
    /// `sample_rate_hz` (to 1 ppm): replaying at another rate would change the noise density, so
    /// it is refused rather than silently resampled.
    pub fn recorded(
        noise: &RecordedNoise,
        bias: FixedBias,
        sample_rate_hz: f64,
    ) -> Result<SensorModel, ParamError> {
        check_positive("sample_rate_hz", sample_rate_hz, 1.0e5, "Hz")?;
        if (noise.sample_rate_hz - sample_rate_hz).abs() > 1e-6 * sample_rate_hz {
            return Err(ParamError::new(
                "recorded sample_rate_hz",
                noise.sample_rate_hz,
                format!("equal to the sensor rate {sample_rate_hz} Hz (resample the file first)"),
            ));
        }
        if noise.len() < 2 {
            return Err(ParamError::new(
                "recorded rows",
                noise.len(),
                "at least 2 rows",
            ));
        }
        let mean_removed = |rows: &[[f64; 3]]| {
            let n = rows.len() as f64;
            let mean = rows
                .iter()
                .fold(Vector3::zeros(), |s: Vector3<f64>, r| s + Vector3::from(*r))
                / n;
            Arc::new(
                rows.iter()
                    .map(|r| Vector3::from(*r) - mean)
                    .collect::<Vec<_>>(),
            )
        };
        let mut params = SensorErrorParams::paper();
        params.sample_rate_hz = sample_rate_hz;
        Ok(SensorModel {
            params,
            source: Source::Recorded(Recorded {
                gyro_rad_s: mean_removed(&noise.gyro_rad_s),
                accel_m_s2: mean_removed(&noise.accel_m_s2),
                bias,
                next: 0,
                wraps: 0,
            }),
            flags: SampleFlags::default(),
        })
    }

    /// The parameters (for a recorded model: the paper preset with the record's rate; only the
    /// rate is used).
    pub fn params(&self) -> &SensorErrorParams {
        &self.params
    }

    /// Checks a model restored from a saved FMU state before it is used: the parameters by
    /// [`SensorErrorParams::validate`], every process's stream position inside its block, and a
    /// replay's read position inside its record (two columns of equal length, at least 2 rows).
    pub fn check_restored(&self) -> Result<(), String> {
        self.params.validate().map_err(|e| e.to_string())?;
        match &self.source {
            Source::Synthetic(s) => {
                for k in 0..3 {
                    s.gyro_white[k].check_restored()?;
                    s.gyro_gm[k].check_restored()?;
                    s.accel_white[k].check_restored()?;
                    s.accel_gm[k].check_restored()?;
                    s.gyro_random_walk[k].check_restored()?;
                    s.accel_random_walk[k].check_restored()?;
                }
                match &s.temperature {
                    Some(t) => t.check_restored(),
                    None => Ok(()),
                }
            }
            Source::Recorded(r) => {
                let n = r.gyro_rad_s.len();
                if n < 2 || r.accel_m_s2.len() != n || r.next >= n {
                    return Err(format!(
                        "recorded replay at row {} of {n} gyro and {} accelerometer rows (accepted: equal lengths, at least 2 rows, the row inside the record)",
                        r.next,
                        r.accel_m_s2.len()
                    ));
                }
                Ok(())
            }
        }
    }

    /// How often a recorded replay has wrapped around to the start of its record (0 if synthetic).
    pub fn recorded_wraps(&self) -> usize {
        match &self.source {
            Source::Recorded(r) => r.wraps,
            Source::Synthetic(_) => 0,
        }
    }

    /// The corrupted sample for one ideal sample. Deterministic given the seed (or record) and
    /// the sequence of samples; [`SensorModel::last_flags`] tells whether it was clipped.
    #[inline]
    pub fn apply(&mut self, ideal: &ImuSample) -> ImuSample {
        match &mut self.source {
            Source::Recorded(r) => {
                let k = r.next;
                r.next += 1;
                if r.next == r.gyro_rad_s.len() {
                    r.next = 0;
                    r.wraps += 1;
                }
                ImuSample {
                    gyro: ideal.gyro + r.gyro_rad_s[k] + r.bias.gyro,
                    accel: ideal.accel + r.accel_m_s2[k] + r.bias.accel,
                    ..*ideal
                }
            }
            Source::Synthetic(s) => s.apply(&self.params, ideal, &mut self.flags),
        }
    }

    /// Saturation and clipping flags of the last [`SensorModel::apply`].
    pub fn last_flags(&self) -> SampleFlags {
        self.flags
    }

    /// True gyro bias of the last sample (rad/s): constant + temperature drift + bias instability
    /// + rate random walk (not the white noise).
    pub fn current_gyro_bias(&self) -> Vector3<f64> {
        match &self.source {
            Source::Synthetic(s) => s.gyro_bias,
            Source::Recorded(r) => r.bias.gyro,
        }
    }

    /// True accelerometer bias of the last sample (m/s²): constant + turn-on + temperature drift +
    /// bias instability + acceleration random walk (not the white noise), referred to the input (before the scale factor).
    pub fn current_accel_bias(&self) -> Vector3<f64> {
        match &self.source {
            Source::Synthetic(s) => s.accel_bias,
            Source::Recorded(r) => r.bias.accel,
        }
    }

    /// True scale-factor errors of the last sample (dimensionless, gyro and accelerometer):
    /// calibration residual plus temperature drift.
    pub fn current_scale_factor_errors(&self) -> (Vector3<f64>, Vector3<f64>) {
        match &self.source {
            Source::Synthetic(s) => (s.gyro_scale_factor_error, s.accel_scale_factor_error),
            Source::Recorded(_) => (Vector3::zeros(), Vector3::zeros()),
        }
    }

    /// True temperatures of the six locations at the last sample (°C), `None` without a
    /// temperature model.
    pub fn true_temperatures_c(&self) -> Option<[f64; 6]> {
        match &self.source {
            Source::Synthetic(s) => s.temperature.as_ref().map(|t| t.true_c()),
            Source::Recorded(_) => None,
        }
    }

    /// The six temperature-sensor readings at the last sample (°C), what the DSP sees.
    pub fn temperature_readings_c(&self) -> Option<[f64; 6]> {
        match &self.source {
            Source::Synthetic(s) => s.temperature.as_ref().map(|t| t.readings_c()),
            Source::Recorded(_) => None,
        }
    }
}

impl Synthetic {
    #[inline]
    fn apply(
        &mut self,
        p: &SensorErrorParams,
        ideal: &ImuSample,
        flags: &mut SampleFlags,
    ) -> ImuSample {
        let dt = ideal.dt;
        *flags = SampleFlags::default();

        // 1. Temperatures; the terms that follow them (and Δt) change only when they are read.
        let ticked = match &mut self.temperature {
            Some(t) => t.update(ideal.time),
            None => false,
        };
        if ticked || self.terms.dt_s != dt {
            self.terms = self.compute_terms(p, dt);
        }
        let t = &self.terms;

        // 2. FOG (IEEE 952 §6): scale factor and misalignment, then the biases and noise. The
        // processes that are off add zero (a random walk its value), as their own steps do.
        let mut gyro_bias = self.gyro_fixed_bias;
        let mut gyro = ideal.gyro;
        for k in 0..3 {
            let gm = if t.gyro_gm_on[k] {
                self.gyro_gm[k].advance()
            } else {
                0.0
            };
            let walk = &mut self.gyro_random_walk[k];
            let rw = if t.gyro_random_walk.on[k] {
                walk.advance(t.gyro_random_walk.sigma[k])
            } else {
                walk.value()
            };
            gyro_bias[k] += t.gyro_temperature_bias[k] + gm + rw;
        }
        if self.has_gyro_matrix {
            gyro = t.gyro_matrix * gyro;
        }
        for k in 0..3 {
            let white = if t.gyro_white.on[k] {
                self.gyro_white[k].sample_with(t.gyro_white.sigma[k])
            } else {
                0.0
            };
            gyro[k] += gyro_bias[k] + white;
        }
        self.gyro_bias = gyro_bias;
        if t.quantize {
            // Integrating read-out: the quantum is taken off the accumulated angle, the rest
            // carried to the next sample.
            let q = t.gyro_quantum_rad;
            for k in 0..3 {
                let angle = self.gyro_residual_rad[k] + gyro[k] * dt;
                let counts = (angle / q).round();
                self.gyro_residual_rad[k] = angle - counts * q;
                gyro[k] = counts * q / dt;
            }
        }

        // 3. Accelerometer. Multiplexer skew: channel k is read (2 − k)·offset before the frame
        // time; the interval means are treated as samples of a piecewise-linear signal.
        let mut f = ideal.accel;
        if t.acquisition {
            let prev = self.prev_accel.unwrap_or(ideal.accel);
            for k in 0..3 {
                f[k] -= t.mux_lag_over_dt[k] * (ideal.accel[k] - prev[k]);
            }
            self.prev_accel = Some(ideal.accel);
        }
        if self.has_accel_matrix {
            f += self.accel_misalignment * f;
        }
        let range = t.accel_range_m_s2;
        let mut accel = Vector3::zeros();
        for k in 0..3 {
            let gm = if t.accel_gm_on[k] {
                self.accel_gm[k].advance()
            } else {
                0.0
            };
            let walk = &mut self.accel_random_walk[k];
            let rw = if t.accel_random_walk.on[k] {
                walk.advance(t.accel_random_walk.sigma[k])
            } else {
                walk.value()
            };
            let bias = t.accel_fixed_and_temperature_bias[k] + gm + rw;
            self.accel_bias[k] = bias;
            let white = if t.accel_white.on[k] {
                self.accel_white[k].sample_with(t.accel_white.sigma[k])
            } else {
                0.0
            };
            // The proof mass stops at the range: the sensor's input is clipped there.
            let mut input = f[k] + bias + white;
            if input.abs() > range {
                input = input.clamp(-range, range);
                flags.accel_saturated[k] = true;
            }
            let mut out = t.accel_sf_ratio[k] * input;
            if t.acquisition {
                let chain_v_per_m_s2 = t.chain_v_per_m_s2[k];
                let (lsb, max_word) = (t.adc_lsb_v, t.adc_max_word);
                let volts = out * chain_v_per_m_s2;
                let mut word = (volts / lsb).round();
                if word > max_word || word < -max_word - 1.0 {
                    word = word.clamp(-max_word - 1.0, max_word);
                    flags.adc_clipped[k] = true;
                }
                out = word * lsb / chain_v_per_m_s2;
            }
            accel[k] = out;
        }
        ImuSample {
            gyro,
            accel,
            ..*ideal
        }
    }
}
