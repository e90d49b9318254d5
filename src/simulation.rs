//! The semi-physical simulation (paper §4): generator → sensor errors → engine → errors against
//! the truth, for one method and one noise realisation.

use crate::error::ParamError;
use crate::evaluate::{LazyMaxima, NavError, RunMaxima};
use crate::filter::error_state::ErrorState;
use crate::filter::model::{ATT, POS, VEL};
use crate::nav::angles::SurveyAngles;
use crate::nav::{NavState, Strapdown};
use crate::scenario::{Epoch, PipeTally, Trajectory, TruthSample};
use crate::sensor::{FixedBias, ImuSample, VibrationSensitivity};
use crate::smoother::SmootherError;
use crate::survey::{DrillingInput, Engine, EventCounts, FilterTuning, Method};
use nalgebra::{Matrix3, Vector3};

/// What a free-inertial run produced: maxima (whole run and after the first connection) and the
/// final error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunResult {
    pub maxima: RunMaxima,
    pub final_error: NavError,
}

/// The navigation state that equals the truth (the tie-in the paper initialises with).
pub fn initial_state(truth: &TruthSample) -> NavState {
    NavState {
        time: truth.time,
        position: truth.position,
        velocity: truth.velocity,
        attitude: truth.angles.q_bn(),
    }
}

/// Free-inertial navigation over a whole trajectory, with optional fixed sensor biases (the bare
/// mechanization, without the engine).
pub fn free_inertial(trajectory: &Trajectory, bias: Option<FixedBias>) -> RunResult {
    let mut ins = Strapdown::new(initial_state(&trajectory.initial()));
    let mut maxima = RunMaxima::default();
    let mut final_error = NavError::default();
    for epoch in trajectory.epochs() {
        let imu = match bias {
            Some(b) => b.apply(&epoch.imu),
            None => epoch.imu,
        };
        ins.step(&imu);
        final_error = NavError::between(ins.state(), &epoch.truth);
        maxima.include(&final_error, &epoch.truth);
    }
    RunResult {
        maxima,
        final_error,
    }
}

/// What else a realisation gets wrong besides the inertial sensors: the INS's initial error and
/// the pipe tally's error per stand. [`Perturbations::none`] is the paper's setup (the INS starts
/// at the truth, the tally is exact); [`Perturbations::draw`] draws both from what the filter
/// assumes, for consistency checks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Perturbations {
    /// Initial error applied to the INS at the tie-in: its position, velocity and attitude
    /// blocks (filter definitions; the others are not used).
    pub initial_error: ErrorState,
    /// Measurement error of each pipe in the tally, in order (m); missing entries are 0.
    pub pipe_errors_m: Vec<f64>,
}

impl Perturbations {
    pub fn none() -> Self {
        Self::default()
    }

    /// Initial errors from `P₀` and pipe errors from `pipe_tally_sigma_m`, on their own random
    /// stream of `seed`.
    pub fn draw(
        tuning: &FilterTuning,
        position: &crate::nav::Position,
        pipes: usize,
        seed: u64,
    ) -> Self {
        let mut normal = crate::sensor::process::NormalStream::new(seed, STREAM_PERTURBATIONS);
        let p0 = tuning.initial_covariance(position);
        // Position, velocity, attitude, in that order, each axis from its own 1σ.
        let mut block = |first: usize| {
            Vector3::from_fn(|k, _| p0[(first + k, first + k)].sqrt() * normal.draw())
        };
        let mut initial_error = ErrorState::zeros();
        initial_error.set_position(&block(POS));
        initial_error.set_velocity(&block(VEL));
        initial_error.set_attitude(&block(ATT));
        let pipe_errors_m = (0..pipes)
            .map(|_| tuning.pipe_tally_sigma_m * normal.draw())
            .collect();
        Perturbations {
            initial_error,
            pipe_errors_m,
        }
    }

    /// [`Perturbations::draw`] for a run on `trajectory`. Where its depth effect already draws
    /// a per-stand tally error the pipes' own are zero, so the truth's tally carries the one
    /// error the filter's tuning describes, not two of it (the draws are made all the same, so
    /// the initial errors do not change).
    pub fn for_run(tuning: &FilterTuning, trajectory: &Trajectory, seed: u64) -> Self {
        let pipes = trajectory.connections().len();
        let mut p = Self::draw(tuning, &trajectory.initial().position, pipes, seed);
        if trajectory.field().0.stand_tally_sigma_m > 0.0 {
            p.pipe_errors_m.iter_mut().for_each(|e| *e = 0.0);
        }
        p
    }

