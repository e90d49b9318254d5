//! The turntable analysis checked on programs of known errors: calibration, the gyrocompass
//! limit, typed violations, saturation and timing.

use super::analysis::*;
use super::report::*;
use super::{Description, Injected, LogRow};
use crate::frame::FrameEncoder;
use crate::frame::{FrameScales, TimingLimits};
use crate::scenario::turntable::{TurntableProgram, SIX_POSITIONS_DEG};
use crate::turntable::{
    parse_inputs, program_steps, run_program, Lab, ProgramNoise, ProgramSetup, RATE_HZ,
};

const LAB: Lab = Lab {
    latitude_deg: 34.246,
    longitude_deg: 108.91,
    height_m: 380.0,
};

/// A six-position program (and one rate step about y) with biases and scale factors
/// injected and no noise, as frames, rows and description.
fn program(injected: Injected, dwell_s: f64) -> (Vec<u8>, Vec<LogRow>, Description) {
    let steps = program_steps(&SIX_POSITIONS_DEG, dwell_s, Some("y,10,5")).unwrap();
    let program = TurntableProgram::new(LAB.position(), steps, RATE_HZ).unwrap();
    let setup = ProgramSetup {
        lab: LAB,
        injected,
        noise: &ProgramNoise::None,
        noise_label: "bias".into(),
        record_window_s: None,
        dwell_s,
        seed: 1,
    };
    let run = run_program(&program, &setup).unwrap();
    let rows = parse_inputs(&run.inputs_csv, "test.csv").unwrap();
    (run.frames, rows, run.description)
}

fn injected() -> Injected {
    Injected {
        accel_bias_m_s2: [1e-3, -2e-3, 5e-4],
        accel_scale_factor_ppm: [0.0; 3],
        gyro_bias_deg_h: [0.2, -0.3, 0.1],
        gyro_scale_factor_ppm: [0.0, 150.0, 0.0],
    }
}

fn run(frames: &[u8], rows: &[LogRow], d: Option<&Description>, l: &Limits) -> AnalysisReport {
    analyse(&LAB.position(), LAB.latitude_deg, frames, rows, d, l).unwrap()
}

#[test]
fn a_noise_free_program_calibrates_to_its_injected_errors_and_passes() {
    let (frames, rows, d) = program(injected(), 20.0);
    let r = run(&frames, &rows, Some(&d), &Limits::default());
    assert!(r.pass, "{:?}", r.violations);
    assert_eq!(r.positions.len(), 6);
    assert_eq!(r.timing.accepted as usize, rows.len());
    let c = r.calibration.expect("six positions calibrate");
    let e = c.errors.expect("the description gives the injected values");
    // The gyro y scale factor times the Earth rate along y (at most 15.04 °/h) is what the
    // bias-only gyro calibration takes for bias; the frame's quantisation is the rest.
    let leak_deg_h = 150e-6 * 15.041;
    for k in 0..3 {
        assert!(e.accel_bias_ug[k].abs() < 1.0, "{e:?}");
        assert!(e.gyro_bias_deg_h[k].abs() < 1.5 * leak_deg_h, "{e:?}");
    }
    // The rate step's scale factor is the injected 150 ppm (the calibrated bias removed).
    let rate = &r.rates[0];
    assert_eq!((rate.step, rate.axis, rate.kind), (6, 1, StepKind::Rate));
    assert!(rate.scale_factor_error_ppm.unwrap().abs() < 0.5, "{rate:?}");
    // Gyrocompassing with only a bias: the azimuth error stays within its physical limit
    // ε_h/(Ω cos L), and reaches a good part of it (the limit is not vacuous).
    let mut largest = 0.0f64;
    for p in &r.positions {
        let limit = p.azimuth_limit_deg.unwrap();
        assert_eq!(p.azimuth_limit_source, BiasSource::Injected);
        if p.commanded_deg[0] > 175.0 {
            continue; // the up-pointing tool has no toolface, hence no azimuth to judge
        }
        assert!(p.azimuth_error_deg.abs() <= 1.01 * limit, "{p:?}");
        largest = largest.max(p.azimuth_error_deg.abs() / limit);
    }
    assert!(largest > 0.5, "{largest}");
}

#[test]
fn the_limit_is_independent_of_the_description_for_a_real_log() {
    // Without a description the limit comes from the log's own calibration, which recovers
    // the injected bias (to the scale factor's leak, see above): the two limits agree to 2 %.
    let (frames, rows, d) = program(injected(), 20.0);
    let with = run(&frames, &rows, Some(&d), &Limits::default());
    let without = run(&frames, &rows, None, &Limits::default());
    for (a, b) in with.positions.iter().zip(&without.positions) {
        assert_eq!(b.azimuth_limit_source, BiasSource::Calibration);
        let (la, lb) = (a.azimuth_limit_deg.unwrap(), b.azimuth_limit_deg.unwrap());
        assert!((la - lb).abs() < 0.02 * la, "{la} {lb}");
    }
    assert!(without.calibration.unwrap().errors.is_none());
}

