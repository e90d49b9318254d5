//! Survey calculation methods (paper Table 2): station positions from measured depth,
//! inclination and azimuth.
//!
//! Frame: north, east and true vertical depth (TVD positive **down**), metres, with the tie-in
//! (first station) at the origin. The hole direction at a station is the unit tangent
//! `t = [sin I cos A, sin I sin A, cos I]` in (N, E, TVD): the paper's Eq. 8 direction, i.e.
//! [`hole_direction_enu`] with the axes reordered, so the angle convention has one owner.
//!
//! Five methods are offered ([`Method`]); they differ only in the curve assumed between two
//! stations:
//!
//! | method | course assumed to be | error on a short curved course of length `ΔMD`, dogleg `DL` |
//! |---|---|---|
//! | AAM  | a straight line at the averaged angles | `O(ΔMD·DL²)` |
//! | BTM  | two straight halves along the end tangents | `≈ ΔMD·DL²/12` (too short: its length is `ΔMD·cos(DL/2)`) |
//! | CAAM | a cylindrical helix, to second order | `O(ΔMD·Δ⁴)` on that helix, `O(ΔMD·DL²)` on a general arc |
//! | MCM  | a circular arc tangent to both ends | exact on a circular arc |
//! | CSM  | a circular arc whose chord is `ΔMD` | `≈ ΔMD·DL²/24` (too long) |
//!
//! All methods agree on a straight course. The tests in `tests.rs` measure these orders.

use crate::error::ParamError;
use crate::nav::angles::{angle_difference, hole_direction_enu, wrap_2pi, VERTICAL_SIN_THRESHOLD};
use nalgebra::Vector3;
use std::fmt;
use std::str::FromStr;

#[cfg(test)]
mod tests;

/// Course length over which dogleg severity is expressed: degrees per 30 m (API/ISCWSA metric
/// convention; 100 ft in imperial units).
pub const DLS_COURSE_LENGTH_M: f64 = 30.0;

/// Below this dogleg (rad) [`ratio_factor`] uses its Taylor series; the first omitted term is
/// `62 (DL/2)⁸ / 2835 < 1e-20` there.
const RATIO_FACTOR_SERIES_BELOW: f64 = 1e-2;

/// Below this `|t1 + t2|` the chord direction of [`Method::Csm`] is undefined (see there).
const CHORD_DIRECTION_MIN_NORM: f64 = 1e-12;

/// A survey station: measured depth and the hole direction there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Station {
    /// Measured depth along the hole, m.
    pub md: f64,
    /// Angle between the hole direction and the downward vertical, rad, `[0, π]`.
    pub inclination: f64,
    /// Direction of the hole's horizontal projection from true north, clockwise, rad, `[0, 2π]`.
    pub azimuth: f64,
}

impl Station {
    pub fn new(md: f64, inclination: f64, azimuth: f64) -> Self {
        Station {
            md,
            inclination,
            azimuth,
        }
    }

    pub fn from_degrees(md_m: f64, inclination_deg: f64, azimuth_deg: f64) -> Self {
        Self::new(md_m, inclination_deg.to_radians(), azimuth_deg.to_radians())
    }

    /// The unit hole direction `t = [sin I cos A, sin I sin A, cos I]` in (N, E, TVD) (Eq. 8).
    fn tangent(&self) -> Vector3<f64> {
        let enu = hole_direction_enu(self.inclination, self.azimuth);
        Vector3::new(enu.y, enu.x, -enu.z)
    }
}

/// A well-path (survey calculation) method (paper Table 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Average angle method (straight-line class).
    Aam,
    /// Balanced tangential method (broken-line class).
    Btm,
    /// Corrected average angle method (curve class: cylindrical helix, second order).
    Caam,
    /// Minimum curvature method (curve class: circular arc; the paper's choice, Eq. 8).
    Mcm,
    /// Chord step method (curve class: circular arc with the course length as chord).
    Csm,
}

impl Method {
    /// All methods, in the order of the paper's Table 2.
    pub const ALL: [Method; 5] = [
        Method::Aam,
        Method::Btm,
        Method::Caam,
        Method::Mcm,
        Method::Csm,
    ];