    /// The INS's initial state: the truth with the initial error applied.
    pub fn initial_state(&self, truth: &TruthSample) -> NavState {
        self.initial_error.apply_to(&initial_state(truth))
    }

    /// The tally's measured depth at the `k`-th connection (1-based) whose true depth is `md`.
    pub fn tally(&self, k: usize, md: f64) -> f64 {
        md + self.pipe_errors_m.iter().take(k).sum::<f64>()
    }
}

/// Random stream of [`Perturbations::draw`] (distinct from the sensor model's streams).
const STREAM_PERTURBATIONS: u64 = 0x80;

/// The filter's consistency at one survey station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationCheck {
    pub time: f64,
    pub md: f64,
    /// The estimate there (filter or smoother), its survey angles and the covariance of its
    /// position error (latitude, longitude in rad, height in m: the filter's definitions).
    pub nav: NavState,
    pub angles: SurveyAngles,
    pub position_covariance: Matrix3<f64>,
    /// Covariance of the misalignment (east, north, up; rad²).
    pub attitude_covariance: Matrix3<f64>,
    pub error: NavError,
    /// The truth there.
    pub truth: TruthSample,
    /// Normalised estimation error squared of position (3 dof) and misalignment (3 dof).
    pub nees_position: f64,
    pub nees_attitude: f64,
}

/// One recorded instant for plots.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistoryPoint {
    pub time: f64,
    pub md: f64,
    pub error: NavError,
    /// 1σ east/north/up (m).
    pub position_sigma_m: Vector3<f64>,
}

/// The outcome of one method on one realisation.
#[derive(Debug, Clone, PartialEq)]
pub struct MethodRun {
    pub method: Method,
    pub maxima: RunMaxima,
    pub final_error: NavError,
    pub stations: Vec<StationCheck>,
    pub history: Vec<HistoryPoint>,
    pub counts: EventCounts,
    /// The definitive survey over the same run, when asked for ([`run_method_smoothed_on`]).
    pub smoothed: Option<SmoothedRun>,
    /// With the field states on: their estimate at the end of the run against the truth.
    pub field_states: Option<FieldStateCheck>,
    /// Where the whole run's azimuth maximum was reached (its first sample).
    pub azimuth_max_at: MaxAt,
}

/// The instant of a run maximum: time (s) and the truth's MD (m) there.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct MaxAt {
    pub time_s: f64,
    pub md_m: f64,
}

impl MaxAt {
    /// Moves to `t` where the maximum `after` rose above `before`.
    fn update(&mut self, before: f64, after: f64, t: &TruthSample) {
        if after != before {
            *self = MaxAt {
                time_s: t.time,
                md_m: t.md,
            };
        }
    }
}

/// The field states at the end of a run: estimate, 1σ and truth of `[μ_x, μ_z, s]` (the hole's
/// direction in the tool's body axes `(μ_x + g u_x, 1, μ_z + g u_z)`, `u` the upward vertical in
/// body axes, the depth scale), and the shock gate's count. Without the sag state the `μ`
/// truth is the whole offset (the sag's share included).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FieldStateCheck {
    pub estimate: [f64; 3],
    pub sigma: [f64; 3],
    pub truth: [f64; 3],
    pub shock_epochs: u64,
    /// With the g-sensitivity states on: their estimate, 1σ and truth (row-major, gyro by
    /// specific-force axis, °/h per g).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gyro_g: Option<GyroGCheck>,
    /// With the sag state on: `[estimate, 1σ, truth]` of the sag at 90° inclination (rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sag: Option<[f64; 3]>,
}

/// The g-sensitivity states at the end of a run (row-major `G_ij`, °/h per g).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GyroGCheck {
    pub estimate: [f64; 9],
    pub sigma: [f64; 9],
    pub truth: [f64; 9],
}

