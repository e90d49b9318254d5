//! Error of a navigation solution against the truth, and running maxima as in the paper's
//! Tables 5 and 6 (over the whole run, and again after the first pipe connection: docs/results.md).

use crate::nav::angles::{angle_difference, SurveyAngles};
use crate::nav::trig::FineSinCos;
use crate::nav::NavState;
use crate::scenario::TruthSample;
use nalgebra::UnitQuaternion;
use serde::Serialize;

mod lanes;
use lanes::Avx;

/// Solution minus truth at one instant. Positions in metres on the local east/north/up axes;
/// angles in degrees (the survey angles, with the truth's azimuth held at the vertical).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct NavError {
    pub inclination_deg: f64,
    pub toolface_deg: f64,
    pub azimuth_deg: f64,
    pub east_m: f64,
    pub north_m: f64,
    pub vertical_m: f64,
    /// Largest component of the ENU velocity error (m/s).
    pub velocity_m_s: f64,
}

impl NavError {
    pub fn between(solution: &NavState, truth: &TruthSample) -> Self {
        let angles = SurveyAngles::from_q_bn(&solution.attitude, truth.angles.azimuth);
        Self::with_angles(solution, &angles, truth)
    }

    /// As [`NavError::between`], with the solution's survey angles already extracted.
    pub fn with_angles(solution: &NavState, angles: &SurveyAngles, truth: &TruthSample) -> Self {
        let lat_trig = FineSinCos::default().sin_cos(truth.position.latitude);
        Self::with_angles_and_trig(solution, angles, truth, lat_trig)
    }

    /// [`NavError::with_angles`] with the truth latitude's sine and cosine given (by
    /// [`FineSinCos`], whose values depend on the angle alone: every path gives the same bits).
    fn with_angles_and_trig(
        solution: &NavState,
        angles: &SurveyAngles,
        truth: &TruthSample,
        lat_trig: (f64, f64),
    ) -> Self {
        let [inclination, toolface, azimuth] = angle_errors(angles, &truth.angles);
        NavError {
            inclination_deg: inclination.to_degrees(),
            toolface_deg: toolface.to_degrees(),
            azimuth_deg: azimuth.to_degrees(),
            ..Self::without_angles(solution, truth, lat_trig)
        }
    }

    /// The position and velocity errors, the angle errors left at zero; `lat_trig` is the
    /// truth latitude's sine and cosine.
    #[inline(always)]
    fn without_angles(solution: &NavState, truth: &TruthSample, lat_trig: (f64, f64)) -> Self {
        let offset =
            solution
                .position
                .enu_offset_with_trig(&truth.position, lat_trig.0, lat_trig.1);
        let dv = solution.velocity - truth.velocity;
        NavError {
            inclination_deg: 0.0,
            toolface_deg: 0.0,
            azimuth_deg: 0.0,
            east_m: offset.x,
            north_m: offset.y,
            vertical_m: offset.z,
            velocity_m_s: dv.amax(),
        }
    }

    pub fn horizontal_m(&self) -> f64 {
        self.east_m.hypot(self.north_m)
    }

    /// The errors in [`MaxErrors::values`]' order, with the horizontal one given.
    fn values(&self, horizontal_m: f64) -> [f64; 8] {
        [
            self.inclination_deg,
            self.toolface_deg,
            self.azimuth_deg,
            self.east_m,
            self.north_m,
            self.vertical_m,
            horizontal_m,
            self.velocity_m_s,
        ]
    }
}

/// Maximum absolute errors (the keys of `simulate --json`, docs/cli.md).
// `repr(C)`: the eight numbers in this order are raised in lanes (`lanes`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
#[repr(C)]
pub struct MaxErrors {
    pub inclination_deg: f64,
    pub toolface_deg: f64,
    pub azimuth_deg: f64,
    pub east_m: f64,
    pub north_m: f64,
    pub vertical_m: f64,
    pub horizontal_m: f64,
    pub velocity_m_s: f64,
}

impl MaxErrors {
    /// The maxima in table order: inclination, toolface, azimuth (deg), east, north, vertical,
    /// horizontal (m), velocity (m/s) — the order of the paper's tables and of the FMU outputs.
    pub fn values(&self) -> [f64; 8] {
        [
            self.inclination_deg,
            self.toolface_deg,
            self.azimuth_deg,
            self.east_m,
            self.north_m,
            self.vertical_m,
            self.horizontal_m,
            self.velocity_m_s,
        ]
    }

