//! The epoch cursor's cruise path: Simpson's rule on reused points.
//!
//! Inside one cruise (a field-free, still well at constant speed) the depth is linear in time and
//! so are the three angles (no indexing turn happens there). An interval's sensor means are taken
//! by Simpson's rule on its start, middle and end: the start is the interval before's end (its
//! sensors kept), so each sample evaluates the sensors twice instead of the general path's three
//! Gauss–Legendre nodes plus the end's kinematics. The end's sines, cosines and vertical depth are
//! the end before's advanced by a fixed turn ([`NearStep`], [`TvdStep`]), the middle's the end's
//! turned back by half of it; every [`ANCHOR_SAMPLES`] samples (and at a cruise's first sample)
//! the end is evaluated in full instead, so the rounding of the fixed turns does not accumulate.
//! A sample's end is thus a pure function of its index (the last anchor, then fixed turns), and
//! its sensors of that end and the cursor's latitude there: a restored cursor (its memo empty)
//! evaluates its start from the last anchor and continues bit for bit.
//!
//! The middle's Earth quantities (the latitude's sine and cosine, the radii with the height,
//! gravity) are its two ends' averaged ([`midway`]): they follow the latitude and the height,
//! which move smoothly and by little over a sample, so the average misses the middle's value by
//! `ẍ dt²/8`. Gravity's is the one that counts (`−2g/a` per metre up times the height's
//! curvature `v² b sin I`: 7e-15 relative in a 12°/30 m build at 6 m/min sampled at 20 Hz) and is
//! taken off; the others' are below 1e-17 relative. The interval's latitude step comes before
//! the end's own Earth quantities, so its position rates at the end and the middle take the
//! radii at the end's latitude extrapolated from the start's (its sine and cosine the start's
//! turned by `L̇ dt` to second order, no trigonometry) and their average with the start's.
//!
//! Simpson's rule is of fourth order where the Gauss rule is of sixth: for a component turning at
//! `ω` it overstates the interval's mean by `(ω dt)⁴ / 2880` relative (the mean of `cos ωt` over
//! `dt` is `sinc(ω dt/2)` times its middle value; Simpson gives `(2 + cos(ω dt/2))/3` times it).
//! In a well whose string rotates at 30°/s sampled at 100 Hz that is 2.6e-13 of the transverse
//! specific force; the standard well turns at 5e-4 rad/s, 1e-24.

use super::cursor::{index_f64, EpochCursor};
use super::fast::Path;
use super::kinematics::{sensors_at, steady_hole_motion, Kinematics, ToolFrame, TrigMemo, TvdStep};
use super::pair::{LocalPair, Pair, TrigPair};

/// A point's `ω_ib^b` and `f^b` in pairs of components: `[ω_x, ω_y]`, `[ω_z, f_x]`, `[f_y, f_z]`
/// (lane 0 the first; [`Pair`]'s lanes hold two components here, not two points).
type SensorPairs = [Pair; 3];
use super::profile::DepthState;
use super::{Epoch, Trajectory};
use crate::nav::angles::{AngleTrig, SurveyAngles};
use crate::nav::earth;
use crate::nav::trig::{NearStep, NEAR_LIMIT_RAD};
use crate::sensor::ImuSample;
use nalgebra::Vector3;

/// A cruise sample's end is evaluated in full every this many samples (sample indices that are
/// multiples of it); between, it is advanced by fixed turns, whose rounding grows by an ulp or
/// so a step.
pub(super) const ANCHOR_SAMPLES: usize = 16;

/// A fixed turn of the three angles and the vertical depth over a fixed MD step; `None` for an
/// angle that does not move (a well that does not turn, a string that does not rotate), whose
/// sines and cosines stay as they are.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Turn {
    inclination: Option<NearStep>,
    azimuth: Option<NearStep>,
    toolface: Option<NearStep>,
    tvd: TvdStep,
}

