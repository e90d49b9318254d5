//! The sensor model's per-sample terms that change only with the temperature tick or Δt.

use super::super::params::{SensorErrorParams, STANDARD_GRAVITY_M_S2};
use super::super::process::{GaussMarkov, RandomWalk, WhiteNoise};
use super::Synthetic;
use crate::units::{arcsec_to_rad, deg_h_to_rad_s};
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
    /// Whether the angle increments are quantized and the acquisition chain is read.
    pub(super) quantize: bool,
    pub(super) acquisition: bool,
    /// Which processes are on (a process that is off draws nothing and adds zero, or a random
    /// walk its value), and the white noises' and random walks' 1σ over Δt: tested and
    /// computed here, not per sample.
    pub(super) gyro_gm_on: [bool; 3],
    pub(super) accel_gm_on: [bool; 3],
    pub(super) gyro_white: OnSigma,
    pub(super) accel_white: OnSigma,
    pub(super) gyro_random_walk: OnSigma,
    pub(super) accel_random_walk: OnSigma,
}

/// Three processes' switches and 1σ (zero where off).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct OnSigma {
    pub(super) on: [bool; 3],
    pub(super) sigma: [f64; 3],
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
            quantize: false,
            acquisition: false,
            gyro_gm_on: [false; 3],
            accel_gm_on: [false; 3],
            gyro_white: OnSigma::default(),
            accel_white: OnSigma::default(),
            gyro_random_walk: OnSigma::default(),
            accel_random_walk: OnSigma::default(),
        }
    }
}

impl Synthetic {
    /// The terms at Δt `dt` and the current temperatures; also sets the scale-factor truths.
    pub(super) fn compute_terms(&mut self, p: &SensorErrorParams, dt: f64) -> Terms {
        if dt != self.dt_s {
            self.dt_s = dt;
            self.inv_sqrt_dt = 1.0 / dt.sqrt();
        }
        let isd = self.inv_sqrt_dt;
        let sqrt_dt = dt * isd;
        let gm_on = |gm: &mut [GaussMarkov; 3]| {
            [0, 1, 2].map(|k| {
                let on = gm[k].is_on();
                if on {
                    gm[k].set_interval(dt);
                }
                on
            })
        };
        let white = |w: &[WhiteNoise; 3]| OnSigma {
            on: [0, 1, 2].map(|k| w[k].is_on()),
            sigma: [0, 1, 2].map(|k| w[k].sigma(isd)),
        };
        let walk = |w: &[RandomWalk; 3]| OnSigma {
            on: [0, 1, 2].map(|k| w[k].is_on()),
            sigma: [0, 1, 2].map(|k| w[k].step_sigma(sqrt_dt)),
        };
        let gyro_gm_on = gm_on(&mut self.gyro_gm);
        let accel_gm_on = gm_on(&mut self.accel_gm);
        // ΔT per sensor from the reference.
        let (gyro_dt_c, accel_dt_c) = match &self.temperature {
            Some(t) => {
                let c = t.true_c();
                let r = t.params().reference_c;
                (
                    Vector3::new(c[0] - r, c[1] - r, c[2] - r),
                    Vector3::new(c[3] - r, c[4] - r, c[5] - r),
                )
            }
            None => (Vector3::zeros(), Vector3::zeros()),
        };
        let mut gyro_temperature_bias = Vector3::zeros();
        for k in 0..3 {
            let g = &p.gyro[k];
            gyro_temperature_bias[k] =
                deg_h_to_rad_s(g.bias_temperature_coefficient_deg_per_h_per_c * gyro_dt_c[k]);
            self.gyro_scale_factor_error[k] = 1e-6
                * (g.scale_factor_error_ppm
                    + g.scale_factor_temperature_coefficient_ppm_per_c * gyro_dt_c[k]);
        }
        let gyro_matrix = self.gyro_misalignment
            + Matrix3::from_diagonal(&self.gyro_scale_factor_error)
            + Matrix3::identity();
        let mut t = Terms {
            dt_s: dt,
            gyro_temperature_bias,
            gyro_matrix,
            gyro_quantum_rad: arcsec_to_rad(p.gyro_angle_quantum_arcsec),
            accel_fixed_and_temperature_bias: Vector3::zeros(),
            accel_sf_ratio: Vector3::zeros(),
            mux_lag_over_dt: Vector3::zeros(),
            accel_range_m_s2: p.accel_range_g * STANDARD_GRAVITY_M_S2,
            chain_v_per_m_s2: Vector3::zeros(),
            adc_lsb_v: 0.0,
            adc_max_word: 0.0,
            quantize: p.gyro_angle_quantum_arcsec > 0.0,
            acquisition: p.acquisition.is_some(),
            gyro_gm_on,
            accel_gm_on,
            gyro_white: white(&self.gyro_white),
            accel_white: white(&self.accel_white),
            gyro_random_walk: walk(&self.gyro_random_walk),
            accel_random_walk: walk(&self.accel_random_walk),
        };
        for k in 0..3 {
            let a = &p.accel[k];
            t.accel_fixed_and_temperature_bias[k] = self.accel_fixed_bias[k]
                + a.bias_temperature_coefficient_ug_per_c
                    * 1e-6
                    * STANDARD_GRAVITY_M_S2
                    * accel_dt_c[k];
            // K_true(T)/K_cal with K_cal = K/(1 + error): Table 1's sensitivity coefficient.
            t.accel_sf_ratio[k] = (1.0 + 1e-6 * a.scale_factor_error_ppm)
                * (1.0 + 1e-6 * a.scale_factor_temperature_coefficient_ppm_per_c * accel_dt_c[k]);
            self.accel_scale_factor_error[k] = t.accel_sf_ratio[k] - 1.0;
            if let Some(acq) = &p.acquisition {
                let lag = (2 - k) as f64 * acq.mux_channel_offset_s;
                t.mux_lag_over_dt[k] = lag / dt;
                // Fig. 3: I = K_true·a/g → V = I·R·G → A/D word → the DSP divides by the
                // calibrated chain, K_cal = K_true/(K_true/K_cal) (mA/g, Table 1).
                t.chain_v_per_m_s2[k] = 1e-3 * a.scale_factor_ma_per_g / STANDARD_GRAVITY_M_S2
                    * acq.sampling_resistor_ohm
                    * acq.amplifier_gain;
                t.adc_lsb_v = 2.0 * acq.adc_full_scale_v / (1u64 << acq.adc_bits) as f64;
                t.adc_max_word = ((1u64 << (acq.adc_bits - 1)) - 1) as f64;
            }
        }
        t
    }
}
