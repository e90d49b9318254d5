//! All filter tuning in one place: the process noise, the initial covariance, the aiding noise
//! and the gate, derived from the sensor model, the tool's vibration or a recording.

use crate::error::ParamError;
use crate::filter::error_state::LocalMetres;
use crate::filter::model::{StateMat, StateVec, ACC, ATT, GM, GYR, POS, VEL};
use crate::filter::ProcessNoise;
use crate::nav::earth::Position;
use crate::scenario::VibrationParams;
use crate::sensor::{FixedBias, RecordedNoise, SensorErrorParams};
use crate::units;

/// The aiding σ of [`FilterTuning`] (ZUPT, NHC, pipe speed) are those of measurements taken at
/// this rate (Hz). The filter applies them at its own rate with the variance scaled by
/// `reference / rate`, so the information per second, and hence the estimate, does not depend on
/// the filter rate (white measurement noise of fixed density).
pub const AIDING_REFERENCE_RATE_HZ: f64 = 10.0;

/// 1σ of the initial error state (the tie-in).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InitialSigma {
    pub position_m: f64,
    pub velocity_m_s: f64,
    /// Inclination/toolface part of the misalignment (east and north components).
    pub tilt_rad: f64,
    /// Heading (up) component of the misalignment.
    pub heading_rad: f64,
    pub accel_bias_m_s2: f64,
    pub gyro_bias_rad_s: f64,
}

/// All filter tuning in one place: process noise, initial covariance, measurement noise, gate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilterTuning {
    /// Covariance propagation and aiding rate (Hz); the INS runs at the sample rate.
    pub filter_rate_hz: f64,
    pub process: ProcessNoise,
    pub initial: InitialSigma,
    /// ZUPT: residual velocity of a tool standing in the hole (m/s, 1σ at
    /// [`AIDING_REFERENCE_RATE_HZ`]).
    pub zupt_sigma_m_s: f64,
    /// NHC: lateral velocity of the drilling tool, vibration (m/s, 1σ at the reference rate).
    pub nhc_sigma_m_s: f64,
    /// M2: misfit of the stand's mean speed to the instantaneous speed along the axis (m/s, 1σ
    /// at the reference rate).
    pub pipe_speed_axial_sigma_m_s: f64,
    /// M4: misfit of the stand's mean drilling speed to the speed along the axis (m/s, 1σ at the
    /// reference rate).
    pub axial_speed_sigma_m_s: f64,
    /// Measurement error of one pipe in the tally (m). The MCM station's uncertainty is this,
    /// accumulated over the stands, plus the survey angles' effect (see [`Engine`]'s station
    /// update).
    pub pipe_tally_sigma_m: f64,
    /// Innovation gate: reject when the normalised innovation exceeds the χ² quantile at
    /// probability `1 − 1e-4` (scaled by this factor; 1 = the quantile itself).
    pub gate_scale: f64,
    /// The field states and robust aiding ([`super::field`]); `None` is the ideal hole's filter.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub field: Option<super::field::FieldTuning>,
}

/// Gyro-bias random walk a vibrating tool's filter allows for (rad/s/√s; 0.05 °/h in an hour,
/// see [`FilterTuning::for_tool`]).
pub const VIBRATING_TOOL_GYRO_BIAS_RW: f64 = 0.05 * crate::units::RAD_S_PER_DEG_H / 60.0;
/// Accelerometer-bias random walk a vibrating tool's filter allows for (m/s²/√s; 2e-5 m/s² in
/// an hour).
pub const VIBRATING_TOOL_ACCEL_BIAS_RW: f64 = 2.0e-5 / 60.0;

/// The sensor model's bias random walks, the largest axis' (gyro rad/s/√s, accelerometer
/// m/s²/√s).
fn sensor_bias_random_walks(sensor: &SensorErrorParams) -> (f64, f64) {
    // °/h/√h and m/s²/√h → per √s (1 √h = 60 √s).
    let gyro = sensor.gyro.iter().fold(0.0, |m: f64, g| {
        m.max(units::deg_h_sqrt_h_to_rad_s_sqrt_s(
            g.rate_random_walk_deg_per_h_per_sqrt_h,
        ))
    });
    let accel = sensor.accel.iter().fold(0.0, |m: f64, a| {
        m.max(units::per_sqrt_h_to_per_sqrt_s(
            a.acceleration_random_walk_m_s2_per_sqrt_h,
        ))
    });
    (gyro, accel)
}