/// `(sin, cos)` turned by `step`, if any.
#[inline]
fn turned(step: &Option<NearStep>, sin: f64, cos: f64) -> (f64, f64) {
    match step {
        Some(s) => s.apply(sin, cos),
        None => (sin, cos),
    }
}

impl Turn {
    /// The turn over `back` seconds of the cruise (negative: backward); `None` if too large for
    /// the series.
    fn new(tr: &Trajectory, back: f64) -> Option<Self> {
        let md_step = tr.profile.speed * back;
        let angles = [tr.build * md_step, tr.turn * md_step, tr.tool_rate * back];
        if angles.iter().any(|d| d.abs() >= NEAR_LIMIT_RAD) {
            return None;
        }
        let step = |d: f64| (d != 0.0).then(|| NearStep::new(d));
        Some(Turn {
            inclination: step(angles[0]),
            azimuth: step(angles[1]),
            toolface: step(angles[2]),
            tvd: TvdStep::new(tr.build, md_step)?,
        })
    }

    /// The sines and cosines of `from`'s angles turned, and its vertical depth moved.
    #[inline]
    fn apply(&self, from: &Kinematics) -> (AngleTrig, f64) {
        let e = &from.trig;
        (self.trig(e), from.tvd + self.tvd.apply(e.si, e.ci))
    }

    /// The sines and cosines `e` turned.
    #[inline]
    fn trig(&self, e: &AngleTrig) -> AngleTrig {
        AngleTrig::from_sin_cos(
            turned(&self.inclination, e.si, e.ci),
            turned(&self.azimuth, e.sa, e.ca),
            turned(&self.toolface, e.st, e.ct),
        )
    }
}

/// The cruise's fixed turns, taken once per run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct CruiseSteps {
    /// One sample forward.
    forward: Turn,
    /// Half a sample back (the end to the middle).
    half_back: Turn,
    /// `v dt` and `ω_T dt`.
    md_step: f64,
    toolface_step: f64,
    /// [`gravity_curvature`].
    gravity_curvature: f64,
}

impl CruiseSteps {
    /// `None` if a turn is too large for the series (a very fast turn or a slow sample rate):
    /// the general path then takes the cruise too.
    pub(super) fn new(tr: &Trajectory) -> Option<Self> {
        Some(CruiseSteps {
            forward: Turn::new(tr, tr.dt)?,
            half_back: Turn::new(tr, -0.5 * tr.dt)?,
            md_step: tr.profile.speed * tr.dt,
            toolface_step: tr.tool_rate * tr.dt,
            gravity_curvature: gravity_curvature(tr),
        })
    }
}

/// `v² b dt² / (4a)`: times the middle's `sin I`, the relative excess of a cruise interval's
/// ends' average gravity over its middle's (the height's curvature `h'' = v² b sin I` lowers the
/// middle by `h'' dt²/8` below the ends' average height; gravity grows by `2g/a` per metre down).
pub(super) fn gravity_curvature(tr: &Trajectory) -> f64 {
    let v = tr.profile.speed;
    v * v * tr.build * tr.dt * tr.dt / (4.0 * earth::A)
}

/// The Earth quantities at a cruise interval's middle from its two ends' (the module docs):
/// averaged, gravity less the excess `g_excess` (relative) of its average.
#[inline]
pub(super) fn midway(a: &earth::Local, b: &earth::Local, g_excess: f64) -> earth::Local {
    earth::Local {
        sin_lat: 0.5 * (a.sin_lat + b.sin_lat),
        cos_lat: 0.5 * (a.cos_lat + b.cos_lat),
        rmh: 0.5 * (a.rmh + b.rmh),
        rnh: 0.5 * (a.rnh + b.rnh),
        g: 0.5 * (a.g + b.g) * (1.0 + g_excess),
    }
}

