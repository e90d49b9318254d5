//! Temperatures of the tool and the multiple-linear-regression drift compensation (paper §2.1).
//!
//! [`TemperatureField`] gives the six sensor locations' temperatures under the self-heating
//! profile of [`TemperatureParams`] and the readings of the six temperature sensors.
//!
//! [`TemperatureCompensation`] is the paper's "temperature drift error model established using
//! the multiple linear regression method" (§2.1). Per accelerometer axis the raw output is
//! modelled as `ã = (1 + s(T))·a + b(T)` with `b(T) = β₀ + Σᵢ βᵢ (Tᵢ − T̄)` and
//! `s(T) = σ₀ + Σᵢ σᵢ (Tᵢ − T̄)` over the six readings `Tᵢ` (`T̄` the calibration mean, for
//! conditioning), fitted by least squares (`faer` column-pivoted QR) on a
//! calibration run in which the tool warms up while turned through known static positions, so
//! bias and scale factor separate. Per FOG axis, only the bias `b(T)` (7 coefficients): a static
//! calibration has no rate to separate a scale factor. Applied to raw samples before the estimator
//! it inverts the model: `a = (ã − b(T))/(1 + s(T))`, `ω = ω̃ − b_g(T)`.
//!
//! As fitted, the sums over the six readings run over their retained principal components instead
//! (those whose RMS variation over the calibration exceeds `MIN_COMPONENT_RMS_C`; see
//! `principal_basis`), and the accelerometer model has cross-axis terms: six nearly collinear
//! readings of one warm-up would otherwise be fitted to their noise.

use super::model::STREAM_TEMPERATURE;
use super::params::{TemperatureParams, STANDARD_GRAVITY_M_S2};
use super::process::NormalStream;
use super::ImuSample;
use faer::prelude::*;
use faer::Mat;
use nalgebra::Vector3;

/// Temperatures of the six locations (0–2 FOG X/Y/Z, 3–5 accelerometer X/Y/Z).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct TemperatureField {
    params: TemperatureParams,
    noise: NormalStream,
    true_c: [f64; 6],
    readings_c: [f64; 6],
    last_tick: i64,
}

/// Rate at which the temperatures are updated and read (Hz; assumed). Temperatures change over
/// minutes, so the drift is held for a second at a time; this keeps the per-sample cost down.
pub const TEMPERATURE_READ_RATE_HZ: f64 = 1.0;

impl TemperatureField {
    pub fn new(params: TemperatureParams, seed: u64) -> Self {
        let mut field = TemperatureField {
            params,
            noise: NormalStream::new(seed, STREAM_TEMPERATURE),
            true_c: [params.ambient_c; 6],
            readings_c: [params.ambient_c; 6],
            last_tick: i64::MIN,
        };
        field.readings_c = field.read();
        field
    }

    /// Checks a restored field (FMU state): its stream.
    pub fn check_restored(&self) -> Result<(), String> {
        self.noise.check_restored()
    }

    pub fn params(&self) -> &TemperatureParams {
        &self.params
    }

    /// True temperature of location `i` at `time_s` after power-on: first-order warm-up plus a
    /// linear rise (see [`TemperatureParams`]).
    pub fn profile_c(params: &TemperatureParams, i: usize, time_s: f64) -> f64 {
        let t = time_s.max(0.0);
        params.ambient_c
            + params.ramp_c_per_h * t / 3600.0
            + params.self_heating_rise_c[i]
                * (1.0 - (-t / params.self_heating_time_constant_s[i]).exp())
    }

    /// Moves to `time_s`; takes new readings when a new tick of [`TEMPERATURE_READ_RATE_HZ`]
    /// has begun (the first call always reads). True when it did (the temperatures may have
    /// changed).
    pub fn update(&mut self, time_s: f64) -> bool {
        let tick = (time_s * TEMPERATURE_READ_RATE_HZ).floor() as i64;
        if tick == self.last_tick {
            return false;
        }
        self.last_tick = tick;
        for i in 0..6 {
            self.true_c[i] = Self::profile_c(&self.params, i, time_s);
        }
        self.readings_c = self.read();
        true
    }

