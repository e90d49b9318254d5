//! The engine: one step function that consumes a sensor sample plus drilling events and returns
//! the navigation solution with its covariance. The CLI, the FMU and the HIL bench all call
//! [`Engine::step`].
//!
//! Each step integrates the sample in the strapdown INS (100 Hz). The error covariance is
//! propagated at the filter rate (default 10 Hz: the error dynamics are slow, Schuler period
//! 84 min) with `F` evaluated at the end of the interval and the interval's mean specific force.
//! Aiding updates follow the method (paper Table 4; ALGORITHMS.md §5):
//!
//! | method | updates |
//! |---|---|
//! | INS | none |
//! | M1 | ZUPT at every filter epoch while stopped |
//! | M2 | body velocity `[0, v̄, 0]` at every filter epoch after the first connection, `v̄` = last stand's length / time between its connections |
//! | M3 | NHC at every filter epoch while drilling, and the MCM station position at each connection |
//! | M4 | NHC, the MCM station's along-hole position at each connection against the chain's error state (see [`StationAlongHole`], [`crate::filter::model`]), ZUPT at every filter epoch while stopped, and while drilling the axial speed with the NHC as one body-velocity update `[0, v̄_d, 0]`; `v̄_d` = last stand's tally length / its drilling time (before the first connection: the rig's reported ROP) |
//!
//! After every accepted update the estimated errors are fed back into the INS and the bias
//! estimates (closed loop).

use crate::aiding::{self, NonHolonomic, PipeSpeed, StationAlongHole, StationPosition, Zupt};
use crate::error::ParamError;
use crate::filter::error_state::SensorEstimates;
use crate::filter::kalman::chi2_gate_9999;
use crate::filter::smoother::{History, Propagation};
use crate::filter::model::{self, StateMat, StateVec, ACC, ATT, CHAIN, GM, GYR, POS, VEL};
use crate::filter::{Kalman, Observation, ProcessNoise};
use crate::nav::angles::SurveyAngles;
use crate::nav::angles::{hole_direction_enu, hole_frame_enu, wrap_pi};
use crate::nav::earth::{self, Position};
use crate::nav::{NavState, Strapdown};
use crate::scenario::VibrationParams;
use crate::sensor::{ImuSample, SensorErrorParams};
use nalgebra::{Matrix3, Vector3};
use std::fmt;
use std::str::FromStr;

/// Which drilling features aid the INS.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Method {
    Ins,
    M1,
    M2,
    M3,
    /// Ours (beyond the paper): M3 + ZUPT in the stops + the axial speed from the tally.
    M4,
}

impl Method {
    pub const ALL: [Method; 5] = [Method::Ins, Method::M1, Method::M2, Method::M3, Method::M4];

    /// The key used in tables and JSON (`INS`, `M1`, …).
    pub fn name(&self) -> &'static str {
        match self {
            Method::Ins => "INS",
            Method::M1 => "M1",
            Method::M2 => "M2",
            Method::M3 => "M3",
            Method::M4 => "M4",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = ParamError;
    fn from_str(s: &str) -> Result<Self, ParamError> {
        Method::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| ParamError::new("method", s, "one of INS, M1, M2, M3, M4"))
    }
}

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
}

/// Gyro-bias random walk a vibrating tool's filter allows for (rad/s/√s; 0.05 °/h in an hour,
/// see [`FilterTuning::for_tool`]).
pub const VIBRATING_TOOL_GYRO_BIAS_RW: f64 = 0.05 * (std::f64::consts::PI / 180.0) / 3600.0 / 60.0;
/// Accelerometer-bias random walk a vibrating tool's filter allows for (m/s²/√s; 2e-5 m/s² in
/// an hour).
pub const VIBRATING_TOOL_ACCEL_BIAS_RW: f64 = 2.0e-5 / 60.0;

