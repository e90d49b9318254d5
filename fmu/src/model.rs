//! What one FMU instance simulates: the parameters turned into an [`Engine`], a motion source
//! (the built-in trajectory or the held inputs), a sensor model, and the outputs written back
//! into the variable values. Nothing numerical lives here: every number comes from the core
//! (the sensor and its matching tuning from [`fogmwd::source`]).
//!
//! Time (FMI 2.0 §4.2.2, `fmi2DoStep`): the FMU integrates whole sensor samples only. A step
//! `doStep(t, h)` integrates every sample whose end time `t₀ + k/rate` is at or before `t + h`
//! (to 1e-6 of a sample period, so a communication point computed in floating point still
//! reaches the sample it names). A step that is not a multiple of the sample period carries the
//! fractional remainder over to the next step: the outputs at `t + h` are those of the last whole
//! sample, and the run is the same sample sequence whatever the master's steps. Inputs are held
//! over the step (zero-order hold at the values set before `doStep`), so the sample over
//! `(t_{k−1}, t_k]` takes the inputs set at the step that contains it.

mod checks;

use crate::variables::vr;
use fogmwd::evaluate::{NavError, RunMaxima};
use fogmwd::frame::{AccelHold, FrameScales, FrameStream, TimingLimits, Verdict};
use fogmwd::nav::angles::SurveyAngles;
use fogmwd::nav::earth::Position;
use fogmwd::nav::NavState;
use fogmwd::scenario::{
    field, EpochCursor, PipeTally, TallyReader, Trajectory, TrajectoryParams, TruthSample,
};
use fogmwd::sensor::{
    FixedBias, ImuSample, RecordedNoise, SensorErrorParams, VibrationSensitivity,
};
use fogmwd::simulation::initial_state;
use fogmwd::source::{Sensor, SensorSource};
use fogmwd::survey::{DrillingInput, Engine, FieldPlan, FilterTuning, Method, Solution};
use fogmwd::units::{deg_h_to_rad_s, m_per_min_to_m_s, rad_s_to_deg_h};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// The variable values of an instance (the workspace's one definition, in `fmi2`).
pub use fmi2::Values;

// One `Source` per FMU instance: the variants' size difference costs nothing worth a box.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
enum Source {
    BuiltIn {
        trajectory: Box<Trajectory>,
        cursor: EpochCursor,
        /// The rig's tally of the well (its field depth errors) and the sensors' vibration
        /// sensitivities of the field hole, as `fogmwd simulate` has them.
        tally: PipeTally,
        sensitivity: Option<VibrationSensitivity>,
    },
    /// The held inputs; in a field hole the sensors' vibration sensitivities, drawn as the
    /// built-in source draws them (the rectification takes `imu.vibrationMeanSquare`).
    External {
        sensitivity: Option<VibrationSensitivity>,
    },
    /// FPGA frames, one per communication step; `origin_us` maps the FPGA clock to FMI time.
    Frames {
        stream: FrameStream,
        origin_us: Option<u64>,
        last_verdict: i32,
        last_status: u16,
        /// The decoding policy for flagged accelerometer words (its count and held reading);
        /// flattened, so a saved state keeps the field names `flagged` and `last_good_accel`.
        #[serde(flatten)]
        accel_hold: AccelHold,
    },
}

/// The last sample's truth and error (built-in trajectory only).
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
struct Truth {
    sample: TruthSample,
    error: NavError,
}

/// A running simulation (exists from ExitInitializationMode on).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Model {
    engine: Engine,
    source: Source,
    sensor: Sensor,
    #[serde(with = "maxima_serde")]
    maxima: RunMaxima,
    tie_in: Position,
    tie_in_md: f64,
    /// Start time of the experiment and sample period (s).
    t0: f64,
    dt: f64,
    samples: u64,
    tally: TallyReader,
    solution: Solution,
    reading: ImuSample,
    truth: Option<Truth>,
}

