//! Trajectory generator: the truth and the error-free sensor samples of a drilled well
//! (paper §4.1, docs/cli.md).
//!
//! The reading of the paper's standard trajectory implemented here ([`TrajectoryParams::default`]):
//! start at 35° N, 116° E, h = −1000 m with inclination 20°, azimuth 180°, toolface 0°; the tool
//! moves first, at 2 m/min along the hole, and stops for 1 min after every 10 m pipe (5 min of
//! drilling), 14 stops in 5100 s, 142 m drilled; inclination is linear in measured depth from 20°
//! to 50° (build rate 30°/142 m, a circular arc in a vertical plane on which MCM is exact);
//! azimuth and toolface constant; speed changes are 2 s quintic ramps ([`profile`]).
//!
//! Truth: `MD(t)` from the speed profile; `I, A` linear in MD, `T` linear in time; ENU velocity
//! `v = ṡ u(I, A)` with `u` the hole direction; height in closed form (`h = h₀ − TVD(MD)`);
//! latitude and longitude from `L̇ = v_N/(R_M+h)`, `λ̇ = v_E/((R_N+h) cos L)`.
//! Sensors (the [`ImuSample`] convention, mean over each interval): the continuous body rate
//! `ω_ib^b = C_n^b(ω_ie^n + ω_en^n) + ω_nb^b` and specific force
//! `f^b = C_n^b(v̇ + (2ω_ie^n + ω_en^n) × v − g^n)` (paper Eq. 4 solved for the sensor outputs),
//! integrated over each interval by 3-point Gauss–Legendre quadrature; latitude and longitude by
//! the same rule. Inside a cruise of a field-free, still well the rule is Simpson's on the
//! interval's start, middle and end instead, the start being the sample before's end ([`cruise`]:
//! fourth order, `(ω dt)⁴/2880` relative for a component turning at `ω`).
//!
//! A field hole ([`field`], [`hole`]; docs/field.md) changes this: the tool's attitude is the
//! hole frame turned by the misalignment and the sag (the sensors and `TruthSample::angles` are
//! the tool's, `TruthSample::hole` the hole's), a tortuous hole's angles wander about the plan's
//! (its height is then integrated with latitude and longitude), and rotary drilling adds the
//! string's turn to the toolface. With every magnitude 0 the well is the ideal one bit for bit.

mod cruise;
mod cursor;
pub mod depth;
mod fast;
pub mod field;
#[cfg(test)]
mod field_tests;
pub mod hole;
mod kinematics;
mod pair;
pub mod profile;
pub mod shock;
pub mod spec;
pub mod tally;
#[cfg(test)]
mod tests;
pub mod trip;
pub mod turntable;
pub mod vibration;

use crate::error::{check_range, ParamError};
use crate::nav::angles::{wrap_2pi, wrap_pi, SurveyAngles};
use crate::nav::earth::{self, Position};
use crate::sensor::ImuSample;
pub use cursor::{EpochCursor, Epochs};
use field::FieldParams;
pub use hole::FieldDraws;
use kinematics::{Kinematics, TrigMemo};
use nalgebra::{Matrix3, Vector3};
pub use profile::{DepthState, SpeedProfile};
pub use tally::{connection_md, PipeTally, TallyReader};
pub use trip::Trip;
use vibration::Vibration;
pub use vibration::VibrationParams;

/// Everything that shapes a generated well. Units are in the names; [`Default`] is the
/// paper's standard trajectory.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrajectoryParams {
    pub start_latitude_deg: f64,
    pub start_longitude_deg: f64,
    pub start_height_m: f64,
    pub start_inclination_deg: f64,
    pub start_azimuth_deg: f64,
    pub start_toolface_deg: f64,
    /// Inclination change per 30 m of measured depth.
    pub build_rate_deg_per_30m: f64,
    /// Azimuth change per 30 m of measured depth.
    pub turn_rate_deg_per_30m: f64,
    /// Rotation of the tool about its axis (string rotation), constant.
    pub toolface_rate_deg_per_s: f64,
    /// Toolface indexing: the driller turns the string by this angle during every connection
    /// (0 = none). The horizontal gyro biases then change sign or direction in the navigation
    /// frame from stand to stand, which separates them from the azimuth error.
    pub toolface_index_deg: f64,
    /// Duration of each indexing turn (a quintic smoothstep centred in the stop's zero-speed part).
    pub toolface_index_duration_s: f64,
    /// Cruise speed along the hole while drilling.
    pub speed_m_per_min: f64,
    /// Length drilled between stops; one pipe connection at each stop.
    pub pipe_length_m: f64,
    pub stop_duration_s: f64,
    /// Duration of each speed change (start or stop), centred on the nominal instant.
    pub ramp_duration_s: f64,
    pub duration_s: f64,
    pub sample_rate_hz: f64,
}