/// The sensor model's bias random walks, the largest axis' (gyro rad/s/√s, accelerometer
/// m/s²/√s).
fn sensor_bias_random_walks(sensor: &SensorErrorParams) -> (f64, f64) {
    // °/h/√h and m/s²/√h → per √s (1 √h = 60 √s).
    let gyro = sensor.gyro.iter().fold(0.0, |m: f64, g| {
        m.max(g.rate_random_walk_deg_per_h_per_sqrt_h.to_radians() / 3600.0 / 60.0)
    });
    let accel = sensor.accel.iter().fold(0.0, |m: f64, a| {
        m.max(a.acceleration_random_walk_m_s2_per_sqrt_h / 60.0)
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
            gyro_axes[k] = g.arw_deg_per_sqrt_h * deg / 60.0;
            gyro_gm_sigma[k] = g.bias_instability_sigma_deg_per_h * deg / 3600.0;
            gyro_gm_time_s[k] = g.bias_correlation_time_s;
            gyro_bias = gyro_bias.max(g.constant_bias_deg_per_h.abs() * deg / 3600.0);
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
                gyro_bias_rad_s: gyro_bias.max(0.01 * deg / 3600.0),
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
        Ok(())
    }

    /// The initial covariance `P₀` at a tie-in position.
    pub fn initial_covariance(&self, position: &Position) -> StateMat {
        let i = &self.initial;
        let rmh = earth::meridian_radius(position.latitude) + position.height;
        let rnh = earth::prime_vertical_radius(position.latitude) + position.height;
        let mut d = StateVec::zeros();
        d[POS] = (i.position_m / rmh).powi(2);
        d[POS + 1] = (i.position_m / (rnh * position.latitude.cos())).powi(2);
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

/// What the driller's side tells the engine with a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DrillingInput {
    /// The string is drilling (moving); `false` while stopped.
    pub drilling: bool,
    /// A pipe connection happened in this sample's interval: the tally's measured depth of the
    /// new survey station (m).
    pub connection_md: Option<f64>,
    /// The rig's rate of penetration while drilling (m/s; its depth tracking or the automatic
    /// driller's set point). M4 uses it until the tally gives a stand's drilling speed.
    pub rop_m_s: Option<f64>,
}

/// Something the engine refused or noticed; the solution continues.
#[derive(Debug, Clone, PartialEq)]
pub enum EngineEvent {
    SampleRejected {
        time: f64,
        reason: String,
    },
    ConnectionRejected {
        time: f64,
        md: f64,
        reason: String,
    },
    UpdateRejected {
        time: f64,
        kind: &'static str,
        nis: f64,
    },
}

impl fmt::Display for EngineEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineEvent::SampleRejected { time, reason } => {
                write!(f, "t = {time} s: sample rejected: {reason}")
            }
            EngineEvent::ConnectionRejected { time, md, reason } => {
                write!(
                    f,
                    "t = {time} s: pipe connection at MD {md} m rejected: {reason}"
                )
            }
            EngineEvent::UpdateRejected { time, kind, nis } => {
                write!(
                    f,
                    "t = {time} s: {kind} update rejected by the innovation gate (NIS {nis:.1})"
                )
            }
        }
    }
}

/// Counts of what was refused, so nothing is silently lost.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct EventCounts {
    pub samples_rejected: u64,
    pub connections_rejected: u64,
    pub updates_rejected: u64,
    pub updates_accepted: u64,
}

/// The navigation solution after a step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Solution {
    pub nav: NavState,
    pub angles: SurveyAngles,
    /// Estimated accelerometer bias (m/s²) and gyro bias (rad/s, the constant part and the bias
    /// instability `β` together: what the engine removes from the samples now), body axes.
    pub accel_bias: Vector3<f64>,
    pub gyro_bias: Vector3<f64>,
    /// 1σ of the position error, east/north/up (m).
    pub position_sigma_m: Vector3<f64>,
    /// 1σ of the misalignment φ, east/north/up (rad).
    pub attitude_sigma_rad: Vector3<f64>,
}

/// The covariance's 1σ outputs of a [`Solution`], east/north/up.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Sigmas {
    position_m: Vector3<f64>,
    attitude_rad: Vector3<f64>,
}