/// The last cruise sample: its index, end kinematics, Earth quantities and sensors, and the
/// anchor it was advanced from (index, MD, toolface). `k == usize::MAX`: none yet.
#[derive(Debug, Clone, Copy)]
pub(super) struct CruisePoint {
    k: usize,
    end: Kinematics,
    loc: earth::Local,
    /// Its sensors in pairs of components ([`SensorPairs`]).
    sensors: SensorPairs,
    anchor: (usize, f64, f64),
}

impl Default for CruisePoint {
    fn default() -> Self {
        CruisePoint {
            k: usize::MAX,
            end: Kinematics {
                depth: DepthState::default(),
                angles: SurveyAngles::new(0.0, 0.0, 0.0),
                trig: AngleTrig::from_sin_cos((0.0, 1.0), (0.0, 1.0), (0.0, 1.0)),
                tool: ToolFrame::default(),
                toolface_rate: 0.0,
                velocity: Vector3::zeros(),
                accel: Vector3::zeros(),
                tvd: 0.0,
                height: 0.0,
                vibration_accel: Vector3::zeros(),
                build: 0.0,
                turn: 0.0,
            },
            loc: earth::Local::with_trig(0.0, 1.0, 0.0),
            sensors: [Pair::splat(0.0); 3],
            anchor: (0, 0.0, 0.0),
        }
    }
}

/// `ω_ib^b` and `f^b` at a cruise point of the sines and cosines `trig`, velocity and
/// acceleration as given, with the Earth quantities `loc` there.
#[inline]
fn sensors(
    tr: &Trajectory,
    trig: &AngleTrig,
    (velocity, accel): (&Vector3<f64>, &Vector3<f64>),
    loc: &earth::Local,
) -> (Vector3<f64>, Vector3<f64>) {
    let speed = tr.profile.speed;
    let rates = [tr.build * speed, tr.turn * speed, tr.tool_rate];
    sensors_at(trig, velocity, accel, rates, loc)
}

/// A cruise anchor's sample index and kinematics ([`EpochCursor::cruise_anchor`]).
struct CruiseAnchor {
    k: usize,
    end: Kinematics,
}

impl CruiseAnchor {
    /// The cruise point `p` at this anchor (its sensors and Earth quantities left as they are).
    #[inline]
    fn set(self, p: &mut CruisePoint) {
        p.anchor = (self.k, self.end.depth.md, self.end.angles.toolface);
        p.end = self.end;
        p.k = self.k;
    }
}

impl Trajectory {
    /// Advances the cruise point `p` to sample `k` (the next) by the fixed turn: the MD and
    /// toolface from the anchor's, the sines, cosines and vertical depth from `p`'s. Speed,
    /// toolface rate and the rest are the cruise's, as the anchor's full evaluation left them;
    /// the velocity and acceleration are left to the caller ([`steady_hole_motion`] of the new
    /// sines and cosines).
    #[inline(always)]
    fn advance_cruise(&self, steps: &CruiseSteps, p: &mut CruisePoint, k: usize) {
        let (a, md_a, tool_a) = p.anchor;
        let i = index_f64(k - a);
        let (trig, tvd) = steps.forward.apply(&p.end);
        let md = md_a + i * steps.md_step;
        let e = &mut p.end;
        e.depth.md = md;
        e.angles = SurveyAngles::new(
            self.inc0 + self.build * md,
            self.azi0 + self.turn * md,
            tool_a + i * steps.toolface_step,
        );
        e.trig = trig;
        e.tool.inclination = e.angles.inclination;
        e.tool.si = trig.si;
        e.tool.ci = trig.ci;
        e.tvd = tvd;
        e.height = self.start.height - tvd;
        p.k = k;
    }
}

impl EpochCursor {
    /// Sample `k` of a cruise evaluated in full: an anchor (a multiple of [`ANCHOR_SAMPLES`] or
    /// the cruise's first sample).
    fn cruise_anchor(&mut self, tr: &Trajectory, k: usize) -> CruiseAnchor {
        let end = tr.kinematics_memo::<false>(index_f64(k) * tr.dt, &mut self.memo, None);
        // The cruise's constant speed: its motion is [`steady_hole_motion`]'s.
        debug_assert_eq!(end.depth.accel, 0.0);
        CruiseAnchor { k, end }
    }

