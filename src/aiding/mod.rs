//! Drilling features as observations of the error state (paper §3.2, §3.3.2; docs/algorithms.md §5).
//!
//! Each model is a small type that, given the INS solution, returns `(z, H, R)` as an
//! [`Observation`]; it knows nothing of the filter or of the other models. `z` is the innovation
//! `predicted − measured`, so that `z ≈ H x` with the error definitions of [`crate::filter::model`].
//! Each type also exposes its nonlinear prediction so tests can check `H` by finite differences.

pub mod field;

use crate::filter::error_state::LocalMetres;
use crate::filter::model::{ATT, CHAIN, N, POS, VEL};
use crate::filter::Observation;
use crate::nav::angles::SurveyAngles;
use crate::nav::earth::Position;
use crate::nav::NavState;
use crate::wellpath::{self, Method, Station};
use nalgebra::{Matrix3, SMatrix, SVector, Vector2, Vector3};

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// Body-frame velocity `v^b = C_n^b v^n` of a navigation solution.
pub fn body_velocity(nav: &NavState) -> Vector3<f64> {
    nav.attitude.inverse_transform_vector(&nav.velocity)
}

/// Zero-velocity update (method M1): `v^n = 0 + w` while the tool stands still.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Zupt {
    /// Per-axis standard deviation of the zero-velocity "measurement" (m/s).
    pub sigma_m_s: f64,
}

impl Zupt {
    pub fn predict(&self, nav: &NavState) -> Vector3<f64> {
        nav.velocity
    }

    /// `z = v'^n`, `H_δv = I`.
    pub fn observe(&self, nav: &NavState) -> Observation<3> {
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, VEL)
            .copy_from(&Matrix3::identity());
        Observation {
            z: self.predict(nav),
            h,
            r: Matrix3::identity() * self.sigma_m_s.powi(2),
        }
    }
}

/// `∂v'^b/∂(δv, φ)`: `H_δv = C_n^b`, `H_φ = −C_n^b (v^n×)` (docs/algorithms.md §3), from
/// `v'^b = C_n^b (I + φ×)(v^n + δv)` with `C'_n^b = C_n^b (I + φ×)`.
fn body_velocity_jacobian(nav: &NavState) -> (Matrix3<f64>, Matrix3<f64>) {
    let c_nb = nav.attitude.to_rotation_matrix().into_inner().transpose();
    (c_nb, -c_nb * skew(&nav.velocity))
}

/// The tool's velocity along its own axis from the pipe tally (method M2): body velocity
/// `[0, v̄, 0]` with `v̄` the mean speed over the last stand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PipeSpeed {
    /// Mean speed along the hole over the last stand (m/s).
    pub speed_m_s: f64,
    /// Standard deviation across the axis (vibration) (m/s).
    pub lateral_sigma_m_s: f64,
    /// Standard deviation along the axis: the mean speed is not the speed (m/s).
    pub axial_sigma_m_s: f64,
}

impl PipeSpeed {
    pub fn predict(&self, nav: &NavState) -> Vector3<f64> {
        body_velocity(nav)
    }

    pub fn observe(&self, nav: &NavState) -> Observation<3> {
        let (h_v, h_phi) = body_velocity_jacobian(nav);
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, VEL).copy_from(&h_v);
        h.fixed_view_mut::<3, 3>(0, ATT).copy_from(&h_phi);
        let lat = self.lateral_sigma_m_s.powi(2);
        Observation {
            z: self.predict(nav) - Vector3::new(0.0, self.speed_m_s, 0.0),
            h,
            r: Matrix3::from_diagonal(&Vector3::new(lat, self.axial_sigma_m_s.powi(2), lat)),
        }
    }
}

/// Non-holonomic constraint while drilling (paper Eq. 7, 14–19): the tool moves only along its
/// axis, so the body `x` and `z` velocities are zero plus vibration noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NonHolonomic {
    pub sigma_m_s: f64,
}

impl NonHolonomic {
    pub fn predict(&self, nav: &NavState) -> Vector2<f64> {
        let vb = body_velocity(nav);
        Vector2::new(vb.x, vb.z)
    }

    pub fn observe(&self, nav: &NavState) -> Observation<2> {
        let (h_v, h_phi) = body_velocity_jacobian(nav);
        let mut h = SMatrix::<f64, 2, N>::zeros();
        for (row, axis) in [(0, 0), (1, 2)] {
            h.fixed_view_mut::<1, 3>(row, VEL)
                .copy_from(&h_v.fixed_view::<1, 3>(axis, 0));
            h.fixed_view_mut::<1, 3>(row, ATT)
                .copy_from(&h_phi.fixed_view::<1, 3>(axis, 0));
        }
        Observation {
            z: self.predict(nav),
            h,
            r: SMatrix::<f64, 2, 2>::identity() * self.sigma_m_s.powi(2),
        }
    }
}