    /// The method's abbreviation as the paper spells it (`"MCM"`).
    pub fn name(&self) -> &'static str {
        match self {
            Method::Aam => "AAM",
            Method::Btm => "BTM",
            Method::Caam => "CAAM",
            Method::Mcm => "MCM",
            Method::Csm => "CSM",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = ParamError;

    /// Parses `aam`, `btm`, `caam`, `mcm` or `csm`, case-insensitively.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| ParamError::new("method", s, "one of aam, btm, caam, mcm, csm"))
    }
}

/// A position change (or, cumulated, a position) in metres: north, east, TVD positive down.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Displacement {
    pub north: f64,
    pub east: f64,
    pub tvd: f64,
}

impl Displacement {
    fn from_vector(v: Vector3<f64>) -> Self {
        Displacement {
            north: v.x,
            east: v.y,
            tvd: v.z,
        }
    }

    /// Euclidean length, m.
    pub fn length(&self) -> f64 {
        (self.north * self.north + self.east * self.east + self.tvd * self.tvd).sqrt()
    }
}

impl std::ops::Add for Displacement {
    type Output = Displacement;
    fn add(self, rhs: Displacement) -> Displacement {
        Displacement {
            north: self.north + rhs.north,
            east: self.east + rhs.east,
            tvd: self.tvd + rhs.tvd,
        }
    }
}

impl std::ops::Sub for Displacement {
    type Output = Displacement;
    fn sub(self, rhs: Displacement) -> Displacement {
        Displacement {
            north: self.north - rhs.north,
            east: self.east - rhs.east,
            tvd: self.tvd - rhs.tvd,
        }
    }
}

/// The dogleg: the angle between the hole directions at two stations, rad, `[0, π]`.
///
/// Equal to `DL = arccos(cos(I2 − I1) − sin I1 sin I2 (1 − cos(A2 − A1)))` (paper Eq. 8), but
/// computed as `atan2(|t1 × t2|, t1 · t2)` of the unit tangents, which keeps full relative
/// precision near 0 (where arccos of a number near 1 loses half the digits) and near π.
pub fn dogleg(from: &Station, to: &Station) -> f64 {
    let (t1, t2) = (from.tangent(), to.tangent());
    t1.cross(&t2).norm().atan2(t1.dot(&t2))
}

/// The minimum-curvature ratio factor `RF = (2/DL) tan(DL/2)` (paper Eq. 8; Bourgoyne et al.
/// 1986 §8.1), `DL` in rad.
///
/// Below `DL = 1e-2` the series `RF = 1 + DL²/12 + DL⁴/120 + 17 DL⁶/20160` (from
/// `tan x / x = 1 + x²/3 + 2x⁴/15 + 17x⁶/315 + …`) is used, so `RF(0) = 1` and there is no
/// division by a tiny dogleg. `RF` grows without bound as `DL → π` (a half turn).
pub fn ratio_factor(dl: f64) -> f64 {
    if dl.abs() < RATIO_FACTOR_SERIES_BELOW {
        let d2 = dl * dl;
        1.0 + d2 * (1.0 / 12.0 + d2 * (1.0 / 120.0 + d2 * (17.0 / 20160.0)))
    } else {
        2.0 / dl * (0.5 * dl).tan()
    }
}

/// The displacement from station `from` to station `to` under `method` (see each [`Method`]
/// arm below for its formula). Infallible: inputs are assumed valid (see [`survey_listing`]).
pub fn displacement(method: Method, from: &Station, to: &Station) -> Displacement {
    let d_md = to.md - from.md;
    let v = match method {
        Method::Aam => average_angle(d_md, from, to),
        Method::Btm => balanced_tangential(d_md, from, to),
        Method::Caam => corrected_average_angle(d_md, from, to),
        Method::Mcm => balanced_tangential(d_md, from, to) * ratio_factor(dogleg(from, to)),
        Method::Csm => chord_step(d_md, from, to),
    };
    Displacement::from_vector(v)
}

