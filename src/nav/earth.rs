//! WGS-84 Earth model: radii of curvature, Earth rate, normal gravity (docs/algorithms.md §1.4).
//!
//! Source: NIMA TR8350.2, *Department of Defense World Geodetic System 1984*, 3rd ed. (2000):
//! defining parameters (Table 3.1), Somigliana normal gravity (Eq. 4-1) and the second-order
//! height expansion (Eq. 4-3). The height term is a series in `h/a`, so it holds below the
//! ellipsoid as well as above it (the standard well sits at h = −1000 m); it ignores the mass
//! above the point, which is documented as the model's approximation, not the true gravity
//! inside the Earth.

use nalgebra::Vector3;

/// Semi-major axis (m).
pub const A: f64 = 6_378_137.0;
/// Flattening.
pub const F: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared, `f(2 − f)`.
pub const E2: f64 = F * (2.0 - F);
/// Earth rotation rate (rad/s).
pub const OMEGA: f64 = 7.292_115e-5;
/// Normal gravity at the equator (m/s²), TR8350.2 Table 3.4.
const GAMMA_E: f64 = 9.780_325_335_9;
/// Somigliana constant `k = (b γ_p)/(a γ_e) − 1`, TR8350.2 Eq. 4-1.
const SOMIGLIANA_K: f64 = 0.001_931_852_652_41;
/// `m = ω² a² b / GM`, TR8350.2 Table 3.4.
const M_RATIO: f64 = 0.003_449_786_506_84;

/// Meridian radius of curvature `R_M` (m).
pub fn meridian_radius(latitude: f64) -> f64 {
    let s2 = latitude.sin().powi(2);
    A * (1.0 - E2) / (1.0 - E2 * s2).powf(1.5)
}

/// Prime-vertical radius of curvature `R_N` (m).
pub fn prime_vertical_radius(latitude: f64) -> f64 {
    let s2 = latitude.sin().powi(2);
    A / (1.0 - E2 * s2).sqrt()
}

/// Normal gravity magnitude (m/s²) at geodetic latitude (rad) and height (m).
pub fn gravity(latitude: f64, height: f64) -> f64 {
    let s2 = latitude.sin().powi(2);
    let g0 = GAMMA_E * (1.0 + SOMIGLIANA_K * s2) / (1.0 - E2 * s2).sqrt();
    let r = height / A;
    g0 * (1.0 - 2.0 * (1.0 + F + M_RATIO - 2.0 * F * s2) * r + 3.0 * r * r)
}

/// `∂g/∂h` of [`gravity`] (s⁻²): about −3.09e-6, the vertical channel's unstable feedback.
pub fn gravity_height_gradient(latitude: f64, height: f64) -> f64 {
    gravity_gradient_at(latitude.sin().powi(2), height)
}

/// [`gravity_height_gradient`] from `sin² L`.
fn gravity_gradient_at(s2: f64, height: f64) -> f64 {
    let g0 = GAMMA_E * (1.0 + SOMIGLIANA_K * s2) / (1.0 - E2 * s2).sqrt();
    g0 * (-2.0 * (1.0 + F + M_RATIO - 2.0 * F * s2) / A + 6.0 * height / (A * A))
}

/// Gravity vector in ENU, `g^n = [0, 0, −g]`.
pub fn gravity_enu(latitude: f64, height: f64) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, -gravity(latitude, height))
}

/// Earth rate in ENU, `ω_ie^n = [0, Ω cos L, Ω sin L]`.
pub fn earth_rate_enu(latitude: f64) -> Vector3<f64> {
    let (s, c) = latitude.sin_cos();
    Vector3::new(0.0, OMEGA * c, OMEGA * s)
}

/// Transport rate `ω_en^n = [−v_N/(R_M+h), v_E/(R_N+h), v_E tan L/(R_N+h)]` (paper Eq. 4).
pub fn transport_rate_enu(latitude: f64, height: f64, vel_enu: &Vector3<f64>) -> Vector3<f64> {
    let rmh = meridian_radius(latitude) + height;
    let rnh = prime_vertical_radius(latitude) + height;
    Vector3::new(
        -vel_enu.y / rmh,
        vel_enu.x / rnh,
        vel_enu.x * latitude.tan() / rnh,
    )
}

/// The Earth quantities at one point, computed once for a mechanization step (the radii and
/// gravity share `sin L`; `powf` avoided).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Local {
    pub sin_lat: f64,
    pub cos_lat: f64,
    /// `R_M + h`, `R_N + h` (m).
    pub rmh: f64,
    pub rnh: f64,
    /// Normal gravity magnitude (m/s²).
    pub g: f64,
}

impl Local {
    pub fn at(latitude: f64, height: f64) -> Self {
        let (sin_lat, cos_lat) = latitude.sin_cos();
        Self::with_trig(sin_lat, cos_lat, height)
    }

    /// [`Local::at`] from the latitude's sine and cosine.
    pub fn with_trig(sin_lat: f64, cos_lat: f64, height: f64) -> Self {
        let s2 = sin_lat * sin_lat;
        let w2 = 1.0 - E2 * s2;
        let w = w2.sqrt();
        let r = height / A;
        Local {
            sin_lat,
            cos_lat,
            rmh: A * (1.0 - E2) / (w2 * w) + height,
            rnh: A / w + height,
            g: GAMMA_E * (1.0 + SOMIGLIANA_K * s2) / w
                * (1.0 - 2.0 * (1.0 + F + M_RATIO - 2.0 * F * s2) * r + 3.0 * r * r),
        }
    }