/// The NHC noise of a tool that does not vibrate (m/s, see [`FilterTuning::for_tool`]).
pub const NHC_FLOOR_M_S: f64 = 1e-4;
/// The ZUPT noise of a tool that does not vibrate (m/s, see [`FilterTuning::for_tool`]).
pub const ZUPT_FLOOR_M_S: f64 = 1e-4;

impl Default for FilterTuning {
    /// Tuned to the paper's sensor setup ([`FilterTuning::for_sensor`] of
    /// [`SensorErrorParams::paper`]).
    fn default() -> Self {
        Self::for_sensor(&SensorErrorParams::paper())
    }
}

impl FilterTuning {
    /// Tuning derived from the sensor error model, so the filter assumes the physics it is given.
    /// White noise passes through; the FOGs' first-order Gauss–Markov bias instability is the
    /// filter's `β` states with the same σ and correlation time ([`crate::filter::model`]); the
    /// accelerometers' (zero in the paper's set-up) enters as extra white noise of density
    /// `√(2T)·σ` (its low-frequency spectrum; Gelb, *Applied Optimal Estimation*, Table 3.8-1).
    /// The constant biases are the 1σ of the bias states (the paper's fixed biases are 1σ draws);
    /// their random walks are the sensor's, at least those of a vibrating tool (see
    /// [`FilterTuning::for_tool`]), since this tuning's ZUPT and NHC assume one.
    pub fn for_sensor(sensor: &SensorErrorParams) -> Self {
        let deg = std::f64::consts::PI / 180.0;
        let mut gyro_axes = [0.0; 3];
        let mut accel_axes = [0.0; 3];
        let mut gyro_bias: f64 = 0.0;
        let mut accel_bias: f64 = 0.0;
        let mut gyro_gm_sigma = [0.0; 3];
        let mut gyro_gm_time_s = [0.0; 3];
        let (gyro_bias_rw, accel_bias_rw) = sensor_bias_random_walks(sensor);
        for k in 0..3 {
            let g = &sensor.gyro[k];
            gyro_axes[k] = units::deg_sqrt_h_to_rad_sqrt_s(g.arw_deg_per_sqrt_h);
            gyro_gm_sigma[k] = units::deg_h_to_rad_s(g.bias_instability_sigma_deg_per_h);
            gyro_gm_time_s[k] = g.bias_correlation_time_s;
            gyro_bias = gyro_bias.max(units::deg_h_to_rad_s(g.constant_bias_deg_per_h.abs()));
            let a = &sensor.accel[k];
            let s = a.bias_instability_sigma_m_s2;
            accel_axes[k] =
                (a.vrw_m_per_s_per_sqrt_s.powi(2) + 2.0 * a.bias_correlation_time_s * s * s).sqrt();
            accel_bias = accel_bias
                .max((a.constant_bias_m_s2.powi(2) + a.turn_on_bias_sigma_m_s2.powi(2)).sqrt());
        }
        // Each axis keeps its own density (the largest is the scalar, the others its fractions):
        // the paper's x accelerometer is 2.2x quieter than its z, and a filter that gives every
        // axis the worst one's noise over-states the tilt uncertainty.
        let largest = |v: &[f64; 3]| v.iter().cloned().fold(0.0, f64::max);
        let (gyro_arw, accel_vrw) = (largest(&gyro_axes), largest(&accel_axes));
        let fraction = |v: [f64; 3], m: f64| v.map(|x| if m > 0.0 { x / m } else { 1.0 });
        FilterTuning {
            // Far above the error dynamics' bandwidth (Schuler period 84 min); the aiding noise
            // is rate-independent (see AIDING_REFERENCE_RATE_HZ). 5 Hz would save 10 % of a
            // run's time but costs ~5 % of M3's horizontal accuracy (velocity noise between
            // updates), so 10 Hz.
            filter_rate_hz: 10.0,
            process: ProcessNoise {
                gyro_arw,
                accel_vrw,
                // At least the drift a vibrating tool's errors look like (the tuning's NHC and
                // ZUPT noise assume one); `for_tool` of a still tool keeps the sensor's own.
                gyro_bias_rw: gyro_bias_rw.max(VIBRATING_TOOL_GYRO_BIAS_RW),
                accel_bias_rw: accel_bias_rw.max(VIBRATING_TOOL_ACCEL_BIAS_RW),
                gyro_axis_scale: fraction(gyro_axes, gyro_arw),
                accel_axis_scale: fraction(accel_axes, accel_vrw),
                gyro_gm_sigma,
                gyro_gm_time_s,
            },
            initial: InitialSigma {
                position_m: 0.01,
                velocity_m_s: 1e-3,
                tilt_rad: 0.005 * deg,
                heading_rad: 0.02 * deg,
                accel_bias_m_s2: accel_bias.max(1e-5),
                gyro_bias_rad_s: gyro_bias.max(units::deg_h_to_rad_s(0.01)),
            },
            // A tool standing in the hole; mud pumps keep it from perfect rest.
            zupt_sigma_m_s: 1e-3,
            // Lateral vibration of the drilling tool.
            nhc_sigma_m_s: 5e-3,
            // The stand's mean speed differs from the speed by ~20 % while drilling and by all
            // of it while stopped; as white noise this is only an approximation (see survey docs).
            pipe_speed_axial_sigma_m_s: 1e-2,
            // An automatic driller holds the rate of penetration to ~1 % of the stand's mean;
            // that misfit persists over the stand (T ≈ 300 s), so as white noise at the
            // reference rate r it is σ_b·√(T·r) = 1 % × 2 m/min × √3000 ≈ 0.018 m/s, which gives
            // the along-hole position the same variance at the stand's end as the persistent
            // misfit does.
            axial_speed_sigma_m_s: 0.01 * (2.0 / 60.0) * (300.0 * AIDING_REFERENCE_RATE_HZ).sqrt(),
            // A steel tape on a 10 m pipe, and its stretch under load: 5 mm.
            pipe_tally_sigma_m: 0.005,
            gate_scale: 1.0,
            field: None,
        }
    }