    fn read(&mut self) -> [f64; 6] {
        let p = self.params;
        let mut r = [0.0; 6];
        for (i, slot) in r.iter_mut().enumerate() {
            // Six draws per update whatever σ is, so the stream never depends on the parameters.
            let v = self.true_c[i] + p.sensor_noise_c * self.noise.draw();
            *slot = if p.sensor_resolution_c > 0.0 {
                (v / p.sensor_resolution_c).round() * p.sensor_resolution_c
            } else {
                v
            };
        }
        r
    }

    pub fn true_c(&self) -> [f64; 6] {
        self.true_c
    }

    pub fn readings_c(&self) -> [f64; 6] {
        self.readings_c
    }
}

/// One calibration row: means over a bin of samples of a static position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationRow {
    pub temperatures_c: [f64; 6],
    pub raw: ImuSample,
    pub truth: ImuSample,
}

/// Averages consecutive samples into calibration rows of `bin` samples each (noise reduction
/// before the regression; a bin must not straddle a change of position, which the caller
/// arranges by choosing dwell times that are multiples of the bin).
#[derive(Debug, Clone)]
pub struct CalibrationRecorder {
    bin: usize,
    count: usize,
    sum_t: [f64; 6],
    sum_raw: (Vector3<f64>, Vector3<f64>),
    sum_truth: (Vector3<f64>, Vector3<f64>),
    rows: Vec<CalibrationRow>,
}

impl CalibrationRecorder {
    pub fn new(bin: usize) -> Self {
        CalibrationRecorder {
            bin: bin.max(1),
            count: 0,
            sum_t: [0.0; 6],
            sum_raw: (Vector3::zeros(), Vector3::zeros()),
            sum_truth: (Vector3::zeros(), Vector3::zeros()),
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, raw: &ImuSample, truth: &ImuSample, temperatures_c: &[f64; 6]) {
        for (s, t) in self.sum_t.iter_mut().zip(temperatures_c) {
            *s += t;
        }
        self.sum_raw.0 += raw.gyro;
        self.sum_raw.1 += raw.accel;
        self.sum_truth.0 += truth.gyro;
        self.sum_truth.1 += truth.accel;
        self.count += 1;
        if self.count == self.bin {
            let n = self.bin as f64;
            let mean = |g: Vector3<f64>, a: Vector3<f64>| ImuSample {
                time: raw.time,
                dt: raw.dt * n,
                gyro: g / n,
                accel: a / n,
            };
            self.rows.push(CalibrationRow {
                temperatures_c: self.sum_t.map(|s| s / n),
                raw: mean(self.sum_raw.0, self.sum_raw.1),
                truth: mean(self.sum_truth.0, self.sum_truth.1),
            });
            *self = CalibrationRecorder {
                rows: std::mem::take(&mut self.rows),
                ..CalibrationRecorder::new(self.bin)
            };
        }
    }

    pub fn rows(&self) -> &[CalibrationRow] {
        &self.rows
    }
}

/// The ideal output of a six-position static calibration: position `k = ⌊t/dwell⌋ mod 6` has
/// body axis `⌊k/2⌋` up (`k` even) or down (`k` odd), so each accelerometer sees `+g`, `−g` and
/// `0`; the table holds the tool still (ideal rate zero: the turntable is taken as the inertial
/// reference of the calibration).
pub fn six_position_ideal(time_s: f64, dt_s: f64, dwell_s: f64) -> ImuSample {
    let k = ((time_s - 0.5 * dt_s) / dwell_s).floor().rem_euclid(6.0) as usize;
    let mut accel = Vector3::zeros();
    accel[k / 2] = if k % 2 == 0 { 1.0 } else { -1.0 } * STANDARD_GRAVITY_M_S2;
    ImuSample {
        time: time_s,
        dt: dt_s,
        gyro: Vector3::zeros(),
        accel,
    }
}

/// The fitted multiple-linear-regression temperature model (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct TemperatureCompensation {
    /// Mean calibration temperature per sensor (°C): the centre of the regressors.
    pub centre_c: [f64; 6],
    /// Retained principal directions of the six readings (unit vectors; see `principal_basis`).
    pub basis: Vec<[f64; 6]>,
    /// Per accelerometer axis: `β₀, β₁…β₆` on `[1, p₁…p₆]` (m/s², m/s²/°C).
    pub accel_bias: [[f64; 7]; 3],
    /// Per accelerometer axis: `σ₀, σ₁…σ₆` (1, 1/°C).
    pub accel_scale: [[f64; 7]; 3],
    /// Per accelerometer axis `k`: sensitivity to the axes `k+1`, `k+2` (mod 3), the
    /// misalignment the calibration sees alongside the temperature terms (dimensionless).
    pub accel_cross: [[f64; 2]; 3],
    /// Per FOG axis: bias coefficients (rad/s, rad/s/°C).
    pub gyro_bias: [[f64; 7]; 3],
    /// RMS of the accelerometer fit residual per axis (m/s²), a diagnostic.
    pub accel_fit_rms_m_s2: [f64; 3],
}

