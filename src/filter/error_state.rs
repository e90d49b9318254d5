//! The error state by its named blocks ([`crate::filter::model`]'s order and definitions:
//! estimate − truth), and the one closed-loop correction that removes an estimated error from a
//! navigation state and the sensor-error estimates: the filter's feedback and the smoother's
//! correction both use it.

use super::model::{StateMat, StateVec, ACC, ATT, CHAIN, GM, GYR, POS, VEL};
use crate::nav::earth::{self, Position};
use crate::nav::NavState;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// An error state `x` read and written by its blocks, so that no index arithmetic leaves
/// [`crate::filter::model`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorState(pub StateVec);

impl Default for ErrorState {
    fn default() -> Self {
        Self::zeros()
    }
}

impl ErrorState {
    pub fn zeros() -> Self {
        ErrorState(StateVec::zeros())
    }

    /// `(δL, δλ, δh)`: radians, radians, metres.
    pub fn position(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(POS).into_owned()
    }
    /// `δv` ENU (m/s).
    pub fn velocity(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(VEL).into_owned()
    }
    /// The misalignment `φ` ENU (rad).
    pub fn attitude(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(ATT).into_owned()
    }
    /// The accelerometer bias `∇` (m/s², body).
    pub fn accel_bias(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(ACC).into_owned()
    }
    /// The gyro bias `ε` (rad/s, body).
    pub fn gyro_bias(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(GYR).into_owned()
    }
    /// The FOGs' bias instability `β` (rad/s, body).
    pub fn bias_instability(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(GM).into_owned()
    }
    /// The minimum-curvature chain's position error `δc` ENU (m).
    pub fn chain(&self) -> Vector3<f64> {
        self.0.fixed_rows::<3>(CHAIN).into_owned()
    }

    pub fn set_position(&mut self, v: &Vector3<f64>) {
        self.0.fixed_rows_mut::<3>(POS).copy_from(v);
    }
    pub fn set_velocity(&mut self, v: &Vector3<f64>) {
        self.0.fixed_rows_mut::<3>(VEL).copy_from(v);
    }
    pub fn set_attitude(&mut self, v: &Vector3<f64>) {
        self.0.fixed_rows_mut::<3>(ATT).copy_from(v);
    }

    /// Applies this error to a true navigation state: the state an INS with this error holds
    /// (the inverse of [`ErrorState::remove_from`] for the navigation blocks).
    pub fn apply_to(&self, truth: &NavState) -> NavState {
        let mut s = *truth;
        let p = self.position();
        s.position.latitude += p.x;
        s.position.longitude += p.y;
        s.position.height += p.z;
        s.velocity += self.velocity();
        s.attitude = UnitQuaternion::from_scaled_axis(-self.attitude()) * s.attitude;
        s
    }

    /// Removes this estimated error from a navigation state and adds it to the bias estimates.
    pub fn remove_from(&self, nav: &mut NavState, biases: &mut SensorEstimates) {
        let p = self.position();
        nav.position.latitude -= p.x;
        nav.position.longitude -= p.y;
        nav.position.height -= p.z;
        nav.velocity -= self.velocity();
        nav.attitude = UnitQuaternion::from_scaled_axis(self.attitude()) * nav.attitude;
        biases.accel += self.accel_bias();
        biases.gyro += self.gyro_bias();
        biases.gyro_gm += self.bias_instability();
    }
}

/// The sensor-error estimates the engine removes from the samples: accelerometer bias (m/s²),
/// gyro bias and the FOGs' bias instability `β` (rad/s), body axes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SensorEstimates {
    pub accel: Vector3<f64>,
    pub gyro: Vector3<f64>,
    pub gyro_gm: Vector3<f64>,
}

/// Removes an estimated error `x` from a navigation state and adds it to the bias estimates
/// ([`ErrorState::remove_from`] over loose estimates).
pub fn correct(
    nav: &mut NavState,
    accel_bias: &mut Vector3<f64>,
    gyro_bias: &mut Vector3<f64>,
    gyro_gm: &mut Vector3<f64>,
    x: &StateVec,
) {
    let mut b = SensorEstimates {
        accel: *accel_bias,
        gyro: *gyro_bias,
        gyro_gm: *gyro_gm,
    };
    ErrorState(*x).remove_from(nav, &mut b);
    *accel_bias = b.accel;
    *gyro_bias = b.gyro;
    *gyro_gm = b.gyro_gm;
}

/// The one conversion between geodetic errors `(δL, δλ, δh)` and local east/north/up metres at a
/// point: `δE = δλ (R_N + h) cos L`, `δN = δL (R_M + h)`, `δU = δh`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalMetres {
    /// Metres per radian of longitude, of latitude.
    pub east_per_rad: f64,
    pub north_per_rad: f64,
}