    /// [`FilterTuning::for_sensor`] with the ZUPT and NHC noise set to the vibration the tool
    /// actually has (`VibrationParams`: its RMS velocity at rest and laterally while drilling),
    /// down to floors for what remains on a tool that does not vibrate at all: the lateral
    /// velocity a 0.1° misalignment of the IMU to the tool axis makes at 2 m/min (6e-5 m/s),
    /// rounded up to [`NHC_FLOOR_M_S`]; the residual motion of a tool on slips,
    /// [`ZUPT_FLOOR_M_S`]. (A floor of 0.5 mm/s, which also allowed for a hole that is not quite
    /// straight, left the simulated hole's high-side position NEES at 0.5: its hole is smooth.) The shipped default assumes a vibrating tool (5 mm/s,
    /// 1 mm/s); this is the tuning for a simulation whose vibration is known, e.g. the paper's
    /// vibration-free well.
    ///
    /// The bias random walks: those of [`FilterTuning::for_sensor`] for a vibrating tool, the
    /// sensor's own (zero for the paper's random-constant biases) for a still one. The
    /// vibration's tones, sampled by the 10 Hz aiding, leave slowly varying errors the filter can
    /// only follow as bias drift: without it, on a tool vibrating at 5 mm/s (1 mm/s at rest), the
    /// lateral position NEES was 3–8 at 10–60 m and the horizontal error at 20 m 0.10 m (100
    /// seeds); with it 0.05–0.70 and 0.015 m (30 seeds). On the still tool the drift the sensor
    /// lacks made the filter forget the accelerometer biases it separates from the tilt as the
    /// hole builds: the inclination-axis attitude NEES was 0.57 with it, 0.90 without (60 seeds,
    /// mean over the run after 1000 s; 1.1 either way in a straight hole).
    pub fn for_tool(sensor: &SensorErrorParams, vibration: &VibrationParams) -> Self {
        let mut tuning = FilterTuning {
            nhc_sigma_m_s: vibration.drilling_lateral_m_s.max(NHC_FLOOR_M_S),
            zupt_sigma_m_s: vibration.rest_m_s.max(ZUPT_FLOOR_M_S),
            ..Self::for_sensor(sensor)
        };
        if vibration.is_none() {
            let (gyro, accel) = sensor_bias_random_walks(sensor);
            tuning.process.gyro_bias_rw = gyro;
            tuning.process.accel_bias_rw = accel;
        }
        tuning
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        use crate::error::check_positive;
        check_positive("filter_rate_hz", self.filter_rate_hz, 1000.0, "Hz")?;
        let p = &self.process;
        for (name, v) in [
            ("process.gyro_arw", p.gyro_arw),
            ("process.accel_vrw", p.accel_vrw),
            ("process.gyro_bias_rw", p.gyro_bias_rw),
            ("process.accel_bias_rw", p.accel_bias_rw),
        ] {
            crate::error::check_range(name, v, 0.0, 1.0, "(SI density)")?;
        }
        for k in 0..3 {
            let axis = ["x", "y", "z"][k];
            crate::error::check_range(
                &format!("process.gyro_gm_sigma[{axis}]"),
                p.gyro_gm_sigma[k],
                0.0,
                1e-2,
                "rad/s",
            )?;
            check_positive(
                &format!("process.gyro_gm_time_s[{axis}]"),
                p.gyro_gm_time_s[k],
                1e6,
                "s",
            )?;
        }
        let i = &self.initial;
        for (name, v) in [
            ("initial.position_m", i.position_m),
            ("initial.velocity_m_s", i.velocity_m_s),
            ("initial.tilt_rad", i.tilt_rad),
            ("initial.heading_rad", i.heading_rad),
            ("initial.accel_bias_m_s2", i.accel_bias_m_s2),
            ("initial.gyro_bias_rad_s", i.gyro_bias_rad_s),
            ("zupt_sigma_m_s", self.zupt_sigma_m_s),
            ("nhc_sigma_m_s", self.nhc_sigma_m_s),
            (
                "pipe_speed_axial_sigma_m_s",
                self.pipe_speed_axial_sigma_m_s,
            ),
            ("axial_speed_sigma_m_s", self.axial_speed_sigma_m_s),
            ("pipe_tally_sigma_m", self.pipe_tally_sigma_m),
            ("gate_scale", self.gate_scale),
        ] {
            check_positive(name, v, 1e6, "")?;
        }
        if let Some(f) = &self.field {
            f.validate()?;
        }
        Ok(())
    }

