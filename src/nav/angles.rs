//! The one owner of the survey-angle convention: body frame, inclination, azimuth, toolface.
//!
//! Body axes (paper §2.4.1): `x_b` right, `y_b` along the tool axis pointing **down-hole** (the
//! drilling direction), `z_b` completing the right-handed set (the high side at toolface 0).
//! Navigation frame: ENU. `C_n^b` has the body axes, expressed in ENU, as its rows.
//!
//! This is the paper's Eq. 1 evaluated at `I' = π − I` (docs/algorithms.md §1.1): as printed, Eq. 1
//! points the axis up-hole at `I = 0`, which contradicts the minimum-curvature formulas (Eq. 8).
//! With this reading
//!
//! ```text
//! x_b = [ cosT cosA − sinT sinA cosI,  −cosT sinA − sinT cosA cosI,  −sinT sinI ]
//! y_b = [ sinA sinI,                     cosA sinI,                    −cosI      ]
//! z_b = [ sinT cosA + cosT sinA cosI,  −sinT sinA + cosT cosA cosI,    cosT sinI ]
//! ```
//!
//! so `I = 0` is straight down, `I = 90°, A = 90°` is due east, and at `T = 0` `z_b` is the high
//! side `[sinA cosI, cosA cosI, sinI]` and `x_b = [cosA, −sinA, 0]`.
//!
//! Angles from the matrix use the quadrant-safe forms of the paper's Eq. 3:
//! `I = atan2(√(C21² + C22²), −C23)`, `A = atan2(C21, C22)` in `[0, 2π)`, `T = atan2(−C13, C33)`.
//! At the vertical (`sin I` below [`VERTICAL_SIN_THRESHOLD`]) azimuth and toolface are not
//! separable: only `A + T` (at `I = 0`) or `A − T` (at `I = 180°`) is defined. There the caller's
//! azimuth hint (normally the last azimuth reported) is held and the toolface is chosen so that
//! the combined angle, which the matrix does define, is exact.

use super::trig::sin_cos_near;
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use std::f64::consts::{PI, TAU};

/// Below this value of `sin I` the azimuth is held at the caller's hint (see module docs).
pub const VERTICAL_SIN_THRESHOLD: f64 = 1e-9;

/// Inclination, azimuth and toolface in radians.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SurveyAngles {
    /// Angle between the tool axis and the downward vertical, `[0, π]`.
    pub inclination: f64,
    /// Direction of the axis' horizontal projection from true north, clockwise, `[0, 2π)`.
    pub azimuth: f64,
    /// Rotation about the tool axis from the high side, `(−π, π]`.
    pub toolface: f64,
}

impl SurveyAngles {
    pub fn new(inclination: f64, azimuth: f64, toolface: f64) -> Self {
        SurveyAngles {
            inclination,
            azimuth,
            toolface,
        }
    }

    pub fn from_degrees(inclination_deg: f64, azimuth_deg: f64, toolface_deg: f64) -> Self {
        Self::new(
            inclination_deg.to_radians(),
            azimuth_deg.to_radians(),
            toolface_deg.to_radians(),
        )
    }

    /// `[inclination, azimuth, toolface]` in degrees.
    pub fn to_degrees(&self) -> [f64; 3] {
        [
            self.inclination.to_degrees(),
            self.azimuth.to_degrees(),
            self.toolface.to_degrees(),
        ]
    }

    /// `C_n^b`: rows are the body axes in ENU (module docs).
    pub fn c_nb(&self) -> Matrix3<f64> {
        AngleTrig::of(self).c_nb()
    }

    /// `C_b^n = (C_n^b)ᵀ`: rotates body vectors into ENU.
    pub fn c_bn(&self) -> Matrix3<f64> {
        self.c_nb().transpose()
    }

