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
//! the same rule.

pub mod profile;
pub mod turntable;
pub mod vibration;

use crate::error::{check_positive, check_range, ParamError};
use crate::nav::angles::{
    sin_cos_near, wrap_2pi, wrap_pi, AngleTrig, SurveyAngles, NEAR_LIMIT_RAD,
};
use crate::nav::earth::{self, Position};
use crate::sensor::ImuSample;
use nalgebra::Vector3;
pub use profile::{DepthState, SpeedProfile};
pub use vibration::VibrationParams;
use vibration::{HoleFrame, Vibration};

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
    fn default() -> Self {
        TrajectoryParams {
            start_latitude_deg: 35.0,
            start_longitude_deg: 116.0,
            start_height_m: -1000.0,
            start_inclination_deg: 20.0,
            start_azimuth_deg: 180.0,
            start_toolface_deg: 0.0,
            build_rate_deg_per_30m: 30.0 / 142.0 * 30.0,
            turn_rate_deg_per_30m: 0.0,
            toolface_rate_deg_per_s: 0.0,
            toolface_index_deg: 0.0,
            toolface_index_duration_s: 20.0,
            speed_m_per_min: 2.0,
            pipe_length_m: 10.0,
            stop_duration_s: 60.0,
            ramp_duration_s: 2.0,
            duration_s: 5100.0,
            sample_rate_hz: 100.0,
        }
    }
}

impl TrajectoryParams {
    /// Checks every parameter and the well it makes; the error names the first offender.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range(
            "start_latitude_deg",
            self.start_latitude_deg,
            -89.0,
            89.0,
            "deg",
        )?;
        check_range(
            "start_longitude_deg",
            self.start_longitude_deg,
            -180.0,
            360.0,
            "deg",
        )?;
        check_range(
            "start_height_m",
            self.start_height_m,
            -12_000.0,
            9_000.0,
            "m",
        )?;
        check_range(
            "start_inclination_deg",
            self.start_inclination_deg,
            0.0,
            180.0,
            "deg",
        )?;
        check_range(
            "start_azimuth_deg",
            self.start_azimuth_deg,
            0.0,
            360.0,
            "deg",
        )?;
        check_range(
            "start_toolface_deg",
            self.start_toolface_deg,
            -360.0,
            360.0,
            "deg",
        )?;
        check_range(
            "build_rate_deg_per_30m",
            self.build_rate_deg_per_30m,
            -30.0,
            30.0,
            "deg/30m",
        )?;
        check_range(
            "turn_rate_deg_per_30m",
            self.turn_rate_deg_per_30m,
            -30.0,
            30.0,
            "deg/30m",
        )?;
        check_range(
            "toolface_rate_deg_per_s",
            self.toolface_rate_deg_per_s,
            -720.0,
            720.0,
            "deg/s",
        )?;
        check_positive("speed_m_per_min", self.speed_m_per_min, 10.0, "m/min")?;
        check_range("pipe_length_m", self.pipe_length_m, 1.0, 50.0, "m")?;
        check_positive("sample_rate_hz", self.sample_rate_hz, 10_000.0, "Hz")?;
        let period = 1.0 / self.sample_rate_hz;
        let move_s = self.pipe_length_m / (self.speed_m_per_min / 60.0);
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
            86_400.0,
            "s",
        )?;
        check_range(
            "toolface_index_deg",
            self.toolface_index_deg,
            -360.0,
            360.0,
            "deg",
        )?;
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
        check_positive("duration_s", self.duration_s, 1.0e7, "s")?;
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
    pub angles: SurveyAngles,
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
}

/// Continuous-time kinematics at one instant (all but latitude and longitude).
struct Kinematics {
    depth: DepthState,
    angles: SurveyAngles,
    /// Their sines and cosines (taken once per instant).
    trig: AngleTrig,
    /// rad/s.
    toolface_rate: f64,
    velocity: Vector3<f64>,
    accel: Vector3<f64>,
    /// True vertical depth of the drilled path (m), without the vibration's displacement.
    tvd: f64,
    height: f64,
}