/// [`RunMaxima`] keeps whether a connection was seen to itself (its JSON form leaves it out);
/// the saved state carries it beside the two parts.
mod maxima_serde {
    use fogmwd::evaluate::{MaxErrors, RunMaxima};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(m: &RunMaxima, s: S) -> Result<S::Ok, S::Error> {
        (m.whole_run, m.after_first_connection, m.seen_connection()).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<RunMaxima, D::Error> {
        let (whole_run, after, seen) = <(MaxErrors, MaxErrors, bool)>::deserialize(d)?;
        Ok(if seen {
            RunMaxima::from_parts(whole_run, after)
        } else {
            let mut m = RunMaxima::default();
            m.whole_run = whole_run;
            m
        })
    }
}

/// What a step did beyond integrating.
#[derive(Debug, Default)]
pub struct StepReport {
    /// The built-in trajectory ended before `t + h` (the samples up to its end were integrated).
    pub past_end: bool,
    /// Messages for the logEvents category.
    pub events: Vec<String>,
}

/// Resolves `sensor.noiseFile`: relative paths are in the FMU's resources folder.
fn noise_path(name: &str, resources: Option<&Path>) -> Result<PathBuf, String> {
    let p = Path::new(name);
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    match resources {
        Some(dir) => Ok(dir.join(p)),
        None => Err(format!(
            "sensor.noiseFile = {name:?} is relative but the importer gave no resource location \
             (accepted: an absolute path, or a file in the FMU's resources/)"
        )),
    }
}

/// The sensor of the `sensor.*` parameters: off, the fixed biases, the synthetic model with
/// the parameters' figures, or a recording (`sensor.noiseFile`, its path beside) plus the fixed
/// biases.
fn sensor_source(
    v: &Values,
    resources: Option<&Path>,
    rate: f64,
) -> Result<(SensorSource, Option<PathBuf>), String> {
    let bias = FixedBias {
        gyro: Vector3::repeat(deg_h_to_rad_s(v.r(vr::GYRO_BIAS))),
        accel: Vector3::repeat(v.r(vr::ACCEL_BIAS)),
    };
    if !v.b(vr::SENSOR_ENABLED) {
        return Ok((SensorSource::Ideal, None));
    }
    let source = match v.i(vr::SENSOR_NOISE) {
        0 => SensorSource::Ideal,
        1 => SensorSource::Bias(bias),
        2 => {
            let mut params = SensorErrorParams::paper();
            params.sample_rate_hz = rate;
            let (gs, as_) = (v.r(vr::GYRO_NOISE_SCALE), v.r(vr::ACCEL_NOISE_SCALE));
            let arw = [vr::GYRO_ARW_X, vr::GYRO_ARW_Y, vr::GYRO_ARW_Z];
            let bi = [vr::GYRO_BI_X, vr::GYRO_BI_Y, vr::GYRO_BI_Z];
            let vrw = [vr::ACCEL_VRW_X, vr::ACCEL_VRW_Y, vr::ACCEL_VRW_Z];
            for k in 0..3 {
                let g = &mut params.gyro[k];
                g.constant_bias_deg_per_h = v.r(vr::GYRO_BIAS);
                g.arw_deg_per_sqrt_h = v.r(arw[k]) * gs;
                g.bias_instability_sigma_deg_per_h = v.r(bi[k]) * gs;
                g.bias_correlation_time_s = v.r(vr::GYRO_BI_TIME);
                let a = &mut params.accel[k];
                a.constant_bias_m_s2 = v.r(vr::ACCEL_BIAS);
                a.vrw_m_per_s_per_sqrt_s = v.r(vrw[k]) * as_;
                a.bias_instability_sigma_m_s2 *= as_;
            }
            SensorSource::Synthetic {
                params,
                random_constant_biases: false,
            }
        }
        _ => {
            let path = noise_path(&v.string[vr::SENSOR_NOISE_FILE as usize], resources)?;
            let record = RecordedNoise::load(&path)
                .map_err(|e| format!("sensor.noiseFile {}: {e}", path.display()))?;
            return Ok((SensorSource::Recorded { record, bias }, Some(path)));
        }
    };
    Ok((source, None))
}

impl Model {
    /// Builds the simulation from the parameters (FMI 2.0 §4.2.4: fixed parameters are frozen at
    /// ExitInitializationMode). The error names the parameter and its accepted range.
    pub fn new(v: &Values, resources: Option<&Path>, t0: f64) -> Result<Model, String> {
        let rate = v.r(vr::SAMPLE_RATE);
        // fmi2SetInteger has checked the code against the variable's range (the method table's).
        let code = v.i(vr::METHOD);
        let method = Method::from_code(code).ok_or_else(|| {
            format!(
                "invalid method: {code} (accepted: 0 to {})",
                Method::ALL.len() - 1
            )
        })?;
        let (sensor_source, noise_file) = sensor_source(v, resources, rate)?;
        // The filter assumes the noise it is fed (as `fogmwd simulate`): the model's, a
        // recording's own.
        let base_tuning = sensor_source.tuning(None).map_err(|e| e.to_string())?;
        let sensor = sensor_source
            .sensor(rate, v.i(vr::SENSOR_SEED) as u64)
            .map_err(|e| match noise_file {
                Some(path) => format!("sensor.noiseFile {}: {e}", path.display()),
                None => e,
            })?;
        let mut tuning = FilterTuning {
            filter_rate_hz: v.r(vr::FILTER_RATE),
            zupt_sigma_m_s: v.r(vr::FILTER_ZUPT_SIGMA),
            nhc_sigma_m_s: v.r(vr::FILTER_NHC_SIGMA),
            pipe_tally_sigma_m: v.r(vr::FILTER_TALLY_SIGMA),
            gate_scale: v.r(vr::FILTER_GATE_SCALE),
            ..base_tuning
        };
        let tie_in_md = v.r(vr::INITIAL_MD);
        let field = field::fmu_params(v.i(vr::SCENARIO), |i| v.r(vr::FIELD_DEPTH_SCALE + i as u32))
            .map_err(|e| format!("{e} [scenario]"))?;
        // The field hole's draws come from the sensor's seed, as `fogmwd simulate --seed`.
        let field_seed = v.i(vr::SENSOR_SEED) as u64;

        let (source, initial) = if v.i(vr::SOURCE) == 1 {
            let params = TrajectoryParams {
                start_latitude_deg: v.r(vr::INITIAL_LATITUDE),
                start_longitude_deg: v.r(vr::INITIAL_LONGITUDE),
                start_height_m: v.r(vr::INITIAL_HEIGHT),
                start_inclination_deg: v.r(vr::INITIAL_INCLINATION),
                start_azimuth_deg: v.r(vr::INITIAL_AZIMUTH),
                start_toolface_deg: v.r(vr::INITIAL_TOOLFACE),
                pipe_length_m: v.r(vr::PIPE_LENGTH),
                duration_s: v.r(vr::DURATION),
                sample_rate_hz: rate,
                ..TrajectoryParams::default()
            };
            let trajectory = Trajectory::new(params)
                .and_then(|t| t.with_field(field, field_seed))
                .map_err(|mut e| {
                    // The core names its own fields: name the FMU variable (the same spec) instead.
                    if let Some(s) = fogmwd::scenario::spec::by_field(&e.name) {
                        e.name = s.name.to_string();
                    }
                    format!("{e} [built-in trajectory]")
                })?;
            // The engine runs on the trajectory's own clock (0 at its start); the FMI time is
            // `t0` plus that, so any startTime works.
            let initial = initial_state(&trajectory.initial());
            let cursor = trajectory.cursor();
            let (field, seed) = trajectory.field();
            // A field hole gets the filter's field states, as `fogmwd simulate --scenario field`.
            if !field.is_ideal() {
                tuning = tuning.with_field_states(field, &trajectory);
            }
            (
                Source::BuiltIn {
                    tally: PipeTally::for_trajectory(&trajectory, tie_in_md),
                    sensitivity: VibrationSensitivity::draw(field, seed),
                    trajectory: Box::new(trajectory),
                    cursor,
                },
                initial,
            )
        } else {
            let angles = SurveyAngles::from_degrees(
                v.r(vr::INITIAL_INCLINATION),
                v.r(vr::INITIAL_AZIMUTH),
                v.r(vr::INITIAL_TOOLFACE),
            );
            let initial = NavState {
                time: t0,
                position: Position::from_degrees(
                    v.r(vr::INITIAL_LATITUDE),
                    v.r(vr::INITIAL_LONGITUDE),
                    v.r(vr::INITIAL_HEIGHT),
                ),
                velocity: Vector3::new(
                    v.r(vr::INITIAL_VEL_E),
                    v.r(vr::INITIAL_VEL_N),
                    v.r(vr::INITIAL_VEL_U),
                ),
                attitude: angles.q_bn(),
            };
            let source = if v.i(vr::SOURCE) == 2 {
                Source::Frames {
                    stream: FrameStream::new(FrameScales::prototype(), TimingLimits::default()),
                    origin_us: None,
                    last_verdict: 0,
                    last_status: 0,
                    accel_hold: AccelHold::default(),
                }
            } else {
                // The well's physics is outside (DrillModel, say): its field effects on the
                // motion arrive in the inputs; the sensors' response to them and the filter's
                // field states are ours, as with the built-in source.
                if !field.is_ideal() {
                    let plan = FieldPlan {
                        md_end_m: v.r(vr::PLAN_TOTAL_DEPTH),
                        stand_length_m: v.r(vr::PIPE_LENGTH),
                        tool_vibration: None,
                    };
                    tuning = tuning.with_field_states_for(&field, &plan);
                }
                // Raw readings (sensor.enabled = false) already carry the sensors' response.
                let sensitivity = v
                    .b(vr::SENSOR_ENABLED)
                    .then(|| VibrationSensitivity::draw(&field, field_seed))
                    .flatten();
                Source::External { sensitivity }
            };
            (source, initial)
        };
        // Frames are the prototype's raw readings: no sensor model on top.
        let sensor = if matches!(source, Source::Frames { .. }) {
            Sensor::Ideal
        } else {
            sensor
        };
        let engine = Engine::new(initial, tie_in_md, method, tuning, rate)
            .map_err(|e| format!("{e} [see the filter.*, sampleRate and initial.md parameters]"))?;
        let solution = engine.solution();
        // The truth at the start is known for the built-in trajectory (outputs at t0; the maxima
        // start with the first sample, as in `fogmwd simulate`).
        let truth = match &source {
            Source::BuiltIn { trajectory, .. } => {
                let sample = trajectory.initial();
                let error = NavError::with_angles(&solution.nav, &solution.angles, &sample);
                Some(Truth { sample, error })
            }
            Source::External { .. } | Source::Frames { .. } => None,
        };
        Ok(Model {
            engine,
            source,
            sensor,
            maxima: RunMaxima::default(),
            tie_in: initial.position,
            tie_in_md,
            t0,
            dt: 1.0 / rate,
            samples: 0,
            tally: TallyReader::new(v.r(vr::TALLY_MD)),
            solution,
            reading: ImuSample {
                time: t0,
                dt: 1.0 / rate,
                gyro: Vector3::zeros(),
                accel: Vector3::zeros(),
            },
            truth,
        })
    }

