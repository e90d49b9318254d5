//! In-run/out-run QC: two surveys over the same stations (in and out of the hole, or a repeat
//! run) compared station by station against the gyro survey QA/QC tolerances in common use:
//! inclination within 0.23°, azimuth within 1.0° at inclinations of 10° or more and within 5.0°
//! below, at least 10 stations compared. Where both listings carry their positions and NEV
//! covariances, each station's separation is also tested against the two covariances combined
//! (docs/process.md): `d² = Δᵀ (C_a + C_b)⁻¹ Δ` with `Δ` the NEV difference, `d` at most
//! [`SEPARATION_LIMIT`].

use crate::nav::angles::angle_difference;
use nalgebra::{Matrix3, Vector3};

pub const INCLINATION_TOLERANCE_DEG: f64 = 0.23;
pub const AZIMUTH_TOLERANCE_DEG: f64 = 1.0;
pub const AZIMUTH_TOLERANCE_NEAR_VERTICAL_DEG: f64 = 5.0;
/// Below this inclination the azimuth tolerance is the near-vertical one.
pub const NEAR_VERTICAL_DEG: f64 = 10.0;
pub const MIN_STATIONS: usize = 10;
/// Stations of the two runs pair up when their MDs agree to this (m).
pub const MD_MATCH_M: f64 = 0.5;
/// Largest accepted separation in units of the combined σ (the Mahalanobis distance): 3, which
/// a three-dimensional normal difference exceeds with probability 2.9 % (χ²₃ > 9).
pub const SEPARATION_LIMIT: f64 = 3.0;

