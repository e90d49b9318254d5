//! The survey listing a drilling engineer reads: one row per station (pipe connection) with
//! measured depth, inclination, azimuth, TVD, north, east and dogleg severity, and the 1σ
//! position uncertainty as a covariance in north/east/vertical (NEV, vertical positive down, as
//! ISCWSA error models report it) and in high-side/lateral/along-hole (HLA) axes.
//!
//! North, east and TVD are offsets from the tie-in in its local level frame, to first order in
//! the offset ([`Position::enu_offset_from`]): over a few kilometres the neglected curvature
//! term is below a millimetre.

use crate::nav::angles::{hole_frame_enu, SurveyAngles};
use crate::nav::earth::{Local, Position};
use crate::wellpath::{dogleg, Station, DLS_COURSE_LENGTH_M};
use nalgebra::{Matrix3, Vector3};

/// One station of the listing.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ListedStation {
    pub md_m: f64,
    pub inclination_deg: f64,
    pub azimuth_deg: f64,
    /// True vertical depth below the tie-in plus the tie-in's TVD (m).
    pub tvd_m: f64,
    pub north_m: f64,
    pub east_m: f64,
    /// Dogleg severity over the course from the previous station (deg per 30 m; 0 at the first).
    pub dls_deg_per_30m: f64,
    /// Position covariance, north/east/vertical-down (m²).
    pub covariance_nev_m2: [[f64; 3]; 3],
    /// Position covariance, high side/lateral (right of the high side looking down-hole)/along
    /// hole (m²).
    pub covariance_hla_m2: [[f64; 3]; 3],
}

impl ListedStation {
    /// The CSV columns of a station, in the order of [`ListedStation::csv_values`]: one owner
    /// for `fogmwd survey --csv` and `fogmwd process --csv` (the covariances' upper triangles).
    pub const CSV_COLUMNS: &'static str = "md_m,inclination_deg,azimuth_deg,tvd_m,north_m,east_m,\
        dls_deg_per_30m,cov_nn_m2,cov_ne_m2,cov_nv_m2,cov_ee_m2,cov_ev_m2,cov_vv_m2,\
        cov_hh_m2,cov_hl_m2,cov_ha_m2,cov_ll_m2,cov_la_m2,cov_aa_m2";

    /// The station's CSV values, in the order of [`ListedStation::CSV_COLUMNS`].
    pub fn csv_values(&self) -> [f64; 19] {
        let (c, h) = (&self.covariance_nev_m2, &self.covariance_hla_m2);
        [
            self.md_m,
            self.inclination_deg,
            self.azimuth_deg,
            self.tvd_m,
            self.north_m,
            self.east_m,
            self.dls_deg_per_30m,
            c[0][0],
            c[0][1],
            c[0][2],
            c[1][1],
            c[1][2],
            c[2][2],
            h[0][0],
            h[0][1],
            h[0][2],
            h[1][1],
            h[1][2],
            h[2][2],
        ]
    }

    /// The station's CSV line (no newline): [`ListedStation::csv_values`] then `extra`.
    pub fn csv_line(&self, extra: &[f64]) -> String {
        let fields: Vec<String> = self
            .csv_values()
            .iter()
            .chain(extra)
            .map(|&x| csv_number(x))
            .collect();
        fields.join(",")
    }

    /// 1σ along each NEV and HLA axis (m).
    pub fn sigma_nev_m(&self) -> [f64; 3] {
        std::array::from_fn(|i| self.covariance_nev_m2[i][i].max(0.0).sqrt())
    }
    pub fn sigma_hla_m(&self) -> [f64; 3] {
        std::array::from_fn(|i| self.covariance_hla_m2[i][i].max(0.0).sqrt())
    }
}

/// A number as a CSV field: the shortest text that reads back to the same `f64`, in exponent
/// form where the plain one would be long (a covariance of 1e-30 m² is `1e-30`, not 31 zeros).
pub fn csv_number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e15).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// What the listing needs of an estimated station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StationEstimate {
    pub md: f64,
    pub position: Position,
    pub angles: SurveyAngles,
    /// Covariance of the position error in the filter's units (latitude, longitude in rad,
    /// height in m).
    pub position_covariance: Matrix3<f64>,
}

/// `C_NEV = J P Jᵀ` with `J = diag(R_M + h, (R_N + h) cos L, −1)`.
pub fn covariance_nev(position: &Position, p: &Matrix3<f64>) -> Matrix3<f64> {
    let loc = Local::at(position.latitude, position.height);
    let j = Matrix3::from_diagonal(&Vector3::new(loc.rmh, loc.rnh * loc.cos_lat, -1.0));
    j * p * j.transpose()
}

