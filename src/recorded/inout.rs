//! In-run/out-run QC: two surveys over the same stations (in and out of the hole, or a repeat
//! run) compared station by station against the gyro survey QA/QC tolerances in common use:
//! inclination within 0.23°, azimuth within 1.0° at inclinations of 10° or more and within 5.0°
//! below, at least 10 stations compared.

use crate::nav::angles::angle_difference;

pub const INCLINATION_TOLERANCE_DEG: f64 = 0.23;
pub const AZIMUTH_TOLERANCE_DEG: f64 = 1.0;
pub const AZIMUTH_TOLERANCE_NEAR_VERTICAL_DEG: f64 = 5.0;
/// Below this inclination the azimuth tolerance is the near-vertical one.
pub const NEAR_VERTICAL_DEG: f64 = 10.0;
pub const MIN_STATIONS: usize = 10;
/// Stations of the two runs pair up when their MDs agree to this (m).
pub const MD_MATCH_M: f64 = 0.5;

/// A station: MD (m), inclination and azimuth (deg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Angles {
    pub md_m: f64,
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StationComparison {
    pub md_m: f64,
    pub inclination_difference_deg: f64,
    pub azimuth_difference_deg: f64,
    pub azimuth_tolerance_deg: f64,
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
        stations.push(StationComparison {
            md_m: s.md_m,
            inclination_difference_deg: di,
            azimuth_difference_deg: da,
            azimuth_tolerance_deg: tol,
            pass: di.abs() <= INCLINATION_TOLERANCE_DEG && da.abs() <= tol,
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
}
