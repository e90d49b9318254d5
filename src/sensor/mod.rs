//! Inertial sensor samples and the error model of the FOG MWD prototype.
//!
//! Sample convention, shared by the trajectory generator and the mechanization: a sample stamped
//! `time` holds the **mean** body angular rate and the **mean** specific force over the interval
//! `(time − dt, time]`, i.e. the angle and velocity increments `Δθ = gyro·dt`, `Δv = accel·dt`
//! that integrating sensors (FOGs read out as angle increments, the PSINS recording) deliver.
//!
//! The error model ([`SensorModel`], one call [`SensorModel::apply`] per sample) has two noise
//! sources behind the same call:
//!
//! - **synthetic**: `SensorModel::new(SensorErrorParams::paper() | ::prototype(), seed)`; the
//!   parameters, their presets and the reading of the paper's Table 3 are in [`params`];
//! - **recorded**: `SensorModel::recorded(&RecordedNoise::load(path)?, FixedBias::paper(), 100.0)`
//!   replays a static record in the format of [`recorded`] (paper §4.2: mean removed, fixed
//!   biases added, added to the ideal signals).
//!
//! [`temperature`] holds the six temperature sensors and the multiple-linear-regression drift
//! compensation; [`allan`] the overlapping Allan deviation used to check all of it.

pub mod allan;
pub mod calibration;
mod model;
pub mod params;
pub mod process;
pub mod recorded;
pub mod temperature;
pub mod vibration;
mod ziggurat;

pub use model::{SampleFlags, SensorModel};
pub use params::{
    AccelAxisParams, AcquisitionParams, FogAxisParams, SensorErrorParams, TemperatureParams,
};
pub use recorded::RecordedNoise;
pub use temperature::{CalibrationRecorder, CalibrationRow, TemperatureCompensation};
pub use vibration::VibrationSensitivity;

use nalgebra::Vector3;

/// One inertial sample (see the module docs for what it means).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImuSample {
    /// End of the sample interval (s).
    pub time: f64,
    /// Length of the sample interval (s).
    pub dt: f64,
    /// Mean body angular rate relative to inertial space, `ω_ib^b` (rad/s).
    pub gyro: Vector3<f64>,
    /// Mean specific force in the body frame, `f^b` (m/s²).
    pub accel: Vector3<f64>,
}

impl ImuSample {
    /// Angle increment `Δθ` (rad).
    pub fn delta_angle(&self) -> Vector3<f64> {
        self.gyro * self.dt
    }

    /// Velocity increment `Δv` (m/s).
    pub fn delta_velocity(&self) -> Vector3<f64> {
        self.accel * self.dt
    }
}

/// Constant sensor biases added to every sample: the paper's fixed biases of §4.2 are
/// [`FixedBias::paper`]. [`SensorModel`] is the full error model; this stays as the simplest one
/// and as the bias added to a recorded-noise replay.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FixedBias {
    /// Gyro bias per body axis (rad/s).
    pub gyro: Vector3<f64>,
    /// Accelerometer bias per body axis (m/s²).
    pub accel: Vector3<f64>,
}

impl FixedBias {
    /// FOG 0.2 °/h and accelerometer 1.0e-3 m/s² on every axis (paper §4.2).
    pub fn paper() -> Self {
        let gyro = crate::units::deg_h_to_rad_s(0.2);
        FixedBias {
            gyro: Vector3::repeat(gyro),
            accel: Vector3::repeat(1.0e-3),
        }
    }

    pub fn apply(&self, sample: &ImuSample) -> ImuSample {
        ImuSample {
            gyro: sample.gyro + self.gyro,
            accel: sample.accel + self.accel,
            ..*sample
        }
    }
}
