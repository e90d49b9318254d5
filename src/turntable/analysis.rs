//! The analysis of a turntable frame log: decoded and timing-checked frame by frame, each step
//! averaged (frames with a saturated accelerometer or an A/D fault kept out of the means and
//! counted), the static steps levelled and gyrocompassed against the commanded angles and
//! against the gyrocompass's physical limit `ε_h/(Ω cos L)`, the rate steps' scale factor, the
//! multi-position calibration, and each limit exceeded as a [`Violation`].

pub use super::report::{AnalysisReport, Violation};
use super::report::{
    Angle, BiasSource, Calibrated, CalibrationErrors, CalibrationReport, PositionReport,
    RateReport, SaturationReport, StepKind,
};
use super::{Description, Injected, LogRow};
use crate::error::{check_range, ParamError};
use crate::frame::{status, FrameScales, FrameStream, TimingLimits, Verdict, FRAME_LEN};
use crate::nav::alignment::static_survey;
use crate::nav::angles::{angle_difference, SurveyAngles};
use crate::nav::earth::{self, Position};
use crate::scenario::turntable::axis_rate_rad_s;
use crate::sensor::calibration::{multi_position, Calibration, PositionMeans};
use crate::units::{deg_h_to_rad_s, m_s2_to_ug, rad_s_to_deg_h, ratio_to_ppm};
use nalgebra::Vector3;

/// The limits of an analysis. Each is named as the `fogmwd turntable` flag that sets it; `None`
/// is reported, not checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest static inclination error at inclinations of 5° to 175° (deg).
    pub max_inclination_error_deg: f64,
    /// Largest static toolface error at inclinations of 5° to 175° (deg).
    pub max_toolface_error_deg: f64,
    /// Largest gyrocompass azimuth error (deg).
    pub max_azimuth_error_deg: Option<f64>,
    pub max_rejected_frames: u64,
    pub max_repaired_frames: u64,
    /// Frames with a saturated accelerometer or an A/D fault.
    pub max_saturated_frames: u64,
    /// Largest deviation of a frame interval from the nominal 10 ms (µs).
    pub max_jitter_us: f64,
    /// With a description: calibration errors against the injected values (µg, ppm, °/h, ppm).
    pub max_accel_bias_error_ug: Option<f64>,
    pub max_accel_scale_factor_error_ppm: Option<f64>,
    pub max_gyro_bias_error_deg_h: Option<f64>,
    pub max_gyro_scale_factor_error_ppm: Option<f64>,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_inclination_error_deg: 0.05,
            max_toolface_error_deg: 0.1,
            max_azimuth_error_deg: None,
            max_rejected_frames: 0,
            max_repaired_frames: 0,
            max_saturated_frames: 0,
            max_jitter_us: 100.0,
            max_accel_bias_error_ug: None,
            max_accel_scale_factor_error_ppm: None,
            max_gyro_bias_error_deg_h: None,
            max_gyro_scale_factor_error_ppm: None,
        }
    }
}

impl Limits {
    /// Every limit finite and at least 0 (angles at most 180°, the others at most 1e6).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range(
            "max_inclination_error_deg",
            self.max_inclination_error_deg,
            0.0,
            180.0,
            "deg",
        )?;
        check_range(
            "max_toolface_error_deg",
            self.max_toolface_error_deg,
            0.0,
            180.0,
            "deg",
        )?;
        check_range("max_jitter_us", self.max_jitter_us, 0.0, 1e6, "us")?;
        for (name, v, max, unit) in [
            (
                "max_azimuth_error_deg",
                self.max_azimuth_error_deg,
                180.0,
                "deg",
            ),
            (
                "max_accel_bias_error_ug",
                self.max_accel_bias_error_ug,
                1e6,
                "ug",
            ),
            (
                "max_accel_scale_factor_error_ppm",
                self.max_accel_scale_factor_error_ppm,
                1e6,
                "ppm",
            ),
            (
                "max_gyro_bias_error_deg_h",
                self.max_gyro_bias_error_deg_h,
                1e6,
                "deg/h",
            ),
            (
                "max_gyro_scale_factor_error_ppm",
                self.max_gyro_scale_factor_error_ppm,
                1e6,
                "ppm",
            ),
        ] {
            if let Some(v) = v {
                check_range(name, v, 0.0, max, unit)?;
            }
        }
        Ok(())
    }
}