impl Default for TrajectoryParams {
    /// The defaults of the parameter specs ([`spec`]).
    fn default() -> Self {
        TrajectoryParams {
            start_latitude_deg: spec::START_LATITUDE.default,
            start_longitude_deg: spec::START_LONGITUDE.default,
            start_height_m: spec::START_HEIGHT.default,
            start_inclination_deg: spec::START_INCLINATION.default,
            start_azimuth_deg: spec::START_AZIMUTH.default,
            start_toolface_deg: spec::START_TOOLFACE.default,
            build_rate_deg_per_30m: spec::BUILD_RATE.default,
            turn_rate_deg_per_30m: spec::TURN_RATE.default,
            toolface_rate_deg_per_s: spec::STRING_ROTATION.default,
            toolface_index_deg: spec::TOOLFACE_INDEX.default,
            toolface_index_duration_s: spec::TOOLFACE_INDEX_DURATION.default,
            speed_m_per_min: spec::RATE_OF_PENETRATION.default,
            pipe_length_m: spec::STAND_LENGTH.default,
            stop_duration_s: spec::CONNECTION_DURATION.default,
            ramp_duration_s: spec::RAMP_DURATION.default,
            duration_s: spec::DURATION.default,
            sample_rate_hz: spec::SAMPLE_RATE.default,
        }
    }
}

impl TrajectoryParams {
    /// Checks every parameter and the well it makes; the error names the first offender.
    pub fn validate(&self) -> Result<(), ParamError> {
        // The static ranges are the specs' (the FMUs declare the same).
        for (spec, value) in [
            (spec::START_LATITUDE, self.start_latitude_deg),
            (spec::START_LONGITUDE, self.start_longitude_deg),
            (spec::START_HEIGHT, self.start_height_m),
            (spec::START_INCLINATION, self.start_inclination_deg),
            (spec::START_AZIMUTH, self.start_azimuth_deg),
            (spec::START_TOOLFACE, self.start_toolface_deg),
            (spec::BUILD_RATE, self.build_rate_deg_per_30m),
            (spec::TURN_RATE, self.turn_rate_deg_per_30m),
            (spec::STRING_ROTATION, self.toolface_rate_deg_per_s),
            (spec::RATE_OF_PENETRATION, self.speed_m_per_min),
            (spec::STAND_LENGTH, self.pipe_length_m),
            (spec::SAMPLE_RATE, self.sample_rate_hz),
        ] {
            spec.check(value)?;
        }
        let period = 1.0 / self.sample_rate_hz;
        let move_s = self.pipe_length_m / crate::units::m_per_min_to_m_s(self.speed_m_per_min);
        let ramp_min = 2.0 * period;
        let ramp_max = move_s.min(self.stop_duration_s.max(0.0));
        if !(self.ramp_duration_s.is_finite()
            && self.ramp_duration_s >= ramp_min
            && self.ramp_duration_s < ramp_max)
        {
            return Err(ParamError::new(
                "ramp_duration_s",
                self.ramp_duration_s,
                format!(
                    "finite, at least two sample periods ({ramp_min} s) and less than both the stop \
                     duration and the drilling time per pipe ({ramp_max} s)"
                ),
            ));
        }
        check_range(
            "stop_duration_s",
            self.stop_duration_s,
            ramp_min,
            spec::CONNECTION_DURATION.max,
            "s",
        )?;
        spec::TOOLFACE_INDEX.check(self.toolface_index_deg)?;
        if self.toolface_index_deg != 0.0 {
            // The turn must happen while the tool is at rest: inside the zero-speed part of the stop.
            check_range(
                "toolface_index_duration_s",
                self.toolface_index_duration_s,
                ramp_min,
                self.stop_duration_s - self.ramp_duration_s,
                "s (within the zero-speed part of a stop: stop_duration_s - ramp_duration_s)",
            )?;
        }
        spec::DURATION.check(self.duration_s)?;
        if self.duration_s < 2.0 * period {
            return Err(ParamError::new(
                "duration_s",
                self.duration_s,
                format!("at least two sample periods ({} s)", 2.0 * period),
            ));
        }
        let traj = Trajectory::unchecked(*self);
        let md_end = traj.profile.at(self.duration_s).md;
        let final_inc = self.start_inclination_deg + self.build_rate_deg_per_30m * md_end / 30.0;
        if !(0.0..=180.0).contains(&final_inc) {
            return Err(ParamError::new(
                "build_rate_deg_per_30m",
                self.build_rate_deg_per_30m,
                format!(
                    "a rate that keeps the inclination within 0 to 180 deg over the {md_end:.1} m \
                     drilled (it would reach {final_inc:.2} deg)"
                ),
            ));
        }
        Ok(())
    }
}