/// A station: MD (m), inclination and azimuth (deg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angles {
    pub md_m: f64,
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
    /// North, east, TVD (m) from a common origin and their covariance (m²), when listed.
    pub nev_m: Option<[f64; 3]>,
    pub covariance_nev_m2: Option<[[f64; 3]; 3]>,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StationComparison {
    pub md_m: f64,
    pub inclination_difference_deg: f64,
    pub azimuth_difference_deg: f64,
    pub azimuth_tolerance_deg: f64,
    /// The positions' separation (m) and its Mahalanobis distance under the combined
    /// covariance, when both listings give them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub separation_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub separation_sigma: Option<f64>,
    pub pass: bool,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comparison {
    pub stations: Vec<StationComparison>,
    /// Stations of the first run with no station of the second within [`MD_MATCH_M`].
    pub unpaired: usize,
    pub failed: usize,
    /// Every compared station within tolerance, and at least [`MIN_STATIONS`] compared.
    pub pass: bool,
}

/// Compares run `a` with run `b` at the stations they share (the tie-in, where both start from
/// the same angles, included as listed).
pub fn compare(a: &[Angles], b: &[Angles]) -> Comparison {
    let mut stations = Vec::new();
    let mut unpaired = 0;
    for s in a {
        let Some(o) = b
            .iter()
            .filter(|o| (o.md_m - s.md_m).abs() <= MD_MATCH_M)
            .min_by(|x, y| (x.md_m - s.md_m).abs().total_cmp(&(y.md_m - s.md_m).abs()))
        else {
            unpaired += 1;
            continue;
        };
        let di = s.inclination_deg - o.inclination_deg;
        let da =
            angle_difference(s.azimuth_deg.to_radians(), o.azimuth_deg.to_radians()).to_degrees();
        let tol = if 0.5 * (s.inclination_deg + o.inclination_deg) < NEAR_VERTICAL_DEG {
            AZIMUTH_TOLERANCE_NEAR_VERTICAL_DEG
        } else {
            AZIMUTH_TOLERANCE_DEG
        };
        let (separation_m, separation_sigma) = separation(s, o).unzip();
        stations.push(StationComparison {
            md_m: s.md_m,
            inclination_difference_deg: di,
            azimuth_difference_deg: da,
            azimuth_tolerance_deg: tol,
            separation_m,
            separation_sigma,
            pass: di.abs() <= INCLINATION_TOLERANCE_DEG
                && da.abs() <= tol
                && separation_sigma.map_or(true, |d| d <= SEPARATION_LIMIT),
        });
    }
    let failed = stations.iter().filter(|s| !s.pass).count();
    Comparison {
        pass: failed == 0 && stations.len() >= MIN_STATIONS,
        stations,
        unpaired,
        failed,
    }
}

/// The NEV separation of two stations (m) and its Mahalanobis distance under the sum of their
/// covariances (`None` without positions; a zero separation at a shared tie-in is distance 0).
fn separation(a: &Angles, b: &Angles) -> Option<(f64, f64)> {
    let (pa, pb) = (a.nev_m?, b.nev_m?);
    let (ca, cb) = (a.covariance_nev_m2?, b.covariance_nev_m2?);
    let delta = Vector3::from(pa) - Vector3::from(pb);
    let m = |c: [[f64; 3]; 3]| Matrix3::from_fn(|i, j| c[i][j]);
    let c = m(ca) + m(cb);
    let norm = delta.norm();
    if norm == 0.0 {
        return Some((0.0, 0.0));
    }
    // A singular combined covariance (both stations exactly known) makes any separation infinite.
    let d2 = c
        .cholesky()
        .map_or(f64::INFINITY, |ch| delta.dot(&ch.solve(&delta)));
    Some((norm, d2.max(0.0).sqrt()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_station_is_judged_by_its_tolerance_and_too_few_stations_fail() {
        let a: Vec<Angles> = (0..12)
            .map(|k| Angles {
                md_m: 10.0 * k as f64,
                inclination_deg: if k < 2 { 5.0 } else { 30.0 },
                azimuth_deg: 359.8,
                nev_m: None,
                covariance_nev_m2: None,
            })
            .collect();
        let mut b = a.clone();
        b[0].azimuth_deg = 3.0; // 3.2° across north, near vertical: within 5°
        b[5].azimuth_deg = 1.0; // 1.2° at 30°: out
        b[7].inclination_deg = 30.3; // 0.3°: out
        b[9].md_m += 0.4;
        let c = compare(&a, &b);
        assert!((c.stations[0].azimuth_difference_deg + 3.2).abs() < 1e-9);
        let failed: Vec<f64> = c
            .stations
            .iter()
            .filter(|s| !s.pass)
            .map(|s| s.md_m)
            .collect();
        assert_eq!(failed, vec![50.0, 70.0]);
        assert!(!c.pass);
        let c = compare(&a[..9], &a[..9]);
        assert!(c.failed == 0 && !c.pass, "nine stations are too few");
        assert!(compare(&a, &a).pass);
        assert_eq!(compare(&a, &a[..6]).unpaired, 6);
    }

    #[test]
    fn the_separation_is_judged_against_the_combined_covariance() {
        let at = |north: f64, var: f64| Angles {
            md_m: 10.0,
            inclination_deg: 30.0,
            azimuth_deg: 180.0,
            nev_m: Some([north, 0.0, 8.0]),
            covariance_nev_m2: Some([[var, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
        };
        // 0.5 m apart north, σ_N² 0.02 + 0.02: d = 0.5/0.2 = 2.5, within 3.
        let c = compare(&[at(0.5, 0.02)], &[at(0.0, 0.02)]);
        let s = c.stations[0];
        assert!((s.separation_m.unwrap() - 0.5).abs() < 1e-12);
        assert!((s.separation_sigma.unwrap() - 2.5).abs() < 1e-12, "{s:?}");
        assert!(s.pass);
        // 0.7 m: d = 3.5, out.
        let s = compare(&[at(0.7, 0.02)], &[at(0.0, 0.02)]).stations[0];
        assert!(!s.pass && (s.separation_sigma.unwrap() - 3.5).abs() < 1e-12);
        // Without positions only the angles count.
        let mut bare = at(0.7, 0.02);
        bare.nev_m = None;
        assert!(compare(&[bare], &[at(0.0, 0.02)]).stations[0].pass);
    }
}