    /// Samples integrated so far.
    pub fn samples(&self) -> u64 {
        self.samples
    }

    /// Integrates every whole sample that ends at or before `t_end` (see the module docs).
    pub fn advance_to(&mut self, t_end: f64, v: &Values) -> StepReport {
        let mut report = StepReport::default();
        let target = ((t_end - self.t0) / self.dt + 1e-6).floor();
        let target = if target > 0.0 { target as u64 } else { 0 };
        if let Source::Frames { .. } = self.source {
            // One frame per communication step, whatever its length (FMI time follows the
            // master; the sample's interval comes from the FPGA timestamps).
            self.consume_frame(v);
            report.events = self
                .engine
                .take_events()
                .into_iter()
                .map(|e| e.to_string())
                .collect();
            return report;
        }
        let mut first = true;
        while self.samples < target {
            let ok = match &mut self.source {
                Source::BuiltIn {
                    trajectory,
                    cursor,
                    tally,
                    sensitivity,
                } => match cursor.next_epoch(trajectory) {
                    None => false,
                    Some(epoch) => {
                        let t = epoch.truth;
                        let reading = VibrationSensitivity::read(
                            sensitivity.as_ref(),
                            &epoch.imu,
                            &epoch.vibration_mean_square,
                            |s| self.sensor.apply(s),
                        );
                        let planned = m_per_min_to_m_s(trajectory.params().speed_m_per_min);
                        let input = DrillingInput {
                            drilling: t.moving,
                            connection_md: tally.advance(&t),
                            rop_m_s: Some(tally.rop_m_s(planned, &t)),
                        };
                        let sol = self.engine.step(&reading, &input);
                        let error = NavError::with_angles(&sol.nav, &sol.angles, &t);
                        self.maxima.include(&error, &t);
                        self.truth = Some(Truth { sample: t, error });
                        self.solution = sol;
                        self.reading = reading;
                        true
                    }
                },
                Source::Frames { .. } => unreachable!("frames are consumed above"),
                Source::External { sensitivity } => {
                    let k = self.samples + 1;
                    let ideal = ImuSample {
                        time: self.t0 + k as f64 * self.dt,
                        dt: self.dt,
                        gyro: Vector3::new(v.r(vr::RATE_X), v.r(vr::RATE_Y), v.r(vr::RATE_Z)),
                        accel: Vector3::new(v.r(vr::FORCE_X), v.r(vr::FORCE_Y), v.r(vr::FORCE_Z)),
                    };
                    let mean_square = Vector3::new(
                        v.r(vr::VIBRATION_MS_X),
                        v.r(vr::VIBRATION_MS_Y),
                        v.r(vr::VIBRATION_MS_Z),
                    );
                    let reading = VibrationSensitivity::read(
                        sensitivity.as_ref(),
                        &ideal,
                        &mean_square,
                        |s| self.sensor.apply(s),
                    );
                    self.step_with_inputs(&reading, v, first);
                    true
                }
            };
            if !ok {
                report.past_end = true;
                break;
            }
            first = false;
            self.samples += 1;
        }
        report.events = self
            .engine
            .take_events()
            .into_iter()
            .map(|e| e.to_string())
            .collect();
        report
    }

