//! Parameters of the sensor error model, their presets and their validation.
//!
//! Two presets: [`SensorErrorParams::paper`] is what the paper's semi-physical simulation added to
//! the ideal signals (§4.2: noise with the statistics of Table 3, plus fixed biases, nothing else);
//! [`SensorErrorParams::prototype`] switches on every effect of the prototype (Fig. 1–3, Table 1)
//! with the documented defaults below. Values the paper does not give are marked *assumed*.
//!
//! **Reading of Table 3** (the paper does not define "bias stability 1σ", docs/sensor-model.md): we read
//! it the way Chinese FOG test practice quotes zero-bias stability, as the standard deviation of
//! averages of the static output (over all overlapping windows, `allan::std_of_averages`), with the averaging time
//! [`BIAS_STABILITY_AVERAGING_S`] = 30 s. 10 s is impossible: the angle random walk alone gives
//! `N/√τ` = 0.376/0.440/0.366 °/h at 10 s, above the table's 0.287/0.324/0.325 °/h; the
//! shortest averaging time that all three axes can reach is 18.5 s (Y axis). 30 s leaves the
//! bias-instability process a clear share and still gives 240 independent averages in a 2 h
//! record (about ±5 % estimation spread).
//!
//! The accelerometer column (3.46e-4 / 6.26e-4 / 7.68e-4 m/s²) is read as the **1σ of the 100 Hz
//! static samples**, i.e. white noise of `σ·√Δt` = 3.5–7.7 µg/√Hz. Reasons: the paper obtained
//! these figures from "noise data" with the mean removed, at 100 Hz (§4.2); 3.5–7.7 µg/√Hz is
//! the usual noise density of quartz-flexure accelerometers; whereas a 1σ of 35–78 µg over 30 s
//! averages would be a poor quartz accelerometer and would put the paper's M3 horizontal error of
//! 11 m out of reach (a 30 s Gauss–Markov bias of that size alone drives ±20 m of along-hole drift
//! per stand). The accelerometer bias-instability process is therefore off in both presets.

use crate::error::{check_positive, check_range, ParamError};
use nalgebra::Matrix3;

/// Averaging time of the "bias stability (1σ)" figure of Table 3 (s); see the module docs.
pub const BIAS_STABILITY_AVERAGING_S: f64 = 30.0;

/// Conventional standard gravity (m/s²), the `g` of "mA/g" and "µg" (CGPM 1901).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// Random-number stream of [`SensorErrorParams::with_random_constant_biases`] (distinct from the
/// model's own streams).
const STREAM_RANDOM_CONSTANT_BIAS: u64 = 0x70;

/// Paper Table 3, FOG angle random walk per axis (°/√h).
pub const TABLE3_ARW_DEG_PER_SQRT_H: [f64; 3] = [0.0198, 0.0232, 0.0193];
/// Paper Table 3, FOG bias stability (1σ) per axis (°/h).
pub const TABLE3_GYRO_BIAS_STABILITY_DEG_PER_H: [f64; 3] = [0.287, 0.324, 0.325];
/// Paper Table 3, accelerometer noise per axis (m/s²), read as the 1σ of the 100 Hz samples
/// (module docs).
pub const TABLE3_ACCEL_NOISE_1SIGMA_M_S2: [f64; 3] = [3.46e-4, 6.26e-4, 7.68e-4];

/// The sample rate at which Table 3's accelerometer 1σ was taken (Hz, paper §4.2).
pub const TABLE3_RATE_HZ: f64 = 100.0;

/// Correlation time of the bias-instability Gauss–Markov processes of both presets (s, assumed:
/// the paper gives none). Equal to the averaging time, which keeps consecutive 30 s averages
/// nearly independent so that a 2 h record measures the Table 3 figure to a few per cent.
pub const DEFAULT_BIAS_CORRELATION_TIME_S: f64 = 30.0;

/// Variance factor of the mean of a first-order Gauss–Markov process over `τ`, relative to the
/// process variance: `Var(mean_τ)/σ² = (2/r)·[1 − (1 − e^{−r})/r]`, `r = τ/T`
/// (Papoulis, *Probability, Random Variables and Stochastic Processes*, variance of a time average).
pub fn gauss_markov_mean_variance_factor(averaging_s: f64, correlation_time_s: f64) -> f64 {
    let r = averaging_s / correlation_time_s;
    if r < 1e-6 {
        return 1.0;
    }
    2.0 / r * (1.0 - (1.0 - (-r).exp()) / r)
}

