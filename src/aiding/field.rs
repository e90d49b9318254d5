//! The drilling features' observations with the field states ([`crate::filter::augmented`]): the
//! tool-to-hole misalignment `μ = (μ_x, μ_z)` and the depth scale `s` (the g-sensitivity states
//! enter no observation: their columns of `H_a` are zero). Each returns the 21-state
//! [`Observation`] and its `H_a` rows; `predict` is the nonlinear model the tests differentiate.
//!
//! The hole's direction in the tool's body axes is `h(μ) = (μ_x, 1, μ_z)/‖·‖` (body `y` is the
//! tool axis): the tool moves along the hole, so its body velocity is `‖v‖ h(μ)`, and the
//! listing's hole direction is `C_b^n h(μ̂)`, the tool attitude corrected by the estimate.

use super::body_velocity;
use crate::filter::augmented::{FieldVec, A, MIS_X, MIS_Z, SCALE};
use crate::filter::model::{ATT, N, VEL};
use crate::filter::Observation;
use crate::nav::angles::SurveyAngles;
use crate::nav::NavState;
use nalgebra::{Matrix3, SMatrix, Vector2, Vector3};

/// The field states' estimate `[μ̂_x, μ̂_z, ŝ, Ĝ]` ([`crate::filter::augmented`]'s layout).
pub type FieldEstimate = FieldVec;

fn body_velocity_rows(nav: &NavState) -> (Matrix3<f64>, Matrix3<f64>) {
    let c_nb = nav.attitude.to_rotation_matrix().into_inner().transpose();
    (c_nb, -c_nb * nav.velocity.cross_matrix())
}

/// The hole's direction in body axes for a misalignment `(μ_x, μ_z)`.
pub fn hole_in_body(a: &FieldEstimate) -> Vector3<f64> {
    Vector3::new(a[MIS_X], 1.0, a[MIS_Z]).normalize()
}

/// The hole's survey angles: the tool attitude's direction corrected by the misalignment; the
/// toolface stays the tool's.
pub fn hole_angles(nav: &NavState, a: &FieldEstimate, azimuth_hint: f64) -> SurveyAngles {
    let tool = SurveyAngles::from_q_bn(&nav.attitude, azimuth_hint);
    let u = nav.attitude * hole_in_body(a);
    let inclination = u.xy().norm().atan2(-u.z);
    let azimuth = if u.xy().norm() > 1e-9 {
        crate::nav::angles::wrap_2pi(u.x.atan2(u.y))
    } else {
        tool.azimuth
    };
    SurveyAngles {
        inclination,
        azimuth,
        ..tool
    }
}

/// The NHC with the misalignment: `[v_x − μ̂_x v_y, v_z − μ̂_z v_y] = 0 + w` in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MisalignedNhc {
    pub sigma_m_s: f64,
}

impl MisalignedNhc {
    pub fn predict(&self, nav: &NavState, a: &FieldEstimate) -> Vector2<f64> {
        let v = body_velocity(nav);
        Vector2::new(v.x - a[MIS_X] * v.y, v.z - a[MIS_Z] * v.y)
    }

    pub fn observe(
        &self,
        nav: &NavState,
        a: &FieldEstimate,
    ) -> (Observation<2>, SMatrix<f64, 2, A>) {
        let (h_v, h_phi) = body_velocity_rows(nav);
        let v = body_velocity(nav);
        let mut h = SMatrix::<f64, 2, N>::zeros();
        let mut h_a = SMatrix::<f64, 2, A>::zeros();
        for (row, axis, mis) in [(0, 0, MIS_X), (1, 2, MIS_Z)] {
            let rv = h_v.row(axis) - a[mis] * h_v.row(1);
            let rp = h_phi.row(axis) - a[mis] * h_phi.row(1);
            h.fixed_view_mut::<1, 3>(row, VEL).copy_from(&rv);
            h.fixed_view_mut::<1, 3>(row, ATT).copy_from(&rp);
            h_a[(row, mis)] = -v.y;
        }
        (
            Observation {
                z: self.predict(nav, a),
                h,
                r: SMatrix::<f64, 2, 2>::identity() * self.sigma_m_s.powi(2),
            },
            h_a,
        )
    }
}

/// M4's axial speed with the field states: body velocity `v̄ (1+ŝ)⁻¹ (μ̂_x, 1, μ̂_z)`, `v̄` the
/// tally's speed (scaled by the depth scale error), the hole's direction in body axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MisalignedAxialSpeed {
    pub speed_m_s: f64,
    pub lateral_sigma_m_s: f64,
    pub axial_sigma_m_s: f64,
}

