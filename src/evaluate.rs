//! Error of a navigation solution against the truth, and running maxima as in the paper's
//! Tables 5 and 6 (over the whole run, and again after the first pipe connection: docs/results.md).

use crate::nav::angles::{angle_difference, SurveyAngles};
use crate::nav::NavState;
use crate::scenario::TruthSample;
use serde::Serialize;

/// Solution minus truth at one instant. Positions in metres on the local east/north/up axes;
/// angles in degrees (the survey angles, with the truth's azimuth held at the vertical).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct NavError {
    pub inclination_deg: f64,
    pub toolface_deg: f64,
    pub azimuth_deg: f64,
    pub east_m: f64,
    pub north_m: f64,
    pub vertical_m: f64,
    /// Largest component of the ENU velocity error (m/s).
    pub velocity_m_s: f64,
}

impl NavError {
    pub fn between(solution: &NavState, truth: &TruthSample) -> Self {
        let angles = SurveyAngles::from_q_bn(&solution.attitude, truth.angles.azimuth);
        Self::with_angles(solution, &angles, truth)
    }

    /// As [`NavError::between`], with the solution's survey angles already extracted.
    pub fn with_angles(solution: &NavState, angles: &SurveyAngles, truth: &TruthSample) -> Self {
        let offset = solution.position.enu_offset_from(&truth.position);
        let dv = solution.velocity - truth.velocity;
        NavError {
            inclination_deg: (angles.inclination - truth.angles.inclination).to_degrees(),
            toolface_deg: angle_difference(angles.toolface, truth.angles.toolface).to_degrees(),
            azimuth_deg: angle_difference(angles.azimuth, truth.angles.azimuth).to_degrees(),
            east_m: offset.x,
            north_m: offset.y,
            vertical_m: offset.z,
            velocity_m_s: dv.amax(),
        }
    }

    pub fn horizontal_m(&self) -> f64 {
        self.east_m.hypot(self.north_m)
    }
}

/// Maximum absolute errors (the keys of `simulate --json`, docs/cli.md).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
pub struct MaxErrors {
    pub inclination_deg: f64,
    pub toolface_deg: f64,
    pub azimuth_deg: f64,
    pub east_m: f64,
    pub north_m: f64,
    pub vertical_m: f64,
    pub horizontal_m: f64,
    pub velocity_m_s: f64,
}

impl MaxErrors {
    /// The maxima in table order: inclination, toolface, azimuth (deg), east, north, vertical,
    /// horizontal (m), velocity (m/s) — the order of the paper's tables and of the FMU outputs.
    pub fn values(&self) -> [f64; 8] {
        [
            self.inclination_deg,
            self.toolface_deg,
            self.azimuth_deg,
            self.east_m,
            self.north_m,
            self.vertical_m,
            self.horizontal_m,
            self.velocity_m_s,
        ]
    }

    /// Folds one instant's error into the maxima; a NaN error makes the maximum NaN (never
    /// hidden by `f64::max`).
    pub fn include(&mut self, e: &NavError) {
        fn fold(m: &mut f64, x: f64) {
            let a = x.abs();
            if a.is_nan() || a > *m {
                *m = a;
            }
        }
        fold(&mut self.inclination_deg, e.inclination_deg);
        fold(&mut self.toolface_deg, e.toolface_deg);
        fold(&mut self.azimuth_deg, e.azimuth_deg);
        fold(&mut self.east_m, e.east_m);
        fold(&mut self.north_m, e.north_m);
        fold(&mut self.vertical_m, e.vertical_m);
        fold(&mut self.horizontal_m, e.horizontal_m());
        fold(&mut self.velocity_m_s, e.velocity_m_s);
    }
}

/// Maxima over the whole run and after the first pipe connection.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct RunMaxima {
    #[serde(flatten)]
    pub whole_run: MaxErrors,
    pub after_first_connection: MaxErrors,
    #[serde(skip)]
    seen_connection: bool,
}

impl RunMaxima {
    /// Maxima assembled from their two parts (statistics over runs).
    pub fn from_parts(whole_run: MaxErrors, after_first_connection: MaxErrors) -> Self {
        RunMaxima {
            whole_run,
            after_first_connection,
            seen_connection: true,
        }
    }

    /// Whether a pipe connection has been seen (the after-connection maxima are running); with
    /// the two parts, what restores a running maximum (the FMU's saved state).
    pub fn seen_connection(&self) -> bool {
        self.seen_connection
    }

    /// Includes an error whose epoch is (`after_first_connection`) or is not after the first
    /// connection, for passes that do not run forwards (the smoother's).
    pub fn include_at(&mut self, e: &NavError, after_first_connection: bool) {
        self.whole_run.include(e);
        if after_first_connection {
            self.after_first_connection.include(e);
        }
    }

    pub fn include(&mut self, e: &NavError, truth: &TruthSample) {
        self.seen_connection |= truth.connection;
        self.whole_run.include(e);
        if self.seen_connection {
            self.after_first_connection.include(e);
        }
    }
}