    /// The attitude quaternion `q_b^n` (rotates body vectors into ENU).
    pub fn q_bn(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(self.c_bn()))
    }

    /// The tool axis (down-hole direction) in ENU.
    pub fn tool_axis_enu(&self) -> Vector3<f64> {
        hole_direction_enu(self.inclination, self.azimuth)
    }

    /// Extracts the angles from `C_n^b`; `azimuth_hint` is held at the vertical (module docs).
    pub fn from_c_nb(c: &Matrix3<f64>, azimuth_hint: f64) -> Self {
        let horizontal = c[(1, 0)].hypot(c[(1, 1)]);
        let inclination = horizontal.atan2(-c[(1, 2)]);
        if horizontal >= VERTICAL_SIN_THRESHOLD {
            SurveyAngles {
                inclination,
                azimuth: wrap_2pi(c[(1, 0)].atan2(c[(1, 1)])),
                toolface: wrap_pi((-c[(0, 2)]).atan2(c[(2, 2)])),
            }
        } else {
            let azimuth = wrap_2pi(azimuth_hint);
            // Row z_b at the vertical is [sin(A ± T), cos(A ± T), 0] (+ at I = 0, − at I = 180°,
            // with both signs of the row flipped for the latter).
            let toolface = if -c[(1, 2)] > 0.0 {
                let sum = c[(2, 0)].atan2(c[(2, 1)]);
                sum - azimuth
            } else {
                let diff = (-c[(2, 0)]).atan2(-c[(2, 1)]);
                azimuth - diff
            };
            SurveyAngles {
                inclination,
                azimuth,
                toolface: wrap_pi(toolface),
            }
        }
    }

    /// Extracts the angles from `C_b^n` (see [`SurveyAngles::from_c_nb`]).
    pub fn from_c_bn(c_bn: &Matrix3<f64>, azimuth_hint: f64) -> Self {
        Self::from_c_nb(&c_bn.transpose(), azimuth_hint)
    }

    /// Extracts the angles from `q_b^n` (see [`SurveyAngles::from_c_nb`]).
    pub fn from_q_bn(q_bn: &UnitQuaternion<f64>, azimuth_hint: f64) -> Self {
        Self::from_c_bn(q_bn.to_rotation_matrix().matrix(), azimuth_hint)
    }

    /// Body angular rate relative to the navigation frame, `ω_nb^b`, for the given angle rates
    /// (rad/s), from `(ω_nb^b ×) = C_n^b Ċ_b^n` with `Ċ` the analytic derivative of `C_n^b`.
    pub fn body_rate(
        &self,
        inclination_rate: f64,
        azimuth_rate: f64,
        toolface_rate: f64,
    ) -> Vector3<f64> {
        AngleTrig::of(self).body_rate(inclination_rate, azimuth_rate, toolface_rate)
    }
}

/// The sines and cosines of one set of survey angles, taken once for everything built from them
/// (`C_n^b`, its rates, the hole direction): the trajectory generator evaluates all three at
/// every quadrature node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleTrig {
    pub si: f64,
    pub ci: f64,
    pub sa: f64,
    pub ca: f64,
    pub st: f64,
    pub ct: f64,
}

impl AngleTrig {
    pub fn of(angles: &SurveyAngles) -> Self {
        Self::from_sin_cos(
            angles.inclination.sin_cos(),
            angles.azimuth.sin_cos(),
            angles.toolface.sin_cos(),
        )
    }

    /// From the `(sin, cos)` pairs of the inclination, azimuth and toolface.
    pub fn from_sin_cos((si, ci): (f64, f64), (sa, ca): (f64, f64), (st, ct): (f64, f64)) -> Self {
        AngleTrig {
            si,
            ci,
            sa,
            ca,
            st,
            ct,
        }
    }

    fn values(&self) -> (f64, f64, f64, f64, f64, f64) {
        (self.si, self.ci, self.sa, self.ca, self.st, self.ct)
    }

    /// `C_n^b` ([`SurveyAngles::c_nb`]).
    pub fn c_nb(&self) -> Matrix3<f64> {
        let (si, ci, sa, ca, st, ct) = self.values();
        Matrix3::new(
            ct * ca - st * sa * ci,
            -ct * sa - st * ca * ci,
            -st * si,
            sa * si,
            ca * si,
            -ci,
            st * ca + ct * sa * ci,
            -st * sa + ct * ca * ci,
            ct * si,
        )
    }