/// Gauss–Markov 1σ that makes white noise of density `white_per_sqrt_s` (unit·√s) plus the
/// process total `target_sigma` as the 1σ of `averaging_s` averages (the Table 3 reading):
/// `target² = N²/τ + σ²·factor(τ/T)`. `None` when the white noise alone already exceeds it.
pub fn gauss_markov_sigma_for_bias_stability(
    target_sigma: f64,
    white_per_sqrt_s: f64,
    averaging_s: f64,
    correlation_time_s: f64,
) -> Option<f64> {
    let rest = target_sigma * target_sigma - white_per_sqrt_s * white_per_sqrt_s / averaging_s;
    (rest >= 0.0)
        .then(|| (rest / gauss_markov_mean_variance_factor(averaging_s, correlation_time_s)).sqrt())
}

/// One FOG axis (IEEE Std 952-1997 error terms).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FogAxisParams {
    /// Constant bias (°/h).
    pub constant_bias_deg_per_h: f64,
    /// Angle random walk `N` (°/√h): white rate noise, `σ_A(τ) = N/√τ` (IEEE 952 Annex C).
    pub arw_deg_per_sqrt_h: f64,
    /// Bias instability, as the stationary 1σ of a first-order Gauss–Markov bias (°/h).
    pub bias_instability_sigma_deg_per_h: f64,
    /// Correlation time of that Gauss–Markov bias (s).
    pub bias_correlation_time_s: f64,
    /// Scale-factor error left after calibration (ppm).
    pub scale_factor_error_ppm: f64,
    /// Bias temperature coefficient (°/h per °C, relative to the reference temperature).
    pub bias_temperature_coefficient_deg_per_h_per_c: f64,
    /// Scale-factor temperature coefficient (ppm per °C).
    pub scale_factor_temperature_coefficient_ppm_per_c: f64,
    /// Rate random walk `K` (°/h/√h): the bias wanders as a random walk, `σ_A(τ) = K·√(τ/3)`
    /// (IEEE 952 Annex C). Ageing and what the temperature model leaves; 0 = the bias is a
    /// random constant. Absent in a file = 0.
    #[serde(default)]
    pub rate_random_walk_deg_per_h_per_sqrt_h: f64,
}

/// One accelerometer axis (QZ-25A, paper Table 1 and 3).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AccelAxisParams {
    /// Constant bias (m/s²).
    pub constant_bias_m_s2: f64,
    /// White noise as a velocity random walk (m/s/√s; `σ_A(τ) = VRW/√τ`).
    pub vrw_m_per_s_per_sqrt_s: f64,
    /// Bias instability, stationary 1σ of a first-order Gauss–Markov bias (m/s²).
    pub bias_instability_sigma_m_s2: f64,
    /// Correlation time of that Gauss–Markov bias (s).
    pub bias_correlation_time_s: f64,
    /// 1σ of the bias drawn anew at each power-on (m/s²; Table 1 "bias repeatability" 100 µg).
    pub turn_on_bias_sigma_m_s2: f64,
    /// Scale factor of this unit (mA/g; Table 1: 1.2 ± 0.2 mA/g).
    pub scale_factor_ma_per_g: f64,
    /// Error of the calibrated scale factor the DSP divides by, relative to the true one (ppm).
    pub scale_factor_error_ppm: f64,
    /// Bias temperature coefficient (µg/°C; Table 1: 100 µg/°C).
    pub bias_temperature_coefficient_ug_per_c: f64,
    /// Scale-factor temperature coefficient (ppm/°C; Table 1: 100 ppm/°C).
    pub scale_factor_temperature_coefficient_ppm_per_c: f64,
    /// Acceleration random walk (m/s² per √h): the bias wanders as a random walk,
    /// `σ_A(τ) = K·√(τ/3)`; 0 = the bias is a random constant. Absent in a file = 0.
    #[serde(default)]
    pub acceleration_random_walk_m_s2_per_sqrt_h: f64,
}

/// The accelerometer acquisition chain of paper Fig. 3: current → sampling resistor → amplifier
/// → analog multiplexer → one A/D converter → FPGA. All values assumed (the paper gives none).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AcquisitionParams {
    /// Sampling resistor turning the accelerometer current into a voltage (Ω).
    pub sampling_resistor_ohm: f64,
    /// Voltage gain of the amplifier.
    pub amplifier_gain: f64,
    /// A/D converter input range ±full scale (V).
    pub adc_full_scale_v: f64,
    /// A/D converter word width (bits, two's complement over ±full scale).
    pub adc_bits: u32,
    /// Time between the conversions of consecutive multiplexer channels (s). The FPGA converts
    /// x, y, z in that order and stamps the frame at the z conversion, so x is sampled
    /// `2·offset` and y `offset` before the frame time.
    pub mux_channel_offset_s: f64,
}