/// A survey station the engine has taken (M3's MCM chain, and what `survey` reports).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StationRecord {
    pub time: f64,
    pub md: f64,
    pub angles: SurveyAngles,
    /// The minimum-curvature position of the station (M4: corrected by the estimate of the
    /// chain's error after the station's update).
    pub mcm_position: Position,
}

pub use crate::filter::error_state::correct;

/// The aiding σ of [`FilterTuning`] (ZUPT, NHC, pipe speed) are those of measurements taken at
/// this rate (Hz). The filter applies them at its own rate with the variance scaled by
/// `reference / rate`, so the information per second, and hence the estimate, does not depend on
/// the filter rate (white measurement noise of fixed density).
pub const AIDING_REFERENCE_RATE_HZ: f64 = 10.0;

/// Largest sample magnitudes accepted (rad/s, m/s²): beyond the prototype's FOG and ±15 g range.
const MAX_RATE_RAD_S: f64 = 20.0;
const MAX_SPECIFIC_FORCE: f64 = 20.0 * 9.80665;
/// Largest course between stations (m): a stand of three 30 m pipes at most.
pub const MAX_COURSE_M: f64 = 100.0;
/// Event log cap: counts keep growing past it, the log does not.
const EVENT_LOG_CAP: usize = 1000;

/// The minimum-curvature arc's misfit to the hole along it over one stand (m, 1σ): the tally
/// measures the hole's length, so along the hole this is second order in the hole's departure
/// from a circular arc. The chain's accumulated errors are its state, not this.
const MCM_ARC_MISFIT_M: f64 = 1e-3;

/// `P₀`'s chain block: the chain starts at the tie-in the INS starts from, so its error is the
/// INS's initial position error (in ENU metres).
fn chain_starts_at_the_tie_in(p0: &mut StateMat, tie_in: &Position) {
    let loc = earth::Local::at(tie_in.latitude, tie_in.height);
    // (δL, δλ, δh) → (east, north, up) metres.
    let t = Matrix3::new(
        0.0,
        loc.rnh * loc.cos_lat,
        0.0,
        loc.rmh,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
    );
    let pp = p0.fixed_view::<3, 3>(POS, POS).into_owned();
    let cross = t * pp;
    p0.fixed_view_mut::<3, 3>(CHAIN, POS).copy_from(&cross);
    p0.fixed_view_mut::<3, 3>(POS, CHAIN)
        .copy_from(&cross.transpose());
    p0.fixed_view_mut::<3, 3>(CHAIN, CHAIN)
        .copy_from(&(t * pp * t.transpose()));
}

/// The surveying engine.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Engine {
    method: Method,
    tuning: FilterTuning,
    ins: Strapdown,
    kf: Kalman,
    accel_bias: Vector3<f64>,
    gyro_bias: Vector3<f64>,
    /// The FOGs' bias-instability estimate `β`, decaying between updates as its model does.
    #[serde(default)]
    gyro_gm: Vector3<f64>,
    /// `√(AIDING_REFERENCE_RATE_HZ / epoch rate)`: scales the aiding σ to the epoch rate.
    rate_scale: f64,
    /// Samples per filter epoch, and samples since the last covariance propagation.
    samples_per_epoch: usize,
    pending: usize,
    pending_dt: f64,
    sum_f_n_dt: Vector3<f64>,
    last_sample: Option<ImuSample>,
    azimuth_hint: f64,
    stations: Vec<StationRecord>,
    /// M2: mean speed over the last completed stand.
    stand_speed: Option<f64>,
    /// M4: time spent drilling since the last station (s), and the last completed stand's mean
    /// drilling speed (m/s).
    drilling_time: f64,
    stand_drilling_speed: Option<f64>,
    /// The MCM chain's last station: where the next stand's displacement starts from. M4
    /// corrects it with the estimate of its error state ([`model::CHAIN`]).
    chain: Position,
    /// M3: the MCM chain's accumulated tally variance (m²) and coherent angle error (m).
    chain_tally_var: f64,
    chain_angle_sigma: f64,
    /// M4: the angle variances (tilt, heading; rad²) at the last station and at the start of the
    /// stand being drilled (see [`Engine::connection`]).
    station_angle_var: [f64; 2],
    stand_start_angle_var: [f64; 2],
    was_drilling: bool,
    /// The covariance-derived outputs (1σ position and attitude), derived once per filter epoch
    /// (after its propagation and updates), not at every sample.
    #[serde(default)]
    sigmas: Option<Sigmas>,
    /// Not saved with the engine (FMU state): the log is drained after every step there.
    #[serde(skip)]
    events: Vec<EngineEvent>,
    /// The filter epochs kept for the smoother, when asked for (not part of the FMU state).
    #[serde(skip)]
    history: Option<History>,
    counts: EventCounts,
}