    /// Folds one instant's error into the maxima; a NaN error makes the maximum NaN (never
    /// hidden by `f64::max`).
    pub fn include(&mut self, e: &NavError) {
        self.include_with_horizontal(e, e.horizontal_m());
    }

    /// [`MaxErrors::include`] with `e`'s horizontal error given (or any value that leaves the
    /// maximum as `e`'s would: see [`horizontal_or_zero`]).
    fn include_with_horizontal(&mut self, e: &NavError, horizontal_m: f64) {
        lanes::raise_all(self, &e.values(horizontal_m), Avx::detect());
    }

    /// The maxima as [`MaxErrors::values`] orders them, to be raised.
    fn slots_mut(&mut self) -> [&mut f64; 8] {
        [
            &mut self.inclination_deg,
            &mut self.toolface_deg,
            &mut self.azimuth_deg,
            &mut self.east_m,
            &mut self.north_m,
            &mut self.vertical_m,
            &mut self.horizontal_m,
            &mut self.velocity_m_s,
        ]
    }
}

/// Raises the maximum `m` to `|x|` where it is larger; a NaN error makes it NaN (never hidden
/// by `f64::max`). Returns whether it rose.
#[inline]
fn raise(m: &mut f64, x: f64) -> bool {
    let a = x.abs();
    let rises = a.is_nan() || a > *m;
    if rises {
        *m = a;
    }
    rises
}

/// `e`'s horizontal error, or 0 where its square is clearly below `limit²` (then the
/// `hypot` cannot raise a maximum of at least `limit`, and neither does 0): the `hypot` only
/// where it may count. NaN and overflow fail the comparison and take the `hypot`.
#[inline(always)]
fn horizontal_or_zero(e: &NavError, limit: f64) -> f64 {
    let square = e.east_m * e.east_m + e.north_m * e.north_m;
    if square < limit * limit * (1.0 - 1e-9) {
        0.0
    } else {
        e.horizontal_m()
    }
}

/// Inclination, toolface and azimuth errors (rad) of `angles` against the truth's.
fn angle_errors(angles: &SurveyAngles, truth: &SurveyAngles) -> [f64; 3] {
    [
        angles.inclination - truth.inclination,
        angle_difference(angles.toolface, truth.toolface),
        angle_difference(angles.azimuth, truth.azimuth),
    ]
}

/// Maxima over the whole run and after the first pipe connection.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct RunMaxima {
    #[serde(flatten)]
    pub whole_run: MaxErrors,
    pub after_first_connection: MaxErrors,
    #[serde(skip)]
    seen_connection: bool,
}

impl RunMaxima {
    /// Maxima assembled from their two parts (statistics over runs).
    pub fn from_parts(whole_run: MaxErrors, after_first_connection: MaxErrors) -> Self {
        RunMaxima {
            whole_run,
            after_first_connection,
            seen_connection: true,
        }
    }

    /// Whether a pipe connection has been seen (the after-connection maxima are running); with
    /// the two parts, what restores a running maximum (the FMU's saved state).
    pub fn seen_connection(&self) -> bool {
        self.seen_connection
    }

    /// Includes an error whose epoch is (`after_first_connection`) or is not after the first
    /// connection, for passes that do not run forwards (the smoother's).
    pub fn include_at(&mut self, e: &NavError, after_first_connection: bool) {
        self.include_at_by(e, after_first_connection, Avx::detect());
    }

    /// [`RunMaxima::include_at`], the maxima raised in AVX lanes with `avx`.
    #[inline(always)]
    fn include_at_by(&mut self, e: &NavError, after_first_connection: bool, avx: Option<Avx>) {
        // The horizontal error once for both maxima (the smaller one, when both take it, is
        // the one it may raise).
        let limit = if after_first_connection {
            self.after_first_connection.horizontal_m
        } else {
            self.whole_run.horizontal_m
        };
        let horizontal_m = horizontal_or_zero(e, limit);
        if after_first_connection {
            // The after-connection maxima never exceed the whole run's: what does not raise
            // one cannot raise the other.
            lanes::raise_both(
                &mut self.after_first_connection,
                &mut self.whole_run,
                &e.values(horizontal_m),
                avx,
            );
        } else {
            lanes::raise_all(&mut self.whole_run, &e.values(horizontal_m), avx);
        }
    }

    pub fn include(&mut self, e: &NavError, truth: &TruthSample) {
        self.include_by(e, truth, Avx::detect());
    }

    /// [`RunMaxima::include`] as [`RunMaxima::include_at_by`].
    #[inline(always)]
    fn include_by(&mut self, e: &NavError, truth: &TruthSample, avx: Option<Avx>) {
        self.seen_connection |= truth.connection;
        self.include_at_by(e, self.seen_connection, avx);
    }

