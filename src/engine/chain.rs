//! The tally's minimum-curvature chain of survey stations (paper Eq. 8): where each stand's
//! displacement starts from, the stands' mean speeds, and the chain's error (M3: as growing
//! measurement noise; M4: the noise each stand adds to the chain's error state).

use crate::aiding;
use crate::filter::error_state::LocalMetres;
use crate::nav::angles::{hole_frame_enu, wrap_pi, SurveyAngles};
use crate::nav::earth::Position;
use nalgebra::{Matrix3, Vector3};

/// The chain and what the engine tracks of the stand being drilled. Saved with the engine (the
/// field names are part of the FMU state).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct McmChain {
    /// M2: mean speed over the last completed stand.
    pub stand_speed: Option<f64>,
    /// M4: time spent drilling since the last station (s), and the last completed stand's mean
    /// drilling speed (m/s).
    pub drilling_time: f64,
    pub stand_drilling_speed: Option<f64>,
    /// The chain's last station: where the next stand's displacement starts from. M4 corrects
    /// it with the estimate of its error state ([`crate::filter::model::CHAIN`]).
    pub chain: Position,
    /// M3: the chain's accumulated tally variance (m²) and coherent angle error (m).
    pub chain_tally_var: f64,
    pub chain_angle_sigma: f64,
    /// M4: the angle variances (tilt, heading; rad²) at the last station and at the start of
    /// the stand being drilled.
    pub station_angle_var: [f64; 2],
    pub stand_start_angle_var: [f64; 2],
    pub was_drilling: bool,
}

impl McmChain {
    /// The chain at the tie-in, whose position error has 1σ `tie_in_sigma_m`.
    pub fn at_tie_in(tie_in: Position, tie_in_sigma_m: f64) -> Self {
        McmChain {
            stand_speed: None,
            drilling_time: 0.0,
            stand_drilling_speed: None,
            chain: tie_in,
            chain_tally_var: tie_in_sigma_m.powi(2),
            chain_angle_sigma: 0.0,
            station_angle_var: [0.0; 2],
            stand_start_angle_var: [0.0; 2],
            was_drilling: false,
        }
    }

    /// One sample of `dt` seconds, drilling or not; `angle_var` gives the filter's angle
    /// variances now (taken when a stand starts).
    pub fn sample(&mut self, dt: f64, drilling: bool, angle_var: impl FnOnce() -> [f64; 2]) {
        if drilling {
            self.drilling_time += dt;
            if !self.was_drilling {
                self.stand_start_angle_var = angle_var();
            }
        }
        self.was_drilling = drilling;
    }

    /// A connection `course` metres and `elapsed` seconds after the last station (`from`, at
    /// the survey angles `to` now): the next station by minimum curvature, and the stand's
    /// mean speeds.
    pub fn next_station(
        &mut self,
        from: &SurveyAngles,
        to: &SurveyAngles,
        course: f64,
        elapsed: f64,
    ) -> Position {
        self.chain = aiding::mcm_next_station(&self.chain, from, to, course);
        if elapsed > 0.0 {
            self.stand_speed = Some(course / elapsed);
        }
        if self.drilling_time > 0.0 {
            self.stand_drilling_speed = Some(course / self.drilling_time);
        }
        self.chain
    }

    /// M4: the process noise (ENU, m²) the stand just completed adds to the chain's error
    /// state. Along the hole, the tally's error of this pipe (`tally_sigma_m`). Across it, what
    /// of the chain's angle error the INS's path does not share: the INS drilled this stand with
    /// the attitude error it had then; the chain uses the estimates at its two stations. Its end
    /// matches (this station is estimated now); its start is the last station's estimate from
    /// before that stop's updates, which corrected the attitude by about √(var before − var
    /// after) (weight ½ in the chord); and within the stand the attitude error wanders off the
    /// chord between its ends by the gyro noise's Brownian bridge (variance `q·T/12` averaged
    /// over the stand, `gyro_arw²` = q). `angle_var_now`: the filter's angle variances now.
    pub fn stand_noise(
        &mut self,
        from: &SurveyAngles,
        to: &SurveyAngles,
        course: f64,
        tally_sigma_m: f64,
        gyro_arw: f64,
        angle_var_now: [f64; 2],
    ) -> Matrix3<f64> {
        let bridge = gyro_arw.powi(2) * self.drilling_time / 12.0;
        let unshared = |k: usize| {
            bridge + 0.25 * (self.station_angle_var[k] - self.stand_start_angle_var[k]).max(0.0)
        };
        let mean_inc = 0.5 * (from.inclination + to.inclination);
        let mean_azi = from.azimuth + 0.5 * wrap_pi(to.azimuth - from.azimuth);
        let [high_side, lateral, along] = hole_frame_enu(mean_inc, mean_azi);
        let stand = tally_sigma_m.powi(2) * along * along.transpose()
            + course.powi(2)
                * (unshared(0) * high_side * high_side.transpose()
                    + unshared(1) * mean_inc.sin().powi(2) * lateral * lateral.transpose());
        self.station_angle_var = angle_var_now;
        stand
    }