/// The mean inclination `Ī = (I1 + I2)/2` and mean azimuth `Ā = A1 + ΔA/2`, with `ΔA` the
/// azimuth change wrapped to `(−π, π]` so that 350° and 10° average to 0°, not 180°; also
/// returns `ΔI` and `ΔA`.
///
/// A vertical station (`sin I` below [`VERTICAL_SIN_THRESHOLD`]) has no azimuth: the number
/// recorded there is arbitrary, so when exactly one end is vertical the other end's azimuth is
/// used for both (`ΔA = 0`; the course leaves or reaches the vertical in a vertical plane).
/// The textbook formulas would average the arbitrary value in.
fn mean_angles(from: &Station, to: &Station) -> (f64, f64, f64, f64) {
    let is_vertical = |s: &Station| s.inclination.sin().abs() < VERTICAL_SIN_THRESHOLD;
    let (azi1, azi2) = match (is_vertical(from), is_vertical(to)) {
        (true, false) => (to.azimuth, to.azimuth),
        (false, true) => (from.azimuth, from.azimuth),
        _ => (from.azimuth, to.azimuth),
    };
    let d_inc = to.inclination - from.inclination;
    let d_azi = angle_difference(azi2, azi1);
    let mean_inc = from.inclination + 0.5 * d_inc;
    let mean_azi = wrap_2pi(azi1 + 0.5 * d_azi);
    (mean_inc, mean_azi, d_inc, d_azi)
}

/// AAM: `Δ = ΔMD [sin Ī cos Ā, sin Ī sin Ā, cos Ī]` (Bourgoyne, Millheim, Chenevert, Young,
/// *Applied Drilling Engineering*, SPE Textbook Series vol. 2, 1986, §8.1).
fn average_angle(d_md: f64, from: &Station, to: &Station) -> Vector3<f64> {
    let (mean_inc, mean_azi, _, _) = mean_angles(from, to);
    Station::new(0.0, mean_inc, mean_azi).tangent() * d_md
}

/// BTM: `Δ = ½ ΔMD (t1 + t2)` (Bourgoyne et al. 1986 §8.1). MCM is this times
/// [`ratio_factor`] (paper Eq. 8; Sawaryn & Thorogood, "A Compendium of Directional
/// Calculations Based on the Minimum Curvature Method", SPE Drilling & Completion 20(1), 2005).
fn balanced_tangential(d_md: f64, from: &Station, to: &Station) -> Vector3<f64> {
    (from.tangent() + to.tangent()) * (0.5 * d_md)
}

/// CAAM, the corrected average angle method of the Chinese oil-industry well-trajectory
/// calculation practice (Han Zhiyong, *Design and Calculation of Directional Drilling*, in
/// Chinese, China University of Petroleum Press), angles in rad, `ΔA` wrapped:
///
/// ```text
/// ΔS   = ΔMD (1 − ΔI²/24) sin Ī        (horizontal length)
/// ΔTVD = ΔMD (1 − ΔI²/24) cos Ī
/// ΔN   = ΔS  (1 − ΔA²/24) cos Ā
/// ΔE   = ΔS  (1 − ΔA²/24) sin Ā
/// ```
///
/// This is the second-order expansion `sin(Δ/2)/(Δ/2) ≈ 1 − Δ²/24` of the exact integrals over
/// a cylindrical helix: inclination linear in MD (the developed vertical section is a circular
/// arc) and azimuth linear in the horizontal length `S` (the plan view is a circular arc) — the
/// radius-of-curvature method of Bourgoyne et al. §8.1. Note the turn is constant per unit of
/// `S`, not of MD; when both change, a path with azimuth linear in MD differs at second order.
fn corrected_average_angle(d_md: f64, from: &Station, to: &Station) -> Vector3<f64> {
    let (mean_inc, mean_azi, d_inc, d_azi) = mean_angles(from, to);
    let along = d_md * (1.0 - d_inc * d_inc / 24.0);
    let horizontal = along * mean_inc.sin() * (1.0 - d_azi * d_azi / 24.0);
    Vector3::new(
        horizontal * mean_azi.cos(),
        horizontal * mean_azi.sin(),
        along * mean_inc.cos(),
    )
}

/// CSM, the chord step method of the same Chinese practice (Han Zhiyong, op. cit.): the course
/// is a circular arc tangent to both ends whose **chord** (not arc) has length `ΔMD`. The chord
/// of a circular arc bisects its end tangents, so `Δ = ΔMD (t1 + t2)/|t1 + t2|`
/// (`|t1 + t2| = 2 cos(DL/2)`).
///
/// At a half turn (`t1 = −t2`, `|t1 + t2| < 1e-12`) the chord direction is undefined; the BTM
/// displacement (≈ 0) is returned instead of dividing by ~0.
fn chord_step(d_md: f64, from: &Station, to: &Station) -> Vector3<f64> {
    let sum = from.tangent() + to.tangent();
    let norm = sum.norm();
    if norm < CHORD_DIRECTION_MIN_NORM {
        sum * (0.5 * d_md)
    } else {
        sum * (d_md / norm)
    }
}

