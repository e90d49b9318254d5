//! The trajectory's kinematics at one instant: the profile's depth, the angles and their
//! sines and cosines, velocity, acceleration and height, and the sensor outputs they imply
//! (the module docs of [`super`]).

use super::fast::FastMemo;
use super::hole::{Rotation, StandMemo};
use super::profile::{self, DepthState};
use super::shock;
use super::vibration::{HoleFrame, TonePhasors, ToneSums};
use super::Trajectory;
use crate::nav::angles::{AngleTrig, SurveyAngles};
use crate::nav::earth;
use crate::nav::trig::{sin_cos_near, FineSinCos, GridSinCos, NEAR_LIMIT_RAD};
use nalgebra::Vector3;

/// The aligned frame's inclination (the hole's less the sag), the sines and cosines of its
/// angles, and `dI_a/dI_h`; the hole frame's own when the BHA does not sag.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct ToolFrame {
    pub(super) inclination: f64,
    pub(super) si: f64,
    pub(super) ci: f64,
    pub(super) inclination_rate_factor: f64,
}

impl ToolFrame {
    /// The aligned frame's sines and cosines, from the hole frame's `hole`.
    pub(super) fn trig(&self, hole: &AngleTrig) -> AngleTrig {
        AngleTrig {
            si: self.si,
            ci: self.ci,
            ..*hole
        }
    }
}

/// The hole frame's angles, their MD-rates and sines and cosines, and the aligned frame.
struct Frames {
    angles: SurveyAngles,
    rates: [f64; 2],
    trig: AngleTrig,
    tool: ToolFrame,
}

/// Continuous-time kinematics at one instant (all but latitude and longitude).
#[derive(Debug, Clone, Copy)]
pub(super) struct Kinematics {
    pub(super) depth: DepthState,
    pub(super) angles: SurveyAngles,
    /// Their sines and cosines (taken once per instant).
    pub(super) trig: AngleTrig,
    /// The aligned frame ([`super::hole`]): the hole frame with the sag's lower inclination.
    pub(super) tool: ToolFrame,
    /// rad/s.
    pub(super) toolface_rate: f64,
    pub(super) velocity: Vector3<f64>,
    pub(super) accel: Vector3<f64>,
    /// True vertical depth of the drilled path (m), without the vibration's displacement.
    pub(super) tvd: f64,
    pub(super) height: f64,
    /// The vibration's part of `accel` (ENU; zero without vibration): the sensors' vibration
    /// effects take its mean square.
    pub(super) vibration_accel: Vector3<f64>,
    /// The hole's inclination and azimuth rates along MD (rad/m).
    pub(super) build: f64,
    pub(super) turn: f64,
}