impl MisalignedAxialSpeed {
    pub fn predict(&self, nav: &NavState, a: &FieldEstimate) -> Vector3<f64> {
        let speed = self.speed_m_s / (1.0 + a[SCALE]);
        body_velocity(nav) - speed * Vector3::new(a[MIS_X], 1.0, a[MIS_Z])
    }

    pub fn observe(
        &self,
        nav: &NavState,
        a: &FieldEstimate,
    ) -> (Observation<3>, SMatrix<f64, 3, A>) {
        let (h_v, h_phi) = body_velocity_rows(nav);
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, VEL).copy_from(&h_v);
        h.fixed_view_mut::<3, 3>(0, ATT).copy_from(&h_phi);
        let speed = self.speed_m_s / (1.0 + a[SCALE]);
        let d_speed = self.speed_m_s / (1.0 + a[SCALE]).powi(2);
        let mut h_a = SMatrix::<f64, 3, A>::zeros();
        h_a[(0, MIS_X)] = -speed;
        h_a[(2, MIS_Z)] = -speed;
        h_a[(0, SCALE)] = d_speed * a[MIS_X];
        h_a[(1, SCALE)] = d_speed;
        h_a[(2, SCALE)] = d_speed * a[MIS_Z];
        let lat = self.lateral_sigma_m_s.powi(2);
        (
            Observation {
                z: self.predict(nav, a),
                h,
                r: Matrix3::from_diagonal(&Vector3::new(lat, self.axial_sigma_m_s.powi(2), lat)),
            },
            h_a,
        )
    }
}

/// A stand's minimum-curvature displacement (ENU, m) from the tally's `course` with the field
/// states `a` applied at both stations (attitudes `from`, `to`): the course corrected by the
/// scale, the directions by the misalignment. The nonlinear model of [`stand_sensitivity`].
pub fn stand_displacement(
    from: &NavState,
    to: &NavState,
    course: f64,
    a: &FieldEstimate,
) -> Vector3<f64> {
    let s0 = hole_angles(from, a, 0.0);
    let s1 = hole_angles(to, a, s0.azimuth);
    let d = crate::wellpath::displacement(
        crate::wellpath::Method::Mcm,
        &crate::wellpath::Station::new(0.0, s0.inclination, s0.azimuth),
        &crate::wellpath::Station::new(course / (1.0 + a[SCALE]), s1.inclination, s1.azimuth),
    );
    Vector3::new(d.east, d.north, -d.tvd)
}