/// The truth of the depth-scale state at a sample: the tally's `d(tally)/d(MD) − 1` there
/// (scale and stretch; 0 without depth errors).
fn true_depth_scale(trajectory: &Trajectory, init: &TruthSample, t: &TruthSample) -> f64 {
    let (field, seed) = trajectory.field();
    crate::scenario::depth::DepthErrors::draw(field, seed).map_or(0.0, |d| {
        let tvd = init.position.height - t.position.height;
        d.rate_factor(t.md, tvd, t.hole.inclination.cos()) - 1.0
    })
}

/// The truth of the misalignment states at a sample: the hole axis in the tool's body axes.
fn true_misalignment(t: &TruthSample) -> [f64; 2] {
    let u = crate::nav::angles::hole_direction_enu(t.hole.inclination, t.hole.azimuth);
    let b = t.angles.q_bn().inverse_transform_vector(&u);
    [b.x / b.y, b.z / b.y]
}

/// The smoother's result beside the filter's, both evaluated at the filter epochs (10 Hz: the
/// smoother exists only there), so the two are compared on the same instants.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothedRun {
    pub maxima: RunMaxima,
    pub final_error: NavError,
    pub stations: Vec<StationCheck>,
    /// The filter's maxima over the same filter epochs.
    pub filter_maxima_at_epochs: RunMaxima,
    /// Where the smoothed azimuth's whole-run maximum was reached (the latest such epoch).
    pub azimuth_max_at: MaxAt,
}

/// `xᵀ P⁻¹ x`, or infinity when `P` is singular.
fn nees(x: &Vector3<f64>, p: &Matrix3<f64>) -> f64 {
    match p.cholesky() {
        Some(c) => x.dot(&c.solve(x)),
        None => f64::INFINITY,
    }
}

/// Runs one method through the engine over the trajectory. `corrupt` turns each ideal sample
/// into the sensor's output (noise, biases, …); `history_every` records every N-th sample.
pub fn run_method(
    trajectory: &Trajectory,
    method: Method,
    tuning: &FilterTuning,
    corrupt: impl FnMut(&ImuSample) -> ImuSample,
    history_every: Option<usize>,
) -> Result<MethodRun, ParamError> {
    run_method_on(
        trajectory,
        trajectory.epochs(),
        method,
        tuning,
        corrupt,
        &Perturbations::none(),
        history_every,
    )
}

/// [`run_method`] over epochs generated beforehand (Monte Carlo shares one generation).
pub fn run_method_on(
    trajectory: &Trajectory,
    epochs: impl IntoIterator<Item = Epoch>,
    method: Method,
    tuning: &FilterTuning,
    corrupt: impl FnMut(&ImuSample) -> ImuSample,
    perturbations: &Perturbations,
    history_every: Option<usize>,
) -> Result<MethodRun, ParamError> {
    run_method_smoothed_on(
        trajectory,
        epochs,
        method,
        tuning,
        corrupt,
        perturbations,
        history_every,
        false,
    )
    .map_err(|e| match e {
        RunError::Param(p) => p,
        RunError::Smoother(_) => unreachable!("no smoothing asked for"),
    })
}

/// Why a run could not be done.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    Param(ParamError),
    Smoother(SmootherError),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Param(e) => e.fmt(f),
            RunError::Smoother(e) => write!(f, "smoother: {e}"),
        }
    }
}

impl std::error::Error for RunError {}

/// The misalignment `φ` of `nav`'s attitude from the truth's (east, north, up; rad), as the
/// filter's attitude states define it.
fn attitude_error(nav: &NavState, t: &TruthSample) -> Vector3<f64> {
    -(nav.attitude * t.angles.q_bn().inverse()).scaled_axis()
}

impl StationCheck {
    /// [`attitude_error`] of the station's estimate.
    pub fn attitude_error(&self) -> Vector3<f64> {
        attitude_error(&self.nav, &self.truth)
    }
}

/// Position and attitude NEES of a state against the truth, with covariance `p`.
fn station_check(
    nav: &NavState,
    angles: &SurveyAngles,
    error: NavError,
    t: &TruthSample,
    p: &crate::filter::model::StateMat,
) -> StationCheck {
    let dp = Vector3::new(
        nav.position.latitude - t.position.latitude,
        nav.position.longitude - t.position.longitude,
        nav.position.height - t.position.height,
    );
    let phi = attitude_error(nav, t);
    let position_covariance = p.fixed_view::<3, 3>(POS, POS).into_owned();
    let attitude_covariance = p.fixed_view::<3, 3>(ATT, ATT).into_owned();
    StationCheck {
        time: t.time,
        md: t.md,
        nav: *nav,
        angles: *angles,
        position_covariance,
        attitude_covariance,
        error,
        truth: *t,
        nees_position: nees(&dp, &position_covariance),
        nees_attitude: nees(&phi, &attitude_covariance),
    }
}