    /// The hole direction ([`hole_direction_enu`]).
    pub fn hole_direction_enu(&self) -> Vector3<f64> {
        Vector3::new(self.si * self.sa, self.si * self.ca, -self.ci)
    }

    /// The hole frame ([`hole_frame_enu`]) of these inclination and azimuth.
    pub fn hole_frame_enu(&self) -> [Vector3<f64>; 3] {
        let (si, ci, sa, ca, _, _) = self.values();
        [
            Vector3::new(ci * sa, ci * ca, si),
            Vector3::new(ca, -sa, 0.0),
            self.hole_direction_enu(),
        ]
    }

    /// `ω_nb^b` ([`SurveyAngles::body_rate`]). With `x, y, z` the body axes in ENU (the rows of
    /// `C_n^b`), `(ω×) = C_n^b Ċ_b^n` gives `ω = [z·ẏ, x·ż, y·ẋ]`; per angle rate, from the
    /// module's rows: `İ` turns about `[cos T, 0, sin T]`, `Ȧ` about `[sin T sin I, cos I,
    /// −cos T sin I]` (the vertical in body axes), `Ṫ` about the tool axis `[0, 1, 0]`.
    pub fn body_rate(
        &self,
        inclination_rate: f64,
        azimuth_rate: f64,
        toolface_rate: f64,
    ) -> Vector3<f64> {
        let (si, ci, _, _, st, ct) = self.values();
        Vector3::new(
            ct * inclination_rate + st * si * azimuth_rate,
            ci * azimuth_rate + toolface_rate,
            st * inclination_rate - ct * si * azimuth_rate,
        )
    }

    /// The sines and cosines of `to` from these of `base` (`self`) when the angles differ by
    /// little, as the trajectory's quadrature nodes do from their interval's end: angle addition
    /// with the difference's sine and `cos − 1` by short series (within an ulp or two of
    /// [`AngleTrig::of`]); a difference of [`NEAR_LIMIT_RAD`] or more is taken in full.
    pub fn near(&self, base: &SurveyAngles, to: &SurveyAngles) -> AngleTrig {
        Self::from_sin_cos(
            sin_cos_near(self.si, self.ci, base.inclination, to.inclination),
            sin_cos_near(self.sa, self.ca, base.azimuth, to.azimuth),
            sin_cos_near(self.st, self.ct, base.toolface, to.toolface),
        )
    }
}

/// The unit hole direction in ENU for inclination `i` and azimuth `a` (radians):
/// `[sin I sin A, sin I cos A, −cos I]` (docs/algorithms.md §1.1, the MCM direction of Eq. 8).
pub fn hole_direction_enu(inclination: f64, azimuth: f64) -> Vector3<f64> {
    let (si, ci) = inclination.sin_cos();
    let (sa, ca) = azimuth.sin_cos();
    Vector3::new(si * sa, si * ca, -ci)
}

/// The hole frame in ENU at inclination `i` and azimuth `a` (radians): the high side
/// `∂u/∂I = [cos I sin A, cos I cos A, sin I]`, the lateral (right, looking down-hole)
/// `[cos A, −sin A, 0]` and the hole direction `u` ([`hole_direction_enu`]); orthonormal.
pub fn hole_frame_enu(inclination: f64, azimuth: f64) -> [Vector3<f64>; 3] {
    AngleTrig::from_sin_cos(inclination.sin_cos(), azimuth.sin_cos(), (0.0, 1.0)).hole_frame_enu()
}

/// Wraps an angle to `[0, 2π)`.
#[inline]
pub fn wrap_2pi(angle: f64) -> f64 {
    // Within one turn of the range this is what `rem_euclid` returns (`a % TAU` is `a` there),
    // without the software `fmod` it calls: every sample wraps several angles.
    let w = if (0.0..TAU).contains(&angle) {
        return angle;
    } else if angle < 0.0 && angle > -TAU {
        angle + TAU
    } else {
        angle.rem_euclid(TAU)
    };
    // rem_euclid can return TAU itself for tiny negative inputs.
    if w >= TAU {
        0.0
    } else {
        w
    }
}