impl Engine {
    /// Starts at a tie-in: a known navigation state and the measured depth there.
    pub fn new(
        initial: NavState,
        tie_in_md: f64,
        method: Method,
        tuning: FilterTuning,
        sample_rate_hz: f64,
    ) -> Result<Self, ParamError> {
        tuning.validate()?;
        crate::error::check_positive("sample_rate_hz", sample_rate_hz, 10_000.0, "Hz")?;
        crate::error::check_range("tie_in_md", tie_in_md, 0.0, 20_000.0, "m")?;
        let samples_per_epoch = ((sample_rate_hz / tuning.filter_rate_hz).round() as usize).max(1);
        let epoch_rate_hz = sample_rate_hz / samples_per_epoch as f64;
        let angles = SurveyAngles::from_q_bn(&initial.attitude, 0.0);
        let mut p0 = tuning.initial_covariance(&initial.position);
        if method == Method::M4 {
            chain_starts_at_the_tie_in(&mut p0, &initial.position);
        }
        Ok(Engine {
            method,
            tuning,
            ins: Strapdown::new(initial),
            kf: Kalman::new(p0),
            accel_bias: Vector3::zeros(),
            gyro_bias: Vector3::zeros(),
            gyro_gm: Vector3::zeros(),
            rate_scale: (AIDING_REFERENCE_RATE_HZ / epoch_rate_hz).sqrt(),
            samples_per_epoch,
            pending: 0,
            pending_dt: 0.0,
            sum_f_n_dt: Vector3::zeros(),
            last_sample: None,
            azimuth_hint: angles.azimuth,
            stations: vec![StationRecord {
                time: initial.time,
                md: tie_in_md,
                angles,
                mcm_position: initial.position,
            }],
            stand_speed: None,
            drilling_time: 0.0,
            stand_drilling_speed: None,
            chain: initial.position,
            chain_tally_var: tuning.initial.position_m.powi(2),
            chain_angle_sigma: 0.0,
            station_angle_var: [0.0; 2],
            stand_start_angle_var: [0.0; 2],
            was_drilling: false,
            sigmas: None,
            events: Vec::new(),
            history: None,
            counts: EventCounts::default(),
        })
    }

    pub fn method(&self) -> Method {
        self.method
    }

    pub fn covariance(&self) -> &StateMat {
        &self.kf.p
    }

    pub fn stations(&self) -> &[StationRecord] {
        &self.stations
    }

    pub fn counts(&self) -> EventCounts {
        self.counts
    }

    /// Takes the logged events (the log is capped; [`Engine::counts`] is not).
    pub fn take_events(&mut self) -> Vec<EngineEvent> {
        std::mem::take(&mut self.events)
    }

    fn log(&mut self, e: EngineEvent) {
        if self.events.len() < EVENT_LOG_CAP {
            self.events.push(e);
        }
    }