#[test]
fn limits_exceeded_are_typed_named_and_fail_the_report() {
    let (frames, rows, d) = program(injected(), 5.0);
    let tight = Limits {
        max_inclination_error_deg: 1e-9,
        max_gyro_scale_factor_error_ppm: Some(1e-6),
        max_accel_bias_error_ug: Some(1e-9),
        ..Limits::default()
    };
    let r = run(&frames, &rows, Some(&d), &tight);
    assert!(!r.pass);
    let inclination = r
        .violations
        .iter()
        .filter(|v| {
            matches!(
                v,
                Violation::Accuracy {
                    angle: Angle::Inclination,
                    ..
                }
            )
        })
        .count();
    assert_eq!(
        inclination,
        r.positions.iter().filter(|p| p.checked).count()
    );
    assert!(r
        .violations
        .iter()
        .any(|v| matches!(v, Violation::GyroScaleFactor { axis: 1, .. })));
    assert!(r.violations.iter().any(|v| matches!(
        v,
        Violation::Calibration {
            quantity: Calibrated::AccelBias,
            ..
        }
    )));
    let text = r.violations[0].to_string();
    assert!(
        text.contains("inclination error")
            && text.contains("--max-inclination-error-deg 0.000000001"),
        "{text}"
    );
    // In JSON each violation is its text.
    let json = r.to_json();
    assert_eq!(json["violations"][0], serde_json::Value::String(text));
    assert_eq!(json["pass"], false);
    assert!(r.positions.iter().any(|p| !p.pass));
}

#[test]
fn saturated_frames_are_excluded_from_the_means_and_counted() {
    let steps = program_steps(&[(60.0, 30.0, 20.0)], 10.0, None).unwrap();
    let program = TurntableProgram::new(LAB.position(), steps, RATE_HZ).unwrap();
    let mut enc = FrameEncoder::new(FrameScales::prototype(), &TimingLimits::default());
    let (mut frames, mut rows) = (Vec::new(), Vec::new());
    for (k, s) in program.samples().iter().enumerate() {
        let mut imu = s.imu;
        if k % 100 == 7 {
            imu.accel.x = 1e9; // far beyond the A/D range: clipped, flagged
        }
        frames.extend_from_slice(&enc.encode(&imu, &[25.0; 6]));
        rows.push(LogRow {
            step: 0,
            angles: s.angles,
            rate: None,
        });
    }
    let limits = Limits {
        max_saturated_frames: 5,
        ..Limits::default()
    };
    let r = run(&frames, &rows, None, &limits);
    assert_eq!(r.saturated_frames.x, 10);
    assert_eq!((r.saturated_frames.y, r.saturated_frames.excluded), (0, 10));
    assert_eq!(r.positions[0].excluded_frames, 10);
    assert_eq!(r.positions[0].frames, rows.len() - 10);
    // The means are the clean frames': the levelling is exact to the quantisation.
    assert!(
        r.positions[0].inclination_error_deg.abs() < 1e-4,
        "{:?}",
        r.positions[0]
    );
    let v = r.violations.last().unwrap();
    assert!(matches!(v, Violation::Saturated { limit: 5, .. }));
    let text = v.to_string();
    assert!(text.contains("saturated in 10 frames (x 10;"), "{text}");
}

#[test]
fn a_corrupted_frame_is_rejected_and_bad_limits_are_refused() {
    let (mut frames, rows, d) = program(injected(), 2.0);
    frames[58 * 50 + 10] ^= 0xff;
    let r = run(&frames, &rows, Some(&d), &Limits::default());
    assert_eq!(r.timing.crc_failures, 1);
    let text = r.violations[0].to_string();
    assert!(
        text.starts_with("timing: 1 frames rejected (crc 1)"),
        "{text}"
    );
    let bad = Limits {
        max_jitter_us: f64::NAN,
        ..Limits::default()
    };
    let e = analyse(
        &LAB.position(),
        LAB.latitude_deg,
        &frames,
        &rows,
        None,
        &bad,
    )
    .unwrap_err();
    assert_eq!(e.name, "max_jitter_us");
    let short = analyse(
        &LAB.position(),
        LAB.latitude_deg,
        &frames[..58 * 3],
        &rows,
        None,
        &Limits::default(),
    );
    assert!(short.is_err());
}