/// `[1, p₁ … p₆]`: the readings' deviations from the centre projected on the retained principal
/// directions (unused trailing entries are zero).
fn regressors(centre: &[f64; 6], basis: &[[f64; 6]], t: &[f64; 6]) -> [f64; 7] {
    let mut r = [0.0; 7];
    r[0] = 1.0;
    for (slot, w) in r[1..].iter_mut().zip(basis) {
        *slot = (0..6).map(|i| w[i] * (t[i] - centre[i])).sum();
    }
    r
}

/// Principal directions of the calibration readings whose RMS variation exceeds
/// [`MIN_COMPONENT_RMS_C`]. The six sensors follow one warm-up and are nearly collinear: a plain
/// regression on all six fits their reading noise with huge, opposite coefficients that blow up
/// on any other run. Regressing on the well-excited principal components only (principal
/// component regression, Jolliffe, *Principal Component Analysis*, 2nd ed., §8.1) keeps the
/// multiple regression and drops the directions the calibration cannot determine.
fn principal_basis(rows: &[CalibrationRow], centre: &[f64; 6]) -> Vec<[f64; 6]> {
    let n = rows.len() as f64;
    let mut cov = nalgebra::Matrix6::<f64>::zeros();
    for r in rows {
        let d = nalgebra::Vector6::from_fn(|i, _| r.temperatures_c[i] - centre[i]);
        cov += d * d.transpose() / n;
    }
    let eig = nalgebra::SymmetricEigen::new(cov);
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    order
        .into_iter()
        .filter(|&j| eig.eigenvalues[j].max(0.0).sqrt() > MIN_COMPONENT_RMS_C)
        .map(|j| std::array::from_fn(|i| eig.eigenvectors[(i, j)]))
        .collect()
}

/// RMS variation (°C) a principal direction of the six readings needs over the calibration run
/// to enter the regression: ten times the reading noise of the prototype preset (0.02 °C noise,
/// 0.0625 °C steps ≈ 0.018 °C RMS).
pub const MIN_COMPONENT_RMS_C: f64 = 0.3;

fn dot7(c: &[f64; 7], r: &[f64; 7]) -> f64 {
    c.iter().zip(r).map(|(a, b)| a * b).sum()
}