/// The true state of the tool at one sample instant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TruthSample {
    pub time: f64,
    pub position: Position,
    /// ENU velocity (m/s).
    pub velocity: Vector3<f64>,
    /// The tool's attitude (what the INS estimates): the hole's turned by the misalignment and
    /// the sag ([`hole`]).
    pub angles: SurveyAngles,
    /// The hole axis' inclination and azimuth, with the toolface of the hole frame (equal to
    /// `angles` in an ideal hole).
    pub hole: SurveyAngles,
    /// Measured depth drilled since the start (m).
    pub md: f64,
    /// Speed along the hole is non-zero.
    pub moving: bool,
    /// A pipe connection (survey station) happens in the interval ending at this sample: the
    /// first sample at which the tool is at rest in a stop.
    pub connection: bool,
}

/// The truth at `t_k` and the error-free sample over `(t_{k−1}, t_k]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Epoch {
    pub truth: TruthSample,
    pub imu: ImuSample,
    /// Mean square over the interval of the vibratory acceleration (the tones' and the shocks'),
    /// per body axis (m²/s⁴; zero for a still tool): what the sensors' vibration effects
    /// rectify ([`crate::sensor::VibrationSensitivity`]). Kept beside the sample, not in it: an
    /// [`ImuSample`] is what a sensor outputs, and no sensor outputs this.
    pub vibration_mean_square: Vector3<f64>,
    /// The sine and cosine of the truth's latitude by [`FineSinCos`] (a pure function of the
    /// latitude, the same on every path), which the evaluation's position error needs: the
    /// generator has them at hand.
    ///
    /// [`FineSinCos`]: crate::nav::trig::FineSinCos
    pub truth_latitude_trig: (f64, f64),
}

/// A pipe connection: the survey station at the start of a stop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Connection {
    /// Instant the tool comes to rest (s).
    pub time: f64,
    /// Measured depth of the station (m): a whole number of pipes.
    pub md: f64,
}

/// A generated well, ready to be iterated sample by sample.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Trajectory {
    params: TrajectoryParams,
    profile: SpeedProfile,
    start: Position,
    inc0: f64,
    azi0: f64,
    tool0: f64,
    /// rad per metre of MD.
    build: f64,
    /// rad per metre of MD.
    turn: f64,
    /// rad/s.
    tool_rate: f64,
    /// rad per connection.
    tool_index: f64,
    /// s.
    tool_index_duration: f64,
    dt: f64,
    samples: usize,
    /// Tool vibration added to the drilled path (none by default).
    vibration: Option<Vibration>,
    /// The field effects ([`field`]; the ideal hole by default) and the seed of their draws.
    field: FieldParams,
    field_seed: u64,
    /// The out-of-hole run's motion ([`trip`]; `None`: drilling in).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    trip: Option<trip::TripOut>,
    /// Their per-run values, drawn from `field` and `field_seed`.
    draws: FieldDraws,
    /// `C_a^b` of the misalignment ([`hole`]), if any.
    misalignment: Option<Matrix3<f64>>,
    /// The hole's wander about the plan, if any.
    tortuosity: Option<hole::Tortuosity>,
    /// Rotary drilling, if any.
    rotation: Option<hole::Rotation>,
}

pub(super) const GAUSS_NODES: [f64; 3] = [0.112_701_665_379_258_31, 0.5, 0.887_298_334_620_741_7];
pub(super) const GAUSS_WEIGHTS: [f64; 3] = [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0];