    /// Frames mode: decode, timing-check and integrate the frame in `frame.word[1..15]`.
    fn consume_frame(&mut self, v: &Values) {
        let Source::Frames {
            stream,
            origin_us,
            last_verdict,
            last_status,
            accel_hold,
        } = &mut self.source
        else {
            return;
        };
        let mut bytes = [0u8; 60];
        for k in 0..15 {
            let w = v.i(vr::FRAME_W1 + k as u32);
            bytes[4 * k..4 * k + 4].copy_from_slice(&w.to_le_bytes());
        }
        let (verdict, sample) = stream.push(&bytes[..fogmwd::frame::FRAME_LEN]);
        *last_verdict = match verdict {
            Verdict::Accepted { .. } => 0,
            Verdict::Repaired { .. } => 1,
            Verdict::Rejected(_) => 2,
        };
        let Some(fs) = sample else {
            return;
        };
        *last_status = fs.status;
        let ts_us = (fs.sample.time * 1e6).round() as u64;
        let origin = *origin_us.get_or_insert(ts_us);
        let mut reading = accel_hold.apply(&fs);
        reading.time = self.t0 + self.dt + (ts_us - origin) as f64 * 1e-6;
        self.step_with_inputs(&reading, v, true);
        self.samples += 1;
    }

    /// One engine step on a reading with the held drilling inputs. A change of `tally.md` is a
    /// pipe connection, taken at the first sample of the communication step (`first`).
    fn step_with_inputs(&mut self, reading: &ImuSample, v: &Values, first: bool) {
        let connection_md = first.then(|| self.tally.read(v.r(vr::TALLY_MD))).flatten();
        let input = DrillingInput {
            drilling: v.b(vr::DRILLING),
            connection_md,
            rop_m_s: Some(v.r(vr::ROP)).filter(|r| *r > 0.0),
        };
        self.solution = self.engine.step(reading, &input);
        self.reading = *reading;
    }