    /// `∂g/∂h` at this point's latitude and the given height ([`gravity_height_gradient`]).
    pub fn gravity_height_gradient(&self, height: f64) -> f64 {
        gravity_gradient_at(self.sin_lat * self.sin_lat, height)
    }

    pub fn earth_rate(&self) -> Vector3<f64> {
        Vector3::new(0.0, OMEGA * self.cos_lat, OMEGA * self.sin_lat)
    }

    pub fn transport_rate(&self, vel_enu: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            -vel_enu.y / self.rmh,
            vel_enu.x / self.rnh,
            vel_enu.x * self.sin_lat / (self.cos_lat * self.rnh),
        )
    }

    /// `(L̇, λ̇, ḣ)` for an ENU velocity.
    pub fn position_rate(&self, vel_enu: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            vel_enu.y / self.rmh,
            vel_enu.x / (self.rnh * self.cos_lat),
            vel_enu.z,
        )
    }
}

/// Geodetic position: latitude and longitude in radians, height above the ellipsoid in metres.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Position {
    pub latitude: f64,
    pub longitude: f64,
    pub height: f64,
}

impl Position {
    pub fn from_degrees(latitude_deg: f64, longitude_deg: f64, height_m: f64) -> Self {
        Position {
            latitude: latitude_deg.to_radians(),
            longitude: longitude_deg.to_radians(),
            height: height_m,
        }
    }

    /// Rate of change of (L, λ, h) for an ENU velocity (paper Eq. 4).
    pub fn rate(&self, vel_enu: &Vector3<f64>) -> Vector3<f64> {
        let rmh = meridian_radius(self.latitude) + self.height;
        let rnh = prime_vertical_radius(self.latitude) + self.height;
        Vector3::new(
            vel_enu.y / rmh,
            vel_enu.x / (rnh * self.latitude.cos()),
            vel_enu.z,
        )
    }

    /// The local east/north/up offset (m) of `self` from `reference`, to first order in the
    /// difference (the scale used for position errors and station offsets).
    pub fn enu_offset_from(&self, reference: &Position) -> Vector3<f64> {
        let (sin_lat, cos_lat) = reference.latitude.sin_cos();
        self.enu_offset_with_trig(reference, sin_lat, cos_lat)
    }

    /// [`Position::enu_offset_from`] with the reference latitude's sine and cosine given.
    #[inline]
    pub fn enu_offset_with_trig(
        &self,
        reference: &Position,
        sin_lat: f64,
        cos_lat: f64,
    ) -> Vector3<f64> {
        let loc = Local::with_trig(sin_lat, cos_lat, reference.height);
        Vector3::new(
            (self.longitude - reference.longitude) * loc.rnh * loc.cos_lat,
            (self.latitude - reference.latitude) * loc.rmh,
            self.height - reference.height,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_gravity_matches_published_values() {
        // TR8350.2: γ_e = 9.7803253359 at the equator, γ_p = 9.8321849378 at the pole.
        assert!((gravity(0.0, 0.0) - 9.780_325_335_9).abs() < 1e-10);
        assert!((gravity(std::f64::consts::FRAC_PI_2, 0.0) - 9.832_184_937_8).abs() < 1e-9);
        // Free-air gradient about −3.086e-6 s⁻² at mid latitudes; gravity grows below the ellipsoid.
        let l = 35f64.to_radians();
        let grad = (gravity(l, 1.0) - gravity(l, -1.0)) / 2.0;
        assert!((grad + 3.086e-6).abs() < 0.01e-6, "{grad}");
        assert!(gravity(l, -1000.0) > gravity(l, 0.0));
    }

    #[test]
    fn local_quantities_equal_the_separate_functions() {
        let (l, h) = (0.61, -1000.0);
        let loc = Local::at(l, h);
        assert!((loc.rmh - meridian_radius(l) - h).abs() < 1e-8);
        assert!((loc.rnh - prime_vertical_radius(l) - h).abs() < 1e-8);
        assert!((loc.g - gravity(l, h)).abs() < 1e-14);
        assert!((loc.gravity_height_gradient(h) - gravity_height_gradient(l, h)).abs() < 1e-20);
        let v = Vector3::new(0.3, -0.2, 0.1);
        assert!((loc.transport_rate(&v) - transport_rate_enu(l, h, &v)).norm() < 1e-20);
        let p = Position {
            latitude: l,
            longitude: 0.0,
            height: h,
        };
        assert!((loc.position_rate(&v) - p.rate(&v)).norm() < 1e-20);
    }

    #[test]
    fn radii_are_wgs84() {
        assert!((prime_vertical_radius(0.0) - A).abs() < 1e-9);
        assert!((meridian_radius(0.0) - A * (1.0 - E2)).abs() < 1e-9);
        let pole = std::f64::consts::FRAC_PI_2;
        assert!((meridian_radius(pole) - prime_vertical_radius(pole)).abs() < 1e-6);
    }
}