impl TemperatureCompensation {
    /// Least-squares fit on calibration rows. Needs at least 28 rows and both signs of specific
    /// force on every axis; errors say what is missing.
    pub fn fit(rows: &[CalibrationRow]) -> Result<TemperatureCompensation, String> {
        if rows.len() < 28 {
            return Err(format!(
                "calibration rows: {} (accepted: at least 28, two per coefficient)",
                rows.len()
            ));
        }
        let n = rows.len();
        let mut centre = [0.0; 6];
        for r in rows {
            for (c, t) in centre.iter_mut().zip(&r.temperatures_c) {
                *c += t / n as f64;
            }
        }
        let basis = principal_basis(rows, &centre);
        let mut accel_bias = [[0.0; 7]; 3];
        let mut accel_scale = [[0.0; 7]; 3];
        let mut gyro_bias = [[0.0; 7]; 3];
        let mut accel_fit_rms = [0.0; 3];
        let mut accel_cross = [[0.0; 2]; 3];
        for k in 0..3 {
            let (pos, neg) = rows.iter().fold((0, 0), |(p, m), r| {
                let a = r.truth.accel[k];
                (p + (a > 0.5) as usize, m + (a < -0.5) as usize)
            });
            if pos == 0 || neg == 0 {
                return Err(format!(
                    "calibration: accelerometer axis {k} needs rows with both +g and −g input \
                     to separate bias from scale factor"
                ));
            }
            // ã − a = b(T) + s(T)·a + m₁·a_j + m₂·a_l, with a in g so that all parts are of
            // similar size; the cross-axis terms (misalignment) must be in the model, or the
            // ±g of the other axes leaks into the temperature coefficients.
            let (j1, j2) = ((k + 1) % 3, (k + 2) % 3);
            let p = 1 + basis.len();
            let a_design = Mat::<f64>::from_fn(n, 2 * p + 2, |i, j| {
                let r = regressors(&centre, &basis, &rows[i].temperatures_c);
                let a = rows[i].truth.accel / STANDARD_GRAVITY_M_S2;
                if j < p {
                    r[j]
                } else if j < 2 * p {
                    r[j - p] * a[k]
                } else if j == 2 * p {
                    a[j1]
                } else {
                    a[j2]
                }
            });
            let y = Mat::<f64>::from_fn(n, 1, |i, _| rows[i].raw.accel[k] - rows[i].truth.accel[k]);
            let x = a_design.col_piv_qr().solve_lstsq(&y);
            for j in 0..p {
                accel_bias[k][j] = x[(j, 0)];
                accel_scale[k][j] = x[(j + p, 0)] / STANDARD_GRAVITY_M_S2;
            }
            accel_cross[k] = [
                x[(2 * p, 0)] / STANDARD_GRAVITY_M_S2,
                x[(2 * p + 1, 0)] / STANDARD_GRAVITY_M_S2,
            ];
            let fitted = &a_design * &x;
            accel_fit_rms[k] = ((0..n)
                .map(|i| (y[(i, 0)] - fitted[(i, 0)]).powi(2))
                .sum::<f64>()
                / n as f64)
                .sqrt();

            let g_design = Mat::<f64>::from_fn(n, 7, |i, j| {
                regressors(&centre, &basis, &rows[i].temperatures_c)[j]
            });
            let yg = Mat::<f64>::from_fn(n, 1, |i, _| rows[i].raw.gyro[k] - rows[i].truth.gyro[k]);
            let xg = g_design.col_piv_qr().solve_lstsq(&yg);
            for j in 0..p {
                gyro_bias[k][j] = xg[(j, 0)];
            }
        }
        Ok(TemperatureCompensation {
            centre_c: centre,
            basis,
            accel_bias,
            accel_scale,
            accel_cross,
            gyro_bias,
            accel_fit_rms_m_s2: accel_fit_rms,
        })
    }

    /// Modelled accelerometer bias (m/s²) and scale-factor error at the readings `t`.
    pub fn accel_bias_and_scale(&self, t: &[f64; 6]) -> (Vector3<f64>, Vector3<f64>) {
        let r = regressors(&self.centre_c, &self.basis, t);
        (
            Vector3::from_fn(|k, _| dot7(&self.accel_bias[k], &r)),
            Vector3::from_fn(|k, _| dot7(&self.accel_scale[k], &r)),
        )
    }

    /// Modelled gyro bias (rad/s) at the readings `t`.
    pub fn gyro_bias(&self, t: &[f64; 6]) -> Vector3<f64> {
        let r = regressors(&self.centre_c, &self.basis, t);
        Vector3::from_fn(|k, _| dot7(&self.gyro_bias[k], &r))
    }

    /// The compensated sample: the model inverted at the temperature readings `t`.
    pub fn apply(&self, raw: &ImuSample, t: &[f64; 6]) -> ImuSample {
        let (b, s) = self.accel_bias_and_scale(t);
        // The cross-axis terms use the raw other axes: their errors enter only at second order.
        ImuSample {
            gyro: raw.gyro - self.gyro_bias(t),
            accel: Vector3::from_fn(|k, _| {
                let c = self.accel_cross[k];
                let cross = c[0] * raw.accel[(k + 1) % 3] + c[1] * raw.accel[(k + 2) % 3];
                (raw.accel[k] - b[k] - cross) / (1.0 + s[k])
            }),
            ..*raw
        }
    }
}
