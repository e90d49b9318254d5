//! Another run's `fogmwd process --json` (or `fogmwd survey --json`) listing read back: the
//! stations for the in-run/out-run comparison and the tie-in candidates of `--tie-in-from`.

use fogmwd::listing::ListedStation;
use fogmwd::nav::earth::Position;
use fogmwd::recorded::inout::Angles;
use fogmwd::recorded::TieInStation;
use std::path::Path;

pub fn angles_of(s: &ListedStation) -> Angles {
    Angles {
        md_m: s.md_m,
        inclination_deg: s.inclination_deg,
        azimuth_deg: s.azimuth_deg,
        nev_m: Some([s.north_m, s.east_m, s.tvd_m]),
        covariance_nev_m2: Some(s.covariance_nev_m2),
    }
}

/// Another run's JSON listing: its tie-in (the origin of its north, east and TVD) and stations.
pub struct OtherListing {
    pub origin: Option<Position>,
    pub stations: Vec<Angles>,
}

/// The stations of another run's JSON listing (`stations[].station`; positions and NEV
/// covariances where given) and its `tie_in`'s position.
pub fn read_listing(path: &Path, flag: &str) -> Result<OtherListing, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e} [flag --{flag}]", path.display()))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| format!("{}: not JSON: {e} [flag --{flag}]", path.display()))?;
    let stations = v["stations"]
        .as_array()
        .ok_or_else(|| format!("{}: no \"stations\" array [flag --{flag}]", path.display()))?;
    let t = &v["tie_in"];
    let origin = match (
        t["latitude_deg"].as_f64(),
        t["longitude_deg"].as_f64(),
        t["height_m"].as_f64(),
    ) {
        (Some(lat), Some(lon), Some(h)) => Some(Position::from_degrees(lat, lon, h)),
        _ => None,
    };
    let stations = stations
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let st = &s["station"];
            let f = |key: &str| {
                st[key].as_f64().ok_or_else(|| {
                    format!(
                        "{}: stations[{k}].station.{key} missing or not a number [flag --{flag}]",
                        path.display()
                    )
                })
            };
            let nev = match (
                st["north_m"].as_f64(),
                st["east_m"].as_f64(),
                st["tvd_m"].as_f64(),
            ) {
                (Some(n), Some(e), Some(v)) => Some([n, e, v]),
                _ => None,
            };
            let cov = st["covariance_nev_m2"].as_array().and_then(|rows| {
                let m: Vec<f64> = rows
                    .iter()
                    .filter_map(|r| r.as_array())
                    .flatten()
                    .filter_map(|x| x.as_f64())
                    .collect();
                (m.len() == 9)
                    .then(|| std::array::from_fn(|i| std::array::from_fn(|j| m[3 * i + j])))
            });
            Ok(Angles {
                md_m: f("md_m")?,
                inclination_deg: f("inclination_deg")?,
                azimuth_deg: f("azimuth_deg")?,
                nev_m: nev,
                covariance_nev_m2: cov,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(OtherListing { origin, stations })
}

/// The stations of `--tie-in-from`'s listing as tie-in candidates: positions back from its
/// north, east and TVD (the inverse of [`fogmwd::nav::earth::Position::enu_offset_from`]).
pub fn tie_in_stations(other: &OtherListing, path: &Path) -> Result<Vec<TieInStation>, String> {
    let origin = other.origin.ok_or_else(|| {
        format!(
            "{}: no tie_in latitude_deg, longitude_deg and height_m [flag --tie-in-from]",
            path.display()
        )
    })?;
    let loc = fogmwd::nav::earth::Local::at(origin.latitude, origin.height);
    other
        .stations
        .iter()
        .map(|s| {
            let (Some([n, e, tvd]), Some(c)) = (s.nev_m, s.covariance_nev_m2) else {
                return Err(format!(
                    "{}: station at MD {} m has no north_m, east_m, tvd_m and covariance_nev_m2 \
                     [flag --tie-in-from]",
                    path.display(),
                    s.md_m
                ));
            };
            let cov = nalgebra::Matrix3::from_fn(|i, j| c[i][j]);
            let sigma = cov.symmetric_eigen().eigenvalues.max().max(0.0).sqrt();
            Ok(TieInStation {
                md_m: s.md_m,
                position: Position {
                    latitude: origin.latitude + n / loc.rmh,
                    longitude: origin.longitude + e / (loc.rnh * loc.cos_lat),
                    height: origin.height - tvd,
                },
                inclination_deg: s.inclination_deg,
                azimuth_deg: s.azimuth_deg,
                position_sigma_m: sigma,
            })
        })
        .collect()
}