const GAUSS_NODES: [f64; 3] = [0.112_701_665_379_258_31, 0.5, 0.887_298_334_620_741_7];
const GAUSS_WEIGHTS: [f64; 3] = [5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0];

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
                speed: p.speed_m_per_min / 60.0,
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
        }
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

    /// The vibration's parameters, if the tool vibrates.
    pub fn vibration(&self) -> Option<&VibrationParams> {
        self.vibration.as_ref().map(|v| v.params())
    }

    /// The same well and vibration statistics with the vibration realisation of `seed` (a Monte
    /// Carlo gives each seed its own); a copy of `self` if the tool does not vibrate.
    pub fn with_vibration_seed(&self, seed: u64) -> Self {
        let mut tr = *self;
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
        Self::truth(
            &self.kinematics(0.0),
            0.0,
            self.start.latitude,
            self.start.longitude,
            false,
        )
    }

    /// The pipe connections inside the run, in order.
    pub fn connections(&self) -> Vec<Connection> {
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
        }
    }

    /// The iteration state of [`Trajectory::epochs`] on its own, for owners that cannot hold a
    /// borrow (the FMU instance, which also saves and restores it).
    pub fn cursor(&self) -> EpochCursor {
        EpochCursor {
            k: 0,
            latitude: self.start.latitude,
            longitude: self.start.longitude,
            rate_at_start: {
                let k = self.kinematics(0.0);
                Self::position_rate(&k, &earth::Local::at(self.start.latitude, k.height))
            },
            next_stop: 1,
            memo: TrigMemo::default(),
        }
    }

    /// Toolface (rad, unwrapped) and its rate (rad/s) at `t`: the string rotation plus the
    /// indexing turns completed so far and the one in progress.
    fn toolface(&self, t: f64) -> (f64, f64) {
        let mut angle = self.tool0 + self.tool_rate * t;
        let mut rate = self.tool_rate;
        if self.tool_index != 0.0 {
            let p = &self.profile;
            let period = p.cycle();
            let cycle = (t / period).floor();
            // The stop of this cycle is centred at move + stop/2 into it.
            let start = p.move_duration() + 0.5 * p.stop - 0.5 * self.tool_index_duration;
            let x = ((t - cycle * period - start) / self.tool_index_duration).clamp(0.0, 1.0);
            angle += self.tool_index * (cycle + profile::smoothstep(x));
            if x > 0.0 && x < 1.0 {
                rate += self.tool_index * profile::smoothstep_rate(x) / self.tool_index_duration;
            }
        }
        (angle, rate)
    }

    fn kinematics(&self, t: f64) -> Kinematics {
        self.kinematics_memo(t, &mut TrigMemo::default())
    }

    /// [`Trajectory::kinematics`] with the sines and cosines of the angles it met last time.
    fn kinematics_memo(&self, t: f64, memo: &mut TrigMemo) -> Kinematics {
        let depth = self.profile.at(t);
        let (toolface, toolface_rate) = self.toolface(t);
        let angles = self.angles(depth.md, toolface);
        let (si, ci) = memo.inclination.sin_cos(angles.inclination);
        let (sa, ca) = memo.azimuth.sin_cos(angles.azimuth);
        let (st, ct) = memo.toolface.sin_cos(angles.toolface);
        let trig = AngleTrig {
            si,
            ci,
            sa,
            ca,
            st,
            ct,
        };
        let tvd = self.tvd(depth.md, memo);
        self.kinematics_from(t, depth, angles, trig, toolface_rate, tvd)
    }

    /// [`Trajectory::kinematics`] at an instant near `end`'s (a quadrature node of the interval
    /// `end` closes): the angles' sines and cosines and the vertical depth from `end`'s by short
    /// series in the difference ([`AngleTrig::near`], [`tvd_step`]) instead of new trigonometry.
    fn kinematics_near(&self, t: f64, end: &Kinematics) -> Kinematics {
        let depth = self.profile.at(t);
        let (toolface, toolface_rate) = self.toolface(t);
        let angles = self.angles(depth.md, toolface);
        let trig = end.trig.near(&end.angles, &angles);
        let tvd = end.tvd
            + tvd_step(
                end.angles.inclination,
                end.trig.si,
                end.trig.ci,
                self.build,
                depth.md - end.depth.md,
            );
        self.kinematics_from(t, depth, angles, trig, toolface_rate, tvd)
    }

    fn angles(&self, md: f64, toolface: f64) -> SurveyAngles {
        SurveyAngles::new(
            self.inc0 + self.build * md,
            self.azi0 + self.turn * md,
            toolface,
        )
    }

    fn kinematics_from(
        &self,
        t: f64,
        depth: DepthState,
        angles: SurveyAngles,
        trig: AngleTrig,
        toolface_rate: f64,
        tvd: f64,
    ) -> Kinematics {
        let AngleTrig { si, ci, sa, ca, .. } = trig;
        let u = trig.hole_direction_enu();
        let du_dmd = self.build * Vector3::new(ci * sa, ci * ca, si)
            + self.turn * Vector3::new(si * ca, -si * sa, 0.0);
        let mut k = Kinematics {
            depth,
            angles,
            trig,
            toolface_rate,
            velocity: depth.speed * u,
            accel: depth.accel * u + depth.speed * depth.speed * du_dmd,
            tvd,
            height: self.start.height - tvd,
        };
        if let Some(vib) = &self.vibration {
            let v = self.profile.speed;
            let frame = HoleFrame::new(
                angles.inclination,
                angles.azimuth,
                self.build,
                self.turn,
                depth.speed,
                depth.accel,
            );
            let s = [depth.speed / v, depth.accel / v, depth.jerk / v];
            let d = vib.at(t, s, &frame);
            k.velocity += d.velocity;
            k.accel += d.accel;
            k.height += d.displacement.z;
        }
        k
    }

    /// `TVD(MD) = ∫₀^MD cos(I₀ + b s) ds = MD cos(I₀ + b MD/2) sinc(b MD/2)`, safe as `b → 0`.
    fn tvd(&self, md: f64, memo: &mut TrigMemo) -> f64 {
        let x = 0.5 * self.build * md;
        let sinc = if x.abs() < 1e-4 {
            1.0 - x * x / 6.0
        } else {
            memo.half_build.sin_cos(x).0 / x
        };
        md * memo.mid_inclination.sin_cos(self.inc0 + x).1 * sinc
    }

    /// `(L̇, λ̇)` for the kinematics `k` with the Earth quantities `loc` at its point.
    fn position_rate(k: &Kinematics, loc: &earth::Local) -> (f64, f64) {
        let r = loc.position_rate(&k.velocity);
        (r.x, r.y)
    }

    /// Body angular rate `ω_ib^b` and specific force `f^b` for the kinematics `k` with the Earth
    /// quantities `loc` at its point.
    fn sensors(&self, k: &Kinematics, loc: &earth::Local) -> (Vector3<f64>, Vector3<f64>) {
        let w_ie = loc.earth_rate();
        let w_en = loc.transport_rate(&k.velocity);
        let gravity = Vector3::new(0.0, 0.0, -loc.g);
        let f_n = k.accel + (2.0 * w_ie + w_en).cross(&k.velocity) - gravity;
        let c_nb = k.trig.c_nb();
        let speed = k.depth.speed;
        let w_nb = k
            .trig
            .body_rate(self.build * speed, self.turn * speed, k.toolface_rate);
        (c_nb * (w_ie + w_en) + w_nb, c_nb * f_n)
    }

    fn truth(k: &Kinematics, t: f64, lat: f64, lon: f64, connection: bool) -> TruthSample {
        TruthSample {
            time: t,
            position: Position {
                latitude: lat,
                longitude: lon,
                height: k.height,
            },
            velocity: k.velocity,
            angles: SurveyAngles::new(
                k.angles.inclination,
                wrap_2pi(k.angles.azimuth),
                wrap_pi(k.angles.toolface),
            ),
            md: k.depth.md,
            moving: k.depth.speed > 0.0,
            connection,
        }
    }
}