/// Six temperature sensors and the self-heating profile of the tool (paper §2.1: "the
/// temperature data is obtained by the slow self-heating"). Locations 0–2 sit at the X/Y/Z
/// fibre coils, 3–5 at the X/Y/Z accelerometers; each sensor's drift follows its location.
/// Location `i` has temperature
/// `T_i(t) = ambient + ramp·t + rise_i·(1 − e^{−t/τ_i})` (first-order warm-up after power-on,
/// plus a linear rise standing for the geothermal gradient met while the tool goes down).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TemperatureParams {
    /// Ambient temperature at power-on (°C).
    pub ambient_c: f64,
    /// Linear rise with time, e.g. geothermal gradient × rate of penetration (°C/h).
    pub ramp_c_per_h: f64,
    /// Self-heating rise of each location (°C).
    pub self_heating_rise_c: [f64; 6],
    /// Self-heating time constant of each location (s).
    pub self_heating_time_constant_s: [f64; 6],
    /// Temperature at which biases and scale factors take their nominal values (°C).
    pub reference_c: f64,
    /// White noise of each temperature reading (°C, 1σ).
    pub sensor_noise_c: f64,
    /// Resolution of the temperature readings (°C; 0 = not quantized).
    pub sensor_resolution_c: f64,
}

/// Every parameter of the sensor error model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorErrorParams {
    /// Nominal output rate (Hz).
    pub sample_rate_hz: f64,
    /// FOG X, Y, Z.
    pub gyro: [FogAxisParams; 3],
    /// FOG axis misalignment: off-diagonal small angles (rad) of `ω_meas = (I + M)·ω`
    /// (row = sensor axis, column = body axis; the diagonal is ignored).
    pub gyro_misalignment_rad: Matrix3<f64>,
    /// FOG output quantum of the angle increment (arcsec; 0 = not quantized).
    pub gyro_angle_quantum_arcsec: f64,
    /// Accelerometers X, Y, Z.
    pub accel: [AccelAxisParams; 3],
    /// Accelerometer axis misalignment, as for the gyro (rad).
    pub accel_misalignment_rad: Matrix3<f64>,
    /// Accelerometer input range ± (g; Table 1: 15 g). Beyond it the output is clipped and flagged.
    pub accel_range_g: f64,
    /// The acquisition chain (multiplexer skew, A/D quantization); `None` = ideal read-out.
    pub acquisition: Option<AcquisitionParams>,
    /// Temperature model; `None` = the tool stays at the reference temperature (no drift).
    pub temperature: Option<TemperatureParams>,
}

impl SensorErrorParams {
    /// The paper's semi-physical setup (§4.2): Table 3 noise (under the reading of the module
    /// docs) plus fixed biases FOG 0.2 °/h and accelerometer 1.0e-3 m/s² on every axis; no scale
    /// factor, misalignment, temperature, quantization or acquisition effects.
    pub fn paper() -> Self {
        let mut gyro = [FogAxisParams {
            constant_bias_deg_per_h: 0.2,
            arw_deg_per_sqrt_h: 0.0,
            bias_instability_sigma_deg_per_h: 0.0,
            bias_correlation_time_s: DEFAULT_BIAS_CORRELATION_TIME_S,
            scale_factor_error_ppm: 0.0,
            bias_temperature_coefficient_deg_per_h_per_c: 0.0,
            scale_factor_temperature_coefficient_ppm_per_c: 0.0,
            // §4.2: the paper's biases are fixed: random constants, no drift.
            rate_random_walk_deg_per_h_per_sqrt_h: 0.0,
        }; 3];
        let mut accel = [AccelAxisParams {
            constant_bias_m_s2: 1.0e-3,
            vrw_m_per_s_per_sqrt_s: 0.0,
            bias_instability_sigma_m_s2: 0.0,
            bias_correlation_time_s: DEFAULT_BIAS_CORRELATION_TIME_S,
            turn_on_bias_sigma_m_s2: 0.0,
            scale_factor_ma_per_g: 1.2,
            scale_factor_error_ppm: 0.0,
            bias_temperature_coefficient_ug_per_c: 0.0,
            scale_factor_temperature_coefficient_ppm_per_c: 0.0,
            acceleration_random_walk_m_s2_per_sqrt_h: 0.0,
        }; 3];
        for k in 0..3 {
            let g = &mut gyro[k];
            g.arw_deg_per_sqrt_h = TABLE3_ARW_DEG_PER_SQRT_H[k];
            // N in °/h·√s = N in °/√h × 60 (√h = 60 √s).
            g.bias_instability_sigma_deg_per_h = gauss_markov_sigma_for_bias_stability(
                TABLE3_GYRO_BIAS_STABILITY_DEG_PER_H[k],
                g.arw_deg_per_sqrt_h * 60.0,
                BIAS_STABILITY_AVERAGING_S,
                g.bias_correlation_time_s,
            )
            .unwrap_or(0.0);
            // White noise whose 100 Hz samples have Table 3's 1σ: VRW = σ·√Δt.
            accel[k].vrw_m_per_s_per_sqrt_s =
                TABLE3_ACCEL_NOISE_1SIGMA_M_S2[k] / TABLE3_RATE_HZ.sqrt();
        }
        SensorErrorParams {
            sample_rate_hz: 100.0,
            gyro,
            gyro_misalignment_rad: Matrix3::zeros(),
            gyro_angle_quantum_arcsec: 0.0,
            accel,
            accel_misalignment_rad: Matrix3::zeros(),
            accel_range_g: 15.0,
            acquisition: None,
            temperature: None,
        }
    }

