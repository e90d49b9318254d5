//! DrillModel: a drilling-model FMU (FMI 2.0 co-simulation) that turns a drilling plan into the
//! bottom-hole assembly's true motion and the ideal IMU signals FogMwd's external mode takes.
//!
//! A Rust FMU in the workspace rather than a pythonfmu one: the kinematics are the core's
//! trajectory generator (`fogmwd::scenario`, the one owner of the well's physics and of the
//! ideal-sample convention: the mean of the continuous body rate and specific force over each
//! sample interval, by 3-point Gauss–Legendre quadrature), so the coupled example drives FogMwd
//! with exactly the samples its built-in source uses, at 100 Hz without an embedded
//! interpreter. The FMI plumbing is the workspace's `fmi2` crate, shared with FogMwd.
//!
//! Time (FMI 2.0 §4.2.2): as FogMwd, the model generates whole samples only: `doStep(t, h)`
//! generates every sample ending at or before `t + h` (to 1e-6 of a period), carrying a
//! fractional remainder to the next step. The IMU outputs are the mean of the step's samples:
//! with one sample per step (h = 1 / sampleRate, the natural coupling) that is the sample
//! itself, bit for bit; with longer steps FogMwd holds the mean over the step, which keeps the
//! step's angle and velocity increments but loses their variation within the step (coning,
//! sculling, and a connection taken at the step's first sample). A step with no whole sample
//! leaves the outputs as they were. Before the first step (after initialization) they are the
//! first sample's, so that an importer reading them at t = 0 gets the motion, not zeros.

// The FMI model identifier is the crate name (DrillModel.so), in the standard's spelling.
#![allow(non_snake_case)]

pub mod variables;

use fmi2::{StepReport, Values};
use fogmwd::error::ParamError;
use fogmwd::scenario::{field, EpochCursor, PipeTally, Trajectory, TrajectoryParams, TruthSample};
use fogmwd::units::m_per_min_to_m_s;
use nalgebra::Vector3;
use std::path::Path;
use variables::vr;

/// The plan as the core's trajectory parameters.
pub fn plan(v: &Values) -> TrajectoryParams {
    TrajectoryParams {
        start_latitude_deg: v.r(vr::INITIAL_LATITUDE),
        start_longitude_deg: v.r(vr::INITIAL_LONGITUDE),
        start_height_m: v.r(vr::INITIAL_HEIGHT),
        start_inclination_deg: v.r(vr::INITIAL_INCLINATION),
        start_azimuth_deg: v.r(vr::INITIAL_AZIMUTH),
        start_toolface_deg: v.r(vr::INITIAL_TOOLFACE),
        build_rate_deg_per_30m: v.r(vr::BUILD_RATE),
        turn_rate_deg_per_30m: v.r(vr::TURN_RATE),
        toolface_rate_deg_per_s: v.r(vr::STRING_ROTATION),
        toolface_index_deg: v.r(vr::TOOLFACE_INDEX),
        toolface_index_duration_s: v.r(vr::TOOLFACE_INDEX_DURATION),
        speed_m_per_min: v.r(vr::RATE_OF_PENETRATION),
        pipe_length_m: v.r(vr::STAND_LENGTH),
        stop_duration_s: v.r(vr::CONNECTION_DURATION),
        ramp_duration_s: v.r(vr::RAMP_DURATION),
        duration_s: v.r(vr::DURATION),
        sample_rate_hz: v.r(vr::SAMPLE_RATE),
    }
}

/// The core's error with the FMU variable's name in place of the core field's.
fn rename(mut e: ParamError) -> String {
    if let Some(s) = fogmwd::scenario::spec::by_field(&e.name) {
        e.name = s.name.to_string();
    }
    e.to_string()
}