impl Trajectory {
    /// Toolface (rad, unwrapped) and its rate (rad/s) at `t`: the string rotation plus the
    /// indexing turns completed so far and the one in progress.
    pub(super) fn toolface(&self, t: f64) -> (f64, f64) {
        let mut angle = self.tool0 + self.tool_rate * t;
        let mut rate = self.tool_rate;
        if self.tool_index != 0.0 {
            let p = &self.profile;
            let period = p.cycle();
            let cycle = profile::floor_fast(t / period);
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

    /// Whether the toolface stands still over `[t0, t1]`, every instant of it at the same
    /// toolface bit for bit: no string rotation and no indexing turn in progress (the turn's
    /// phase is monotone in time within a cycle, so both ends before it or both after it in the
    /// same cycle leave it out of the whole interval).
    pub(super) fn toolface_still(&self, t0: f64, t1: f64) -> bool {
        if self.tool_rate != 0.0 {
            return false;
        }
        if self.tool_index == 0.0 {
            return true;
        }
        let p = &self.profile;
        let period = p.cycle();
        let start = p.move_duration() + 0.5 * p.stop - 0.5 * self.tool_index_duration;
        let phase = |t: f64| {
            let cycle = profile::floor_fast(t / period);
            (
                cycle,
                (t - cycle * period - start) / self.tool_index_duration,
            )
        };
        let ((c0, x0), (c1, x1)) = (phase(t0), phase(t1));
        c0 == c1 && ((x0 <= 0.0 && x1 <= 0.0) || (x0 >= 1.0 && x1 >= 1.0))
    }

    pub(super) fn kinematics(&self, t: f64) -> Kinematics {
        self.kinematics_memo::<true>(t, &mut TrigMemo::default(), None)
    }

    /// Whether the field's terms (a trip out, the misalignment, the sag, the tortuosity, rotary
    /// drilling, shocks) are all absent: the epoch cursor then takes the path compiled without
    /// them (`FIELD = false` in the functions below), which computes the same numbers as the
    /// general one in the same order, without its tests and copies.
    pub(super) fn field_free(&self) -> bool {
        self.trip.is_none()
            && self.misalignment.is_none()
            && self.tortuosity.is_none()
            && self.rotation.is_none()
            && self.draws.sag_rad == 0.0
            && !shock::any(&self.field)
    }

    /// The measured depth and its rates at `t` (the trip's only with `FIELD`).
    #[inline]
    fn depth_of<const FIELD: bool>(&self, t: f64) -> DepthState {
        if FIELD {
            self.depth_at(t)
        } else {
            self.profile.at(t)
        }
    }

    /// [`Trajectory::kinematics`] with the sines and cosines of the angles it met last time, and
    /// the vibration's tone sums if the caller has them (else they are evaluated here). Without
    /// `FIELD` the field's terms are left out: for a trajectory that is [`Self::field_free`].
    pub(super) fn kinematics_memo<const FIELD: bool>(
        &self,
        t: f64,
        memo: &mut TrigMemo,
        tones: Option<&ToneSums>,
    ) -> Kinematics {
        let depth = self.depth_of::<FIELD>(t);
        let (mut toolface, mut toolface_rate) = self.toolface(t);
        if let (true, Some(rot)) = (FIELD, &self.rotation) {
            let (angle, rate) = self.rotary_turn(rot, &depth, &mut memo.stands);
            toolface += angle;
            toolface_rate += rate;
        }
        let (angles, rates) = self.hole::<FIELD>(depth.md, toolface);
        let trig = AngleTrig::from_sin_cos(
            memo.inclination.sin_cos(angles.inclination),
            memo.azimuth.sin_cos(angles.azimuth),
            memo.toolface.sin_cos(angles.toolface),
        );
        let tvd = self.tvd(depth.md, memo);
        let tool = self.tool_frame::<FIELD>(&angles, &trig, |i| memo.tool_inclination.sin_cos(i));
        let frames = Frames {
            angles,
            rates,
            trig,
            tool,
        };
        self.kinematics_from(t, depth, frames, toolface_rate, tvd, tones)
    }

    /// [`Trajectory::kinematics`] at an instant near `end`'s (a quadrature node of the interval
    /// `end` closes): the angles' sines and cosines and the vertical depth from `end`'s by short
    /// series in the difference ([`AngleTrig::near`], [`tvd_step`]) instead of new trigonometry.
    /// `FIELD` and `tones` as in [`Trajectory::kinematics_memo`].
    pub(super) fn kinematics_near<const FIELD: bool>(
        &self,
        t: f64,
        end: &Kinematics,
        stands: &mut StandMemo,
        tones: Option<&ToneSums>,
    ) -> Kinematics {
        let depth = self.depth_of::<FIELD>(t);
        let (mut toolface, mut toolface_rate) = self.toolface(t);
        if let (true, Some(rot)) = (FIELD, &self.rotation) {
            let (angle, rate) = self.rotary_turn(rot, &depth, stands);
            toolface += angle;
            toolface_rate += rate;
        }
        let (angles, rates) = self.hole::<FIELD>(depth.md, toolface);
        let trig = end.trig.near(&end.angles, &angles);
        let tvd = end.tvd
            + tvd_step(
                end.angles.inclination,
                end.trig.si,
                end.trig.ci,
                self.build,
                depth.md - end.depth.md,
            );
        let tool = self.tool_frame::<FIELD>(&angles, &trig, |i| {
            sin_cos_near(end.tool.si, end.tool.ci, end.tool.inclination, i)
        });
        let frames = Frames {
            angles,
            rates,
            trig,
            tool,
        };
        self.kinematics_from(t, depth, frames, toolface_rate, tvd, tones)
    }

    /// The aligned frame of the hole frame `angles` (with its sines and cosines `trig`): the BHA
    /// sags by `sag·sin I` in the hole's vertical plane, the weight of the collar between the
    /// stabilisers across the hole (docs/field.md); `sin_cos` gives the sine and cosine of the
    /// lowered inclination. No trigonometry without sag.
    #[inline]
    fn tool_frame<const FIELD: bool>(
        &self,
        angles: &SurveyAngles,
        trig: &AngleTrig,
        sin_cos: impl FnOnce(f64) -> (f64, f64),
    ) -> ToolFrame {
        let sag = self.draws.sag_rad;
        if !FIELD || sag == 0.0 {
            return ToolFrame {
                inclination: angles.inclination,
                si: trig.si,
                ci: trig.ci,
                inclination_rate_factor: 1.0,
            };
        }
        let inclination = angles.inclination - sag * trig.si;
        let (si, ci) = sin_cos(inclination);
        ToolFrame {
            inclination,
            si,
            ci,
            inclination_rate_factor: 1.0 - sag * trig.ci,
        }
    }

    /// The hole frame's angles at `md` with `toolface`, and the hole's inclination and azimuth
    /// rates along MD (rad/m): the plan's arc, plus the tortuosity's wander if any.
    #[inline]
    fn hole<const FIELD: bool>(&self, md: f64, toolface: f64) -> (SurveyAngles, [f64; 2]) {
        let inclination = self.inc0 + self.build * md;
        let azimuth = self.azi0 + self.turn * md;
        match if FIELD {
            self.tortuosity.as_ref()
        } else {
            None
        } {
            None => (
                SurveyAngles::new(inclination, azimuth, toolface),
                [self.build, self.turn],
            ),
            Some(tort) => {
                let w = tort.at(md, inclination, self.build);
                (
                    SurveyAngles::new(inclination + w.inclination, azimuth + w.azimuth, toolface),
                    [self.build + w.inclination_rate, self.turn + w.azimuth_rate],
                )
            }
        }
    }

    /// The rotary drilling's toolface turn (rad) and its rate (rad/s) at the depth `depth`.
    fn rotary_turn(
        &self,
        rot: &Rotation,
        depth: &DepthState,
        stands: &mut StandMemo,
    ) -> (f64, f64) {
        let pipe = self.profile.pipe_length;
        let stand = (depth.md / pipe).floor().max(0.0);
        let (before, rotated) = stands.lookup(rot, stand as u64);
        let mut rotated_md = before as f64 * pipe;
        let mut turn_rate = 0.0;
        if rotated {
            rotated_md += depth.md - stand * pipe;
            turn_rate = rot.rad_per_m * depth.speed;
        }
        (rot.rad_per_m * rotated_md, turn_rate)
    }

    fn kinematics_from(
        &self,
        t: f64,
        depth: DepthState,
        frames: Frames,
        toolface_rate: f64,
        tvd: f64,
        tones: Option<&ToneSums>,
    ) -> Kinematics {
        let Frames {
            angles,
            rates: [build, turn],
            trig,
            tool,
        } = frames;
        let (velocity, accel) = hole_motion(&trig, build, turn, &depth);
        let mut k = Kinematics {
            depth,
            angles,
            trig,
            tool,
            build,
            turn,
            toolface_rate,
            velocity,
            accel,
            tvd,
            height: self.start.height - tvd,
            vibration_accel: Vector3::zeros(),
        };
        if let Some(vib) = &self.vibration {
            let v = self.cruise_speed();
            // With tortuosity the frame's second derivative leaves out the rates' own change
            // along MD (the wander's curvature rate times the vibration's sub-millimetre
            // displacement: below 1e-10 m/s²).
            let frame = HoleFrame::new(&trig, build, turn, depth.speed, depth.accel);
            let s = [depth.speed / v, depth.accel / v, depth.jerk / v];
            let d = match tones {
                Some(sums) => vib.at_sums(sums, s, &frame),
                None => vib.at(t, s, &frame),
            };
            k.velocity += d.velocity;
            k.accel += d.accel;
            k.vibration_accel = d.accel;
            k.height += d.displacement.z;
        }
        k
    }

    /// Sets the drilled path's vertical depth (integrated in a tortuous hole) and moves the
    /// height with it (the vibration's part kept).
    pub(super) fn set_tvd(k: &mut Kinematics, tvd: f64) {
        k.height += k.tvd - tvd;
        k.tvd = tvd;
    }

    /// `TVD(MD) = ∫₀^MD cos(I₀ + b s) ds = MD cos(I₀ + b MD/2) sinc(b MD/2)`, safe as `b → 0`.
    pub(super) fn tvd(&self, md: f64, memo: &mut TrigMemo) -> f64 {
        let x = 0.5 * self.build * md;
        let sinc = if x.abs() < 1e-4 {
            1.0 - x * x / 6.0
        } else {
            memo.half_build.sin_cos(x).0 / x
        };
        md * memo.mid_inclination.sin_cos(self.inc0 + x).1 * sinc
    }

    /// `(L̇, λ̇)` for the kinematics `k` with the Earth quantities `loc` at its point.
    pub(super) fn position_rate(k: &Kinematics, loc: &earth::Local) -> (f64, f64) {
        let r = loc.position_rate(&k.velocity);
        (r.x, r.y)
    }

    /// Body angular rate `ω_ib^b` and specific force `f^b` for the kinematics `k` with the Earth
    /// quantities `loc` at its point.
    pub(super) fn sensors(
        &self,
        k: &Kinematics,
        loc: &earth::Local,
    ) -> (Vector3<f64>, Vector3<f64>) {
        // The sensors are in the (aligned) tool's axes; the misalignment's constant turn is
        // applied to the interval's means.
        let tool_trig = k.tool.trig(&k.trig);
        let speed = k.depth.speed;
        let rates = [
            k.build * speed * k.tool.inclination_rate_factor,
            k.turn * speed,
            k.toolface_rate,
        ];
        sensors_at(&tool_trig, &k.velocity, &k.accel, rates, loc)
    }
}

/// ENU velocity and acceleration of a point moving along the hole as `depth` says, where the
/// hole's direction has the sines and cosines `trig` and turns at the MD-rates `build` and `turn`
/// (rad/m).
#[inline]
pub(super) fn hole_motion(
    trig: &AngleTrig,
    build: f64,
    turn: f64,
    depth: &DepthState,
) -> (Vector3<f64>, Vector3<f64>) {
    let (velocity, turning) = steady_hole_motion(trig, build, turn, depth.speed);
    let u = trig.hole_direction_enu();
    (velocity, depth.accel * u + turning)
}

/// [`hole_motion`] at a constant `speed` along the hole (no acceleration along it: the cruise's):
/// the velocity and the acceleration of the direction's turn, `v² du/dMD`. By component: the
/// turn's vertical part is zero, whose product the compiler would keep (signed zeros, NaN).
#[inline]
pub(super) fn steady_hole_motion(
    trig: &AngleTrig,
    build: f64,
    turn: f64,
    speed: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let AngleTrig { si, ci, sa, ca, .. } = *trig;
    let u = trig.hole_direction_enu();
    let v2 = speed * speed;
    let du_dmd = Vector3::new(
        build * (ci * sa) + turn * (si * ca),
        build * (ci * ca) + turn * -(si * sa),
        build * si,
    );
    (speed * u, v2 * du_dmd)
}

/// `ω_ib^b` and `f^b` of a tool at the attitude `trig` turning at the angle rates `rates`
/// (inclination, azimuth, toolface; rad/s), moving at the ENU `velocity` with the acceleration
/// `accel`, at the point of `loc`. By component: the Earth rate's east component and gravity's
/// horizontal ones are zero, whose products and sums the compiler would keep (signed zeros,
/// NaN); the rest in the order of the vector expressions `C_n^b (ω_ie + ω_en) + ω_nb` and
/// `C_n^b (a + (2ω_ie + ω_en) × v − g)`.
#[inline]
pub(super) fn sensors_at(
    trig: &AngleTrig,
    velocity: &Vector3<f64>,
    accel: &Vector3<f64>,
    [inclination_rate, azimuth_rate, toolface_rate]: [f64; 3],
    loc: &earth::Local,
) -> (Vector3<f64>, Vector3<f64>) {
    let (v, a) = (velocity, accel);
    let w_ie = loc.earth_rate();
    let w_en = loc.transport_rate(velocity);
    // ω_ie + ω_en and 2ω_ie + ω_en (east: ω_en's alone).
    let w_in = [w_en.x, w_ie.y + w_en.y, w_ie.z + w_en.z];
    let c = [w_en.x, 2.0 * w_ie.y + w_en.y, 2.0 * w_ie.z + w_en.z];
    let f_n = [
        a.x + (c[1] * v.z - c[2] * v.y),
        a.y + (c[2] * v.x - c[0] * v.z),
        a.z + (c[0] * v.y - c[1] * v.x) + loc.g,
    ];
    let m = trig.c_nb();
    let w_nb = trig.body_rate(inclination_rate, azimuth_rate, toolface_rate);
    let row = |i: usize, x: &[f64; 3]| m[(i, 0)] * x[0] + m[(i, 1)] * x[1] + m[(i, 2)] * x[2];
    (
        Vector3::new(
            row(0, &w_in) + w_nb.x,
            row(1, &w_in) + w_nb.y,
            row(2, &w_in) + w_nb.z,
        ),
        Vector3::new(row(0, &f_n), row(1, &f_n), row(2, &f_n)),
    )
}

/// `∫₀^Δ cos(I + b s) ds`: the vertical depth drilled over `Δ` (m) of measured depth from the
/// inclination `I` (with its sine and cosine) at the build rate `b` (rad/m). For a short step
/// (`|bΔ|` below [`NEAR_LIMIT_RAD`]) `Δ(cos I sinc(bΔ) − sin I (1 − cos bΔ)/(bΔ))` by series,
/// with no cancellation between two nearly equal depths (and none as `b → 0`).
pub(super) fn tvd_step(inclination: f64, sin_i: f64, cos_i: f64, build: f64, step: f64) -> f64 {
    match TvdStep::new(build, step) {
        Some(s) => s.apply(sin_i, cos_i),
        None => ((inclination + build * step).sin() - sin_i) / build,
    }
}

/// [`tvd_step`]'s series for one short step (`|bΔ|` below [`NEAR_LIMIT_RAD`]), taken once where
/// many inclinations step by the same `Δ`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct TvdStep {
    step: f64,
    sinc: f64,
    one_minus_cos_over_d: f64,
}

impl TvdStep {
    pub(super) fn new(build: f64, step: f64) -> Option<Self> {
        let d = build * step;
        if d.abs() >= NEAR_LIMIT_RAD {
            return None;
        }
        let d2 = d * d;
        Some(TvdStep {
            step,
            sinc: 1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0))),
            one_minus_cos_over_d: 0.5
                * d
                * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0)))),
        })
    }

    /// The vertical depth drilled from an inclination of sine `sin_i` and cosine `cos_i`.
    #[inline]
    pub(super) fn apply(&self, sin_i: f64, cos_i: f64) -> f64 {
        self.step * (cos_i * self.sinc - sin_i * self.one_minus_cos_over_d)
    }
}