    /// Checks a sample; a bad one is replaced by the last good one (held over its interval).
    fn admit(&mut self, sample: &ImuSample) -> Option<ImuSample> {
        let now = self.ins.state().time;
        let reason = if !(sample.dt.is_finite() && sample.dt > 0.0 && sample.dt <= 1.0) {
            Some(format!("dt = {} s outside (0, 1] s", sample.dt))
        } else if !(sample.time.is_finite() && sample.time > now) {
            Some(format!(
                "time {} s does not advance past {now} s",
                sample.time
            ))
        } else if !sample
            .gyro
            .iter()
            .all(|v| v.is_finite() && v.abs() <= MAX_RATE_RAD_S)
        {
            Some(format!(
                "gyro {:?} rad/s not finite or beyond ±{MAX_RATE_RAD_S} rad/s",
                sample.gyro.as_slice()
            ))
        } else if !sample
            .accel
            .iter()
            .all(|v| v.is_finite() && v.abs() <= MAX_SPECIFIC_FORCE)
        {
            Some(format!(
                "accelerometer {:?} m/s² not finite or beyond ±{MAX_SPECIFIC_FORCE:.1} m/s²",
                sample.accel.as_slice()
            ))
        } else {
            None
        };
        match reason {
            None => Some(*sample),
            Some(reason) => {
                self.counts.samples_rejected += 1;
                self.log(EngineEvent::SampleRejected {
                    time: sample.time,
                    reason,
                });
                // Hold the last good rates over the bad sample's interval, if the timing is usable.
                let timing_ok = sample.dt.is_finite()
                    && sample.dt > 0.0
                    && sample.dt <= 1.0
                    && sample.time.is_finite()
                    && sample.time > now;
                match (self.last_sample, timing_ok) {
                    (Some(last), true) => Some(ImuSample {
                        time: sample.time,
                        dt: sample.dt,
                        ..last
                    }),
                    _ => None,
                }
            }
        }
    }

    /// One step: integrate the sample, propagate, aid, feed back. Bad input is refused with an
    /// event (see [`Engine::take_events`]) and the solution continues.
    pub fn step(&mut self, sample: &ImuSample, input: &DrillingInput) -> Solution {
        if let Some(good) = self.admit(sample) {
            if self.last_sample.is_none() || good == *sample {
                self.last_sample = Some(good);
            }
            let corrected = ImuSample {
                gyro: good.gyro - self.gyro_bias - self.gyro_gm,
                accel: good.accel - self.accel_bias,
                ..good
            };
            let c_bn = self.ins.state().attitude;
            self.ins.step(&corrected);
            // Mean specific force in n over the interval, for F (attitude at the interval start
            // is plenty for the error model).
            self.sum_f_n_dt += c_bn * corrected.delta_velocity();
            self.pending += 1;
            self.pending_dt += corrected.dt;
            if input.drilling {
                self.drilling_time += corrected.dt;
                if !self.was_drilling {
                    self.stand_start_angle_var = self.angle_var();
                }
            }
            self.was_drilling = input.drilling;

            if let Some(md) = input.connection_md {
                self.connection(md);
            }
            if self.pending >= self.samples_per_epoch {
                self.propagate();
                self.epoch_updates(input);
            }
        }
        if self.sigmas.is_none() {
            self.sigmas = Some(self.sigmas_now());
        }
        let solution = self.solution();
        self.azimuth_hint = solution.angles.azimuth;
        solution
    }

    fn propagate(&mut self) {
        if self.pending == 0 {
            return;
        }
        let dt = self.pending_dt;
        let f_n = self.sum_f_n_dt / dt;
        let nav = *self.ins.state();
        let (phi, c_bn) = model::Transition::at(&nav, &f_n, &self.tuning.process, dt);
        let qd = model::discrete_noise(&phi, &self.tuning.process, &c_bn, dt);
        self.kf.predict_blocks(&phi, &qd);
        self.sigmas = None;
        // The estimate decays with its model, so the error state β follows Φ's decay too.
        self.gyro_gm.component_mul_assign(&phi.gm_decay());
        if self.history.is_some() {
            let estimates = self.estimates();
            let p = self.kf.p;
            if let Some(h) = self.history.as_mut() {
                h.open_epoch(Propagation { nav, f_n, dt }, &p, &nav, &estimates);
            }
        }
        self.pending = 0;
        self.pending_dt = 0.0;
        self.sum_f_n_dt = Vector3::zeros();
    }

