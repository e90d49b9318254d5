//! The units the tool's data sheets and logs speak, and their SI forms: one owner for each
//! conversion, so that every module turns °/h, µg, ppm and m/min into SI the same way (and to
//! the same last bit).

use crate::sensor::params::STANDARD_GRAVITY_M_S2;

/// One degree per hour in rad/s (`π/180/3600`).
pub const RAD_S_PER_DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;
/// One arc second in radians (the same number as [`RAD_S_PER_DEG_H`]: 1″ = 1°/3600).
pub const RAD_PER_ARCSEC: f64 = RAD_S_PER_DEG_H;
/// One micro-g in m/s² (of the standard gravity, the unit of accelerometer data sheets).
pub const M_S2_PER_UG: f64 = 1e-6 * STANDARD_GRAVITY_M_S2;

/// °/h → rad/s.
pub fn deg_h_to_rad_s(deg_h: f64) -> f64 {
    deg_h * RAD_S_PER_DEG_H
}

/// rad/s → °/h.
pub fn rad_s_to_deg_h(rad_s: f64) -> f64 {
    rad_s / RAD_S_PER_DEG_H
}

/// A density per √h → per √s (1 √h = 60 √s): m/s²/√h → m/s²/√s, m/s/√h → m/s/√s.
pub fn per_sqrt_h_to_per_sqrt_s(x: f64) -> f64 {
    x / 60.0
}

/// An angle random walk °/√h → rad/√s.
pub fn deg_sqrt_h_to_rad_sqrt_s(deg_per_sqrt_h: f64) -> f64 {
    per_sqrt_h_to_per_sqrt_s(deg_per_sqrt_h.to_radians())
}

/// A rate random walk °/h/√h → rad/s/√s.
pub fn deg_h_sqrt_h_to_rad_s_sqrt_s(deg_h_per_sqrt_h: f64) -> f64 {
    per_sqrt_h_to_per_sqrt_s(deg_h_to_rad_s(deg_h_per_sqrt_h))
}

/// Arc seconds → rad.
pub fn arcsec_to_rad(arcsec: f64) -> f64 {
    arcsec * RAD_PER_ARCSEC
}

/// µg → m/s².
pub fn ug_to_m_s2(ug: f64) -> f64 {
    ug * M_S2_PER_UG
}

/// m/s² → µg.
pub fn m_s2_to_ug(m_s2: f64) -> f64 {
    m_s2 / M_S2_PER_UG
}

/// Parts per million → the dimensionless ratio.
pub fn ppm_to_ratio(ppm: f64) -> f64 {
    1e-6 * ppm
}

/// The dimensionless ratio → parts per million.
pub fn ratio_to_ppm(ratio: f64) -> f64 {
    ratio * 1e6
}

/// A scale factor `1 + s` from its error `s` in ppm (a reading is `(1 + s)·x`).
pub fn scale_factor(ppm: f64) -> f64 {
    1.0 + ppm_to_ratio(ppm)
}

/// Rate of penetration in m/min (the rig's unit and the trajectory's parameter) → m/s.
pub fn m_per_min_to_m_s(m_per_min: f64) -> f64 {
    m_per_min / 60.0
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each conversion against an independent spelling of it, and each pair inverts.
    #[test]
    fn conversions_agree_with_their_definitions_and_invert() {
        for x in [0.2, 1e-4, 1.0, 0.01, 0.05, -3.7, 1234.5] {
            let via_degrees = (x / 3600.0f64).to_radians();
            assert!((deg_h_to_rad_s(x) - via_degrees).abs() <= 1e-15 * via_degrees.abs());
            assert!((rad_s_to_deg_h(deg_h_to_rad_s(x)) - x).abs() <= 1e-12 * x.abs());
            assert!((m_s2_to_ug(ug_to_m_s2(x)) - x).abs() <= 1e-12 * x.abs());
            assert!((ppm_to_ratio(x) - x / 1e6).abs() <= 1e-15 * (x / 1e6).abs());
        }
        // The paper's fixed biases and the frame's FOG quantum, as their sources state them.
        assert_eq!(deg_h_to_rad_s(0.2), (0.2f64 / 3600.0).to_radians());
        assert_eq!(arcsec_to_rad(1e-4), (1e-4f64 / 3600.0).to_radians());
        assert!((ug_to_m_s2(1e6) - 9.80665).abs() < 1e-12);
        assert_eq!(m_per_min_to_m_s(2.0) * 60.0, 2.0);
        assert_eq!(scale_factor(0.0), 1.0);
        assert!((ratio_to_ppm(scale_factor(250.0) - 1.0) - 250.0).abs() < 1e-9);
    }
}