    /// Everything on: the paper's noise and biases plus scale-factor errors, misalignment,
    /// quantization, the acquisition chain, turn-on bias repeatability and temperature drift.
    /// Values not in the paper are assumed (typical of the sensor class) and listed here.
    pub fn prototype() -> Self {
        let mut p = Self::paper();
        // Assumed: residual scale-factor errors after calibration, a few tens of ppm.
        let gyro_sf_ppm = [30.0, -20.0, 25.0];
        // Assumed: FOG temperature sensitivity of a well-compensated coil.
        let gyro_bias_tc = [0.010, -0.008, 0.012];
        let gyro_sf_tc_ppm = [5.0, 4.0, -6.0];
        // Assumed: units within the 1.2 ± 0.2 mA/g tolerance of Table 1.
        let accel_sf_ma_per_g = [1.25, 1.15, 1.22];
        let accel_sf_ppm = [50.0, -40.0, 60.0];
        // Table 1 gives the magnitudes (100 µg/°C, 100 ppm/°C); the signs are assumed.
        let accel_bias_tc = [100.0, -100.0, 100.0];
        let accel_sf_tc = [100.0, 100.0, -100.0];
        for k in 0..3 {
            p.gyro[k].scale_factor_error_ppm = gyro_sf_ppm[k];
            p.gyro[k].bias_temperature_coefficient_deg_per_h_per_c = gyro_bias_tc[k];
            p.gyro[k].scale_factor_temperature_coefficient_ppm_per_c = gyro_sf_tc_ppm[k];
            let a = &mut p.accel[k];
            a.scale_factor_ma_per_g = accel_sf_ma_per_g[k];
            a.scale_factor_error_ppm = accel_sf_ppm[k];
            a.bias_temperature_coefficient_ug_per_c = accel_bias_tc[k];
            a.scale_factor_temperature_coefficient_ppm_per_c = accel_sf_tc[k];
            // Table 1: bias repeatability 100 µg.
            a.turn_on_bias_sigma_m_s2 = 100.0e-6 * STANDARD_GRAVITY_M_S2;
            // Assumed: slow drift over hours (ageing, what the temperature model leaves),
            // 0.05 °/h and 2e-5 m/s² (2 µg) in an hour.
            p.gyro[k].rate_random_walk_deg_per_h_per_sqrt_h = 0.05;
            p.accel[k].acceleration_random_walk_m_s2_per_sqrt_h = 2.0e-5;
        }
        // Assumed: 10–20 arcsec non-orthogonality of the mounting.
        let arcsec = crate::units::RAD_PER_ARCSEC;
        p.gyro_misalignment_rad =
            Matrix3::new(0.0, 12.0, -8.0, 10.0, 0.0, 15.0, -9.0, 11.0, 0.0) * arcsec;
        p.accel_misalignment_rad =
            Matrix3::new(0.0, -14.0, 10.0, 12.0, 0.0, -16.0, 8.0, 13.0, 0.0) * arcsec;
        // Assumed: 0.01″ angle-increment quantum of the FOG digital output.
        p.gyro_angle_quantum_arcsec = 0.01;
        // Assumed chain: 100 Ω × gain 2 gives 0.24 V/g at 1.2 mA/g, so ±15 g of a 1.4 mA/g unit
        // (the top of the tolerance) stays inside ±5 V; 24-bit words give a 0.6 µV (≈ 2.5 µg)
        // step; three conversions spread evenly over the 10 ms frame.
        p.acquisition = Some(AcquisitionParams {
            sampling_resistor_ohm: 100.0,
            amplifier_gain: 2.0,
            adc_full_scale_v: 5.0,
            adc_bits: 24,
            mux_channel_offset_s: 1.0 / 300.0,
        });
        // Assumed: power-on at 25 °C, the FOG coils near the light source warm most, the
        // accelerometers less; 3 °C/100 m at 24 m/h of penetration ≈ 0.72 °C/h.
        p.temperature = Some(TemperatureParams {
            ambient_c: 25.0,
            ramp_c_per_h: 0.72,
            self_heating_rise_c: [14.0, 13.0, 15.0, 9.0, 10.0, 8.5],
            self_heating_time_constant_s: [1500.0, 1700.0, 1400.0, 2200.0, 2000.0, 2500.0],
            reference_c: 25.0,
            sensor_noise_c: 0.02,
            sensor_resolution_c: 0.0625,
        });
        p
    }