impl LocalMetres {
    pub fn at(position: &Position) -> Self {
        let loc = earth::Local::at(position.latitude, position.height);
        LocalMetres {
            east_per_rad: loc.rnh * loc.cos_lat,
            north_per_rad: loc.rmh,
        }
    }

    /// `(δL, δλ, δh)` → `(δE, δN, δU)`.
    pub fn to_enu(&self, geodetic: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            geodetic.y * self.east_per_rad,
            geodetic.x * self.north_per_rad,
            geodetic.z,
        )
    }

    /// `(δE, δN, δU)` → `(δL, δλ, δh)`.
    pub fn to_geodetic(&self, enu: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(enu.y / self.north_per_rad, enu.x / self.east_per_rad, enu.z)
    }

    /// The matrix `T` of [`LocalMetres::to_enu`] (ENU = T · geodetic).
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            0.0,
            self.east_per_rad,
            0.0,
            self.north_per_rad,
            0.0,
            0.0,
            0.0,
            0.0,
            1.0,
        )
    }
}

/// Scales `p`'s navigation block (position, velocity and attitude rows and columns together)
/// by `scale`, every other element as it was: adds `(scale − 1)·P_nav` there, which keeps a
/// covariance one for `scale ≥ 1` (the engine's recovery from a gate lockout, replayed by the
/// smoother).
pub fn scale_navigation_block(p: &mut StateMat, scale: f64) {
    for j in POS..ATT + 3 {
        for i in POS..ATT + 3 {
            p[(i, j)] *= scale;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::angles::SurveyAngles;

    fn nav() -> NavState {
        NavState {
            time: 0.0,
            position: Position::from_degrees(35.0, 116.0, -1000.0),
            velocity: Vector3::new(0.01, -0.02, 0.03),
            attitude: SurveyAngles::from_degrees(30.0, 120.0, 10.0).q_bn(),
        }
    }

    #[test]
    fn an_error_applied_and_removed_leaves_the_state() {
        let truth = nav();
        let mut e = ErrorState::zeros();
        e.set_position(&Vector3::new(1e-7, -2e-7, 0.3));
        e.set_velocity(&Vector3::new(1e-3, 2e-3, -1e-3));
        e.set_attitude(&Vector3::new(1e-4, -2e-4, 3e-4));
        let mut ins = e.apply_to(&truth);
        let mut b = SensorEstimates::default();
        e.remove_from(&mut ins, &mut b);
        assert!((ins.position.latitude - truth.position.latitude).abs() < 1e-15);
        assert!((ins.position.height - truth.position.height).abs() < 1e-12);
        assert!((ins.velocity - truth.velocity).norm() < 1e-15);
        assert!(ins.attitude.angle_to(&truth.attitude) < 1e-12);
    }

    #[test]
    fn local_metres_round_trip_and_match_the_matrix() {
        let m = LocalMetres::at(&nav().position);
        let g = Vector3::new(1e-6, -2e-6, 0.5);
        let enu = m.to_enu(&g);
        assert!((m.matrix() * g - enu).norm() < 1e-12);
        assert!((m.to_geodetic(&enu) - g).norm() < 1e-18);
        // A microradian of latitude is about 6.4 m.
        assert!((enu.y + 2.0 * 0.0).abs() > 0.0 && (m.north_per_rad * 1e-6 - 6.36).abs() < 0.05);
    }

    #[test]
    fn blocks_read_what_they_write() {
        let mut e = ErrorState::zeros();
        e.set_attitude(&Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(e.attitude(), Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(e.velocity(), Vector3::zeros());
        assert_eq!(e.0[ATT + 2], 3.0);
    }

    #[test]
    fn the_scaled_navigation_block_leaves_a_covariance() {
        // A correlated covariance over all the states: scaled, it stays symmetric positive
        // definite and only the navigation block moved.
        use crate::filter::model::N;
        let a = StateMat::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let p = a * a.transpose() + StateMat::identity() * 1e-3;
        let mut scaled = p;
        scale_navigation_block(&mut scaled, 40.0);
        assert!(scaled.cholesky().is_some());
        let nav = POS..ATT + 3;
        for i in 0..N {
            for j in 0..N {
                let inside = nav.contains(&i) && nav.contains(&j);
                let want = if inside { p[(i, j)] * 40.0 } else { p[(i, j)] };
                assert_eq!(scaled[(i, j)], want, "({i}, {j})");
                assert_eq!(scaled[(i, j)], scaled[(j, i)]);
            }
        }
    }
}