    /// The cruise point at sample `k0` (the start of the interval now taken) when the memo does
    /// not hold it (the cruise's first interval, or a restored cursor): from the last anchor at
    /// or before it, as the uninterrupted iteration reached it.
    fn cruise_start(&mut self, tr: &Trajectory, steps: &CruiseSteps, k0: usize) -> CruisePoint {
        let mut j = k0;
        while j % ANCHOR_SAMPLES != 0
            && j > 0
            && tr.interval_path((j - 1) as f64 * tr.dt, j as f64 * tr.dt) == Path::Cruise
        {
            j -= 1;
        }
        let mut p = CruisePoint::default();
        self.cruise_anchor(tr, j).set(&mut p);
        for k in j + 1..=k0 {
            tr.advance_cruise(steps, &mut p, k);
        }
        if k0 > j {
            let e = &mut p.end;
            (e.velocity, e.accel) = steady_hole_motion(&e.trig, tr.build, tr.turn, e.depth.speed);
        }
        let (sin_l, cos_l) = self.memo.fine_latitude.sin_cos(self.latitude);
        p.loc = earth::Local::with_trig(sin_l, cos_l, p.end.height);
        let (gyro, accel) = sensors(tr, &p.end.trig, (&p.end.velocity, &p.end.accel), &p.loc);
        p.sensors = [
            Pair::new(gyro.x, gyro.y),
            Pair::new(gyro.z, accel.x),
            Pair::new(accel.y, accel.z),
        ];
        p
    }

