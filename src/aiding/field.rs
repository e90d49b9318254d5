//! The drilling features' observations with the field states ([`crate::filter::augmented`]): the
//! tool-to-hole misalignment `μ = (μ_x, μ_z)`, the BHA's sag `g` and the depth scale `s` (the
//! g-sensitivity states enter no observation: their columns of `H_a` are zero). Each returns the
//! 21-state [`Observation`] and its `H_a` rows; `predict` is the nonlinear model the tests
//! differentiate.
//!
//! The hole's direction in the tool's body axes is `h = (m_x, 1, m_z)/‖·‖` (body `y` is the tool
//! axis) with the offset `m = (μ_x + g u_x, μ_z + g u_z)`, `u = C_n^b e_U` the upward vertical in
//! body axes: the misalignment is fixed in the body, the sag in the hole's vertical plane (the
//! tool axis droops `g sin I` below the hole, so the hole lies `g sin I` toward the high side,
//! whose body direction is `(−sin T, 0, cos T)`, and `(u_x, u_z) = sin I (−sin T, cos T)`;
//! docs/algorithms.md §10.3). The tool moves along the hole, so its body velocity is `‖v‖ h`,
//! and the listing's hole direction is `C_b^n ĥ`, the tool attitude corrected by the estimate.

use super::body_velocity;
use crate::filter::augmented::{FieldVec, A, DISP, DISP_PREV, MIS_X, MIS_Z, SAG, SCALE};
use crate::filter::model::{ATT, N, VEL};
use crate::filter::Observation;
use crate::nav::angles::SurveyAngles;
use crate::nav::NavState;
use nalgebra::{Matrix3, SMatrix, Vector2, Vector3};

/// The field states' estimate `[μ̂_x, μ̂_z, ŝ, Ĝ, ĝ]` ([`crate::filter::augmented`]'s layout).
pub type FieldEstimate = FieldVec;

/// `row_velocity`: the velocity the attitude rows `−C_n^b [v×]` take, the INS's own where `None`.
fn body_velocity_rows(
    nav: &NavState,
    row_velocity: Option<Vector3<f64>>,
) -> (Matrix3<f64>, Matrix3<f64>) {
    let c_nb = nav.attitude.to_rotation_matrix().into_inner().transpose();
    let v = row_velocity.unwrap_or(nav.velocity);
    (c_nb, -c_nb * v.cross_matrix())
}

/// The tool's axial speed that the offset's columns (`∂/∂μ`, `∂/∂g`: `−v_y`, `−v_y u`) take:
/// `row_velocity`'s along the tool axis when given, else the INS's, `measured`.
///
/// Why: the INS's epoch-mean axial velocity carries the filter's own corrections, and under
/// vibration those follow the innovations (about 6e-5 m/s an epoch at the preset's 5 mm/s): a
/// regressor that moves with the noise it weighs (errors in the variables). Under the
/// across-hole model, whose noise is correlated from epoch to epoch, the sag's gain and the
/// noise then correlate and the estimate leans toward a droop, by the vibration's square
/// (docs/field.md, "The sag's lean: a regressor that moves with the noise"). The low-passed
/// speed holds the rig's motion, not the corrections; the residual keeps the INS's own.
fn offset_speed(nav: &NavState, row_velocity: Option<Vector3<f64>>, measured: f64) -> f64 {
    row_velocity.map_or(measured, |r| nav.attitude.inverse_transform_vector(&r).y)
}

/// Where the sag points in body axes: the upward vertical `turn · C_n^b e_U` and its
/// derivative by the attitude error, `−turn · C_n^b [e_U×]` (`φ` as in the 21-state model, the
/// estimate's `C_n^b` being the truth's times `I + [φ×]`). `turn` takes the last attitude's body
/// axes to the epoch's mean ones (`C̄_n^b (C_n^b)ᵀ`, the identity at an instant): under string
/// rotation the toolface turns by tens of degrees in a filter epoch, and the epoch's mean body
/// velocity carries the sag's mean direction over it, not its last.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SagDirection {
    pub up: Vector3<f64>,
    pub d_up: Matrix3<f64>,
}