/// Wraps an angle to `(−π, π]`.
#[inline]
pub fn wrap_pi(angle: f64) -> f64 {
    let w = wrap_2pi(angle);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

/// The signed smallest difference `a − b` of two angles, in `(−π, π]`.
pub fn angle_difference(a: f64, b: f64) -> f64 {
    wrap_pi(a - b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
        (a - b).norm() < tol
    }

    #[test]
    fn tool_axis_points_straight_down_at_zero_inclination() {
        let c = SurveyAngles::from_degrees(0.0, 37.0, 12.0).c_nb();
        assert!(close(
            &c.row(1).transpose(),
            &Vector3::new(0.0, 0.0, -1.0),
            1e-15
        ));
    }

    #[test]
    fn tool_axis_points_due_east_at_inclination_90_azimuth_90() {
        let c = SurveyAngles::from_degrees(90.0, 90.0, 0.0).c_nb();
        assert!(close(
            &c.row(1).transpose(),
            &Vector3::new(1.0, 0.0, 0.0),
            1e-15
        ));
        // High side at toolface 0 is up; x_b is the right-hand side, looking down-hole: south.
        assert!(close(
            &c.row(2).transpose(),
            &Vector3::new(0.0, 0.0, 1.0),
            1e-15
        ));
        assert!(close(
            &c.row(0).transpose(),
            &Vector3::new(0.0, -1.0, 0.0),
            1e-15
        ));
    }

    #[test]
    fn matrix_is_a_proper_rotation_and_matches_the_hole_direction() {
        for (i, a, t) in [
            (20.0, 180.0, 0.0),
            (73.0, 311.0, -140.0),
            (179.0, 5.0, 90.0),
        ] {
            let s = SurveyAngles::from_degrees(i, a, t);
            let c = s.c_nb();
            assert!((c * c.transpose() - Matrix3::identity()).norm() < 1e-15);
            assert!((c.determinant() - 1.0).abs() < 1e-15);
            assert!(close(&c.row(1).transpose(), &s.tool_axis_enu(), 1e-15));
        }
    }

    #[test]
    fn angles_round_trip_through_the_matrix_on_a_dense_grid() {
        let mut incs: Vec<f64> = (0..=180).map(|d| d as f64).collect();
        incs.extend([1e-6, 1e-4, 0.01, 179.99, 180.0 - 1e-4, 180.0 - 1e-6]);
        let mut azis: Vec<f64> = (0..360).step_by(5).map(|d| d as f64).collect();
        azis.extend([1e-9, 1e-6, 0.01, 359.99, 360.0 - 1e-6, 360.0 - 1e-9]);
        let tools = [-179.99, -135.0, -45.0, 0.0, 1e-7, 30.0, 90.0, 179.0, 180.0];
        let mut worst = 0.0f64;
        for &i in &incs {
            for &a in &azis {
                for &t in &tools {
                    let s = SurveyAngles::from_degrees(i, a, t);
                    let back = SurveyAngles::from_c_nb(&s.c_nb(), s.azimuth);
                    let sin_i = s.inclination.sin().max(1e-300);
                    // Azimuth and toolface are conditioned by 1/sin I near the vertical.
                    let tol = 1e-14 + 4e-16 / sin_i;
                    let di = (back.inclination - s.inclination).abs();
                    let da = angle_difference(back.azimuth, s.azimuth).abs();
                    let dt = angle_difference(back.toolface, s.toolface).abs();
                    assert!(di < 1e-14, "I {i} A {a} T {t}: dI {di}");
                    assert!(da < tol && dt < tol, "I {i} A {a} T {t}: dA {da} dT {dt}");
                    assert!((0.0..TAU).contains(&back.azimuth));
                    worst = worst.max(di);
                    // Quaternion path agrees with the matrix path.
                    let q = SurveyAngles::from_q_bn(&s.q_bn(), s.azimuth);
                    assert!((q.inclination - s.inclination).abs() < 1e-12);
                }
            }
        }
        assert!(worst < 1e-14);
    }

    #[test]
    fn vertical_holds_the_azimuth_hint_and_keeps_the_combined_angle() {
        for (i, sign) in [(0.0, 1.0), (180.0, -1.0)] {
            let s = SurveyAngles::from_degrees(i, 40.0, 25.0);
            let back = SurveyAngles::from_c_nb(&s.c_nb(), 100f64.to_radians());
            assert!((back.azimuth - 100f64.to_radians()).abs() < 1e-15);
            let combined = back.azimuth + sign * back.toolface;
            let expected = s.azimuth + sign * s.toolface;
            assert!(
                angle_difference(combined, expected).abs() < 1e-14,
                "I = {i}"
            );
            // The held angles rebuild the same matrix.
            assert!((back.c_nb() - s.c_nb()).norm() < 1e-14);
        }
    }

    #[test]
    fn body_rate_matches_finite_differences_of_the_matrix() {
        let rates = [0.8e-2, -1.1e-2, 0.4e-2];
        // Angle steps of ~1e-4 rad: truncation (fourth order) and rounding both near 1e-14.
        let h = 1e-2;
        for (i, a, t) in [
            (0.5, 10.0, 170.0),
            (20.0, 180.0, 0.0),
            (50.0, 180.0, 0.0),
            (89.0, 275.0, -100.0),
            (120.0, 45.0, 60.0),
            (179.5, 300.0, -10.0),
        ] {
            let s = SurveyAngles::from_degrees(i, a, t);
            let at = |k: f64| {
                SurveyAngles::new(
                    s.inclination + rates[0] * k,
                    s.azimuth + rates[1] * k,
                    s.toolface + rates[2] * k,
                )
                .c_bn()
            };
            // Fourth-order central difference of C_b^n.
            let dot = (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h);
            let w = s.c_nb() * dot;
            let fd = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let analytic = s.body_rate(rates[0], rates[1], rates[2]);
            assert!(
                (fd - analytic).norm() < 1e-10 * analytic.norm(),
                "I {i} A {a} T {t}: {fd} vs {analytic}"
            );
            // Toolface rate alone spins the tool about its own axis.
            let spin = s.body_rate(0.0, 0.0, 1.0);
            assert!(close(&spin, &Vector3::new(0.0, 1.0, 0.0), 1e-15));
        }
    }

    #[test]
    fn nearby_angle_trig_agrees_with_the_full_one() {
        let a = SurveyAngles::from_degrees(33.0, 150.0, 20.0);
        let b = SurveyAngles::new(a.inclination + 1e-6, a.azimuth, a.toolface - 3e-5);
        let near = AngleTrig::of(&a).near(&a, &b);
        let full = AngleTrig::of(&b);
        assert!((near.c_nb() - full.c_nb()).abs().max() < 1e-15);
        assert_eq!((near.sa, near.ca), (full.sa, full.ca));
    }

    #[test]
    fn wraps_equal_rem_euclid_bit_for_bit() {
        let reference = |a: f64| {
            let w = a.rem_euclid(TAU);
            if w >= TAU {
                0.0
            } else {
                w
            }
        };
        for k in -2000..=2000 {
            for a in [
                k as f64 * 0.00731,
                k as f64 * PI / 1000.0,
                -(k as f64) * 1e-19,
            ] {
                assert_eq!(wrap_2pi(a).to_bits(), reference(a).to_bits(), "{a}");
            }
        }
        for a in [
            0.0,
            -0.0,
            TAU,
            -TAU,
            PI,
            -PI,
            TAU - 1e-16,
            -1e-300,
            7.0 * TAU + 0.1,
        ] {
            assert_eq!(wrap_2pi(a).to_bits(), reference(a).to_bits(), "{a}");
        }
    }

    #[test]
    fn wraps_are_in_range() {
        assert_eq!(wrap_2pi(-1e-20), 0.0);
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-15);
        assert!((angle_difference(0.1, TAU - 0.1) - 0.2).abs() < 1e-15);
    }
}