/// `G = ∂d/∂a` of a stand's displacement `d` ([`stand_displacement`]) at the estimate: the
/// chain's error grows by `G δa` per stand. To first order in the stand's dogleg the arc is
/// the chord of the two directions, `d ≈ c/(1+ŝ) · ½(u₀ + u₁)`, and each direction moves with
/// `μ` by `C_b^n ∂h/∂μ`.
pub fn stand_sensitivity(
    from: &NavState,
    to: &NavState,
    course: f64,
    a: &FieldEstimate,
    displacement: &Vector3<f64>,
) -> SMatrix<f64, 3, A> {
    let h = Vector3::new(a[MIS_X], 1.0, a[MIS_Z]);
    let n = h.norm();
    // ∂(h/‖h‖)/∂h = (I − ĥĥᵀ)/‖h‖.
    let dh = (Matrix3::identity() - (h / n) * (h / n).transpose()) / n;
    let c = course / (1.0 + a[SCALE]);
    let dir = |nav: &NavState| nav.attitude.to_rotation_matrix().into_inner() * dh;
    let m = 0.5 * c * (dir(from) + dir(to));
    let mut g = SMatrix::<f64, 3, A>::zeros();
    g.set_column(MIS_X, &m.column(0));
    g.set_column(MIS_Z, &m.column(2));
    g.set_column(SCALE, &(-displacement / (1.0 + a[SCALE])));
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::model::{StateVec, POS};
    use crate::nav::earth::Position;
    use nalgebra::{SVector, UnitQuaternion};

    fn nav() -> NavState {
        NavState {
            time: 0.0,
            position: Position::from_degrees(35.0, 116.0, -1000.0),
            velocity: Vector3::new(0.004, -0.03, -0.012),
            attitude: SurveyAngles::from_degrees(27.0, 170.0, 40.0).q_bn(),
        }
    }

    fn estimate() -> FieldEstimate {
        let mut a = FieldEstimate::zeros();
        a.fixed_rows_mut::<3>(0)
            .copy_from(&Vector3::new(2e-3, -1.5e-3, 4e-4));
        a
    }

    fn perturb(nav: &NavState, x: &StateVec) -> NavState {
        NavState {
            velocity: nav.velocity + x.fixed_rows::<3>(VEL),
            attitude: UnitQuaternion::from_scaled_axis(-x.fixed_rows::<3>(ATT).into_owned())
                * nav.attitude,
            ..*nav
        }
    }

    /// Central differences of `predict` over the velocity, attitude and field states against
    /// `H` and `H_a`.
    fn check<const M: usize>(
        h: &SMatrix<f64, M, N>,
        h_a: &SMatrix<f64, M, A>,
        predict: impl Fn(&NavState, &FieldEstimate) -> SVector<f64, M>,
    ) {
        let (base, a) = (nav(), estimate());
        let scale = h.abs().max().max(h_a.abs().max());
        for j in (VEL..VEL + 3).chain(ATT..ATT + 3) {
            let step = if j < ATT { 1e-4 } else { 1e-6 };
            let mut x = StateVec::zeros();
            x[j] = step;
            let up = predict(&perturb(&base, &x), &a);
            x[j] = -step;
            let fd = (up - predict(&perturb(&base, &x), &a)) / (2.0 * step);
            let err = (fd - h.column(j)).abs().max();
            assert!(
                err <= 1e-6 * scale,
                "state {j}: fd {fd:?} vs H {:?}",
                h.column(j)
            );
        }
        for j in 0..A {
            let step = 1e-6;
            let mut da = FieldEstimate::zeros();
            da[j] = step;
            let fd = (predict(&base, &(a + da)) - predict(&base, &(a - da))) / (2.0 * step);
            let err = (fd - h_a.column(j)).abs().max();
            assert!(
                err <= 1e-6 * scale,
                "field state {j}: fd {fd:?} vs {:?}",
                h_a.column(j)
            );
        }
        // The position columns are zero, as the model does not depend on position.
        assert!(h.fixed_columns::<3>(POS).iter().all(|v| *v == 0.0));
    }

    #[test]
    fn misaligned_nhc_jacobian_matches_finite_differences() {
        let m = MisalignedNhc { sigma_m_s: 0.01 };
        let (obs, h_a) = m.observe(&nav(), &estimate());
        check(&obs.h, &h_a, |n, a| m.predict(n, a));
        // A tool moving exactly along the misaligned hole satisfies it.
        let mut moving = nav();
        let a = estimate();
        moving.velocity = moving.attitude * (0.03 * Vector3::new(a[MIS_X], 1.0, a[MIS_Z]));
        assert!(m.predict(&moving, &a).norm() < 1e-15);
    }

    #[test]
    fn misaligned_axial_speed_jacobian_matches_finite_differences() {
        let m = MisalignedAxialSpeed {
            speed_m_s: 0.033,
            lateral_sigma_m_s: 0.01,
            axial_sigma_m_s: 0.02,
        };
        let (obs, h_a) = m.observe(&nav(), &estimate());
        check(&obs.h, &h_a, |n, a| m.predict(n, a));
    }

    #[test]
    fn stand_sensitivity_matches_finite_differences_of_the_arc() {
        let from = nav();
        let mut to = nav();
        to.attitude = SurveyAngles::from_degrees(28.5, 171.0, 40.0).q_bn();
        let (a, course) = (estimate(), 10.0);
        let d = stand_displacement(&from, &to, course, &a);
        let g = stand_sensitivity(&from, &to, course, &a, &d);
        for j in 0..A {
            let step = 1e-6;
            let mut da = FieldEstimate::zeros();
            da[j] = step;
            let fd = (stand_displacement(&from, &to, course, &(a + da))
                - stand_displacement(&from, &to, course, &(a - da)))
                / (2.0 * step);
            // The chord approximation: second order in the 1.6° dogleg (≈ 1e-4 of G).
            let err = (fd - g.column(j)).norm();
            assert!(
                err <= 2e-3 * g.column(j).norm(),
                "field state {j}: fd {fd:?} vs {:?}",
                g.column(j)
            );
        }
        // The corrected direction of a tool with no misalignment estimate is the tool's.
        let zero = FieldEstimate::zeros();
        let tool = SurveyAngles::from_q_bn(&from.attitude, 0.0);
        let hole = hole_angles(&from, &zero, 0.0);
        assert!((hole.inclination - tool.inclination).abs() < 1e-12);
        assert!((hole.azimuth - tool.azimuth).abs() < 1e-12);
    }
}
