//! The sensors' response to vibration (field effect `sensor-vibration`, docs/field.md "Sensor
//! vibration effects"), drawn per run from the trajectory's field parameters and seed.
//!
//! - **Accelerometer vibration rectification**: a pendulous accelerometer's second-order
//!   response turns vibration into a bias, `b_k = K_k · ⟨a_k²⟩`, with `⟨a_k²⟩` the interval's mean
//!   square of the vibratory acceleration along axis `k` (the tones' and the shocks', from the
//!   trajectory: [`crate::scenario::Epoch::vibration_mean_square`]) and `K_k = σ_VRE · N(0, 1)`
//!   per axis.
//! - **FOG g-sensitivity**: `b_ω = G f^b`, `f^b` the specific force (gravity included). A FOG
//!   triad has no spin axis, so we read the two OWSG terms as: the **in-phase** part `G_kk`
//!   (GXY-G1) couples each gyro to the specific force along its own input axis, the
//!   **quadrature** part `G_kj, j ≠ k` (GXY-G4) to the two axes across it; nine coefficients,
//!   each `σ · N(0, 1)`. `G` is linear, so its interval mean is `G` times the sample's mean
//!   specific force, exactly.
//!
//! Both are applied at the sensor model's input, as input-referred biases (the model's own
//! biases enter the same way, `ã = K(f + b)`): the model's range, saturation flags, A/D chain
//! and quantization then act on them, and the noise sources (synthetic, recorded, none) all get
//! them. The g-sensitivity is **compensable**: a DSP that knows a calibrated coefficient `Ĝ`
//! removes `Ĝ f̃` with the *measured* specific force `f̃`; with `Ĝ = κ G` (`κ` the parameter
//! `gyro_g_compensation`) the residual is `(1 − κ) G f + κ G (f − f̃)`. The rectification is not
//! compensable from the outputs (an interval mean carries no mean square), so it stays.

use super::params::STANDARD_GRAVITY_M_S2;
use super::ImuSample;
use crate::scenario::field::{stream, FieldParams};
use crate::sensor::process::NormalStream;
use crate::units::deg_h_to_rad_s;
use nalgebra::{Matrix3, Vector3};

/// One run's vibration sensitivities (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VibrationSensitivity {
    /// Rectification coefficient per accelerometer axis (m/s² per (m/s²)²).
    pub accel_vre: Vector3<f64>,
    /// g-sensitivity (rad/s per m/s²): row = gyro, column = specific-force axis.
    pub gyro_g: Matrix3<f64>,
    /// The DSP's calibrated coefficient `Ĝ = κ G` (zero: no compensation).
    pub gyro_g_compensation: Matrix3<f64>,
}

impl VibrationSensitivity {
    /// The draws of `field`'s sensor-vibration magnitudes from `seed`; `None` when they are 0.
    pub fn draw(field: &FieldParams, seed: u64) -> Option<Self> {
        let vre = field.accel_vre_ug_per_g2;
        let (g1, g4) = (
            field.gyro_g_sensitivity_deg_per_h_per_g,
            field.gyro_g_quadrature_deg_per_h_per_g,
        );
        if vre == 0.0 && g1 == 0.0 && g4 == 0.0 {
            return None;
        }
        let g = STANDARD_GRAVITY_M_S2;
        // µg/g² → (m/s²)/(m/s²)²: 1e-6 g / g².
        let mut s = NormalStream::new(seed, stream::ACCEL_VRE);
        let accel_vre = Vector3::from_fn(|_, _| vre * 1e-6 / g * s.draw());
        let mut in_phase = NormalStream::new(seed, stream::GYRO_G);
        let mut quadrature = NormalStream::new(seed, stream::GYRO_G_QUADRATURE);
        // Row-major draws: the diagonal from the in-phase stream, the rest from the quadrature's.
        let mut gyro_g = Matrix3::zeros();
        for r in 0..3 {
            for c in 0..3 {
                let (sigma, z) = if r == c {
                    (g1, in_phase.draw())
                } else {
                    (g4, quadrature.draw())
                };
                gyro_g[(r, c)] = deg_h_to_rad_s(sigma) / g * z;
            }
        }
        Some(VibrationSensitivity {
            accel_vre,
            gyro_g,
            gyro_g_compensation: gyro_g * field.gyro_g_compensation,
        })
    }

    /// The ideal sample with the vibration-induced biases added at the sensor's input, for the
    /// interval's mean-square vibratory acceleration `mean_square` (body, m²/s⁴).
    pub fn apply(&self, ideal: &ImuSample, mean_square: &Vector3<f64>) -> ImuSample {
        ImuSample {
            gyro: ideal.gyro + self.gyro_g * ideal.accel,
            accel: ideal.accel + self.accel_vre.component_mul(mean_square),
            ..*ideal
        }
    }