/// A survey-station position from the pipe tally and minimum curvature (paper Eq. 8, 20–23):
/// `z = [L, λ, h]_INS − [L, λ, h]_MCM`, `H_δp = I`, with `R` given in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationPosition {
    pub station: Position,
    /// Horizontal and vertical standard deviation of the station (m).
    pub sigma_m: f64,
}

impl StationPosition {
    pub fn predict(&self, nav: &NavState) -> Vector3<f64> {
        Vector3::new(
            nav.position.latitude,
            nav.position.longitude,
            nav.position.height,
        )
    }

    pub fn observe(&self, nav: &NavState) -> Observation<3> {
        let m = LocalMetres::at(&self.station);
        let s2 = self.sigma_m.powi(2);
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, POS)
            .copy_from(&Matrix3::identity());
        let p = self.predict(nav);
        Observation {
            z: SVector::<f64, 3>::new(
                p.x - self.station.latitude,
                p.y - self.station.longitude,
                p.z - self.station.height,
            ),
            h,
            r: Matrix3::from_diagonal(&Vector3::new(
                s2 / (m.north_per_rad * m.north_per_rad),
                s2 / (m.east_per_rad * m.east_per_rad),
                s2,
            )),
        }
    }
}

/// M4's station update: only the along-hole component of the INS position against the
/// minimum-curvature station, `aᵀ (p − p_station) = aᵀ (δp − δc) + w`, with `a` the tool axis
/// (ENU) at the station and `δc` the chain's own error, a state ([`crate::filter::model`]). The
/// tally measures the hole's length; the station's other two components come from the INS's own
/// survey angles, so they carry no new information and their error is correlated from station to
/// station, which a full-position update would treat as fresh each time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationAlongHole {
    pub station: Position,
    /// Unit tool axis in ENU at the station.
    pub axis_enu: Vector3<f64>,
    /// Standard deviation of what the chain state does not hold: the minimum-curvature arc's
    /// misfit to the hole over the last stand (m).
    pub sigma_m: f64,
}

impl StationAlongHole {
    fn metres_per_unit(&self) -> Vector3<f64> {
        let m = LocalMetres::at(&self.station);
        // (latitude, longitude, height) → (north, east, up) metres, as weights on the axis.
        Vector3::new(
            self.axis_enu.y * m.north_per_rad,
            self.axis_enu.x * m.east_per_rad,
            self.axis_enu.z,
        )
    }

    pub fn predict(&self, nav: &NavState) -> SVector<f64, 1> {
        let w = self.metres_per_unit();
        SVector::<f64, 1>::new(
            w.x * (nav.position.latitude - self.station.latitude)
                + w.y * (nav.position.longitude - self.station.longitude)
                + w.z * (nav.position.height - self.station.height),
        )
    }

    pub fn observe(&self, nav: &NavState) -> Observation<1> {
        let w = self.metres_per_unit();
        let mut h = SMatrix::<f64, 1, N>::zeros();
        h[(0, POS)] = w.x;
        h[(0, POS + 1)] = w.y;
        h[(0, POS + 2)] = w.z;
        for k in 0..3 {
            h[(0, CHAIN + k)] = -self.axis_enu[k];
        }
        Observation {
            z: self.predict(nav),
            h,
            r: SMatrix::<f64, 1, 1>::new(self.sigma_m * self.sigma_m),
        }
    }
}