/// What one step of the log averaged to.
struct StepSums {
    gyro: Vector3<f64>,
    accel: Vector3<f64>,
    used: usize,
    excluded: usize,
    first: Option<SurveyAngles>,
    rate: Option<(usize, f64)>,
}

/// Analyses a frame log (`frames`: one 58-byte frame per row of `rows`) taken at the lab
/// `latitude_deg` (`lab`), with the program's description when there is one.
pub fn analyse(
    lab: &Position,
    latitude_deg: f64,
    frames: &[u8],
    rows: &[LogRow],
    description: Option<&Description>,
    limits: &Limits,
) -> Result<AnalysisReport, ParamError> {
    limits.validate()?;
    if frames.len() != rows.len() * FRAME_LEN {
        return Err(ParamError::new(
            "frames",
            format!("{} bytes", frames.len()),
            format!("{FRAME_LEN} bytes for each of the {} rows", rows.len()),
        ));
    }
    let injected = description.map(|d| d.injected);
    let mut stream = FrameStream::new(FrameScales::prototype(), TimingLimits::default());
    let steps = rows.iter().map(|r| r.step).max().map_or(0, |m| m + 1);
    let mut sums: Vec<StepSums> = (0..steps)
        .map(|_| StepSums {
            gyro: Vector3::zeros(),
            accel: Vector3::zeros(),
            used: 0,
            excluded: 0,
            first: None,
            rate: None,
        })
        .collect();
    let mut saturated = [0u64; 3];
    let mut adc_faults = 0u64;
    for (frame, row) in frames.chunks(FRAME_LEN).zip(rows) {
        let e = &mut sums[row.step];
        e.first.get_or_insert(row.angles);
        e.rate = row.rate;
        let (Verdict::Accepted { .. } | Verdict::Repaired { .. }, Some(fs)) = stream.push(frame)
        else {
            continue;
        };
        if fs.status & status::ACCEL_UNUSABLE != 0 {
            // A clipped word is not the specific force: keep it out of the means, count it.
            for (k, s) in saturated.iter_mut().enumerate() {
                *s += u64::from(fs.status & (1 << k) != 0);
            }
            adc_faults += u64::from(fs.status & status::ADC_FAULT != 0);
            e.excluded += 1;
            continue;
        }
        e.gyro += fs.sample.gyro;
        e.accel += fs.sample.accel;
        e.used += 1;
    }

    let w_h = earth::OMEGA * lab.latitude.cos();
    let mut violations = Vec::new();
    let means: Vec<(usize, PositionMeans)> = sums
        .iter()
        .enumerate()
        .filter(|(_, s)| s.rate.is_none() && s.used > 0)
        .map(|(k, s)| {
            let means = PositionMeans {
                commanded: s.first.expect("a used step has a row"),
                mean_gyro: s.gyro / s.used as f64,
                mean_accel: s.accel / s.used as f64,
            };
            (k, means)
        })
        .collect();
    let calibration = multi_position(lab, &means.iter().map(|m| m.1).collect::<Vec<_>>()).ok();

    let mut positions = Vec::new();
    for (k, p) in &means {
        let r = position_report(*k, p, &sums[*k], w_h, description, calibration.as_ref());
        let mut pass = true;
        let mut exceeds = |angle, error_deg: f64, limit_deg: Option<f64>, applies: bool| {
            if let Some(m) = limit_deg.filter(|m| applies && error_deg.abs() > *m) {
                violations.push(Violation::Accuracy {
                    step: *k,
                    inclination_deg: r.commanded_deg[0],
                    angle,
                    error_deg,
                    limit_deg: m,
                });
                pass = false;
            }
        };
        let l = limits;
        exceeds(
            Angle::Inclination,
            r.inclination_error_deg,
            Some(l.max_inclination_error_deg),
            r.checked,
        );
        exceeds(
            Angle::Toolface,
            r.toolface_error_deg,
            Some(l.max_toolface_error_deg),
            r.checked,
        );
        exceeds(
            Angle::Azimuth,
            r.azimuth_error_deg,
            l.max_azimuth_error_deg,
            true,
        );
        positions.push(PositionReport { pass, ..r });
    }

    let mut rates = Vec::new();
    for (k, s) in sums.iter().enumerate() {
        let (Some((axis, rate_deg_s)), Some(start)) = (s.rate, s.first) else {
            continue;
        };
        if s.used == 0 {
            continue;
        }
        let commanded = axis_rate_rad_s(lab, &start, axis, rate_deg_s.to_radians());
        let measured = s.gyro[axis] / s.used as f64;
        // The bias is taken off with the calibration's estimate when there is one.
        let bias = calibration.map_or(0.0, |c| c.gyro_bias_rad_s[axis]);
        let sf_ppm = ratio_to_ppm((measured - bias) / commanded - 1.0);
        let injected_ppm = injected.map(|i| i.gyro_scale_factor_ppm[axis]);
        let error_ppm = injected_ppm.map(|i| sf_ppm - i);
        if let (Some(m), Some(e)) = (limits.max_gyro_scale_factor_error_ppm, error_ppm) {
            if e.abs() > m {
                violations.push(Violation::GyroScaleFactor {
                    step: k,
                    axis,
                    scale_factor_ppm: sf_ppm,
                    error_ppm: e,
                    limit_ppm: m,
                });
            }
        }
        rates.push(RateReport {
            step: k,
            kind: StepKind::Rate,
            axis,
            frames: s.used,
            excluded_frames: s.excluded,
            table_rate_deg_s: rate_deg_s,
            commanded_axis_rate_deg_s: commanded.to_degrees(),
            measured_axis_rate_deg_s: measured.to_degrees(),
            bias_removed_deg_h: rad_s_to_deg_h(bias),
            scale_factor_ppm: sf_ppm,
            injected_scale_factor_ppm: injected_ppm,
            scale_factor_error_ppm: error_ppm,
        });
    }

    let calibration =
        calibration.map(|c| calibration_report(&c, injected.as_ref(), limits, &mut violations));

    let timing = stream.checker.counts();
    let jitter = stream.checker.jitter();
    if timing.rejected > limits.max_rejected_frames {
        violations.push(Violation::Rejected {
            counts: timing,
            limit: limits.max_rejected_frames,
        });
    }
    if timing.repaired > limits.max_repaired_frames {
        violations.push(Violation::Repaired {
            repaired: timing.repaired,
            missing: timing.missing_frames,
            limit: limits.max_repaired_frames,
        });
    }
    if jitter.max_abs_us > limits.max_jitter_us {
        violations.push(Violation::Jitter {
            max_abs_us: jitter.max_abs_us,
            limit_us: limits.max_jitter_us,
        });
    }
    let saturation = SaturationReport {
        x: saturated[0],
        y: saturated[1],
        z: saturated[2],
        adc_fault: adc_faults,
        excluded: sums.iter().map(|s| s.excluded as u64).sum(),
    };
    if saturation.excluded > limits.max_saturated_frames {
        violations.push(Violation::Saturated {
            saturation,
            limit: limits.max_saturated_frames,
        });
    }
    Ok(AnalysisReport {
        positions,
        rates,
        calibration,
        timing,
        jitter,
        saturated_frames: saturation,
        description: description.cloned(),
        latitude_deg,
        pass: violations.is_empty(),
        violations,
    })
}