/// A running drilling model (exists from ExitInitializationMode on).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct DrillModel {
    trajectory: Box<Trajectory>,
    cursor: EpochCursor,
    t0: f64,
    dt: f64,
    tie_in_md: f64,
    truth: TruthSample,
    /// Mean ideal body rate and specific force over the last step's samples.
    gyro: Vector3<f64>,
    accel: Vector3<f64>,
    /// Mean over the last step's samples of their vibration mean square (body, m²/s⁴).
    vibration_mean_square: Vector3<f64>,
    tally_md: f64,
    /// The rig's tally of the well (the field hole's depth errors).
    tally: PipeTally,
    connection: bool,
    connections: u32,
}

impl DrillModel {
    pub fn new(v: &Values, t0: f64) -> Result<Self, String> {
        let field = field::fmu_params(v.i(vr::SCENARIO), |i| v.r(vr::FIELD_DEPTH_SCALE + i as u32))
            .map_err(|e| format!("{e} [scenario]"))?;
        let trajectory = Trajectory::new(plan(v))
            .and_then(|t| t.with_field(field, v.i(vr::FIELD_SEED) as u64))
            .map_err(rename)?;
        let tie_in_md = v.r(vr::INITIAL_MD);
        // Before the first step the IMU outputs are the first sample's (over [t0, t0 + dt]),
        // so a master that feeds FogMwd the outputs at t for the step [t, t + h] (Jacobi order)
        // starts from the true motion rather than from zeros (free fall).
        let first = trajectory.cursor().next_epoch(&trajectory);
        let (gyro, accel, vibration_mean_square) = first.map_or(
            (Vector3::zeros(), Vector3::zeros(), Vector3::zeros()),
            |e| (e.imu.gyro, e.imu.accel, e.vibration_mean_square),
        );
        let tally = PipeTally::for_trajectory(&trajectory, tie_in_md);
        Ok(DrillModel {
            cursor: trajectory.cursor(),
            truth: trajectory.initial(),
            dt: trajectory.dt(),
            trajectory: Box::new(trajectory),
            t0,
            tie_in_md,
            gyro,
            accel,
            vibration_mean_square,
            tally_md: tie_in_md,
            tally,
            connection: false,
            connections: 0,
        })
    }

    /// Samples generated so far.
    pub fn samples(&self) -> usize {
        self.cursor.samples_done()
    }

    /// The time of the last generated sample.
    pub fn time(&self) -> f64 {
        self.t0 + self.samples() as f64 * self.dt
    }

    /// Generates every whole sample ending at or before `t_end` (see the module docs); `false`
    /// when the plan ended first.
    pub fn advance_to(&mut self, t_end: f64, events: &mut Vec<String>) -> bool {
        let target = ((t_end - self.t0) / self.dt + 1e-6).floor();
        let target = if target > 0.0 { target as usize } else { 0 };
        let (mut gyro, mut accel, mut n) = (Vector3::zeros(), Vector3::zeros(), 0usize);
        let mut mean_square = Vector3::zeros();
        let mut connection = false;
        let mut ended = false;
        while self.samples() < target {
            let Some(epoch) = self.cursor.next_epoch(&self.trajectory) else {
                ended = true;
                break;
            };
            gyro += epoch.imu.gyro;
            accel += epoch.imu.accel;
            mean_square += epoch.vibration_mean_square;
            n += 1;
            let t = epoch.truth;
            // The tally as FogMwd's built-in source forms it (scenario::tally).
            if let Some(md) = self.tally.advance(&t) {
                self.tally_md = md;
                self.connections += 1;
                connection = true;
                events.push(format!(
                    "pipe connection {} at t = {} s, tally {} m",
                    self.connections,
                    self.t0 + t.time,
                    self.tally_md
                ));
            }
            self.truth = t;
        }
        if n > 0 {
            // One sample: the sample itself (dividing by 1 is exact).
            let k = n as f64;
            self.gyro = gyro / k;
            self.accel = accel / k;
            self.vibration_mean_square = mean_square / k;
            self.connection = connection;
        }
        !ended
    }