    /// M3: the station's 1σ (m) after this stand. Tally errors add up as independent
    /// variances; the survey angles' effect over each course (`angle_sigma` rad over the
    /// stand) adds coherently, since the attitude error changes slowly from one station to the
    /// next (the azimuth error above all, which also steers the INS through the NHC: treating
    /// the stations as independent fixes made the position NEES grow to 5× its χ² bound over
    /// the standard run).
    pub fn station_sigma(&mut self, course: f64, tally_sigma_m: f64, angle_sigma: f64) -> f64 {
        self.chain_tally_var += tally_sigma_m.powi(2);
        self.chain_angle_sigma += course.abs() * angle_sigma;
        (self.chain_tally_var + self.chain_angle_sigma.powi(2)).sqrt()
    }

    /// The stand is done: the next one's drilling time starts at zero.
    pub fn end_stand(&mut self) {
        self.drilling_time = 0.0;
    }

    /// Removes the estimated chain error (ENU, m) from the last station.
    pub fn correct(&mut self, error_enu: &Vector3<f64>) {
        let d = LocalMetres::at(&self.chain).to_geodetic(error_enu);
        self.chain.latitude -= d.x;
        self.chain.longitude -= d.y;
        self.chain.height -= d.z;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain() -> McmChain {
        McmChain::at_tie_in(Position::from_degrees(35.0, 116.0, -1000.0), 0.01)
    }

    #[test]
    fn a_straight_stand_moves_the_station_by_its_course_along_the_hole() {
        let mut c = chain();
        let a = SurveyAngles::from_degrees(90.0, 90.0, 0.0);
        c.sample(300.0, true, || [0.0; 2]);
        let start = c.chain;
        let next = c.next_station(&a, &a, 10.0, 360.0);
        // Due east, horizontal: 10 m of longitude.
        let d = LocalMetres::at(&start).to_enu(&Vector3::new(
            next.latitude - start.latitude,
            next.longitude - start.longitude,
            next.height - start.height,
        ));
        assert!((d - Vector3::new(10.0, 0.0, 0.0)).norm() < 1e-6, "{d:?}");
        assert_eq!(c.stand_speed, Some(10.0 / 360.0));
        assert_eq!(c.stand_drilling_speed, Some(10.0 / 300.0));
    }

    #[test]
    fn the_station_sigma_adds_tallies_in_variance_and_angles_coherently() {
        let mut c = chain();
        let s1 = c.station_sigma(10.0, 0.005, 1e-3);
        let s2 = c.station_sigma(10.0, 0.005, 1e-3);
        assert!((s1.powi(2) - (1e-4 + 2.5e-5 + 1e-4)).abs() < 1e-12);
        assert!((s2.powi(2) - (1e-4 + 5e-5 + 4e-4)).abs() < 1e-12);
    }

    #[test]
    fn a_stands_noise_is_the_tally_along_the_hole_without_angle_errors() {
        let mut c = chain();
        let a = SurveyAngles::from_degrees(90.0, 0.0, 0.0);
        let q = c.stand_noise(&a, &a, 10.0, 0.005, 0.0, [0.0; 2]);
        // Horizontal, due north: all of it on the north axis.
        assert!((q[(1, 1)] - 0.005f64.powi(2)).abs() < 1e-15);
        assert!(q[(0, 0)].abs() < 1e-18 && q[(2, 2)].abs() < 1e-18);
    }

    #[test]
    fn correcting_by_an_enu_error_moves_the_station_back() {
        let mut c = chain();
        let before = c.chain;
        c.correct(&Vector3::new(1.0, -2.0, 0.5));
        let d = LocalMetres::at(&before).to_enu(&Vector3::new(
            c.chain.latitude - before.latitude,
            c.chain.longitude - before.longitude,
            c.chain.height - before.height,
        ));
        assert!((d + Vector3::new(1.0, -2.0, 0.5)).norm() < 1e-6);
    }
}