/// `∫₀^Δ cos(I + b s) ds`: the vertical depth drilled over `Δ` (m) of measured depth from the
/// inclination `I` (with its sine and cosine) at the build rate `b` (rad/m). For a short step
/// (`|bΔ|` below [`NEAR_LIMIT_RAD`]) `Δ(cos I sinc(bΔ) − sin I (1 − cos bΔ)/(bΔ))` by series,
/// with no cancellation between two nearly equal depths (and none as `b → 0`).
fn tvd_step(inclination: f64, sin_i: f64, cos_i: f64, build: f64, step: f64) -> f64 {
    let d = build * step;
    if d.abs() >= NEAR_LIMIT_RAD {
        return ((inclination + d).sin() - sin_i) / build;
    }
    let d2 = d * d;
    let sinc = 1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0)));
    let one_minus_cos_over_d =
        0.5 * d * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
    step * (cos_i * sinc - sin_i * one_minus_cos_over_d)
}

/// Iterator over a [`Trajectory`]'s epochs; carries latitude and longitude between samples.
pub struct Epochs<'a> {
    trajectory: &'a Trajectory,
    cursor: EpochCursor,
}

/// The sine and cosine of the last angle asked for. A sample's end often has the angles of the
/// one before (a well that does not turn keeps its azimuth and toolface, a stop all of them,
/// and each interval starts at the last one's latitude). Keyed on the angle's bits, so it gives
/// exactly what `sin_cos` gives: it is not saved with a cursor (it refills itself) and takes no
/// part in a cursor's equality.
#[derive(Debug, Clone, Copy)]
struct SinCosMemo {
    angle: f64,
    sin: f64,
    cos: f64,
}