    pub fn write_outputs(&self, v: &mut Values) {
        for k in 0..3 {
            v.set(vr::RATE_X + k as u32, self.gyro[k]);
            v.set(vr::FORCE_X + k as u32, self.accel[k]);
            v.set(vr::VIBRATION_MS_X + k as u32, self.vibration_mean_square[k]);
            v.set(vr::TRUTH_VEL_E + k as u32, self.truth.velocity[k]);
        }
        v.set(vr::TALLY_MD, self.tally_md);
        // As FogMwd's built-in source gives the engine the rig's rate of penetration.
        let planned = m_per_min_to_m_s(self.trajectory.params().speed_m_per_min);
        v.set(vr::ROP, self.tally.rop_m_s(planned, &self.truth));
        v.boolean[vr::DRILLING as usize] = self.truth.moving;
        v.boolean[vr::CONNECTION as usize] = self.connection;
        v.integer[vr::CONNECTIONS as usize] = self.connections.min(i32::MAX as u32) as i32;
        v.integer[vr::SAMPLES as usize] = self.samples().min(i32::MAX as usize) as i32;
        let t = &self.truth;
        v.set(vr::TRUTH_LATITUDE, t.position.latitude.to_degrees());
        v.set(vr::TRUTH_LONGITUDE, t.position.longitude.to_degrees());
        v.set(vr::TRUTH_HEIGHT, t.position.height);
        let [i, a, f] = t.angles.to_degrees();
        v.set(vr::TRUTH_INCLINATION, i);
        v.set(vr::TRUTH_AZIMUTH, a);
        v.set(vr::TRUTH_TOOLFACE, f);
        v.set(vr::TRUTH_MD, self.tie_in_md + t.md);
    }
}

impl fmi2::Model for DrillModel {
    const NAME: &'static str = "DrillModel";
    const DESCRIPTION: fmi2::Description = variables::DESCRIPTION;
    const STATE_MAGIC: &'static [u8; 16] = b"DRILLMODEL-STATE";
    const STATE_VERSION: u32 = 3;

    fn initialize(values: &Values, _resources: Option<&Path>, t0: f64) -> Result<Self, String> {
        DrillModel::new(values, t0)
    }

    fn write_outputs(&self, values: &mut Values) {
        DrillModel::write_outputs(self, values)
    }

    fn advance(&mut self, t_end: f64, _values: &Values) -> StepReport {
        let mut report = StepReport::default();
        if !self.advance_to(t_end, &mut report.events) {
            report.ended = Some(format!(
                "the drilling plan ends at {} s (plan.duration), before t + h = {t_end} s; the outputs are those at its end",
                self.time()
            ));
        }
        report
    }

    fn time_reached(&self) -> f64 {
        self.time()
    }

    /// The plan ends the run, so a step integrates at most the plan's remaining samples; more
    /// than [`fmi2::MAX_SAMPLES_PER_STEP`] of them is refused.
    fn check_step(&self, t: f64, h: f64, _values: &Values) -> Result<(), String> {
        let target = ((t + h - self.t0) / self.dt + 1e-6).floor();
        let left = (self.trajectory.len() - self.samples().min(self.trajectory.len())) as f64;
        let n = (target - self.samples() as f64).clamp(0.0, left);
        let limit = fmi2::MAX_SAMPLES_PER_STEP as f64;
        if n > limit {
            return Err(format!(
                "communicationStepSize = {h} s would integrate {n:.0} samples, more than the {limit} one step may (accepted: h up to {} s)",
                limit * self.dt
            ));
        }
        Ok(())
    }

    /// The plan as its parameters make it, its period, the start time, the cursor inside the
    /// plan and `time = t0 + samples·dt` to within a sample.
    fn check_restored(&self, values: &Values, start_time: f64, time: f64) -> Result<(), String> {
        let remade = Trajectory::new(plan(values)).map_err(rename)?;
        if remade != *self.trajectory || self.dt.to_bits() != remade.dt().to_bits() {
            return Err("the plan differs from the one the plan.* parameters make".into());
        }
        if self.t0.to_bits() != start_time.to_bits() {
            return Err(format!(
                "t0 = {:?} s (accepted: the start time {start_time:?} s)",
                self.t0
            ));
        }
        let reached = self.time();
        let off = (time - reached).abs();
        if self.samples() > self.trajectory.len() || off.is_nan() || off > self.dt * 1.001 {
            return Err(format!(
                "time = {time:?} s at sample {} of {} (accepted: t0 + samples * dt = {reached:?} s, to within one sample)",
                self.samples(),
                self.trajectory.len()
            ));
        }
        Ok(())
    }
}