/// A static step levelled and gyrocompassed (its `pass` is set by the caller).
fn position_report(
    step: usize,
    p: &PositionMeans,
    sums: &StepSums,
    w_h: f64,
    description: Option<&Description>,
    calibration: Option<&Calibration>,
) -> PositionReport {
    let commanded = p.commanded;
    let got = static_survey(&p.mean_accel, &p.mean_gyro);
    let inc = commanded.inclination.to_degrees();
    let di = (got.inclination - commanded.inclination).to_degrees();
    let dt = angle_difference(got.toolface, commanded.toolface).to_degrees();
    let da = angle_difference(got.azimuth, commanded.azimuth).to_degrees();
    // The horizontal part of the gyro bias at this attitude: the injected one; for a real log
    // the calibrated one.
    let c_bn = commanded.c_bn();
    let (bias, source) = match (description, calibration) {
        (Some(d), _) => (Some(d.injected.gyro_bias_rad_s()), BiasSource::Injected),
        (None, Some(c)) => (
            Some(Vector3::from(c.gyro_bias_rad_s)),
            BiasSource::Calibration,
        ),
        _ => (None, BiasSource::None),
    };
    let limit = bias.map(|b| ((c_bn * b).xy().norm() / w_h).to_degrees());
    let noise = description
        .and_then(|d| d.gyro_noise_over_dwell_deg_h)
        .map(|s| {
            let var: f64 = (0..3)
                .map(|j| deg_h_to_rad_s(c_bn[(0, j)] * s[j]).powi(2))
                .sum();
            (var.sqrt() / w_h).to_degrees()
        });
    PositionReport {
        step,
        kind: StepKind::Static,
        frames: sums.used,
        excluded_frames: sums.excluded,
        commanded_deg: commanded.to_degrees(),
        estimated_deg: got.to_degrees(),
        inclination_error_deg: di,
        toolface_error_deg: dt,
        azimuth_error_deg: da,
        azimuth_limit_deg: limit,
        azimuth_limit_source: source,
        azimuth_noise_deg: noise,
        checked: (5.0..=175.0).contains(&inc),
        pass: true,
    }
}