    /// The maxima a sample is folded into (the after-connection ones, when they run, are the
    /// smaller): below them, an error changes nothing.
    #[inline(always)]
    fn limits(&self, truth: &TruthSample) -> &MaxErrors {
        if self.seen_connection || truth.connection {
            &self.after_first_connection
        } else {
            &self.whole_run
        }
    }
}

/// Running maxima of a solution against the truth, sample by sample, that derive the solution's
/// survey angles (three `atan2` and a `hypot`) only where an angle maximum may change.
///
/// From the last sample whose angles were derived (the anchor: attitude `q_j`, errors `e_j`),
/// the attitude `q_k` has turned by `θ` with `sin(θ/2) ≤ |q_k − q_j|` (the chord: `|q_k − q_j|² =
/// 2 − 2 q_j·q_k ≥ 1 − (q_j·q_k)²`, either sign); the body `y` axis and the up direction in body
/// axes then moved by at most the chord `2 sin(θ/2)`. So the inclination (the `y` axis' angle
/// from the down direction) moved by at most `θ ≤ π sin(θ/2)`, and the azimuth and toolface (the
/// angles of the `y` axis' horizontal part and of the up direction's part across the tool, of
/// length `r_j ≈ sin I`) by at most `asin(2 sin(θ/2) / r_j) ≤ π sin(θ/2) / r_j` while the chord
/// is below `r_j / 2`. With the truth's own change, `|e_k| ≤ |e_j| + (solution's change) +
/// (truth's change)`; where all three bounds (with a margin for rounding) are below the maxima the
/// sample is folded into, its angle errors cannot raise them and are not derived. The maxima are
/// those of deriving every sample's angles, bit for bit.
#[derive(Debug, Clone, Default)]
pub struct LazyMaxima {
    pub maxima: RunMaxima,
    anchor: Option<AngleAnchor>,
}

/// The last sample whose survey angles were derived.
#[derive(Debug, Clone, Copy)]
struct AngleAnchor {
    attitude: UnitQuaternion<f64>,
    truth: SurveyAngles,
    /// |inclination|, |toolface|, |azimuth| errors (rad).
    error: [f64; 3],
    /// The largest chord for which the bounds apply (a quarter of the smaller radius: the
    /// lengths of the body `y` axis' horizontal part, the azimuth's vector, and of the up
    /// direction's part across the tool, the toolface's), or −1 where they never do.
    chord_limit: f64,
    /// Each angle's bound per unit of the chord: `π`, `π / r_toolface`, `π / r_azimuth`.
    per_chord: [f64; 3],
    /// How far (rad) each angle's solution and truth turns together may go before its bound
    /// reaches the maxima it was taken against (the whole run's, `false`, or the
    /// after-connection ones, `true`): those only rise, so the slack stays on the safe side
    /// until the sample is folded into the other maxima; taken again where it does not suffice.
    slack: Option<(bool, [f64; 3])>,
}

/// Below this radius (and within twice the chord of it) the azimuth and toolface are derived:
/// their rounding grows as its inverse.
const MIN_RADIUS: f64 = 1e-3;

impl AngleAnchor {
    fn at(attitude: &UnitQuaternion<f64>, angles: &SurveyAngles, truth: &SurveyAngles) -> Self {
        use std::f64::consts::PI;
        let c = attitude.to_rotation_matrix();
        let c = c.matrix();
        // `C_b^n`: its column 1 is the body y axis in n, its row 2 the up direction in b.
        let y_horizontal = c[(0, 1)].hypot(c[(1, 1)]);
        let up_across = c[(2, 0)].hypot(c[(2, 2)]);
        let radius = y_horizontal.min(up_across);
        AngleAnchor {
            attitude: *attitude,
            truth: *truth,
            error: angle_errors(angles, truth).map(f64::abs),
            // NaN fails this too.
            chord_limit: if radius >= MIN_RADIUS {
                0.25 * radius
            } else {
                -1.0
            },
            per_chord: [PI, PI / up_across, PI / y_horizontal],
            slack: None,
        }
    }