    /// The same model with constant biases drawn at random, each axis `N(0, b²)` with `b` the
    /// preset's constant bias: the "random constant" the filter assumes, for consistency (NEES)
    /// checks over many seeds. Seeded on its own stream, so the noise of `seed` is unchanged.
    pub fn with_random_constant_biases(&self, seed: u64) -> Self {
        let mut normal =
            crate::sensor::process::NormalStream::new(seed, STREAM_RANDOM_CONSTANT_BIAS);
        let mut p = *self;
        for k in 0..3 {
            p.gyro[k].constant_bias_deg_per_h *= normal.draw();
        }
        for k in 0..3 {
            p.accel[k].constant_bias_m_s2 *= normal.draw();
        }
        p
    }

    /// Checks every parameter; the error names the field and the accepted range.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("sample_rate_hz", self.sample_rate_hz, 1.0e5, "Hz")?;
        let axis = ["x", "y", "z"];
        for (k, g) in self.gyro.iter().enumerate() {
            let n = |f: &str| format!("gyro[{}].{f}", axis[k]);
            check_range(
                &n("constant_bias_deg_per_h"),
                g.constant_bias_deg_per_h,
                -3600.0,
                3600.0,
                "deg/h",
            )?;
            check_range(
                &n("arw_deg_per_sqrt_h"),
                g.arw_deg_per_sqrt_h,
                0.0,
                100.0,
                "deg/sqrt(h)",
            )?;
            check_range(
                &n("bias_instability_sigma_deg_per_h"),
                g.bias_instability_sigma_deg_per_h,
                0.0,
                3600.0,
                "deg/h",
            )?;
            check_positive(
                &n("bias_correlation_time_s"),
                g.bias_correlation_time_s,
                1.0e9,
                "s",
            )?;
            check_range(
                &n("scale_factor_error_ppm"),
                g.scale_factor_error_ppm,
                -1.0e5,
                1.0e5,
                "ppm",
            )?;
            check_range(
                &n("bias_temperature_coefficient_deg_per_h_per_c"),
                g.bias_temperature_coefficient_deg_per_h_per_c,
                -100.0,
                100.0,
                "deg/h/degC",
            )?;
            check_range(
                &n("scale_factor_temperature_coefficient_ppm_per_c"),
                g.scale_factor_temperature_coefficient_ppm_per_c,
                -1.0e4,
                1.0e4,
                "ppm/degC",
            )?;
            check_range(
                &n("rate_random_walk_deg_per_h_per_sqrt_h"),
                g.rate_random_walk_deg_per_h_per_sqrt_h,
                0.0,
                100.0,
                "deg/h/sqrt(h)",
            )?;
        }
        for (k, a) in self.accel.iter().enumerate() {
            let n = |f: &str| format!("accel[{}].{f}", axis[k]);
            check_range(
                &n("constant_bias_m_s2"),
                a.constant_bias_m_s2,
                -10.0,
                10.0,
                "m/s^2",
            )?;
            check_range(
                &n("vrw_m_per_s_per_sqrt_s"),
                a.vrw_m_per_s_per_sqrt_s,
                0.0,
                1.0,
                "m/s/sqrt(s)",
            )?;
            check_range(
                &n("bias_instability_sigma_m_s2"),
                a.bias_instability_sigma_m_s2,
                0.0,
                10.0,
                "m/s^2",
            )?;
            check_positive(
                &n("bias_correlation_time_s"),
                a.bias_correlation_time_s,
                1.0e9,
                "s",
            )?;
            check_range(
                &n("turn_on_bias_sigma_m_s2"),
                a.turn_on_bias_sigma_m_s2,
                0.0,
                10.0,
                "m/s^2",
            )?;
            // Table 1: 1.2 ± 0.2 mA/g.
            check_range(
                &n("scale_factor_ma_per_g"),
                a.scale_factor_ma_per_g,
                1.0,
                1.4,
                "mA/g",
            )?;
            check_range(
                &n("scale_factor_error_ppm"),
                a.scale_factor_error_ppm,
                -1.0e5,
                1.0e5,
                "ppm",
            )?;
            check_range(
                &n("bias_temperature_coefficient_ug_per_c"),
                a.bias_temperature_coefficient_ug_per_c,
                -1.0e4,
                1.0e4,
                "ug/degC",
            )?;
            check_range(
                &n("scale_factor_temperature_coefficient_ppm_per_c"),
                a.scale_factor_temperature_coefficient_ppm_per_c,
                -1.0e4,
                1.0e4,
                "ppm/degC",
            )?;
            check_range(
                &n("acceleration_random_walk_m_s2_per_sqrt_h"),
                a.acceleration_random_walk_m_s2_per_sqrt_h,
                0.0,
                1.0,
                "m/s^2/sqrt(h)",
            )?;
        }
        for (name, m) in [
            ("gyro_misalignment_rad", &self.gyro_misalignment_rad),
            ("accel_misalignment_rad", &self.accel_misalignment_rad),
        ] {
            for i in 0..3 {
                for j in 0..3 {
                    check_range(&format!("{name}[{i}][{j}]"), m[(i, j)], -0.1, 0.1, "rad")?;
                }
            }
        }
        check_range(
            "gyro_angle_quantum_arcsec",
            self.gyro_angle_quantum_arcsec,
            0.0,
            3600.0,
            "arcsec",
        )?;
        check_positive("accel_range_g", self.accel_range_g, 1000.0, "g")?;
        if let Some(q) = &self.acquisition {
            check_positive(
                "acquisition.sampling_resistor_ohm",
                q.sampling_resistor_ohm,
                1.0e6,
                "ohm",
            )?;
            check_positive("acquisition.amplifier_gain", q.amplifier_gain, 1.0e4, "")?;
            check_positive(
                "acquisition.adc_full_scale_v",
                q.adc_full_scale_v,
                100.0,
                "V",
            )?;
            if !(8..=32).contains(&q.adc_bits) {
                return Err(ParamError::new(
                    "acquisition.adc_bits",
                    q.adc_bits,
                    "8 to 32 bits",
                ));
            }
            // Three conversions must fit in one frame.
            let frame_s = 1.0 / self.sample_rate_hz;
            check_range(
                "acquisition.mux_channel_offset_s",
                q.mux_channel_offset_s,
                0.0,
                frame_s / 2.0,
                "s (half a sample interval at most)",
            )?;
        }
        if let Some(t) = &self.temperature {
            check_range("temperature.ambient_c", t.ambient_c, -40.0, 175.0, "degC")?;
            check_range(
                "temperature.ramp_c_per_h",
                t.ramp_c_per_h,
                -100.0,
                100.0,
                "degC/h",
            )?;
            for i in 0..6 {
                check_range(
                    &format!("temperature.self_heating_rise_c[{i}]"),
                    t.self_heating_rise_c[i],
                    -50.0,
                    100.0,
                    "degC",
                )?;
                check_positive(
                    &format!("temperature.self_heating_time_constant_s[{i}]"),
                    t.self_heating_time_constant_s[i],
                    1.0e7,
                    "s",
                )?;
            }
            check_range(
                "temperature.reference_c",
                t.reference_c,
                -40.0,
                175.0,
                "degC",
            )?;
            check_range(
                "temperature.sensor_noise_c",
                t.sensor_noise_c,
                0.0,
                10.0,
                "degC",
            )?;
            check_range(
                "temperature.sensor_resolution_c",
                t.sensor_resolution_c,
                0.0,
                10.0,
                "degC",
            )?;
        }
        Ok(())
    }
}