fn calibration_report(
    c: &Calibration,
    injected: Option<&Injected>,
    limits: &Limits,
    violations: &mut Vec<Violation>,
) -> CalibrationReport {
    let gyro_deg_h = c.gyro_bias_rad_s.map(rad_s_to_deg_h);
    let errors = injected.map(|i| {
        let e = CalibrationErrors {
            accel_bias_ug: [0, 1, 2]
                .map(|k| m_s2_to_ug(c.accel_bias_m_s2[k] - i.accel_bias_m_s2[k])),
            accel_scale_factor_ppm: [0, 1, 2]
                .map(|k| c.accel_scale_factor_ppm[k] - i.accel_scale_factor_ppm[k]),
            gyro_bias_deg_h: [0, 1, 2].map(|k| gyro_deg_h[k] - i.gyro_bias_deg_h[k]),
        };
        for (quantity, errs, limit) in [
            (
                Calibrated::AccelBias,
                e.accel_bias_ug,
                limits.max_accel_bias_error_ug,
            ),
            (
                Calibrated::AccelScaleFactor,
                e.accel_scale_factor_ppm,
                limits.max_accel_scale_factor_error_ppm,
            ),
            (
                Calibrated::GyroBias,
                e.gyro_bias_deg_h,
                limits.max_gyro_bias_error_deg_h,
            ),
        ] {
            let Some(m) = limit else { continue };
            for (axis, error) in errs.into_iter().enumerate() {
                if error.abs() > m {
                    violations.push(Violation::Calibration {
                        quantity,
                        axis,
                        error,
                        limit: m,
                    });
                }
            }
        }
        e
    });
    CalibrationReport {
        accel_bias_m_s2: c.accel_bias_m_s2,
        accel_bias_ug: c.accel_bias_m_s2.map(m_s2_to_ug),
        accel_scale_factor_ppm: c.accel_scale_factor_ppm,
        gyro_bias_deg_h: gyro_deg_h,
        injected: injected.copied(),
        errors,
    }
}
