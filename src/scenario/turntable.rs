//! Turntable programs (paper §4.2, Fig. 10): the prototype on a three-axis table that sets its
//! inclination, azimuth and toolface, at rest or turning at a constant rate about one body axis.
//! Produces the ideal samples (the [`ImuSample`] convention: means over each interval, by 3-point
//! Gauss–Legendre quadrature) with the commanded angles as truth. Steps follow one another
//! without a modelled slew: each step is analysed on its own (levelling, gyrocompassing,
//! calibration), as a table's fast slew between positions would be discarded.

use crate::error::{check_positive, check_range, ParamError};
use crate::nav::angles::SurveyAngles;
use crate::nav::earth::{self, Position};
use crate::sensor::ImuSample;
use nalgebra::{UnitQuaternion, Vector3};

/// The six-position program (inclination, azimuth, toolface in degrees): each body axis up and
/// down — x at I = 90° with toolface ∓90°, y (the tool axis) at I = 180°/≈0° (5°, so the toolface
/// stays defined), z at I = 90° with toolface 0°/180° — at azimuth 30°.
pub const SIX_POSITIONS_DEG: [(f64, f64, f64); 6] = [
    (90.0, 30.0, -90.0),
    (90.0, 30.0, 90.0),
    (180.0, 30.0, 0.0),
    (5.0, 30.0, 0.0),
    (90.0, 30.0, 0.0),
    (90.0, 30.0, 180.0),
];

/// One step of a program.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TurntableStep {
    /// At rest at the given angles for `dwell_s`.
    Static { angles: SurveyAngles, dwell_s: f64 },
    /// From `start`, turning about body axis `axis` (0 = x, 1 = y the tool axis, 2 = z) at
    /// `rate_deg_s` for `duration_s`.
    Rate {
        start: SurveyAngles,
        axis: usize,
        rate_deg_s: f64,
        duration_s: f64,
    },
}

impl TurntableStep {
    fn duration(&self) -> f64 {
        match self {
            TurntableStep::Static { dwell_s, .. } => *dwell_s,
            TurntableStep::Rate { duration_s, .. } => *duration_s,
        }
    }

    /// Attitude `C_b^n` (as `q_b^n`) and body rate relative to the Earth at `tau` into the step.
    fn attitude(&self, tau: f64) -> (UnitQuaternion<f64>, Vector3<f64>) {
        match self {
            TurntableStep::Static { angles, .. } => (angles.q_bn(), Vector3::zeros()),
            TurntableStep::Rate {
                start,
                axis,
                rate_deg_s,
                ..
            } => {
                let mut w = Vector3::zeros();
                w[*axis] = rate_deg_s.to_radians();
                (start.q_bn() * UnitQuaternion::from_scaled_axis(w * tau), w)
            }
        }
    }
}

/// A program at a lab position.
#[derive(Debug, Clone, PartialEq)]
pub struct TurntableProgram {
    pub position: Position,
    pub sample_rate_hz: f64,
    pub steps: Vec<TurntableStep>,
}

/// One sample of a program: the step it belongs to, the true angles at its end, the ideal sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurntableSample {
    pub step: usize,
    pub angles: SurveyAngles,
    pub imu: ImuSample,
}