    /// The solution's and the truth's turns since the anchor (rad) as they enter the
    /// inclination, toolface and azimuth bounds, or `None` where the bounds do not apply.
    #[inline(always)]
    fn turns(&self, attitude: &UnitQuaternion<f64>, truth: &SurveyAngles) -> Option<[f64; 3]> {
        use std::f64::consts::PI;
        let (a, b) = (self.attitude.quaternion(), attitude.quaternion());
        let chord = (b.coords - a.coords).norm();
        // The limit is never NaN.
        if chord.is_nan() || chord > self.chord_limit {
            return None;
        }
        // The truth's turn since the anchor, unwrapped only past ±π: inside, `a − b` is the
        // wrapped difference to a rounding the bounds' margin covers.
        let truth_turn = |a: f64, b: f64| {
            let d = (a - b).abs();
            if d <= PI {
                d
            } else {
                angle_difference(a, b).abs()
            }
        };
        let [p0, p1, p2] = self.per_chord;
        Some([
            chord * p0 + (truth.inclination - self.truth.inclination).abs(),
            chord * p1 + truth_turn(truth.toolface, self.truth.toolface),
            chord * p2 + truth_turn(truth.azimuth, self.truth.azimuth),
        ])
    }

    /// The turns each bound allows against the maxima `m` (deg): the bound `(e + turn) · (1 +
    /// 1e-9) + 1e-9` (deg) stays below `m`.
    fn slack(&self, m: &MaxErrors) -> [f64; 3] {
        let allowed = |m: f64, e: f64| ((m - 1e-9) / (1.0 + 1e-9)).to_radians() - e;
        [
            allowed(m.inclination_deg, self.error[0]),
            allowed(m.toolface_deg, self.error[1]),
            allowed(m.azimuth_deg, self.error[2]),
        ]
    }

    /// Whether the turns `t` ([`Self::turns`]) leave every angle error below the maxima `m`
    /// (the after-connection ones if `after`).
    #[inline(always)]
    fn below(&mut self, t: &[f64; 3], m: &MaxErrors, after: bool) -> bool {
        let fits = |s: &[f64; 3]| t[0] < s[0] && t[1] < s[1] && t[2] < s[2];
        if let Some((key, s)) = &self.slack {
            if *key == after && fits(s) {
                return true;
            }
        }
        let s = self.slack(m);
        self.slack = Some((after, s));
        fits(&s)
    }
}

impl LazyMaxima {
    /// Folds the solution `nav` against `truth` into the maxima; `lat_trig` is the truth
    /// latitude's sine and cosine by [`FineSinCos`] (an [`Epoch`]'s `truth_latitude_trig`), and
    /// `angles` gives the solution's survey angles, called only where they may count. Returns
    /// the whole error where the angles were derived.
    ///
    /// [`Epoch`]: crate::scenario::Epoch
    pub fn include(
        &mut self,
        nav: &NavState,
        truth: &TruthSample,
        lat_trig: (f64, f64),
        angles: impl FnOnce() -> SurveyAngles,
    ) -> Option<NavError> {
        self.include_in(nav, truth, lat_trig, angles, false)
    }

    /// [`LazyMaxima::include`], the portable build if `portable` (for the tests).
    #[inline(always)]
    fn include_in(
        &mut self,
        nav: &NavState,
        truth: &TruthSample,
        lat_trig: (f64, f64),
        angles: impl FnOnce() -> SurveyAngles,
        portable: bool,
    ) -> Option<NavError> {
        debug_assert_eq!(
            lat_trig,
            FineSinCos::default().sin_cos(truth.position.latitude)
        );
        if self.include_without_angles(nav, truth, lat_trig, portable) {
            return None;
        }
        let angles = angles();
        let e = NavError::with_angles_and_trig(nav, &angles, truth, lat_trig);
        self.maxima.include(&e, truth);
        self.anchor = Some(AngleAnchor::at(&nav.attitude, &angles, &truth.angles));
        Some(e)
    }

    /// Where the anchor's bounds show that the sample's angle errors cannot raise a maximum:
    /// its other errors folded in (the angles' as zero), and `true`. The same operations
    /// compiled for AVX where the CPU has it ([`crate::cpu::avx`]), the maxima raised in lanes.
    #[inline(always)]
    fn include_without_angles(
        &mut self,
        nav: &NavState,
        truth: &TruthSample,
        lat_trig: (f64, f64),
        portable: bool,
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        if !portable && crate::cpu::avx() {
            // SAFETY: the CPU has AVX (checked just above).
            return unsafe { self.include_without_angles_avx(nav, truth, lat_trig) };
        }
        self.include_without_angles_by(nav, truth, lat_trig, None)
    }