impl Default for SinCosMemo {
    fn default() -> Self {
        SinCosMemo {
            angle: f64::NAN,
            sin: f64::NAN,
            cos: f64::NAN,
        }
    }
}

impl PartialEq for SinCosMemo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl SinCosMemo {
    fn sin_cos(&mut self, angle: f64) -> (f64, f64) {
        if angle.to_bits() != self.angle.to_bits() {
            (self.sin, self.cos) = angle.sin_cos();
            self.angle = angle;
        }
        (self.sin, self.cos)
    }
}

/// The [`SinCosMemo`]s of an interval's end kinematics and latitude.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct TrigMemo {
    inclination: SinCosMemo,
    azimuth: SinCosMemo,
    toolface: SinCosMemo,
    /// `b·MD/2` and `I₀ + b·MD/2` of [`Trajectory::tvd`].
    half_build: SinCosMemo,
    mid_inclination: SinCosMemo,
    latitude: SinCosMemo,
}

/// Where an iteration over a trajectory's epochs stands: the next sample index and the latitude
/// and longitude integrated so far. [`EpochCursor::next_epoch`] is the iterator's step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EpochCursor {
    k: usize,
    latitude: f64,
    longitude: f64,
    /// `(L̇, λ̇)` at the start of the next interval.
    rate_at_start: (f64, f64),
    next_stop: usize,
    #[serde(skip)]
    memo: TrigMemo,
}

impl EpochCursor {
    /// Samples produced so far.
    pub fn samples_done(&self) -> usize {
        self.k
    }

    /// The next epoch of `tr` (the trajectory this cursor was made by), or `None` at the end.
    pub fn next_epoch(&mut self, tr: &Trajectory) -> Option<Epoch> {
        if self.k >= tr.samples {
            return None;
        }
        let dt = tr.dt;
        let t0 = self.k as f64 * dt;
        self.k += 1;
        let t1 = self.k as f64 * dt;

        // Latitude and longitude by the same 3-point Gauss–Legendre rule as the sensors (sixth
        // order in time); within one interval the radii's dependence on latitude is held at the
        // start value's neighbourhood (it changes the increment by ~1e-20 rad). The nodes take
        // their sines and cosines from the interval's end (the angles) and start (the latitude)
        // by short series: one set of trigonometry per sample instead of four.
        let (l0, n0) = (self.latitude, self.longitude);
        let (rate0, _) = self.rate_at_start;
        let (sin_l0, cos_l0) = self.memo.latitude.sin_cos(l0);
        let end = tr.kinematics_memo(t1, &mut self.memo);
        let mut gyro = Vector3::zeros();
        let mut accel = Vector3::zeros();
        let (mut dl, mut dn) = (0.0, 0.0);
        for (x, w) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS) {
            let k = tr.kinematics_near(t0 + x * dt, &end);
            let (sin_l, cos_l) = sin_cos_near(sin_l0, cos_l0, l0, l0 + rate0 * x * dt);
            let loc = earth::Local::with_trig(sin_l, cos_l, k.height);
            let (a, b) = Trajectory::position_rate(&k, &loc);
            dl += w * a;
            dn += w * b;
            let (g, f) = tr.sensors(&k, &loc);
            gyro += w * g;
            accel += w * f;
        }
        let l1 = l0 + dl * dt;
        let n1 = n0 + dn * dt;
        let (sin_l1, cos_l1) = self.memo.latitude.sin_cos(l1);
        let loc1 = earth::Local::with_trig(sin_l1, cos_l1, end.height);
        self.rate_at_start = Trajectory::position_rate(&end, &loc1);

