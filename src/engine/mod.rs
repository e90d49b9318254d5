//! The engine: one step function that consumes a sensor sample plus drilling events and returns
//! the navigation solution with its covariance. The CLI, the FMU and the HIL bench all call
//! [`Engine::step`].
//!
//! Each step integrates the sample in the strapdown INS (100 Hz). The error covariance is
//! propagated at the filter rate (default 10 Hz: the error dynamics are slow, Schuler period
//! 84 min) with `F` evaluated at the end of the interval and the interval's mean specific force.
//! Aiding updates follow the method (paper Table 4; docs/algorithms.md §5.9):
//!
//! | method | updates |
//! |---|---|
//! | INS | none |
//! | M1 | ZUPT at every filter epoch while stopped |
//! | M2 | body velocity `[0, v̄, 0]` at every filter epoch after the first connection, `v̄` = last stand's length / time between its connections |
//! | M3 | NHC at every filter epoch while drilling, and the MCM station position at each connection |
//! | M4 | NHC, the MCM station's along-hole position at each connection against the chain's error state (see [`crate::aiding::StationAlongHole`], [`crate::filter::model`]), ZUPT at every filter epoch while stopped, and while drilling the axial speed with the NHC as one body-velocity update `[0, v̄_d, 0]`; `v̄_d` = last stand's tally length / its drilling time (before the first connection: the rig's reported ROP) |
//!
//! After every accepted update the estimated errors are fed back into the INS and the bias
//! estimates (closed loop).

pub mod chain;
pub mod field;
pub mod guard;
mod hint;
pub mod lockout;
pub mod method;
mod station;
mod sums;
pub mod tuning;
mod updates;

pub use crate::filter::error_state::correct;
pub use field::{FieldCounts, FieldPlan, FieldTuning};
pub use guard::{EngineEvent, EventCounts, MAX_COURSE_M};
pub use method::{Aiding, EpochAid, Method, StationAid};
pub use tuning::{
    FilterTuning, InitialSigma, AIDING_REFERENCE_RATE_HZ, NHC_FLOOR_M_S,
    VIBRATING_TOOL_ACCEL_BIAS_RW, VIBRATING_TOOL_GYRO_BIAS_RW, ZUPT_FLOOR_M_S,
};