    fn epoch_updates(&mut self, input: &DrillingInput) {
        let nav = *self.ins.state();
        match self.method {
            Method::Ins => {}
            Method::M1 => {
                if !input.drilling {
                    let obs = Zupt {
                        sigma_m_s: self.tuning.zupt_sigma_m_s * self.rate_scale,
                    }
                    .observe(&nav);
                    self.apply(&obs, "ZUPT");
                }
            }
            Method::M2 => {
                if let Some(speed) = self.stand_speed {
                    let obs = PipeSpeed {
                        speed_m_s: speed,
                        lateral_sigma_m_s: self.tuning.nhc_sigma_m_s * self.rate_scale,
                        axial_sigma_m_s: self.tuning.pipe_speed_axial_sigma_m_s * self.rate_scale,
                    }
                    .observe(&nav);
                    self.apply(&obs, "pipe speed");
                }
            }
            Method::M3 => {
                if input.drilling {
                    let obs = NonHolonomic {
                        sigma_m_s: self.tuning.nhc_sigma_m_s * self.rate_scale,
                    }
                    .observe(&nav);
                    self.apply(&obs, "NHC");
                }
            }
            Method::M4 => {
                let lateral = self.tuning.nhc_sigma_m_s * self.rate_scale;
                if !input.drilling {
                    let obs = Zupt {
                        sigma_m_s: self.tuning.zupt_sigma_m_s * self.rate_scale,
                    }
                    .observe(&nav);
                    self.apply(&obs, "ZUPT");
                } else if let Some(speed) = self.stand_drilling_speed.or(input.rop_m_s) {
                    let obs = PipeSpeed {
                        speed_m_s: speed,
                        lateral_sigma_m_s: lateral,
                        axial_sigma_m_s: self.tuning.axial_speed_sigma_m_s * self.rate_scale,
                    }
                    .observe(&nav);
                    self.apply(&obs, "axial speed");
                } else {
                    let obs = NonHolonomic { sigma_m_s: lateral }.observe(&nav);
                    self.apply(&obs, "NHC");
                }
            }
        }
    }