    /// [`LazyMaxima::include_without_angles`] compiled for AVX.
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn include_without_angles_avx(
        &mut self,
        nav: &NavState,
        truth: &TruthSample,
        lat_trig: (f64, f64),
    ) -> bool {
        // SAFETY: the CPU has AVX (this function's contract).
        let avx = unsafe { Avx::assumed() };
        self.include_without_angles_by(nav, truth, lat_trig, Some(avx))
    }

    #[inline(always)]
    fn include_without_angles_by(
        &mut self,
        nav: &NavState,
        truth: &TruthSample,
        lat_trig: (f64, f64),
        avx: Option<Avx>,
    ) -> bool {
        let Some(anchor) = self.anchor.as_mut() else {
            return false;
        };
        let Some(t) = anchor.turns(&nav.attitude, &truth.angles) else {
            return false;
        };
        let after = self.maxima.seen_connection || truth.connection;
        if !anchor.below(&t, self.maxima.limits(truth), after) {
            return false;
        }
        let e = NavError::without_angles(nav, truth, lat_trig);
        self.maxima.include_by(&e, truth, avx);
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::earth::Position;
    use nalgebra::Vector3;

    /// The lazy maxima against every sample's over a solution whose attitude wanders about a
    /// slowly turning truth (and once through a large jump), with a connection half way; the
    /// attitude's quaternion negated (the same rotation) at the samples `flip` picks. Returns how
    /// many samples' angles were derived.
    fn lazy_against_every_sample(flip: impl Fn(usize) -> bool) -> usize {
        let mut lazy = LazyMaxima::default();
        let mut portable = LazyMaxima::default();
        let mut every = RunMaxima::default();
        let mut derived = 0;
        for k in 0..5000 {
            let t = k as f64;
            let truth_angles = SurveyAngles::from_degrees(30.0 + 1e-3 * t, 120.0 - 2e-3 * t, 45.0);
            let wobble = 1e-4 * (0.01 * t).sin() + if k == 3000 { 0.05 } else { 0.0 };
            let q = SurveyAngles {
                inclination: truth_angles.inclination + wobble,
                azimuth: truth_angles.azimuth - 0.5 * wobble,
                toolface: truth_angles.toolface + 2.0 * wobble,
            }
            .q_bn();
            let nav = NavState {
                time: t,
                position: Position::from_degrees(35.0, 116.0 + 1e-9 * t, -1000.0 - 0.1 * t),
                velocity: Vector3::new(0.0, 1e-3 * (0.003 * t).cos(), 0.0),
                attitude: if flip(k) {
                    UnitQuaternion::new_unchecked(-q.into_inner())
                } else {
                    q
                },
            };
            let truth = TruthSample {
                time: t,
                position: Position::from_degrees(35.0, 116.0, -1000.0 - 0.1 * t),
                velocity: Vector3::zeros(),
                angles: truth_angles,
                hole: truth_angles,
                md: 0.1 * t,
                moving: true,
                connection: k == 2500,
            };
            let e = NavError::between(&nav, &truth);
            every.include(&e, &truth);
            let angles = || {
                derived += 1;
                SurveyAngles::from_q_bn(&nav.attitude, truth.angles.azimuth)
            };
            let lat_trig = FineSinCos::default().sin_cos(truth.position.latitude);
            if let Some(full) = lazy.include(&nav, &truth, lat_trig, angles) {
                assert_eq!(full, e);
            }
            let angles = || SurveyAngles::from_q_bn(&nav.attitude, truth.angles.azimuth);
            portable.include_in(&nav, &truth, lat_trig, angles, true);
            // Both builds, every bit (the maxima's `PartialEq` would pass a -0 for a 0).
            let bits = |m: &RunMaxima| {
                [m.whole_run, m.after_first_connection].map(|x| x.values().map(f64::to_bits))
            };
            assert_eq!(bits(&portable.maxima), bits(&lazy.maxima), "sample {k}");
        }
        assert_eq!(lazy.maxima, every);
        derived
    }

    #[test]
    fn lazy_maxima_equal_the_maxima_of_every_sample() {
        // The angles are derived at only some of the samples.
        let derived = lazy_against_every_sample(|_| false);
        assert!(derived < 4000, "{derived} of 5000 samples derived");
    }

    #[test]
    fn lazy_maxima_hold_across_a_quaternions_change_of_sign() {
        // The chord to a negated quaternion is near 2: those samples are derived, none skipped
        // wrongly.
        let derived = lazy_against_every_sample(|k| k % 7 == 3);
        let flips = (0..5000).filter(|k| k % 7 == 3).count();
        assert!(derived >= flips, "{derived} derived, {flips} flipped");
        assert!(derived < 4000 + flips, "{derived} of 5000 samples derived");
    }
}