    /// The time of the last integrated sample.
    pub fn time(&self) -> f64 {
        self.t0 + self.samples as f64 * self.dt
    }

    /// Writes the outputs into `v`.
    pub fn write_outputs(&self, v: &mut Values) {
        let s = &self.solution;
        let nav = &s.nav;
        v.set(vr::LATITUDE, nav.position.latitude.to_degrees());
        v.set(vr::LONGITUDE, nav.position.longitude.to_degrees());
        v.set(vr::HEIGHT, nav.position.height);
        v.set(vr::VEL_E, nav.velocity.x);
        v.set(vr::VEL_N, nav.velocity.y);
        v.set(vr::VEL_U, nav.velocity.z);
        let [inc, azi, tool] = s.angles.to_degrees();
        v.set(vr::INCLINATION, inc);
        v.set(vr::AZIMUTH, azi);
        v.set(vr::TOOLFACE, tool);
        let off = nav.position.enu_offset_from(&self.tie_in);
        v.set(vr::OFFSET_E, off.x);
        v.set(vr::OFFSET_N, off.y);
        v.set(vr::OFFSET_TVD, -off.z);
        let triples: [(u32, Vector3<f64>); 6] = [
            (vr::GYRO_BIAS_X, s.gyro_bias.map(rad_s_to_deg_h)),
            (vr::ACCEL_BIAS_X, s.accel_bias),
            (vr::SIGMA_POS_E, s.position_sigma_m),
            (vr::SIGMA_ATT_E, s.attitude_sigma_rad.map(f64::to_degrees)),
            (vr::READING_GYRO_X, self.reading.gyro),
            (vr::READING_ACCEL_X, self.reading.accel),
        ];
        // Each triple is three consecutive value references (x, y, z / east, north, up).
        for (first, x) in triples {
            for k in 0..3 {
                v.set(first + k as u32, x[k]);
            }
        }
        let counts = self.engine.counts();
        v.integer[vr::SAMPLES as usize] = self.samples.min(i32::MAX as u64) as i32;
        v.integer[vr::SAMPLES_REJECTED as usize] =
            counts.samples_rejected.min(i32::MAX as u64) as i32;
        v.integer[vr::UPDATES_REJECTED as usize] =
            counts.updates_rejected.min(i32::MAX as u64) as i32;
        if let Source::Frames {
            stream,
            last_verdict,
            last_status,
            accel_hold,
            ..
        } = &self.source
        {
            let c = stream.checker.counts();
            let clip = |x: u64| x.min(i32::MAX as u64) as i32;
            for (r, x) in [
                (vr::FRAMES_RECEIVED, c.received),
                (vr::FRAMES_ACCEPTED, c.accepted),
                (vr::FRAMES_REPAIRED, c.repaired),
                (vr::FRAMES_REJECTED, c.rejected),
                (vr::FRAMES_MISSING, c.missing_frames),
                (vr::FRAMES_CRC, c.crc_failures),
                (vr::FRAMES_MALFORMED, c.malformed),
                (vr::FRAMES_DUPLICATES, c.duplicates),
                (vr::FRAMES_REORDERED, c.reordered),
                (vr::FRAMES_TIMESTAMP, c.timestamp_faults),
                (vr::FRAMES_MUX, c.mux_skew),
                (vr::FRAMES_GAPS, c.gaps_too_long),
                (vr::FRAMES_FLAGGED, accel_hold.flagged),
            ] {
                v.integer[r as usize] = clip(x);
            }
            v.integer[vr::FRAMES_STATUS as usize] = *last_status as i32;
            v.integer[vr::FRAMES_VERDICT as usize] = *last_verdict;
            let j = stream.checker.jitter();
            v.set(vr::FRAMES_JITTER_MAX, j.max_abs_us * 1e-6);
            v.set(vr::FRAMES_JITTER_STD, j.std_us * 1e-6);
        }
        if let Some(t) = &self.truth {
            let ts = &t.sample;
            v.set(vr::TRUTH_LATITUDE, ts.position.latitude.to_degrees());
            v.set(vr::TRUTH_LONGITUDE, ts.position.longitude.to_degrees());
            v.set(vr::TRUTH_HEIGHT, ts.position.height);
            let [i, a, f] = ts.angles.to_degrees();
            v.set(vr::TRUTH_INCLINATION, i);
            v.set(vr::TRUTH_AZIMUTH, a);
            v.set(vr::TRUTH_TOOLFACE, f);
            v.set(vr::TRUTH_MD, ts.md);
            v.boolean[vr::TRUTH_DRILLING as usize] = ts.moving;
            let e = &t.error;
            v.set(vr::ERR_INCLINATION, e.inclination_deg);
            v.set(vr::ERR_TOOLFACE, e.toolface_deg);
            v.set(vr::ERR_AZIMUTH, e.azimuth_deg);
            v.set(vr::ERR_EAST, e.east_m);
            v.set(vr::ERR_NORTH, e.north_m);
            v.set(vr::ERR_VERTICAL, e.vertical_m);
            v.set(vr::ERR_HORIZONTAL, e.horizontal_m());
            for (first, m) in [
                (vr::MAX_INCLINATION, &self.maxima.whole_run),
                (vr::MAXC_INCLINATION, &self.maxima.after_first_connection),
            ] {
                for (k, x) in m.values().into_iter().enumerate() {
                    v.set(first + k as u32, x);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