/// [`run_method_on`] that, with `smooth`, also keeps the filter history and smooths it at the
/// end ([`MethodRun::smoothed`]).
#[allow(clippy::too_many_arguments)]
pub fn run_method_smoothed_on(
    trajectory: &Trajectory,
    epochs: impl IntoIterator<Item = Epoch>,
    method: Method,
    tuning: &FilterTuning,
    mut corrupt: impl FnMut(&ImuSample) -> ImuSample,
    perturbations: &Perturbations,
    history_every: Option<usize>,
    smooth: bool,
) -> Result<MethodRun, RunError> {
    let init = trajectory.initial();
    let mut engine = Engine::new(
        perturbations.initial_state(&init),
        init.md,
        method,
        *tuning,
        trajectory.params().sample_rate_hz,
    )
    .map_err(RunError::Param)?;
    // The truth at each filter epoch, with the filter's reported angles there (for the smoother).
    let mut epoch_truth = Vec::new();
    if smooth {
        engine.record_history();
        epoch_truth.push((
            init,
            SurveyAngles::from_q_bn(&engine.solution().nav.attitude, 0.0),
        ));
    }
    let mut maxima = LazyMaxima::default();
    let mut azimuth_max_at = MaxAt::default();
    let mut stations = Vec::new();
    let mut history = Vec::new();
    let mut connections = 0;
    // The rig's tally of this well (its field depth errors) under the perturbations' own.
    let mut rig = PipeTally::for_trajectory(trajectory, 0.0);
    let (field, field_seed) = trajectory.field();
    let sensitivity = VibrationSensitivity::draw(field, field_seed);
    let planned_speed = crate::units::m_per_min_to_m_s(trajectory.params().speed_m_per_min);
    // The iterator writes each epoch into one of two slots in turn, where the loop reads it in
    // place: no copy of the epoch per sample, and the last one is still held after the loop.
    let mut slots: [Option<Epoch>; 2] = [None, None];
    let mut epochs = epochs.into_iter();
    for k in 0.. {
        slots[k % 2] = epochs.next();
        let Some(epoch) = &slots[k % 2] else {
            break;
        };
        let t = &epoch.truth;
        connections += usize::from(t.connection);
        let input = DrillingInput {
            drilling: t.moving,
            connection_md: rig
                .advance(t)
                .map(|md| perturbations.tally(connections, md)),
            // The rig's rate of penetration: the plan's, which the generator holds exactly
            // between the speed ramps, as the rig's depth measurement reports it.
            rop_m_s: Some(rig.rop_m_s(planned_speed, t)),
        };
        let reading = VibrationSensitivity::read(
            sensitivity.as_ref(),
            &epoch.imu,
            &epoch.vibration_mean_square,
            &mut corrupt,
        );
        // The solution's survey angles only where something uses them (`Engine::advance`).
        engine.advance(&reading, &input);
        let nav = engine.nav();
        let azimuth_before = maxima.maxima.whole_run.azimuth_deg;
        let evaluated = maxima.include(nav, t, epoch.truth_latitude_trig, || engine.angles());
        azimuth_max_at.update(azimuth_before, maxima.maxima.whole_run.azimuth_deg, t);
        let new_epoch = smooth && engine.history_len() > epoch_truth.len();
        let recorded = history_every.is_some_and(|n| k % n == 0);
        if !(new_epoch || t.connection || recorded) {
            continue;
        }
        let angles = engine.angles();
        let error = evaluated.unwrap_or_else(|| NavError::with_angles(nav, &angles, t));
        if smooth {
            if new_epoch {
                epoch_truth.push((*t, angles));
            } else if t.connection {
                // A station update on an epoch boundary lands in the previous epoch's record,
                // which then holds this sample's state.
                if let Some(last) = epoch_truth.last_mut() {
                    *last = (*t, angles);
                }
            }
        }
        if t.connection {
            stations.push(station_check(nav, &angles, error, t, engine.covariance()));
        }
        if recorded {
            history.push(HistoryPoint {
                time: t.time,
                md: t.md,
                error,
                position_sigma_m: engine.solution().position_sigma_m,
            });
        }
    }
    // The slot the iterator's end left empty is the one after the last epoch's.
    let last_truth = slots.iter().flatten().next().map(|e| e.truth);
    // The last sample's error (none before the first sample: the default, as before).
    let final_error = last_truth.map_or_else(NavError::default, |t| {
        NavError::with_angles(engine.nav(), &engine.angles(), &t)
    });
    let maxima = maxima.maxima;
    let last_truth = last_truth.unwrap_or(init);
    let smoothed = if smooth {
        let history = engine.take_history().expect("recorded since the start");
        // The smoother hands its epochs from the last to the first; the maxima after the first
        // connection count from that epoch on, as in the filter's forward pass.
        let first_connection = epoch_truth
            .iter()
            .position(|(t, _)| t.connection)
            .unwrap_or(epoch_truth.len());
        let mut run = SmoothedRun {
            maxima: RunMaxima::default(),
            final_error: NavError::default(),
            stations: Vec::new(),
            filter_maxima_at_epochs: RunMaxima::default(),
            azimuth_max_at: MaxAt::default(),
        };
        let mut last = true;
        crate::smoother::smooth_each(&history, |k, s| {
            let Some((t, filter_angles)) = epoch_truth.get(k) else {
                return;
            };
            let angles = SurveyAngles::from_q_bn(&s.nav.attitude, filter_angles.azimuth);
            let error = NavError::with_angles(&s.nav, &angles, t);
            let after = k >= first_connection;
            let azimuth_before = run.maxima.whole_run.azimuth_deg;
            run.maxima.include_at(&error, after);
            run.azimuth_max_at
                .update(azimuth_before, run.maxima.whole_run.azimuth_deg, t);
            if last {
                run.final_error = error;
                last = false;
            }
            let filter_error = NavError::with_angles(history.filter_nav(k), filter_angles, t);
            run.filter_maxima_at_epochs.include_at(&filter_error, after);
            if t.connection {
                run.stations
                    .push(station_check(&s.nav, &angles, error, t, &s.p));
            }
        })
        .map_err(RunError::Smoother)?;
        run.stations.reverse();
        Some(run)
    } else {
        None
    };
    let sag = engine
        .field_sag()
        .map(|(est, sigma)| [est, sigma, trajectory.field_draws().sag_rad]);
    let field_states = engine.field_states().map(|(est, sigma)| {
        let [mut mx, mut mz] = true_misalignment(&last_truth);
        if let Some([_, _, g]) = sag {
            // The body-fixed part: the offset less the sag's, `g (u_x, u_z)`.
            let up = last_truth
                .angles
                .q_bn()
                .inverse_transform_vector(&Vector3::z());
            mx -= g * up.x;
            mz -= g * up.z;
        }
        FieldStateCheck {
            estimate: est.into(),
            sigma: sigma.into(),
            truth: [mx, mz, true_depth_scale(trajectory, &init, &last_truth)],
            shock_epochs: engine.field_counts().map_or(0, |c| c.shock_epochs),
            sag,
            gyro_g: engine.field_gyro_g().map(|(est, sigma)| {
                // rad/s per m/s² → °/h per g.
                let unit = crate::sensor::params::STANDARD_GRAVITY_M_S2
                    / crate::units::deg_h_to_rad_s(1.0);
                let truth = sensitivity
                    .as_ref()
                    .map_or_else(Matrix3::zeros, |s| s.gyro_g - s.gyro_g_compensation);
                let row_major =
                    |m: &Matrix3<f64>| std::array::from_fn(|k| m[(k / 3, k % 3)] * unit);
                GyroGCheck {
                    estimate: row_major(&est),
                    sigma: row_major(&sigma),
                    truth: row_major(&truth),
                }
            }),
        }
    });
    Ok(MethodRun {
        field_states,
        azimuth_max_at,
        method,
        maxima,
        final_error,
        stations,
        history,
        counts: engine.counts(),
        smoothed,
    })
}