/// Rows: the high side, lateral and along-hole unit vectors in NEV (vertical down) at `angles`
/// (the hole frame of [`hole_frame_enu`], ENU turned into NEV).
pub fn hla_axes(angles: &SurveyAngles) -> Matrix3<f64> {
    let axes = hole_frame_enu(angles.inclination, angles.azimuth);
    let nev = |v: &Vector3<f64>| [v.y, v.x, -v.z];
    Matrix3::from_row_iterator(axes.iter().flat_map(nev))
}

fn rows(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// The listing of `stations` (in MD order) relative to `tie_in` at true vertical depth `tie_in_tvd`.
pub fn station_listing(
    tie_in: &Position,
    tie_in_tvd: f64,
    stations: &[StationEstimate],
) -> Vec<ListedStation> {
    let mut out = Vec::with_capacity(stations.len());
    let mut previous: Option<&StationEstimate> = None;
    for s in stations {
        let enu = s.position.enu_offset_from(tie_in);
        let nev = covariance_nev(&s.position, &s.position_covariance);
        let r = hla_axes(&s.angles);
        let hla = r * nev * r.transpose();
        let dls = match previous {
            Some(p) if s.md > p.md => {
                let from = Station::new(p.md, p.angles.inclination, p.angles.azimuth);
                let to = Station::new(s.md, s.angles.inclination, s.angles.azimuth);
                dogleg(&from, &to).to_degrees() * DLS_COURSE_LENGTH_M / (s.md - p.md)
            }
            _ => 0.0,
        };
        out.push(ListedStation {
            md_m: s.md,
            inclination_deg: s.angles.inclination.to_degrees(),
            azimuth_deg: s.angles.azimuth.to_degrees(),
            tvd_m: tie_in_tvd - enu.z,
            north_m: enu.y,
            east_m: enu.x,
            dls_deg_per_30m: dls,
            covariance_nev_m2: rows(&nev),
            covariance_hla_m2: rows(&hla),
        });
        previous = Some(s);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_numbers_read_back_exactly_and_stay_short() {
        for x in [
            0.0,
            -0.0,
            1.0,
            20.0,
            0.1,
            1e-4,
            9.99e-5,
            -1.2345678901234567e-30,
            1e15,
            123.456,
        ] {
            let text = csv_number(x);
            assert_eq!(
                text.parse::<f64>().unwrap().to_bits(),
                x.to_bits(),
                "{text}"
            );
            assert!(text.len() <= 24, "{text}");
        }
        assert_eq!(csv_number(-1.5e-30), "-1.5e-30");
        assert_eq!(csv_number(20.0), "20");
    }

    #[test]
    fn hla_axes_are_orthonormal_and_along_hole_is_the_tool_axis() {
        for (i, a, t) in [(20.0, 180.0, 0.0), (90.0, 90.0, 30.0), (5.0, 300.0, -120.0)] {
            let ang = SurveyAngles::from_degrees(i, a, t);
            let r = hla_axes(&ang);
            assert!((r * r.transpose() - Matrix3::identity()).norm() < 1e-14);
            assert!((r.determinant() - 1.0).abs() < 1e-14);
            // The tool axis y_b in ENU → NEV (north, east, down).
            let y = ang.c_nb().row(1).transpose();
            let along = Vector3::new(y.y, y.x, -y.z);
            assert!((r.row(2).transpose() - along).norm() < 1e-14);
            // The high side is z_b at toolface 0.
            let z = SurveyAngles::from_degrees(i, a, 0.0)
                .c_nb()
                .row(2)
                .transpose();
            assert!((r.row(0).transpose() - Vector3::new(z.y, z.x, -z.z)).norm() < 1e-14);
        }
    }

    #[test]
    fn a_sigma_along_the_hole_shows_on_the_along_hole_axis_only() {
        let pos = Position::from_degrees(35.0, 116.0, -1000.0);
        let ang = SurveyAngles::from_degrees(40.0, 120.0, 0.0);
        // 3 cm along the hole, expressed in NEV, then in the filter's units.
        let a = hla_axes(&ang).row(2).transpose() * 0.03;
        let loc = Local::at(pos.latitude, pos.height);
        let d = Vector3::new(a.x / loc.rmh, a.y / (loc.rnh * loc.cos_lat), -a.z);
        let st = StationEstimate {
            md: 10.0,
            position: pos,
            angles: ang,
            position_covariance: d * d.transpose(),
        };
        let l = station_listing(&pos, 0.0, &[st]);
        let s = l[0].sigma_hla_m();
        assert!(
            (s[2] - 0.03).abs() < 1e-12 && s[0] < 1e-9 && s[1] < 1e-9,
            "{s:?}"
        );
        let nev = l[0].sigma_nev_m();
        assert!(
            (nev[0] - 0.03 * 40f64.to_radians().sin() * 120f64.to_radians().cos().abs()).abs()
                < 1e-12
        );
    }
}
