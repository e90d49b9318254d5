//! The sensor model's per-sample terms that change only with the temperature tick or Δt.

use nalgebra::{Matrix3, Vector3};

/// What the per-sample path needs that changes only with the temperature tick or with Δt: the
/// temperature terms and the constants of the parameters. Each is computed by the operations,
/// in the order, that computed it per sample, so the samples are the same to the bit. Not
/// saved with the model (FMU state): stale (Δt NaN) until the first sample after a restore.
#[derive(Debug, Clone)]
pub(super) struct Terms {
    pub(super) dt_s: f64,
    /// FOG temperature bias (rad/s).
    pub(super) gyro_temperature_bias: Vector3<f64>,
    /// `I + M_g + diag(s_g + s_T·ΔT)`.
    pub(super) gyro_matrix: Matrix3<f64>,
    pub(super) gyro_quantum_rad: f64,
    /// Constant, turn-on and temperature accelerometer bias (m/s²).
    pub(super) accel_fixed_and_temperature_bias: Vector3<f64>,
    /// `K_true(T)/K_cal`.
    pub(super) accel_sf_ratio: Vector3<f64>,
    /// Channel `k`'s multiplexer lag over Δt.
    pub(super) mux_lag_over_dt: Vector3<f64>,
    pub(super) accel_range_m_s2: f64,
    /// The calibrated chain (V per m/s²), the A/D step (V) and the largest word.
    pub(super) chain_v_per_m_s2: Vector3<f64>,
    pub(super) adc_lsb_v: f64,
    pub(super) adc_max_word: f64,
}

impl Terms {
    pub(super) fn stale() -> Terms {
        Terms {
            dt_s: f64::NAN,
            gyro_temperature_bias: Vector3::zeros(),
            gyro_matrix: Matrix3::identity(),
            gyro_quantum_rad: 0.0,
            accel_fixed_and_temperature_bias: Vector3::zeros(),
            accel_sf_ratio: Vector3::zeros(),
            mux_lag_over_dt: Vector3::zeros(),
            accel_range_m_s2: 0.0,
            chain_v_per_m_s2: Vector3::zeros(),
            adc_lsb_v: 0.0,
            adc_max_word: 0.0,
        }
    }
}