use crate::error::ParamError;
use crate::filter::error_state::{scale_navigation_block, LocalMetres, SensorEstimates};
use crate::filter::model::{StateMat, ATT, POS};
use crate::filter::smoother::{History, Propagation};
use crate::filter::{model, Kalman};
use crate::nav::angles::SurveyAngles;
use crate::nav::{NavState, Strapdown};
use crate::sensor::ImuSample;
use chain::McmChain;
use guard::EventLog;
use hint::AzimuthHint;
use nalgebra::{Matrix3, Vector3};
pub use station::StationRecord;
use station::{chain_starts_at_the_tie_in, MCM_ARC_MISFIT_M};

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
    /// `∫C_b^n dt` over the epoch's samples (trapezoid per sample), for `Φ`'s sensor coupling.
    #[serde(default)]
    sum_c_bn_dt: Matrix3<f64>,
    last_sample: Option<ImuSample>,
    azimuth_hint: AzimuthHint,
    stations: Vec<StationRecord>,
    #[serde(flatten)]
    chain: McmChain,
    /// The covariance-derived outputs (1σ position and attitude), derived once per filter epoch
    /// (after its propagation and updates), not at every sample.
    #[serde(default)]
    sigmas: Option<Sigmas>,
    /// Not saved with the engine (FMU state): the log is drained after every step there.
    #[serde(skip)]
    events: EventLog,
    /// The filter epochs kept for the smoother, when asked for (not part of the FMU state).
    #[serde(skip)]
    history: Option<History>,
    counts: EventCounts,
    /// The tool travels up the hole: the tally's MD decreases from station to station
    /// ([`Engine::set_tripping_out`]).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    tripping_out: bool,
    /// The field states and robust aiding ([`field`]), when the tuning asks for them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    field: Option<field::FieldFilter>,
    /// Rejected updates in a row, and a lockout's covariance scale owed to the next
    /// propagation ([`lockout`]).
    #[serde(default)]
    gate_watch: lockout::GateWatch,
    /// The process noise's trapezoid halves for the last epoch's `Δt` ([`model::HalfNoise`]),
    /// formed again when the `Δt` changes (the tuning is the engine's for its life). Derived,
    /// not saved.
    #[serde(skip)]
    half_noise: Option<model::HalfNoise>,
    /// The last epoch's `Φ`, kept so that the next is written over it rather than into a
    /// zeroed one (every block is set at every epoch). Derived, not saved.
    #[serde(skip)]
    transition: model::Transition,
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
        if method.aiding().chain_state {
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
            sum_c_bn_dt: Matrix3::zeros(),
            last_sample: None,
            azimuth_hint: AzimuthHint::value(angles.azimuth),
            stations: vec![StationRecord {
                time: initial.time,
                md: tie_in_md,
                angles,
                mcm_position: initial.position,
            }],
            chain: McmChain::at_tie_in(initial.position, tuning.initial.position_m),
            sigmas: None,
            events: EventLog::default(),
            history: None,
            counts: EventCounts::default(),
            tripping_out: false,
            field: tuning.field.map(|t| field::FieldFilter::new(t, &initial)),
            gate_watch: lockout::GateWatch::default(),
            half_noise: None,
            transition: model::Transition::zeros(),
        })
    }

    pub fn method(&self) -> Method {
        self.method
    }

    /// The tool is tripped out of the hole: connections come at decreasing MD (the courses,
    /// the minimum-curvature chain's steps and the stands' speeds along the body `y` axis are
    /// then negative).
    pub fn set_tripping_out(&mut self, out: bool) {
        self.tripping_out = out;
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
        self.events.take()
    }

    /// Checks a sample; a bad one is replaced by the last good one (held over its interval).
    /// Keeps the last good sample.
    /// `AVX`: the check's AVX build ([`Engine::advance_any`]).
    #[inline(always)]
    fn admit<const AVX: bool>(&mut self, sample: &ImuSample) -> Option<ImuSample> {
        let now = self.ins.state().time;
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `AVX` only from `advance_avx`.
        let ok = if AVX {
            unsafe { guard::sample_ok_avx(sample, now) }
        } else {
            guard::sample_ok(sample, now)
        };
        #[cfg(not(target_arch = "x86_64"))]
        let ok = guard::sample_ok(sample, now);
        if ok {
            self.last_sample = Some(*sample);
            return Some(*sample);
        }
        let good = self.refuse(sample, now);
        if let Some(good) = good {
            if self.last_sample.is_none() || good == *sample {
                self.last_sample = Some(good);
            }
        }
        good
    }

    /// [`Engine::admit`] of a sample the check refused: the event, and the held sample.
    #[cold]
    #[inline(never)]
    fn refuse(&mut self, sample: &ImuSample, now: f64) -> Option<ImuSample> {
        let Some(reason) = guard::sample_fault(sample, now) else {
            return Some(*sample);
        };
        self.counts.samples_rejected += 1;
        self.events.push(EngineEvent::SampleRejected {
            time: sample.time,
            reason,
        });
        // Hold the last good rates over the bad sample's interval, if the timing is usable.
        match (self.last_sample, guard::timing_ok(sample, now)) {
            (Some(last), true) => Some(ImuSample {
                time: sample.time,
                dt: sample.dt,
                ..last
            }),
            _ => None,
        }
    }

    /// One step: integrate the sample, propagate, aid, feed back. Bad input is refused with an
    /// event (see [`Engine::take_events`]) and the solution continues.
    pub fn step(&mut self, sample: &ImuSample, input: &DrillingInput) -> Solution {
        self.advance(sample, input);
        let solution = self.solution();
        self.azimuth_hint = AzimuthHint::value(solution.angles.azimuth);
        solution
    }

    /// [`Engine::step`] without forming its [`Solution`]: the state after it is the same, and
    /// [`Engine::nav`], [`Engine::angles`] and [`Engine::solution`] give what `step` returns.
    /// The survey angles (three `atan2` and a `hypot`) are derived only when asked for, so a
    /// caller that needs them at a few samples (the simulation's evaluation) does not pay for
    /// them at the others.
    pub fn advance(&mut self, sample: &ImuSample, input: &DrillingInput) {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            // SAFETY: the CPU has AVX (`cpu::avx` checked it).
            unsafe { self.advance_avx(sample, input) };
            return;
        }
        self.advance_any::<false>(sample, input);
    }

    /// [`Engine::advance_any`] compiled for AVX (the same IEEE operations, no fused
    /// multiply-add: the same state bit for bit) for the per-sample sums, in four-lane
    /// operations, and what inlines.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn advance_avx(&mut self, sample: &ImuSample, input: &DrillingInput) {
        self.advance_any::<true>(sample, input);
    }

    /// One step; `AVX` (the CPU has it) takes the per-sample sums' AVX build.
    #[inline(always)]
    fn advance_any<const AVX: bool>(&mut self, sample: &ImuSample, input: &DrillingInput) {
        if let Some(good) = self.admit::<AVX>(sample) {
            let mut corrected = ImuSample {
                gyro: good.gyro - self.gyro_bias - self.gyro_gm,
                accel: good.accel - self.accel_bias,
                ..good
            };
            if let Some(g) = self.field.as_ref() {
                if let Some(g_f) = g.gyro_g_correction(&corrected.accel) {
                    corrected.gyro -= g_f;
                }
            }
            // Mean specific force in n and mean attitude matrix over the interval, for Φ. The
            // attitude is the mean of the sample's start and end: under string rotation (4.8° a
            // sample at 80 rpm) the start's alone turns the rotating lateral specific force by
            // half a sample, a constant error of ½|Δθ||f_lat|/Δt (0.3 m/s² at 50° inclination).
            // The start's matrix is the strapdown's (and the last sample's end's).
            let start = self.ins.state().attitude;
            let c_start = *self.ins.attitude_matrix();
            #[cfg(target_arch = "x86_64")]
            if AVX {
                // SAFETY: `AVX` only from `advance_avx`.
                unsafe { self.ins.step_avx(&corrected) };
            } else {
                self.ins.step(&corrected);
            }
            #[cfg(not(target_arch = "x86_64"))]
            self.ins.step(&corrected);
            let (sum_f, sum_c) = (&mut self.sum_f_n_dt, &mut self.sum_c_bn_dt);
            let c = (&c_start, self.ins.attitude_matrix());
            let (dv, dt) = (corrected.delta_velocity(), corrected.dt);
            #[cfg(target_arch = "x86_64")]
            if AVX {
                // SAFETY: `AVX` only from `advance_avx`.
                unsafe { sums::add_sample_avx(sum_f, sum_c, c, &dv, dt) };
            } else {
                sums::add_sample_any(sum_f, sum_c, c, &dv, dt);
            }
            #[cfg(not(target_arch = "x86_64"))]
            sums::add_sample_any(sum_f, sum_c, c, &dv, dt);
            if let Some(f) = self.field.as_mut() {
                f.sample(self.ins.state(), &start, &corrected);
            }
            self.pending += 1;
            self.pending_dt += corrected.dt;
            let p = &self.kf.p;
            self.chain
                .sample(corrected.dt, input.drilling, || angle_var(p));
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
        self.azimuth_hint.follow(&self.ins.state().attitude);
    }

    fn propagate(&mut self) {
        if self.pending == 0 {
            return;
        }
        let dt = self.pending_dt;
        let f_n = self.sum_f_n_dt / dt;
        let f_n = match self.field.as_mut() {
            Some(f) => {
                let nav = self.ins.state();
                let g = crate::nav::earth::gravity(nav.position.latitude, nav.position.height);
                f.phi_specific_force(&f_n, dt, &(nav.attitude * Vector3::y()), g)
            }
            None => f_n,
        };
        let nav = *self.ins.state();
        let c_bn_mean = self.sum_c_bn_dt / dt;
        // Formed in place (a returned `Φ` is a copy of its blocks), over the last epoch's.
        let phi = &mut self.transition;
        let c_bn = &phi.set_over(&nav, &f_n, Some(&c_bn_mean), &self.tuning.process, dt);
        let phi = &self.transition;
        let noise = &self.tuning.process;
        let half = match &mut self.half_noise {
            Some(h) if h.dt() == dt => h,
            kept => kept.insert(model::HalfNoise::new(noise, dt)),
        };
        self.kf.predict_trapezoid(phi, half.at(c_bn));
        let gamma = self
            .field
            .as_mut()
            .and_then(|f| f.predict(&mut self.kf, phi, dt));
        self.sigmas = None;
        // The estimate decays with its model, so the error state β follows Φ's decay too.
        self.gyro_gm.component_mul_assign(&phi.gm_decay());
        if self.history.is_some() {
            let estimates = self.estimates();
            let p = self.kf.p;
            if let Some(h) = self.history.as_mut() {
                let propagation = Propagation {
                    nav,
                    f_n,
                    dt,
                    c_bn_mean: Some(c_bn_mean),
                };
                h.open_epoch(propagation, &p, &nav, &estimates);
                if let Some(f) = self.field.as_ref() {
                    h.field_predict(&f.aug, gamma.as_ref());
                }
            }
        }
        // After the epoch's record: its checkpoint holds the covariance without the scale,
        // which the smoother replays as an operation of the epoch.
        if let Some(scale) = self.gate_watch.take_scale() {
            scale_navigation_block(&mut self.kf.p, scale);
            if let Some(h) = self.history.as_mut() {
                h.scale_navigation(scale);
            }
        }
        self.pending = 0;
        self.pending_dt = 0.0;
        self.sum_f_n_dt = Vector3::zeros();
        self.sum_c_bn_dt = Matrix3::zeros();
    }

    /// Starts keeping every filter epoch for the smoother ([`crate::filter::smoother`]), from
    /// the current state on; a few hundred bytes per epoch ([`History`]).
    pub fn record_history(&mut self) {
        if self.history.is_none() {
            let (noise, nav, estimates) = (self.tuning.process, self.ins.state(), self.estimates());
            self.history = Some(match self.field.as_ref() {
                Some(f) => History::new_joint(noise, &self.kf.p, &f.aug, nav, &estimates),
                None => History::new(noise, &self.kf.p, nav, &estimates),
            });
        }
    }

    /// The joint covariance of the 21 states and the field states, when these are on (tests).
    #[cfg(test)]
    pub(crate) fn joint_covariance(
        &self,
    ) -> Option<
        nalgebra::SMatrix<
            f64,
            { model::N + crate::filter::augmented::A },
            { model::N + crate::filter::augmented::A },
        >,
    > {
        self.field
            .as_ref()
            .map(|f| crate::filter::augmented::joint(&self.kf, &f.aug))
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
        let geodetic = Vector3::new(
            p[(POS, POS)].sqrt(),
            p[(POS + 1, POS + 1)].sqrt(),
            p[(POS + 2, POS + 2)].sqrt(),
        );
        Sigmas {
            position_m: LocalMetres::at(&nav.position).to_enu(&geodetic),
            attitude_rad: Vector3::new(
                p[(ATT, ATT)].sqrt(),
                p[(ATT + 1, ATT + 1)].sqrt(),
                p[(ATT + 2, ATT + 2)].sqrt(),
            ),
        }
    }

    /// The navigation state now (the solution's `nav`).
    pub fn nav(&self) -> &NavState {
        self.ins.state()
    }

    /// The survey angles now (the solution's `angles`).
    pub fn angles(&self) -> SurveyAngles {
        let attitude = &self.ins.state().attitude;
        SurveyAngles::from_q_bn(attitude, self.azimuth_hint.for_attitude(attitude))
    }

    /// The current solution (no state change). The 1σ outputs are those derived after the last
    /// filter epoch (or now, before the first step).
    pub fn solution(&self) -> Solution {
        let nav = *self.ins.state();
        let angles = self.angles();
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

/// Variances (rad²) of the tilt (mean of the two horizontal axes: inclination's share) and of
/// the heading, from the covariance `p`.
fn angle_var(p: &StateMat) -> [f64; 2] {
    [
        0.5 * (p[(ATT, ATT)] + p[(ATT + 1, ATT + 1)]),
        p[(ATT + 2, ATT + 2)],
    ]
}

#[cfg(test)]
mod tests;