impl SagDirection {
    pub fn at(nav: &NavState, turn: &Matrix3<f64>) -> Self {
        let c_nb = nav.attitude.to_rotation_matrix().into_inner().transpose();
        let up = turn * c_nb * Vector3::z();
        SagDirection {
            up,
            d_up: -turn * c_nb * Vector3::z().cross_matrix(),
        }
    }

    /// The hole's offset `(m_x, m_z)` from the tool axis in body axes.
    pub fn offset(&self, a: &FieldEstimate) -> Vector2<f64> {
        Vector2::new(a[MIS_X] + a[SAG] * self.up.x, a[MIS_Z] + a[SAG] * self.up.z)
    }
}

/// The hole's direction in body axes for the misalignment and sag `a` at the attitude `nav`.
pub fn hole_in_body(nav: &NavState, a: &FieldEstimate) -> Vector3<f64> {
    let m = SagDirection::at(nav, &Matrix3::identity()).offset(a);
    Vector3::new(m.x, 1.0, m.y).normalize()
}

/// The hole's survey angles: the tool attitude's direction corrected by the misalignment and the
/// sag; the toolface stays the tool's.
pub fn hole_angles(nav: &NavState, a: &FieldEstimate, azimuth_hint: f64) -> SurveyAngles {
    let tool = SurveyAngles::from_q_bn(&nav.attitude, azimuth_hint);
    let u = nav.attitude * hole_in_body(nav, a);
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

/// The epoch-mean velocity (body axes) that the displacement noise makes, `r ⊙ (d̂ − d̂_prev)`,
/// `rate` being `1/Δt` of the epoch on the axes whose aid models its noise so, 0 on the others.
fn displacement_velocity(a: &FieldEstimate, rate: &Vector3<f64>) -> Vector3<f64> {
    let d = a.fixed_rows::<3>(DISP) - a.fixed_rows::<3>(DISP_PREV);
    rate.component_mul(&d)
}

/// `H_a`'s displacement columns of the body axis `axis` in row `row`.
fn displacement_rows<const M: usize>(
    h_a: &mut SMatrix<f64, M, A>,
    row: usize,
    axis: usize,
    rate: &Vector3<f64>,
) {
    h_a[(row, DISP + axis)] = -rate[axis];
    h_a[(row, DISP_PREV + axis)] = rate[axis];
}

/// The NHC with the misalignment and the sag: `[v_x − m̂_x v_y, v_z − m̂_z v_y] = 0 + w` in body
/// axes (`m̂` the hole's offset, [`SagDirection::offset`]), `w` the white noise and, with
/// `displacement_rate`, the epoch's displacement difference over `Δt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MisalignedNhc {
    pub sigma_m_s: f64,
    /// The epoch's mean body axes from its last ([`SagDirection::at`]).
    pub turn: Matrix3<f64>,
    /// `1/Δt` on the body axes (`x`, `y`, `z`) whose noise is the displacement's difference
    /// ([`crate::filter::augmented::DISP`]), 0 on the others.
    pub displacement_rate: Vector3<f64>,
    /// The navigation-frame velocity of the attitude rows, `−C_n^b [v×]`, and the tool's axial
    /// speed of the offset's columns (`None`: the INS's, the exact linearization of `predict`):
    /// the velocity that `Φ`'s specific force integrates to, as the velocity error carries
    /// `−[v×] φ` only for that velocity (the engine's
    /// [`crate::engine::field::FieldFilter::row_velocity`]); [`offset_speed`].
    pub row_velocity: Option<Vector3<f64>>,
}

impl MisalignedNhc {
    pub fn predict(&self, nav: &NavState, a: &FieldEstimate) -> Vector2<f64> {
        let v = body_velocity(nav);
        let m = SagDirection::at(nav, &self.turn).offset(a);
        let d = displacement_velocity(a, &self.displacement_rate);
        Vector2::new(v.x - m.x * v.y - d.x, v.z - m.y * v.y - d.z)
    }