impl Trajectory {
    pub fn new(params: TrajectoryParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self::unchecked(params))
    }

    fn unchecked(p: TrajectoryParams) -> Self {
        let dt = 1.0 / p.sample_rate_hz;
        Trajectory {
            params: p,
            profile: SpeedProfile {
                speed: crate::units::m_per_min_to_m_s(p.speed_m_per_min),
                pipe_length: p.pipe_length_m,
                stop: p.stop_duration_s,
                ramp: p.ramp_duration_s,
            },
            start: Position::from_degrees(
                p.start_latitude_deg,
                p.start_longitude_deg,
                p.start_height_m,
            ),
            inc0: p.start_inclination_deg.to_radians(),
            azi0: p.start_azimuth_deg.to_radians(),
            tool0: p.start_toolface_deg.to_radians(),
            build: p.build_rate_deg_per_30m.to_radians() / 30.0,
            turn: p.turn_rate_deg_per_30m.to_radians() / 30.0,
            tool_rate: p.toolface_rate_deg_per_s.to_radians(),
            tool_index: p.toolface_index_deg.to_radians(),
            tool_index_duration: p.toolface_index_duration_s,
            dt,
            samples: (p.duration_s / dt + 1e-9).floor() as usize,
            vibration: None,
            field: FieldParams::ideal(),
            field_seed: 0,
            trip: None,
            draws: FieldDraws::default(),
            misalignment: None,
            tortuosity: None,
            rotation: None,
        }
    }

    /// Draws the field effects' per-run values from `field` and `field_seed`.
    fn redraw(&mut self) {
        self.draws = FieldDraws::draw(&self.field, self.field_seed);
        self.misalignment = self.draws.misalignment_matrix();
        self.tortuosity = hole::Tortuosity::draw(&self.field, self.field_seed);
        self.rotation = hole::Rotation::draw(&self.field, self.field_seed, self.profile.speed);
    }

    /// Whether stand `k` (0-based) is drilled rotating (`false` without rotary drilling).
    pub fn stand_rotated(&self, stand: u64) -> bool {
        self.rotation.is_some_and(|r| r.rotated(stand))
    }

    /// The same well in a field hole: `field`'s effects drawn from `seed` ([`field`]).
    /// The field's vibration levels, when not both 0, drive the [`vibration`] model (its band
    /// kept from [`Trajectory::with_vibration`]'s, else the default 2 to 20 Hz; its realisation
    /// `seed`'s).
    pub fn with_field(mut self, field: FieldParams, seed: u64) -> Result<Self, ParamError> {
        field.validate()?;
        hole::check_tortuosity(&field)?;
        if field.vibration_lateral_m_s != 0.0 || field.vibration_rest_m_s != 0.0 {
            let band = self
                .vibration
                .map_or_else(VibrationParams::none, |v| *v.params());
            let levels = VibrationParams {
                drilling_lateral_m_s: field.vibration_lateral_m_s,
                rest_m_s: field.vibration_rest_m_s,
                seed,
                ..band
            };
            levels.validate(self.params.sample_rate_hz)?;
            self.vibration = Some(Vibration::new(levels));
        }
        self.field = field;
        self.field_seed = seed;
        self.redraw();
        Ok(self)
    }

    /// The field effects' per-run values (all 0 in the ideal hole), for comparing estimates
    /// with the truth.
    pub fn field_draws(&self) -> &FieldDraws {
        &self.draws
    }

    /// The field effects' magnitudes (all 0 in the ideal hole) and the seed of their draws.
    pub fn field(&self) -> (&FieldParams, u64) {
        (&self.field, self.field_seed)
    }

    /// The well of `params` drilled by a vibrating tool ([`vibration`]); `VibrationParams::none()`
    /// gives exactly [`Trajectory::new`]'s well.
    pub fn with_vibration(
        params: TrajectoryParams,
        vibration: VibrationParams,
    ) -> Result<Self, ParamError> {
        params.validate()?;
        vibration.validate(params.sample_rate_hz)?;
        let mut tr = Self::unchecked(params);
        if !vibration.is_none() {
            tr.vibration = Some(Vibration::new(vibration));
        }
        Ok(tr)
    }

    /// Whether two seeds give different epochs (a vibrating tool, a field hole): a Monte Carlo
    /// then generates each run's own.
    pub fn epochs_depend_on_seed(&self) -> bool {
        self.vibration.is_some() || !self.field.is_ideal()
    }

    /// The vibration's parameters, if the tool vibrates.
    pub fn vibration(&self) -> Option<&VibrationParams> {
        self.vibration.as_ref().map(|v| v.params())
    }

    /// The same well, vibration statistics and field effects with the realisations of `seed` (a
    /// Monte Carlo gives each seed its own); a copy of `self` if the tool does not vibrate and
    /// the hole is ideal.
    pub fn with_vibration_seed(&self, seed: u64) -> Self {
        let mut tr = *self;
        tr.field_seed = seed;
        tr.redraw();
        if let Some(v) = &self.vibration {
            tr.vibration = Some(Vibration::new(v.params().with_seed(seed)));
        }
        tr
    }

    pub fn params(&self) -> &TrajectoryParams {
        &self.params
    }

    pub fn profile(&self) -> &SpeedProfile {
        &self.profile
    }

    /// Sample period (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of samples after the initial instant.
    pub fn len(&self) -> usize {
        self.samples
    }

    pub fn is_empty(&self) -> bool {
        self.samples == 0
    }

    /// The truth at `t = 0`, where the mechanization is initialised.
    pub fn initial(&self) -> TruthSample {
        let (latitude, longitude) = self.start_latitude_longitude();
        self.truth::<true>(&self.kinematics(0.0), 0.0, latitude, longitude, false)
    }

    /// The pipe connections inside the run, in order.
    pub fn connections(&self) -> Vec<Connection> {
        if let Some(out) = self.trip_connections() {
            return out;
        }
        let mut out = Vec::new();
        for k in 1.. {
            let (start, _) = self.profile.stop_window(k);
            if start > self.samples as f64 * self.dt {
                break;
            }
            out.push(Connection {
                time: start,
                md: k as f64 * self.profile.pipe_length,
            });
        }
        out
    }

    /// Iterates the epochs `k = 1 … len()`.
    pub fn epochs(&self) -> Epochs<'_> {
        Epochs {
            trajectory: self,
            cursor: self.cursor(),
            step: cursor::EpochStep::chosen(),
        }
    }

    /// The iteration state of [`Trajectory::epochs`] on its own, for owners that cannot hold a
    /// borrow (the FMU instance, which also saves and restores it).
    pub fn cursor(&self) -> EpochCursor {
        let (latitude, longitude) = self.start_latitude_longitude();
        EpochCursor {
            k: 0,
            latitude,
            longitude,
            rate_at_start: {
                let k = self.kinematics(0.0);
                Self::position_rate(&k, &earth::Local::at(latitude, k.height))
            },
            next_stop: 1,
            tvd: 0.0,
            tvd_rate: {
                let k = self.kinematics(0.0);
                k.depth.speed * k.trig.ci
            },
            memo: TrigMemo::default(),
        }
    }

    /// The tool's angles: the aligned frame of `k` turned by `c_ab` (off the ideal hole's path).
    #[inline(never)]
    fn misaligned(c_ab: &Matrix3<f64>, k: &Kinematics, azimuth_hint: f64) -> SurveyAngles {
        SurveyAngles::from_c_nb(&(c_ab * k.tool.trig(&k.trig).c_nb()), azimuth_hint)
    }

    /// The truth of the kinematics `k`; `FIELD` as in [`Trajectory::kinematics_memo`].
    #[inline]
    fn truth<const FIELD: bool>(
        &self,
        k: &Kinematics,
        t: f64,
        lat: f64,
        lon: f64,
        connection: bool,
    ) -> TruthSample {
        let hole = SurveyAngles::new(
            k.angles.inclination,
            wrap_2pi(k.angles.azimuth),
            wrap_pi(k.angles.toolface),
        );
        let aligned = SurveyAngles {
            inclination: k.tool.inclination,
            ..hole
        };
        let angles = match &self.misalignment {
            Some(c_ab) if FIELD => Self::misaligned(c_ab, k, hole.azimuth),
            _ => aligned,
        };
        TruthSample {
            time: t,
            position: Position {
                latitude: lat,
                longitude: lon,
                height: k.height,
            },
            velocity: k.velocity,
            angles,
            hole,
            md: k.depth.md,
            moving: if FIELD {
                self.is_moving(&k.depth)
            } else {
                k.depth.speed > 0.0
            },
            connection,
        }
    }
}