    /// A pipe connection: checks the tally, records the station, and (M3) updates with the MCM
    /// station position; (M2) refreshes the stand's mean speed.
    fn connection(&mut self, md: f64) {
        let now = self.ins.state().time;
        let last = *self.stations.last().expect("the tie-in is always present");
        let course = md - last.md;
        let reason = if !md.is_finite() {
            Some("measured depth is not finite".to_string())
        } else if course <= 0.0 {
            Some(format!(
                "the pipe tally goes backwards or stands still (last station at MD {} m)",
                last.md
            ))
        } else if course > MAX_COURSE_M {
            Some(format!(
                "course of {course} m since the last station exceeds {MAX_COURSE_M} m"
            ))
        } else {
            None
        };
        if let Some(reason) = reason {
            self.counts.connections_rejected += 1;
            self.log(EngineEvent::ConnectionRejected {
                time: now,
                md,
                reason,
            });
            return;
        }
        self.propagate();
        let angles = self.solution().angles;
        let mcm_position = aiding::mcm_next_station(&self.chain, &last.angles, &angles, course);
        self.chain = mcm_position;
        let elapsed = now - last.time;
        if elapsed > 0.0 {
            self.stand_speed = Some(course / elapsed);
        }
        if self.drilling_time > 0.0 {
            self.stand_drilling_speed = Some(course / self.drilling_time);
        }
        // M4: the stand's errors join the chain's error state. Along the hole, the tally's error
        // of this pipe. Across it, what of the chain's angle error the INS's path does not share:
        // the INS drilled this stand with the attitude error it had then; the chain uses the
        // estimates at its two stations. Its end matches (this station is estimated now); its
        // start is the last station's estimate from before that stop's updates, which corrected
        // the attitude by about √(var before − var after) (weight ½ in the chord); and within the
        // stand the attitude error wanders off the chord between its ends by the gyro noise's
        // Brownian bridge (variance q·T/12 averaged over the stand).
        if self.method == Method::M4 {
            let now_var = self.angle_var();
            let bridge = self.tuning.process.gyro_arw.powi(2) * self.drilling_time / 12.0;
            let unshared = |k: usize| {
                bridge + 0.25 * (self.station_angle_var[k] - self.stand_start_angle_var[k]).max(0.0)
            };
            let mean_inc = 0.5 * (last.angles.inclination + angles.inclination);
            let mean_azi =
                last.angles.azimuth + 0.5 * wrap_pi(angles.azimuth - last.angles.azimuth);
            let [high_side, lateral, along] = hole_frame_enu(mean_inc, mean_azi);
            let stand = self.tuning.pipe_tally_sigma_m.powi(2) * along * along.transpose()
                + course.powi(2)
                    * (unshared(0) * high_side * high_side.transpose()
                        + unshared(1) * mean_inc.sin().powi(2) * lateral * lateral.transpose());
            self.add_chain_noise(&stand);
            self.station_angle_var = now_var;
        }
        self.drilling_time = 0.0;
        // The MCM chain's error: tally errors add up as independent variances; the survey
        // angles' effect over each course adds coherently, since the attitude error changes
        // slowly from one station to the next (the azimuth error above all, which also steers
        // the INS through the NHC: treating the stations as independent fixes made the position
        // NEES grow to 5× its χ² bound over the standard run).
        let p = &self.kf.p;
        let mean_inc = 0.5 * (last.angles.inclination + angles.inclination);
        let angle_sigma = (0.5 * (p[(ATT, ATT)] + p[(ATT + 1, ATT + 1)])
            + mean_inc.sin().powi(2) * p[(ATT + 2, ATT + 2)])
            .sqrt();
        self.chain_tally_var += self.tuning.pipe_tally_sigma_m.powi(2);
        self.chain_angle_sigma += course * angle_sigma;
        match self.method {
            Method::M3 => {
                let obs = StationPosition {
                    station: mcm_position,
                    sigma_m: (self.chain_tally_var + self.chain_angle_sigma.powi(2)).sqrt(),
                }
                .observe(self.ins.state());
                self.apply(&obs, "MCM station");
            }
            Method::M4 => {
                // Along the hole the chain and the INS agree but for the chain's error state
                // (the tallies and the angle errors the INS's path does not share, see above)
                // and the arc's misfit to the hole over the stand.
                let axis = hole_direction_enu(angles.inclination, angles.azimuth);
                let obs = StationAlongHole {
                    station: mcm_position,
                    axis_enu: axis,
                    sigma_m: MCM_ARC_MISFIT_M,
                }
                .observe(self.ins.state());
                self.apply(&obs, "MCM station (along hole)");
            }
            _ => {}
        }
        let angles = self.solution().angles;
        self.stations.push(StationRecord {
            time: now,
            md,
            angles,
            mcm_position: self.chain,
        });
    }

    /// Process noise `q` (ENU, m²) on the chain's error state at a connection. The epoch record
    /// for the smoother gets it as part of this epoch's prediction: the connection's own
    /// propagation has just opened that record, and no update has touched it yet.
    fn add_chain_noise(&mut self, q: &Matrix3<f64>) {
        let mut block = self.kf.p.fixed_view_mut::<3, 3>(CHAIN, CHAIN);
        block += q;
        self.sigmas = None;
        if let Some(h) = self.history.as_mut() {
            h.chain_noise(q);
        }
    }

    /// Variances (rad²) of the tilt (mean of the two horizontal axes: inclination's share) and
    /// of the heading.
    fn angle_var(&self) -> [f64; 2] {
        let p = &self.kf.p;
        [
            0.5 * (p[(ATT, ATT)] + p[(ATT + 1, ATT + 1)]),
            p[(ATT + 2, ATT + 2)],
        ]
    }