    pub fn observe(
        &self,
        nav: &NavState,
        a: &FieldEstimate,
    ) -> (Observation<2>, SMatrix<f64, 2, A>) {
        let (h_v, h_phi) = body_velocity_rows(nav, self.row_velocity);
        let tool_speed = offset_speed(nav, self.row_velocity, body_velocity(nav).y);
        let sag = SagDirection::at(nav, &self.turn);
        let m = sag.offset(a);
        let mut h = SMatrix::<f64, 2, N>::zeros();
        let mut h_a = SMatrix::<f64, 2, A>::zeros();
        for (row, axis, mis) in [(0, 0, MIS_X), (1, 2, MIS_Z)] {
            let rv = h_v.row(axis) - m[row] * h_v.row(1);
            let rp =
                h_phi.row(axis) - m[row] * h_phi.row(1) - a[SAG] * tool_speed * sag.d_up.row(axis);
            h.fixed_view_mut::<1, 3>(row, VEL).copy_from(&rv);
            h.fixed_view_mut::<1, 3>(row, ATT).copy_from(&rp);
            h_a[(row, mis)] = -tool_speed;
            h_a[(row, SAG)] = -tool_speed * sag.up[axis];
            displacement_rows(&mut h_a, row, axis, &self.displacement_rate);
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

/// M4's axial speed with the field states: the tool's axial body velocity is the tally's speed
/// `v̄ (1+ŝ)⁻¹` (scaled by the depth scale error), and its lateral body velocity the hole's
/// offset `m̂` times its own axial velocity, `[v_x − m̂_x v_y, v_y − v̄ (1+ŝ)⁻¹, v_z − m̂_z v_y]`
/// (the NHC's rows across the hole). The tally's speed is a stand's mean: the tool's speed
/// departs from it on every ramp, by up to `v̄`, so it measures the axial velocity only; taken
/// across the hole as `v̄ m̂` it read the ramps as an offset nearer 0 than the hole's. The noise
/// white and, with `displacement_rate`, the epoch's displacement difference over `Δt`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MisalignedAxialSpeed {
    pub speed_m_s: f64,
    pub lateral_sigma_m_s: f64,
    pub axial_sigma_m_s: f64,
    /// The epoch's mean body axes from its last ([`SagDirection::at`]).
    pub turn: Matrix3<f64>,
    /// As [`MisalignedNhc::displacement_rate`].
    pub displacement_rate: Vector3<f64>,
    /// As [`MisalignedNhc::row_velocity`].
    pub row_velocity: Option<Vector3<f64>>,
}

impl MisalignedAxialSpeed {
    pub fn predict(&self, nav: &NavState, a: &FieldEstimate) -> Vector3<f64> {
        let speed = self.speed_m_s / (1.0 + a[SCALE]);
        let v = body_velocity(nav);
        let m = SagDirection::at(nav, &self.turn).offset(a);
        Vector3::new(v.x - m.x * v.y, v.y - speed, v.z - m.y * v.y)
            - displacement_velocity(a, &self.displacement_rate)
    }

    pub fn observe(
        &self,
        nav: &NavState,
        a: &FieldEstimate,
    ) -> (Observation<3>, SMatrix<f64, 3, A>) {
        let (h_v, h_phi) = body_velocity_rows(nav, self.row_velocity);
        let tool_speed = offset_speed(nav, self.row_velocity, body_velocity(nav).y);
        let sag = SagDirection::at(nav, &self.turn);
        let m = sag.offset(a);
        let d_speed = self.speed_m_s / (1.0 + a[SCALE]).powi(2);
        let mut h = SMatrix::<f64, 3, N>::zeros();
        let mut h_a = SMatrix::<f64, 3, A>::zeros();
        h.fixed_view_mut::<1, 3>(1, VEL).copy_from(&h_v.row(1));
        h.fixed_view_mut::<1, 3>(1, ATT).copy_from(&h_phi.row(1));
        h_a[(1, SCALE)] = d_speed;
        for (k, axis, mis) in [(0, 0, MIS_X), (1, 2, MIS_Z)] {
            let rv = h_v.row(axis) - m[k] * h_v.row(1);
            let rp =
                h_phi.row(axis) - m[k] * h_phi.row(1) - a[SAG] * tool_speed * sag.d_up.row(axis);
            h.fixed_view_mut::<1, 3>(axis, VEL).copy_from(&rv);
            h.fixed_view_mut::<1, 3>(axis, ATT).copy_from(&rp);
            h_a[(axis, mis)] = -tool_speed;
            h_a[(axis, SAG)] = -tool_speed * sag.up[axis];
        }
        for axis in 0..3 {
            displacement_rows(&mut h_a, axis, axis, &self.displacement_rate);
        }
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
/// the offset `m` by `C_b^n ∂h/∂m`, `m` with `μ` by the identity and with `g` by `(u_x, u_z)`
/// of its station.
pub fn stand_sensitivity(
    from: &NavState,
    to: &NavState,
    course: f64,
    a: &FieldEstimate,
    displacement: &Vector3<f64>,
) -> SMatrix<f64, 3, A> {
    let c = course / (1.0 + a[SCALE]);
    // Per station: `C_b^n ∂ĥ/∂h` (∂(h/‖h‖)/∂h = (I − ĥĥᵀ)/‖h‖) and the sag's direction.
    let dir = |nav: &NavState| {
        let sag = SagDirection::at(nav, &Matrix3::identity());
        let m = sag.offset(a);
        let h = Vector3::new(m.x, 1.0, m.y);
        let n = h.norm();
        let dh = (Matrix3::identity() - (h / n) * (h / n).transpose()) / n;
        let d = nav.attitude.to_rotation_matrix().into_inner() * dh;
        let d_sag = d.column(0) * sag.up.x + d.column(2) * sag.up.z;
        (d, d_sag)
    };
    let ((d0, s0), (d1, s1)) = (dir(from), dir(to));
    let m = 0.5 * c * (d0 + d1);
    let mut g = SMatrix::<f64, 3, A>::zeros();
    g.set_column(MIS_X, &m.column(0));
    g.set_column(MIS_Z, &m.column(2));
    g.set_column(SAG, &(0.5 * c * (s0 + s1)));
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
        a[SAG] = 3e-3;
        a.fixed_rows_mut::<3>(DISP)
            .copy_from(&Vector3::new(1e-4, -3e-3, 2e-4));
        a.fixed_rows_mut::<3>(DISP_PREV)
            .copy_from(&Vector3::new(-2e-4, 1e-3, 5e-5));
        a
    }

    /// The epochs' `1/Δt` on the lateral axes (the NHC's) and on all three (the rig's rate).
    const LATERAL: Vector3<f64> = Vector3::new(10.0, 0.0, 10.0);
    const ALL: Vector3<f64> = Vector3::new(10.0, 10.0, 10.0);

    /// The epoch-mean turns the tests use: none, and a string turning 40° about the tool axis
    /// over the epoch (mean body axes 20° behind the last).
    fn turns() -> [Matrix3<f64>; 2] {
        let turn = nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), 20f64.to_radians());
        [Matrix3::identity(), turn.into_inner()]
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
        for turn in turns() {
            for displacement_rate in [Vector3::zeros(), LATERAL] {
                let m = MisalignedNhc {
                    sigma_m_s: 0.01,
                    turn,
                    displacement_rate,
                    row_velocity: None,
                };
                let (obs, h_a) = m.observe(&nav(), &estimate());
                assert!(h_a.column(SAG).abs().max() > 0.0);
                let on = displacement_rate != Vector3::zeros();
                assert_eq!(h_a.column(DISP).abs().max() > 0.0, on);
                assert_eq!(h_a.column(DISP_PREV + 2).abs().max() > 0.0, on);
                check(&obs.h, &h_a, |n, a| m.predict(n, a));
            }
        }
        // A tool moving exactly along the misaligned, sagging hole satisfies it.
        let m = MisalignedNhc {
            sigma_m_s: 0.01,
            turn: Matrix3::identity(),
            displacement_rate: Vector3::zeros(),
            row_velocity: None,
        };
        let mut moving = nav();
        let a = estimate();
        moving.velocity = moving.attitude * (0.03 * hole_in_body(&moving, &a));
        assert!(m.predict(&moving, &a).norm() < 1e-15);
    }

    #[test]
    fn the_offsets_columns_take_the_rows_axial_speed_and_the_residual_the_ins_own() {
        let nav = nav();
        let measured = body_velocity(&nav).y;
        let axis = nav.attitude * Vector3::y();
        let slow = 0.6 * measured;
        let a = estimate();
        let nhc = |row_velocity| MisalignedNhc {
            sigma_m_s: 0.01,
            turn: Matrix3::identity(),
            displacement_rate: Vector3::zeros(),
            row_velocity,
        };
        let speed = |row_velocity| MisalignedAxialSpeed {
            speed_m_s: 0.033,
            lateral_sigma_m_s: 0.01,
            axial_sigma_m_s: 0.02,
            turn: Matrix3::identity(),
            displacement_rate: Vector3::zeros(),
            row_velocity,
        };
        let up = SagDirection::at(&nav, &Matrix3::identity()).up;
        for (row_velocity, expected) in [(None, measured), (Some(axis * slow), slow)] {
            let (obs, h_a) = nhc(row_velocity).observe(&nav, &a);
            assert!((h_a[(0, MIS_X)] + expected).abs() < 1e-15);
            assert!((h_a[(1, MIS_Z)] + expected).abs() < 1e-15);
            assert!((h_a[(1, SAG)] + expected * up.z).abs() < 1e-15);
            assert_eq!(obs.z, nhc(None).predict(&nav, &a));
            let (obs, h_a) = speed(row_velocity).observe(&nav, &a);
            assert!((h_a[(0, MIS_X)] + expected).abs() < 1e-15);
            assert!((h_a[(2, SAG)] + expected * up.z).abs() < 1e-15);
            assert_eq!(obs.z, speed(None).predict(&nav, &a));
        }
        // Against the tool's own axis the rows' velocity is signed: backwards, a negative speed.
        let (_, h_a) = nhc(Some(-axis * slow)).observe(&nav, &a);
        assert!((h_a[(0, MIS_X)] - slow).abs() < 1e-15);
    }

    #[test]
    fn misaligned_axial_speed_jacobian_matches_finite_differences() {
        for turn in turns() {
            for displacement_rate in [Vector3::zeros(), LATERAL, ALL] {
                let m = MisalignedAxialSpeed {
                    speed_m_s: 0.033,
                    lateral_sigma_m_s: 0.01,
                    axial_sigma_m_s: 0.02,
                    turn,
                    displacement_rate,
                    row_velocity: None,
                };
                let (obs, h_a) = m.observe(&nav(), &estimate());
                assert!(h_a.column(SAG).abs().max() > 0.0);
                assert_eq!(h_a[(1, DISP + 1)], -displacement_rate.y);
                assert_eq!(h_a[(1, DISP_PREV + 1)], displacement_rate.y);
                check(&obs.h, &h_a, |n, a| m.predict(n, a));
            }
        }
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

    /// The truth's sag ([`crate::scenario`]'s hole frame): the tool reads the inclination
    /// `I_h − sag · sin I_h` at the hole's azimuth and the toolface. The sag state at the drawn
    /// value gives back the hole's direction, at every toolface, to second order in the sag; the
    /// opposite sign misses it by twice the droop.
    #[test]
    fn the_sag_state_gives_back_the_hole_above_the_drooping_tool() {
        let (inc, azi, sag) = (40f64.to_radians(), 170f64.to_radians(), 3.5e-3);
        let droop = sag * inc.sin();
        for toolface_deg in [-150.0, -90.0, -20.0, 0.0, 45.0, 90.0, 135.0, 180.0] {
            let tool = SurveyAngles::new(inc - droop, azi, f64::to_radians(toolface_deg));
            let nav = NavState {
                attitude: tool.q_bn(),
                ..nav()
            };
            let mut a = FieldEstimate::zeros();
            a[SAG] = sag;
            let hole = hole_angles(&nav, &a, azi);
            assert!(
                (hole.inclination - inc).abs() < 1e-5,
                "T {toolface_deg}: {hole:?}"
            );
            assert!(
                (hole.azimuth - azi).abs() * inc.sin() < 1e-5,
                "T {toolface_deg}: {hole:?}"
            );
            let u = crate::nav::angles::hole_direction_enu(inc, azi);
            let h = nav.attitude.inverse_transform_vector(&u);
            assert!(
                (hole_in_body(&nav, &a) - h).norm() < 1e-5,
                "T {toolface_deg}"
            );
            a[SAG] = -sag;
            let wrong = hole_angles(&nav, &a, azi);
            assert!((wrong.inclination - (inc - 2.0 * droop)).abs() < 1e-5);
        }
    }
}