        let mut connection = false;
        let (stop_start, _) = tr.profile.stop_window(self.next_stop);
        if stop_start <= t1 {
            connection = true;
            self.next_stop += 1;
        }
        self.latitude = l1;
        self.longitude = n1;
        Some(Epoch {
            truth: Trajectory::truth(&end, t1, l1, n1, connection),
            imu: ImuSample {
                time: t1,
                dt,
                gyro,
                accel,
            },
        })
    }
}

impl Iterator for Epochs<'_> {
    type Item = Epoch;

    fn next(&mut self) -> Option<Epoch> {
        self.cursor.next_epoch(self.trajectory)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.trajectory.samples - self.cursor.k;
        (left, Some(left))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::angles::angle_difference;

    #[test]
    fn standard_trajectory_matches_the_papers_description() {
        let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
        assert_eq!(tr.len(), 510_000);
        let conns = tr.connections();
        assert_eq!(conns.len(), 14);
        assert!((conns[0].time - 301.0).abs() < 1e-9 && conns[0].md == 10.0);
        let mut last = tr.initial();
        let mut stopped = 0usize;
        let mut flagged = 0usize;
        for e in tr.epochs() {
            if !e.truth.moving {
                stopped += 1;
            }
            if e.truth.connection {
                flagged += 1;
                assert!(!e.truth.moving);
                assert!((e.truth.md / 10.0 - (e.truth.md / 10.0).round()).abs() < 1e-12);
            }
            last = e.truth;
        }
        assert_eq!(flagged, 14);
        // 14 stops at exactly zero speed from 301 s to 359 s inclusive (5801 samples; the ramps take the rest of each minute).
        assert_eq!(stopped, 14 * 5801);
        assert!((last.md - 142.0).abs() < 1e-9);
        let [inc, azi, tool] = last.angles.to_degrees();
        assert!((inc - 50.0).abs() < 1e-9 && (azi - 180.0).abs() < 1e-12 && tool.abs() < 1e-12);
    }

    #[test]
    fn toolface_indexing_turns_once_per_stop_and_only_at_rest() {
        let tr = Trajectory::new(TrajectoryParams {
            toolface_index_deg: 90.0,
            toolface_index_duration_s: 20.0,
            ..Default::default()
        })
        .unwrap();
        let mut turned_while_moving = false;
        let mut after_stop = Vec::new();
        let mut last = tr.initial();
        for e in tr.epochs() {
            let dtool = angle_difference(e.truth.angles.toolface, last.angles.toolface);
            if e.truth.moving && dtool != 0.0 {
                turned_while_moving = true;
            }
            if e.truth.moving && !last.moving {
                after_stop.push(e.truth.angles.toolface.to_degrees());
            }
            last = e.truth;
        }
        assert!(!turned_while_moving);
        assert_eq!(after_stop.len(), 14);
        for (k, t) in after_stop.iter().enumerate() {
            let expected = wrap_pi((90.0 * (k + 1) as f64).to_radians()).to_degrees();
            assert!(
                (t - expected).abs() < 1e-9,
                "stop {}: {t} vs {expected}",
                k + 1
            );
        }
        // A turn longer than the zero-speed part of a stop is refused by name.
        let e = Trajectory::new(TrajectoryParams {
            toolface_index_deg: 90.0,
            toolface_index_duration_s: 59.0,
            ..Default::default()
        })
        .unwrap_err();
        assert_eq!(e.name, "toolface_index_duration_s", "{e}");
    }

    #[test]
    fn node_kinematics_from_the_interval_end_equal_the_full_ones() {
        let wells = [
            TrajectoryParams::default(),
            TrajectoryParams {
                build_rate_deg_per_30m: 0.0,
                turn_rate_deg_per_30m: -4.0,
                toolface_rate_deg_per_s: 30.0,
                ..Default::default()
            },
            TrajectoryParams {
                start_inclination_deg: 88.0,
                build_rate_deg_per_30m: -9.0,
                turn_rate_deg_per_30m: 6.0,
                toolface_index_deg: 90.0,
                ..Default::default()
            },
        ];
        for p in wells {
            let tr = Trajectory::new(p).unwrap();
            let dt = tr.dt();
            // Drilling, a ramp, at rest (with an indexing turn in the third well), drilling late.
            for t1 in [0.01, 150.0, 300.5, 330.0, 4000.37] {
                let end = tr.kinematics(t1);
                for x in GAUSS_NODES {
                    let t = t1 - (1.0 - x) * dt;
                    let near = tr.kinematics_near(t, &end);
                    let full = tr.kinematics(t);
                    let at = format!("{p:?} t {t}");
                    assert!((near.tvd - full.tvd).abs() < 1e-12, "{at}");
                    assert!(
                        (near.trig.c_nb() - full.trig.c_nb()).abs().max() < 1e-15,
                        "{at}"
                    );
                    assert!((near.velocity - full.velocity).norm() < 1e-17, "{at}");
                    assert!((near.accel - full.accel).norm() < 1e-17, "{at}");
                }
            }
        }
        // The series step against the closed form over a long step and as b → 0.
        let (i, b) = (0.4f64, 3.7e-3);
        let step = 2.0;
        let closed = ((i + b * step).sin() - i.sin()) / b;
        assert!((tvd_step(i, i.sin(), i.cos(), b, step) - closed).abs() < 1e-14);
        assert_eq!(tvd_step(i, i.sin(), i.cos(), 0.0, step), step * i.cos());
    }

    #[test]
    fn a_restored_cursor_continues_bit_for_bit() {
        // The cursor's trigonometry memo is not saved: a restored cursor refills it and must give
        // exactly the epochs the uninterrupted one gives.
        let tr = Trajectory::new(TrajectoryParams {
            toolface_index_deg: 45.0,
            ..Default::default()
        })
        .unwrap();
        let mut cursor = tr.cursor();
        for _ in 0..30_050 {
            cursor.next_epoch(&tr);
        }
        // What restoring does to the skipped memo (serde's `Default`), without a text format's
        // rounding of the saved numbers.
        let mut restored = EpochCursor {
            memo: TrigMemo::default(),
            ..cursor
        };
        assert_eq!(restored, cursor);
        assert!(restored.memo.latitude.angle.is_nan() && !cursor.memo.latitude.angle.is_nan());
        for _ in 0..6_000 {
            let a = cursor.next_epoch(&tr).unwrap();
            let b = restored.next_epoch(&tr).unwrap();
            assert_eq!(a, b);
        }
    }

    #[test]
    fn height_follows_the_closed_form_arc() {
        let tr = Trajectory::new(TrajectoryParams::default()).unwrap();
        let b = tr.build;
        let i0 = tr.inc0;
        let md = 142.0;
        let tvd = ((i0 + b * md).sin() - i0.sin()) / b;
        assert!((tr.tvd(md, &mut TrigMemo::default()) - tvd).abs() < 1e-10);
    }

    #[test]
    fn bad_parameters_name_the_parameter_and_range() {
        let cases: Vec<(&str, TrajectoryParams)> = vec![
            (
                "speed_m_per_min",
                TrajectoryParams {
                    speed_m_per_min: -1.0,
                    ..Default::default()
                },
            ),
            (
                "sample_rate_hz",
                TrajectoryParams {
                    sample_rate_hz: 0.0,
                    ..Default::default()
                },
            ),
            (
                "start_latitude_deg",
                TrajectoryParams {
                    start_latitude_deg: f64::NAN,
                    ..Default::default()
                },
            ),
            (
                "start_inclination_deg",
                TrajectoryParams {
                    start_inclination_deg: 181.0,
                    ..Default::default()
                },
            ),
            (
                "duration_s",
                TrajectoryParams {
                    duration_s: f64::INFINITY,
                    ..Default::default()
                },
            ),
            (
                "ramp_duration_s",
                TrajectoryParams {
                    ramp_duration_s: 0.0,
                    ..Default::default()
                },
            ),
            (
                "build_rate_deg_per_30m",
                TrajectoryParams {
                    start_inclination_deg: 170.0,
                    build_rate_deg_per_30m: 10.0,
                    ..Default::default()
                },
            ),
        ];
        for (name, p) in cases {
            let e = Trajectory::new(p).unwrap_err();
            assert_eq!(e.name, name, "{e}");
            assert!(e.to_string().contains("accepted"), "{e}");
        }
    }
}