/// One line of a survey listing: the station, its position relative to the first station, and
/// the dogleg severity of the course ending there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationPosition {
    /// Measured depth, m.
    pub md: f64,
    /// Inclination, rad.
    pub inclination: f64,
    /// Azimuth, rad.
    pub azimuth: f64,
    /// Position from the tie-in (first station), m.
    pub north: f64,
    pub east: f64,
    /// True vertical depth below the tie-in, m (positive down).
    pub tvd: f64,
    /// Dogleg severity `DL · 30 / ΔMD` of the course ending here, deg per 30 m; 0 at the first
    /// station.
    pub dls_deg_per_30m: f64,
}

/// Positions of all stations under `method`, cumulated from the first station (the tie-in, at
/// north = east = TVD = 0).
///
/// Rejects (naming `stations[k].md_m`, `.inclination_deg` or `.azimuth_deg`, with the accepted
/// range): an empty survey; non-finite values; MD outside `[0, MAX_MD_M]` or not strictly increasing; inclination outside
/// `[0, 180]` deg; azimuth outside `[0, 360]` deg.
pub fn survey_listing(
    method: Method,
    stations: &[Station],
) -> Result<Vec<StationPosition>, ParamError> {
    validate(stations)?;
    let mut position = Displacement::default();
    let mut listing = Vec::with_capacity(stations.len());
    let mut previous: Option<&Station> = None;
    for station in stations {
        let mut dls_deg_per_30m = 0.0;
        if let Some(from) = previous {
            position = position + displacement(method, from, station);
            dls_deg_per_30m =
                dogleg(from, station).to_degrees() * DLS_COURSE_LENGTH_M / (station.md - from.md);
        }
        listing.push(StationPosition {
            md: station.md,
            inclination: station.inclination,
            azimuth: station.azimuth,
            north: position.north,
            east: position.east,
            tvd: position.tvd,
            dls_deg_per_30m,
        });
        previous = Some(station);
    }
    Ok(listing)
}

/// The largest measured depth accepted (m): ten times the longest wells drilled, so every
/// position and dogleg severity stays a plain number.
pub const MAX_MD_M: f64 = 100_000.0;

/// The shortest course between two stations (m): 1 mm, so that the dogleg severity per 30 m
/// stays finite (a course of 1e-307 m made it infinite).
pub const MIN_COURSE_LENGTH_M: f64 = 1.0e-3;

/// The checks of [`survey_listing`]. Angle bounds are compared in radians against
/// `180f64.to_radians()` and `360f64.to_radians()`, so they accept exactly the degree values
/// `[0, 180]` and `[0, 360]` converted with `to_radians`.
fn validate(stations: &[Station]) -> Result<(), ParamError> {
    if stations.is_empty() {
        return Err(ParamError::new(
            "stations",
            "0 stations",
            "at least 1 station",
        ));
    }
    let max_inc = 180f64.to_radians();
    let max_azi = 360f64.to_radians();
    for (k, s) in stations.iter().enumerate() {
        if !(s.md.is_finite() && (0.0..=MAX_MD_M).contains(&s.md)) {
            return Err(ParamError::new(
                &format!("stations[{k}].md_m"),
                s.md,
                format!("finite, 0 to {MAX_MD_M} m"),
            ));
        }
        if k > 0 {
            let previous = stations[k - 1].md;
            // A shorter course would make the dogleg severity (per 30 m) overflow.
            if s.md - previous < MIN_COURSE_LENGTH_M {
                return Err(ParamError::new(
                    &format!("stations[{k}].md_m"),
                    s.md,
                    format!(
                        "finite, greater than stations[{}].md_m = {previous} m by at least \
                         {MIN_COURSE_LENGTH_M} m (MD strictly increasing)",
                        k - 1
                    ),
                ));
            }
        }
        if !(s.inclination.is_finite() && (0.0..=max_inc).contains(&s.inclination)) {
            return Err(ParamError::new(
                &format!("stations[{k}].inclination_deg"),
                s.inclination.to_degrees(),
                "finite, 0 to 180 deg",
            ));
        }
        if !(s.azimuth.is_finite() && (0.0..=max_azi).contains(&s.azimuth)) {
            return Err(ParamError::new(
                &format!("stations[{k}].azimuth_deg"),
                s.azimuth.to_degrees(),
                "finite, 0 to 360 deg",
            ));
        }
    }
    Ok(())
}