fmi2::export_fmi2!(DrillModel);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::VARIABLES;

    /// The plan's start values are the core's defaults (the paper's standard well): a change of
    /// a core default must show up here, not silently make the replay differ.
    #[test]
    fn start_values_are_the_papers_standard_well() {
        let v = Values::start(VARIABLES);
        assert_eq!(plan(&v), TrajectoryParams::default());
    }

    #[test]
    fn one_sample_per_step_gives_the_core_samples_bit_for_bit() {
        let mut v = Values::start(VARIABLES);
        v.set(vr::DURATION, 400.0);
        let mut m = DrillModel::new(&v, 0.0).unwrap();
        let tr = Trajectory::new(plan(&v)).unwrap();
        let mut events = Vec::new();
        let mut stations = 0;
        for (k, e) in tr.epochs().enumerate() {
            assert!(m.advance_to((k + 1) as f64 * 0.01, &mut events));
            m.write_outputs(&mut v);
            for i in 0..3 {
                assert_eq!(v.r(vr::RATE_X + i as u32), e.imu.gyro[i]);
                assert_eq!(v.r(vr::FORCE_X + i as u32), e.imu.accel[i]);
            }
            assert_eq!(v.b(vr::DRILLING), e.truth.moving);
            assert_eq!(v.b(vr::CONNECTION), e.truth.connection);
            stations += usize::from(e.truth.connection);
        }
        assert_eq!(stations, 1);
        assert!((v.r(vr::TALLY_MD) - 10.0).abs() < 1e-9);
        assert_eq!(events.len(), 1);
        // The plan is over: the next step ends it.
        assert!(!m.advance_to(400.02, &mut events));
    }

    #[test]
    fn the_outputs_before_the_first_step_are_the_first_samples() {
        let mut v = Values::start(VARIABLES);
        let m = DrillModel::new(&v, 0.0).unwrap();
        m.write_outputs(&mut v);
        let first = Trajectory::new(plan(&v)).unwrap().epochs().next().unwrap();
        for i in 0..3 {
            assert_eq!(v.r(vr::RATE_X + i as u32), first.imu.gyro[i]);
            assert_eq!(v.r(vr::FORCE_X + i as u32), first.imu.accel[i]);
        }
        // At rest on the Earth: the specific force is gravity's, not zero.
        assert!((first.imu.accel.norm() - 9.79).abs() < 0.05);
        assert_eq!(m.samples(), 0);
    }

    #[test]
    fn a_long_step_holds_the_mean_of_its_samples() {
        let v = Values::start(VARIABLES);
        let mut a = DrillModel::new(&v, 0.0).unwrap();
        let mut b = a.clone();
        let mut events = Vec::new();
        assert!(a.advance_to(1.0, &mut events));
        let (mut g, mut n) = (Vector3::zeros(), 0);
        for k in 1..=100 {
            b.advance_to(k as f64 * 0.01, &mut events);
            g += b.gyro;
            n += 1;
        }
        assert_eq!(a.samples(), 100);
        assert!((a.gyro - g / n as f64).norm() < 1e-18);
        assert_eq!(a.truth, b.truth);
    }

    #[test]
    fn a_bad_plan_names_the_fmu_variable_and_its_range() {
        let mut v = Values::start(VARIABLES);
        v.set(vr::RAMP_DURATION, 70.0);
        let e = DrillModel::new(&v, 0.0).unwrap_err();
        assert!(e.starts_with("invalid plan.rampDuration: 70"), "{e}");
        assert!(e.contains("accepted"), "{e}");
    }
}