    fn apply<const M: usize>(&mut self, obs: &Observation<M>, kind: &'static str) {
        let gate = chi2_gate_9999(M) * self.tuning.gate_scale;
        let (outcome, x) = self.kf.update(obs, gate);
        match x {
            Some(x) => {
                self.counts.updates_accepted += 1;
                self.sigmas = None;
                self.feed_back(&x);
                if self.history.is_some() {
                    let (nav, estimates) = (*self.ins.state(), self.estimates());
                    if let Some(h) = self.history.as_mut() {
                        h.update(obs, &x, &nav, &estimates);
                    }
                }
            }
            None => {
                self.counts.updates_rejected += 1;
                let time = self.ins.state().time;
                self.log(EngineEvent::UpdateRejected {
                    time,
                    kind,
                    nis: outcome.nis,
                });
            }
        }
    }

    /// Closed-loop correction with the error definitions of [`crate::filter::model`].
    fn feed_back(&mut self, x: &StateVec) {
        correct(
            self.ins.state_mut(),
            &mut self.accel_bias,
            &mut self.gyro_bias,
            &mut self.gyro_gm,
            x,
        );
        // The chain's error (ENU, m; a state of M4's only) leaves its last station.
        if self.method == Method::M4 {
            let loc = earth::Local::at(self.chain.latitude, self.chain.height);
            self.chain.latitude -= x[CHAIN + 1] / loc.rmh;
            self.chain.longitude -= x[CHAIN] / (loc.rnh * loc.cos_lat);
            self.chain.height -= x[CHAIN + 2];
        }
    }

    /// Starts keeping every filter epoch for the smoother ([`crate::filter::smoother`]), from
    /// the current state on; a few hundred bytes per epoch ([`History`]).
    pub fn record_history(&mut self) {
        if self.history.is_none() {
            self.history = Some(History::new(
                self.tuning.process,
                &self.kf.p,
                self.ins.state(),
                &self.estimates(),
            ));
        }
    }

    /// Filter epochs recorded so far (0 unless [`Engine::record_history`] was called).
    pub fn history_len(&self) -> usize {
        self.history.as_ref().map_or(0, History::len)
    }

    /// Takes the recorded epochs, leaving the recording on from the current state.
    pub fn take_history(&mut self) -> Option<History> {
        let taken = self.history.take();
        if taken.is_some() {
            self.record_history();
        }
        taken
    }

    fn estimates(&self) -> SensorEstimates {
        SensorEstimates {
            accel: self.accel_bias,
            gyro: self.gyro_bias,
            gyro_gm: self.gyro_gm,
        }
    }

    /// The covariance's 1σ outputs at the current state.
    fn sigmas_now(&self) -> Sigmas {
        let nav = self.ins.state();
        let p = &self.kf.p;
        let loc = earth::Local::at(nav.position.latitude, nav.position.height);
        Sigmas {
            position_m: Vector3::new(
                p[(POS + 1, POS + 1)].sqrt() * loc.rnh * loc.cos_lat,
                p[(POS, POS)].sqrt() * loc.rmh,
                p[(POS + 2, POS + 2)].sqrt(),
            ),
            attitude_rad: Vector3::new(
                p[(ATT, ATT)].sqrt(),
                p[(ATT + 1, ATT + 1)].sqrt(),
                p[(ATT + 2, ATT + 2)].sqrt(),
            ),
        }
    }

    /// The current solution (no state change). The 1σ outputs are those derived after the last
    /// filter epoch (or now, before the first step).
    pub fn solution(&self) -> Solution {
        let nav = *self.ins.state();
        let angles = SurveyAngles::from_q_bn(&nav.attitude, self.azimuth_hint);
        let sigmas = self.sigmas.unwrap_or_else(|| self.sigmas_now());
        Solution {
            nav,
            angles,
            accel_bias: self.accel_bias,
            gyro_bias: self.gyro_bias + self.gyro_gm,
            position_sigma_m: sigmas.position_m,
            attitude_sigma_rad: sigmas.attitude_rad,
        }
    }
}