/// The sines and cosines of an interval's end kinematics and latitude ([`GridSinCos`]: a
/// pure function of the angle, so the memo is not saved with a cursor, refills itself and
/// takes no part in a cursor's equality). A sample's end often has the angles of the one
/// before (a well that does not turn keeps its azimuth and toolface, a stop all of them, and
/// each interval starts at the last one's latitude): those are returned as they are.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(super) struct TrigMemo {
    pub(super) inclination: GridSinCos,
    pub(super) azimuth: GridSinCos,
    pub(super) toolface: GridSinCos,
    /// `b·MD/2` and `I₀ + b·MD/2` of [`Trajectory::tvd`].
    pub(super) half_build: GridSinCos,
    pub(super) mid_inclination: GridSinCos,
    pub(super) latitude: GridSinCos,
    /// The cruise's latitudes ([`super::cruise`]), which move by 1e-9 rad a sample, and every
    /// epoch's truth latitude ([`super::Epoch::truth_latitude_trig`]).
    pub(super) fine_latitude: FineSinCos,
    /// The aligned frame's inclination under sag.
    pub(super) tool_inclination: GridSinCos,
    /// The rotary drilling's stands.
    pub(super) stands: StandMemo,
    /// The vibration's tones at the cursor's samples and nodes.
    pub(super) tones: TonePhasors,
    /// The standard well's fast paths ([`super::fast`]).
    pub(super) fast: FastMemo,
}