    /// The cruise interval ending at sample `self.k` (already advanced) at `t1`, by Simpson's
    /// rule (the module docs); latitude and longitude by the same rule. The cruise point is
    /// advanced in the memo, not copied.
    #[inline(always)]
    pub(super) fn cruise_step(&mut self, tr: &Trajectory, t1: f64) -> Epoch {
        let dt = tr.dt;
        let k1 = self.k;
        let k0 = k1 - 1;
        if self.memo.fast.cruise_point.k != k0 {
            // The cruise's first interval or a restored cursor (rare: the turns copied).
            let steps = *self.memo.fast.cruise_parts().0;
            self.memo.fast.cruise_point = self.cruise_start(tr, &steps, k0);
        }
        // The start's sensors and Earth quantities stay in the cruise point (its end's before)
        // until this interval's end replaces them.
        let anchor = k1 % ANCHOR_SAMPLES == 0;
        if anchor {
            // Evaluated apart from the memo that holds the point (the point not copied).
            let a = self.cruise_anchor(tr, k1);
            a.set(&mut self.memo.fast.cruise_point);
        } else {
            let (steps, p) = self.memo.fast.cruise_parts();
            tr.advance_cruise(steps, p, k1);
        }
        let connection = self.connection::<false>(tr, t1);

        let (l0, n0) = (self.latitude, self.longitude);
        let rate0 = self.rate_at_start;
        let TrigMemo {
            fine_latitude: latitude,
            fast,
            ..
        } = &mut self.memo;
        let (steps, p) = fast.cruise_parts();
        let start_loc = p.loc;
        // The middle (the end turned back by half a sample) and the end side by side
        // ([`super::pair`]): their motion, then their position rates and sensors.
        let trig_m = steps.half_back.trig(&p.end.trig);
        let trig = TrigPair::new(&trig_m, &p.end.trig);
        let (mut velocity, mut accel) =
            trig.steady_hole_motion(tr.build, tr.turn, p.end.depth.speed);
        if anchor {
            // The anchor's own motion, from its full evaluation.
            for i in 0..3 {
                velocity[i] = velocity[i].with_end(p.end.velocity[i]);
                accel[i] = accel[i].with_end(p.end.accel[i]);
            }
        } else {
            p.end.velocity = Vector3::new(velocity[0].end(), velocity[1].end(), velocity[2].end());
            p.end.accel = Vector3::new(accel[0].end(), accel[1].end(), accel[2].end());
        }
        let end = &p.end;
        // The end's position rate at its latitude extrapolated from the start's by `d = L̇ dt`
        // (the radii change by 1e-13 relative over the interval; the extrapolation errs by
        // `L̈ dt²`), its sine and cosine the start's turned by `d` to second order (`|d| ≤ v dt/R`,
        // at most 2.6e-8 rad within the parameters' ranges: the third order, `d³/6`, is below
        // 3e-24).
        let d = rate0.0 * dt;
        let h = 0.5 * d * d;
        let (sin_l0, cos_l0) = (start_loc.sin_lat, start_loc.cos_lat);
        let sin_e = sin_l0 + (cos_l0 * d - sin_l0 * h);
        let cos_e = cos_l0 - (sin_l0 * d + cos_l0 * h);
        let loc_e = earth::Local::with_trig(sin_e, cos_e, end.height);
        // The middle's radii for its position rate the start's and the extrapolated end's
        // averaged, its Earth quantities for the sensors the start's and the end's own averaged
        // (the module docs).
        let mid_e = midway(&start_loc, &loc_e, 0.0);
        let rmh = Pair::new(mid_e.rmh, loc_e.rmh);
        let rnh_cos = Pair::new(mid_e.rnh, loc_e.rnh) * Pair::new(mid_e.cos_lat, loc_e.cos_lat);
        let lat_rate = velocity[1] / rmh;
        let lon_rate = velocity[0] / rnh_cos;
        let l1 = l0 + (rate0.0 + 4.0 * lat_rate.middle() + lat_rate.end()) * (dt / 6.0);
        let n1 = n0 + (rate0.1 + 4.0 * lon_rate.middle() + lon_rate.end()) * (dt / 6.0);
        let (sin_l1, cos_l1) = latitude.sin_cos(l1);
        let loc1 = earth::Local::with_trig(sin_l1, cos_l1, end.height);
        let loc_m = midway(&start_loc, &loc1, steps.gravity_curvature * trig_m.si);
        let speed = tr.profile.speed;
        let rates = [tr.build * speed, tr.turn * speed, tr.tool_rate];
        let (gyro_p, accel_p) =
            trig.sensors(&velocity, &accel, rates, &LocalPair::new(&loc_m, &loc1));
        // The sensors' components in pairs, the end's kept as the next interval's start.
        let middle = [
            Pair::middles(gyro_p[0], gyro_p[1]),
            Pair::middles(gyro_p[2], accel_p[0]),
            Pair::middles(accel_p[1], accel_p[2]),
        ];
        let end_sensors = [
            Pair::ends(gyro_p[0], gyro_p[1]),
            Pair::ends(gyro_p[2], accel_p[0]),
            Pair::ends(accel_p[1], accel_p[2]),
        ];
        p.loc = loc1;
        self.rate_at_start = Trajectory::position_rate(end, &loc1);
        let (four, sixth) = (Pair::splat(4.0), Pair::splat(1.0 / 6.0));
        let simpson = |i: usize| (p.sensors[i] + four * middle[i] + end_sensors[i]) * sixth;
        let mean = [simpson(0), simpson(1), simpson(2)];
        self.latitude = l1;
        self.longitude = n1;
        let truth = tr.truth::<false>(end, t1, l1, n1, connection);
        p.sensors = end_sensors;
        Epoch {
            truth,
            imu: ImuSample {
                time: t1,
                dt,
                gyro: Vector3::new(mean[0].middle(), mean[0].end(), mean[1].middle()),
                accel: Vector3::new(mean[1].end(), mean[2].middle(), mean[2].end()),
            },
            vibration_mean_square: Vector3::zeros(),
            truth_latitude_trig: (sin_l1, cos_l1),
        }
    }
}