    /// The reading `sensor` makes of `ideal` with the sensitivities `this` (none: the sensor
    /// alone): the biases at its input ([`VibrationSensitivity::apply`]), the compensation at
    /// its output.
    pub fn read(
        this: Option<&Self>,
        ideal: &ImuSample,
        mean_square: &Vector3<f64>,
        sensor: impl FnOnce(&ImuSample) -> ImuSample,
    ) -> ImuSample {
        match this {
            None => sensor(ideal),
            Some(s) => s.compensate(&sensor(&s.apply(ideal, mean_square))),
        }
    }

    /// The DSP's g-sensitivity compensation of a reading, from its own specific force.
    pub fn compensate(&self, reading: &ImuSample) -> ImuSample {
        if self.gyro_g_compensation == Matrix3::zeros() {
            return *reading;
        }
        ImuSample {
            gyro: reading.gyro - self.gyro_g_compensation * reading.accel,
            ..*reading
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::field::FieldEffect;

    fn sensor_only() -> FieldParams {
        FieldParams::field().only(&[FieldEffect::SensorVibration])
    }

    #[test]
    fn none_without_magnitudes() {
        assert!(VibrationSensitivity::draw(&FieldParams::ideal(), 1).is_none());
        let depth = FieldParams::field().only(&[FieldEffect::Depth]);
        assert!(VibrationSensitivity::draw(&depth, 1).is_none());
    }

    /// Over many seeds: each coefficient has its 1σ (in its unit) and mean 0.
    #[test]
    fn coefficients_have_their_sigmas() {
        let p = sensor_only();
        let n = 3000;
        let g = STANDARD_GRAVITY_M_S2;
        let (mut vre, mut diag, mut off) = (0.0, 0.0, 0.0);
        let mut mean = 0.0;
        for seed in 0..n {
            let s = VibrationSensitivity::draw(&p, seed).unwrap();
            for k in 0..3 {
                let z = s.accel_vre[k] * g / 1e-6 / p.accel_vre_ug_per_g2;
                vre += z * z;
                mean += z;
                for c in 0..3 {
                    let x = s.gyro_g[(k, c)] * g / deg_h_to_rad_s(1.0);
                    if k == c {
                        diag += (x / p.gyro_g_sensitivity_deg_per_h_per_g).powi(2);
                    } else {
                        off += (x / p.gyro_g_quadrature_deg_per_h_per_g).powi(2);
                    }
                }
            }
        }
        let n = n as f64;
        // Variances of 9000, 9000 and 18000 unit normals: 1σ 0.015, 0.015, 0.011.
        assert!((vre / (3.0 * n) - 1.0).abs() < 0.06, "{}", vre / (3.0 * n));
        assert!(
            (diag / (3.0 * n) - 1.0).abs() < 0.06,
            "{}",
            diag / (3.0 * n)
        );
        assert!((off / (6.0 * n) - 1.0).abs() < 0.05, "{}", off / (6.0 * n));
        assert!((mean / (3.0 * n)).abs() < 0.05);
    }

    /// The biases are the model's formulas; compensation leaves `(1 − κ) G f + κ G (f − f̃)`.
    #[test]
    fn biases_and_the_compensation_residual() {
        let mut p = sensor_only();
        p.gyro_g_compensation = 0.9;
        let s = VibrationSensitivity::draw(&p, 4).unwrap();
        let ideal = ImuSample {
            time: 1.0,
            dt: 0.01,
            gyro: Vector3::new(1e-5, -2e-5, 3e-5),
            accel: Vector3::new(0.5, 9.0, 3.0),
        };
        let ms = Vector3::new(4.0, 0.5, 9.0);
        let out = s.apply(&ideal, &ms);
        for k in 0..3 {
            assert_eq!(out.accel[k], ideal.accel[k] + s.accel_vre[k] * ms[k]);
        }
        assert_eq!(out.gyro, ideal.gyro + s.gyro_g * ideal.accel);
        // A reading whose accelerometers are off by 1e-3 m/s² on every axis.
        let reading = ImuSample {
            accel: out.accel + Vector3::repeat(1e-3),
            ..out
        };
        let fixed = s.compensate(&reading);
        let f_meas = reading.accel;
        let want =
            ideal.gyro + s.gyro_g * ideal.accel * 0.1 + 0.9 * s.gyro_g * (ideal.accel - f_meas);
        assert!(
            (fixed.gyro - want).norm() < 1e-18,
            "{}",
            (fixed.gyro - want).norm()
        );
        // The residual is a tenth of the uncompensated bias, plus the measured force's error.
        let before = (out.gyro - ideal.gyro).norm();
        let after = (fixed.gyro - ideal.gyro).norm();
        assert!(
            after < 0.11 * before && after > 0.05 * before,
            "{before} {after}"
        );
    }
}