    /// The initial covariance `P₀` at a tie-in position.
    pub fn initial_covariance(&self, position: &Position) -> StateMat {
        let i = &self.initial;
        let m = LocalMetres::at(position);
        let mut d = StateVec::zeros();
        d[POS] = (i.position_m / m.north_per_rad).powi(2);
        d[POS + 1] = (i.position_m / m.east_per_rad).powi(2);
        d[POS + 2] = i.position_m.powi(2);
        for k in 0..3 {
            d[VEL + k] = i.velocity_m_s.powi(2);
            d[ACC + k] = i.accel_bias_m_s2.powi(2);
            d[GYR + k] = i.gyro_bias_rad_s.powi(2);
            // The bias instability starts in its steady state.
            d[GM + k] = self.process.gyro_gm_sigma[k].powi(2);
        }
        d[ATT] = i.tilt_rad.powi(2);
        d[ATT + 1] = i.tilt_rad.powi(2);
        d[ATT + 2] = i.heading_rad.powi(2);
        StateMat::from_diagonal(&d)
    }
}

impl FilterTuning {
    /// Tuning for a recorded-noise replay (paper §4.2: the record's mean removed, `bias` added).
    /// Each axis' white-noise density is taken from the record as `σ·√Δt` of its mean-removed
    /// samples, per axis (the largest sets the scalar density). A record of a
    /// disturbed platform (the PSINS vehicle log in `data/recorded-imu/` is 15–50× noisier than the FOG
    /// prototype) would otherwise make the innovation gate reject every update. The constant
    /// biases' 1σ are `bias`'s magnitudes; the bias-instability states are off; the biases drift
    /// as slow random walks (assumed); everything else
    /// is [`FilterTuning::default`].
    pub fn for_recording(record: &RecordedNoise, bias: &FixedBias) -> Self {
        let mut t = FilterTuning::default();
        let dt = 1.0 / record.sample_rate_hz;
        let sigma = |k: usize| {
            let c = record.column(k);
            let n = c.len().max(1) as f64;
            let mean = c.iter().sum::<f64>() / n;
            (c.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
        };
        // Each axis its own density: the largest sets the scalar, the others are its fractions.
        let axes = |first: usize| -> ([f64; 3], f64) {
            let d = [0, 1, 2].map(|k| sigma(first + k) * dt.sqrt());
            let m = d.iter().cloned().fold(0.0, f64::max);
            (d.map(|x| if m > 0.0 { x / m } else { 1.0 }), m)
        };
        let (gyro_scale, gyro_arw) = axes(0);
        let (accel_scale, accel_vrw) = axes(3);
        t.process.gyro_arw = gyro_arw;
        t.process.accel_vrw = accel_vrw;
        t.process.gyro_axis_scale = gyro_scale;
        t.process.accel_axis_scale = accel_scale;
        // The record's density is all the filter knows of its noise: no separate bias
        // instability (the paper's Gauss–Markov states belong to the paper's FOGs).
        t.process.gyro_gm_sigma = [0.0; 3];
        // A real unit's bias drifts over hours, which a white density does not describe and a
        // short record cannot measure: assumed slow random walks, the vibrating tool's.
        t.process.gyro_bias_rw = VIBRATING_TOOL_GYRO_BIAS_RW;
        t.process.accel_bias_rw = VIBRATING_TOOL_ACCEL_BIAS_RW;
        t.initial.gyro_bias_rad_s = bias.gyro.amax().max(1e-9);
        t.initial.accel_bias_m_s2 = bias.accel.amax().max(1e-6);
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::model::CHAIN;
    use nalgebra::Vector3;

    #[test]
    fn initial_position_sigma_is_the_same_in_metres_on_every_axis() {
        let tuning = FilterTuning::default();
        let tie_in = Position::from_degrees(35.0, 116.0, -1000.0);
        let p0 = tuning.initial_covariance(&tie_in);
        let geodetic = Vector3::new(
            p0[(POS, POS)].sqrt(),
            p0[(POS + 1, POS + 1)].sqrt(),
            p0[(POS + 2, POS + 2)].sqrt(),
        );
        let metres = LocalMetres::at(&tie_in).to_enu(&geodetic);
        let sigma = tuning.initial.position_m;
        assert!((metres - Vector3::repeat(sigma)).abs().max() < 1e-12 * sigma);
        // Diagonal, positive where the tuning says so, zero for the chain (its block is the
        // engine's to set).
        assert!((p0 - StateMat::from_diagonal(&p0.diagonal())).abs().max() == 0.0);
        assert_eq!(p0[(ATT + 2, ATT + 2)], tuning.initial.heading_rad.powi(2));
        assert_eq!(p0[(CHAIN, CHAIN)], 0.0);
    }

    #[test]
    fn bad_tuning_is_refused_by_name() {
        let mut t = FilterTuning::default();
        t.initial.position_m = f64::NAN;
        assert_eq!(t.validate().unwrap_err().name, "initial.position_m");
        let mut t = FilterTuning::default();
        t.process.gyro_gm_time_s[1] = 0.0;
        assert_eq!(t.validate().unwrap_err().name, "process.gyro_gm_time_s[y]");
        assert!(FilterTuning::default().validate().is_ok());
    }
}