/// The next minimum-curvature station (paper Eq. 8 and 21, with `h_k = h_{k−1} − ΔTVD`, since
/// TVD grows downwards: docs/algorithms.md §5) from the previous station, both stations' survey
/// angles and the course length.
pub fn mcm_next_station(
    previous: &Position,
    previous_angles: &SurveyAngles,
    angles: &SurveyAngles,
    course_m: f64,
) -> Position {
    let d = wellpath::displacement(
        Method::Mcm,
        &Station::new(0.0, previous_angles.inclination, previous_angles.azimuth),
        &Station::new(course_m, angles.inclination, angles.azimuth),
    );
    // Radii at the mid-point of the course, so that the conversion is second-order accurate.
    let mid = Position {
        latitude: previous.latitude + 0.5 * d.north / LocalMetres::at(previous).north_per_rad,
        longitude: previous.longitude,
        height: previous.height - 0.5 * d.tvd,
    };
    let step = LocalMetres::at(&mid).to_geodetic(&Vector3::new(d.east, d.north, -d.tvd));
    Position {
        latitude: previous.latitude + step.x,
        longitude: previous.longitude + step.y,
        height: previous.height + step.z,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::model::StateVec;
    use crate::nav::earth;
    use nalgebra::UnitQuaternion;

    fn nav() -> NavState {
        NavState {
            time: 0.0,
            position: Position::from_degrees(35.0, 116.0, -1000.0),
            velocity: Vector3::new(0.004, -0.03, -0.012),
            attitude: SurveyAngles::from_degrees(27.0, 170.0, 40.0).q_bn(),
        }
    }

    /// Applies an error state to a navigation solution with the filter's definitions.
    fn perturb(nav: &NavState, x: &StateVec) -> NavState {
        NavState {
            position: Position {
                latitude: nav.position.latitude + x[POS],
                longitude: nav.position.longitude + x[POS + 1],
                height: nav.position.height + x[POS + 2],
            },
            velocity: nav.velocity + x.fixed_rows::<3>(VEL),
            attitude: UnitQuaternion::from_scaled_axis(-x.fixed_rows::<3>(ATT).into_owned())
                * nav.attitude,
            ..*nav
        }
    }

    /// Central finite differences of `predict` against `H`, per column, relative to the
    /// column's scale.
    fn check_jacobian<const M: usize>(
        h: &SMatrix<f64, M, N>,
        predict: impl Fn(&NavState) -> SVector<f64, M>,
    ) {
        let base = nav();
        let steps = [
            1e-8, 1e-8, 1e-3, 1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-6, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0,
        ];
        for (j, step) in steps.iter().enumerate() {
            let mut x = StateVec::zeros();
            x[j] = *step;
            let up = predict(&perturb(&base, &x));
            x[j] = -*step;
            let down = predict(&perturb(&base, &x));
            let fd = (up - down) / (2.0 * step);
            let col = h.column(j).into_owned();
            let scale = h.abs().max().max(1e-300);
            let err = (fd - col).abs().max();
            assert!(err <= 1e-6 * scale, "column {j}: fd {fd:?} vs H {col:?}");
        }
    }

    #[test]
    fn zupt_jacobian_matches_finite_differences() {
        let m = Zupt { sigma_m_s: 0.01 };
        check_jacobian(&m.observe(&nav()).h, |n| m.predict(n));
    }

    #[test]
    fn pipe_speed_jacobian_matches_finite_differences() {
        let m = PipeSpeed {
            speed_m_s: 0.03,
            lateral_sigma_m_s: 0.01,
            axial_sigma_m_s: 0.02,
        };
        check_jacobian(&m.observe(&nav()).h, |n| m.predict(n));
    }

    #[test]
    fn nonholonomic_jacobian_matches_finite_differences() {
        let m = NonHolonomic { sigma_m_s: 0.01 };
        check_jacobian(&m.observe(&nav()).h, |n| m.predict(n));
    }

    #[test]
    fn station_position_jacobian_matches_finite_differences() {
        let m = StationPosition {
            station: Position::from_degrees(35.0001, 116.0, -1005.0),
            sigma_m: 0.1,
        };
        check_jacobian(&m.observe(&nav()).h, |n| m.predict(n));
    }

    #[test]
    fn station_along_hole_jacobian_matches_finite_differences() {
        let axis = crate::nav::angles::hole_direction_enu(0.6, 2.9);
        let m = StationAlongHole {
            station: Position::from_degrees(35.0001, 116.0001, -1005.0),
            axis_enu: axis,
            sigma_m: 0.01,
        };
        check_jacobian(&m.observe(&nav()).h, |n| m.predict(n));
        // One metre along the axis is one metre of innovation; one metre across it is none.
        let mut moved = nav();
        let loc = earth::Local::at(moved.position.latitude, moved.position.height);
        let at = |n: &NavState| m.predict(n)[0];
        let before = at(&moved);
        moved.position.latitude += axis.y / loc.rmh;
        moved.position.longitude += axis.x / (loc.rnh * loc.cos_lat);
        moved.position.height += axis.z;
        assert!((at(&moved) - before - 1.0).abs() < 1e-6);
        // The chain's error enters with the opposite sign: a station 1 m further along the axis
        // (δc = +1 m along it) is 1 m less innovation, which H's chain columns say.
        let loc = earth::Local::at(m.station.latitude, m.station.height);
        let mut further = m;
        further.station.latitude += axis.y / loc.rmh;
        further.station.longitude += axis.x / (loc.rnh * loc.cos_lat);
        further.station.height += axis.z;
        let h = m.observe(&nav()).h;
        let by_h: f64 = (0..3).map(|k| h[(0, CHAIN + k)] * axis[k]).sum();
        let by_moving = further.predict(&nav())[0] - m.predict(&nav())[0];
        assert!((by_h + 1.0).abs() < 1e-12 && (by_moving - by_h).abs() < 1e-6);
    }

    #[test]
    fn mcm_station_follows_a_vertical_arc() {
        let start = Position::from_degrees(35.0, 116.0, -1000.0);
        let a0 = SurveyAngles::from_degrees(20.0, 180.0, 0.0);
        let a1 = SurveyAngles::from_degrees(22.0, 180.0, 0.0);
        let next = mcm_next_station(&start, &a0, &a1, 10.0);
        let off = next.enu_offset_from(&start);
        let k = 2f64.to_radians() / 10.0;
        let north = -(a0.inclination.cos() - a1.inclination.cos()) / k;
        let tvd = (a1.inclination.sin() - a0.inclination.sin()) / k;
        assert!(
            // enu_offset_from scales with the radii at the start (first order): ~1e-6 relative.
            (off.y - north).abs() < 1e-5 && (off.z + tvd).abs() < 1e-9 && off.x.abs() < 1e-9,
            "{off:?} vs north {north} tvd {tvd}"
        );
    }
}