const GAUSS: [(f64, f64); 3] = [
    (0.112_701_665_379_258_31, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// Mean body rate about body axis `axis` (rad/s) while the table turns about it at
/// `table_rate_rad_s` from an attitude `angles` (any attitude of the turn: the axis stays fixed
/// in the local frame, so the Earth rate's component along it is constant):
/// `ω_k = rate + (C_n^b ω_ie^n)_k`.
pub fn axis_rate_rad_s(
    position: &Position,
    angles: &SurveyAngles,
    axis: usize,
    table_rate_rad_s: f64,
) -> f64 {
    let w_ie = earth::earth_rate_enu(position.latitude);
    table_rate_rad_s + (angles.c_nb() * w_ie)[axis]
}

impl TurntableProgram {
    /// A program of any steps, validated.
    pub fn new(
        position: Position,
        steps: Vec<TurntableStep>,
        sample_rate_hz: f64,
    ) -> Result<Self, ParamError> {
        let p = TurntableProgram {
            position,
            sample_rate_hz,
            steps,
        };
        p.validate()?;
        Ok(p)
    }

    /// A multi-position static program: every (inclination, azimuth, toolface) in degrees for
    /// `dwell_s` each.
    pub fn static_positions(
        position: Position,
        angles_deg: &[(f64, f64, f64)],
        dwell_s: f64,
        sample_rate_hz: f64,
    ) -> Result<Self, ParamError> {
        let steps = angles_deg
            .iter()
            .map(|&(i, a, t)| TurntableStep::Static {
                angles: SurveyAngles::from_degrees(i, a, t),
                dwell_s,
            })
            .collect();
        let p = TurntableProgram {
            position,
            sample_rate_hz,
            steps,
        };
        p.validate()?;
        Ok(p)
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        check_positive("sample_rate_hz", self.sample_rate_hz, 10_000.0, "Hz")?;
        check_range(
            "latitude_deg",
            self.position.latitude.to_degrees(),
            -89.0,
            89.0,
            "deg",
        )?;
        if self.steps.is_empty() {
            return Err(ParamError::new("steps", 0, "at least one step"));
        }
        for (k, s) in self.steps.iter().enumerate() {
            check_positive(&format!("steps[{k}].duration_s"), s.duration(), 1e6, "s")?;
            if let TurntableStep::Rate {
                axis, rate_deg_s, ..
            } = s
            {
                check_range(
                    &format!("steps[{k}].axis"),
                    *axis as f64,
                    0.0,
                    2.0,
                    "(0 x, 1 y, 2 z)",
                )?;
                check_range(
                    &format!("steps[{k}].rate_deg_s"),
                    *rate_deg_s,
                    -500.0,
                    500.0,
                    "deg/s",
                )?;
            }
        }
        Ok(())
    }

    /// The ideal samples of the whole program, time running on across the steps.
    pub fn samples(&self) -> Vec<TurntableSample> {
        let dt = 1.0 / self.sample_rate_hz;
        let w_ie = earth::earth_rate_enu(self.position.latitude);
        let g = Vector3::new(
            0.0,
            0.0,
            earth::gravity(self.position.latitude, self.position.height),
        );
        let mut out = Vec::new();
        let mut k_total = 0u64;
        for (step_index, step) in self.steps.iter().enumerate() {
            let n = (step.duration() / dt + 1e-9).floor() as u64;
            for k in 0..n {
                let (mut gyro, mut accel) = (Vector3::zeros(), Vector3::zeros());
                for (x, w) in GAUSS {
                    let (q, w_eb) = step.attitude((k as f64 + x) * dt);
                    // At rest on the Earth: ω_ib^b = C_n^b ω_ie^n + ω_eb^b, f^b = C_n^b [0, 0, g].
                    gyro += w * (q.inverse_transform_vector(&w_ie) + w_eb);
                    accel += w * q.inverse_transform_vector(&g);
                }
                k_total += 1;
                let (q_end, _) = step.attitude((k + 1) as f64 * dt);
                out.push(TurntableSample {
                    step: step_index,
                    angles: SurveyAngles::from_q_bn(&q_end, 0.0),
                    imu: ImuSample {
                        time: k_total as f64 * dt,
                        dt,
                        gyro,
                        accel,
                    },
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::alignment::static_survey;
    use crate::nav::angles::angle_difference;

    #[test]
    fn static_positions_level_and_gyrocompass_to_the_commanded_angles() {
        let lab = Position::from_degrees(34.246, 108.910, 380.0);
        let set = [
            (5.0, 0.0, 0.0),
            (30.0, 90.0, 45.0),
            (60.0, 180.0, -90.0),
            (90.0, 270.0, 180.0),
        ];
        let p = TurntableProgram::static_positions(lab, &set, 2.0, 100.0).unwrap();
        let s = p.samples();
        assert_eq!(s.len(), 800);
        for (k, (i, a, t)) in set.iter().enumerate() {
            let seg: Vec<_> = s.iter().filter(|x| x.step == k).collect();
            let n = seg.len() as f64;
            let f = seg.iter().map(|x| x.imu.accel).sum::<Vector3<f64>>() / n;
            let w = seg.iter().map(|x| x.imu.gyro).sum::<Vector3<f64>>() / n;
            let got = static_survey(&f, &w);
            let want = SurveyAngles::from_degrees(*i, *a, *t);
            assert!((got.inclination - want.inclination).abs() < 1e-12);
            assert!(angle_difference(got.toolface, want.toolface).abs() < 1e-12);
            assert!(
                angle_difference(got.azimuth, want.azimuth).abs() < 1e-9,
                "{got:?}"
            );
        }
    }

    #[test]
    fn a_rate_step_turns_the_tool_about_its_axis_at_the_commanded_rate() {
        let lab = Position::from_degrees(34.246, 108.910, 380.0);
        let p = TurntableProgram {
            position: lab,
            sample_rate_hz: 100.0,
            steps: vec![TurntableStep::Rate {
                start: SurveyAngles::from_degrees(30.0, 0.0, 0.0),
                axis: 1,
                rate_deg_s: 10.0,
                duration_s: 36.0,
            }],
        };
        let s = p.samples();
        let mean_y = s.iter().map(|x| x.imu.gyro.y).sum::<f64>() / s.len() as f64;
        // 10 °/s plus the Earth rate's component along the axis, constant over the turn.
        let want = axis_rate_rad_s(&lab, &s[17].angles, 1, 10f64.to_radians());
        assert!((mean_y - want).abs() < 1e-12, "{mean_y} {want}");
        assert!((want - 10f64.to_radians()).abs() > 1e-6); // the Earth rate is in it
        let end = s.last().unwrap().angles;
        assert!(angle_difference(end.toolface, 0.0).abs() < 1e-9, "{end:?}"); // 360° in 36 s
        assert!(TurntableProgram {
            steps: vec![],
            ..p.clone()
        }
        .validate()
        .is_err());
    }
}
