//! The sensor model as a specification: presets reproduce Table 3 under the documented reading,
//! the seed fixes every number, bad parameters are refused by name, and it is cheap.

use fogmwd::sensor::allan::{log_spaced_factors, noise_figures, overlapping_adev, std_of_averages};
use fogmwd::sensor::params::{
    BIAS_STABILITY_AVERAGING_S, TABLE3_ACCEL_NOISE_1SIGMA_M_S2, TABLE3_ARW_DEG_PER_SQRT_H,
    TABLE3_GYRO_BIAS_STABILITY_DEG_PER_H,
};
use fogmwd::sensor::recorded::RAD_S_PER_DEG_H;
use fogmwd::sensor::{ImuSample, SensorErrorParams, SensorModel};
use nalgebra::Vector3;

const RATE_HZ: f64 = 100.0;

fn still(k: usize) -> ImuSample {
    ImuSample {
        time: (k + 1) as f64 / RATE_HZ,
        dt: 1.0 / RATE_HZ,
        gyro: Vector3::zeros(),
        accel: Vector3::zeros(),
    }
}

/// `n` samples of a model on a still tool, as per-axis columns (gyro in °/h, accel in m/s²).
fn static_columns(params: SensorErrorParams, seed: u64, n: usize) -> [Vec<f64>; 6] {
    let mut model = SensorModel::new(params, seed).unwrap();
    let mut cols: [Vec<f64>; 6] = Default::default();
    for c in cols.iter_mut() {
        c.reserve(n);
    }
    for k in 0..n {
        let s = model.apply(&still(k));
        for i in 0..3 {
            cols[i].push(s.gyro[i] / RAD_S_PER_DEG_H);
            cols[3 + i].push(s.accel[i]);
        }
    }
    cols
}

#[test]
fn paper_preset_reproduces_table_3_over_two_hours() {
    let n = (2.0 * 3600.0 * RATE_HZ) as usize;
    let cols = static_columns(SensorErrorParams::paper(), 20160615, n);
    let tau0 = 1.0 / RATE_HZ;
    let factors = log_spaced_factors(n, 10);
    for k in 0..3 {
        let curve = overlapping_adev(&cols[k], tau0, &factors);
        // σ(1 s) in °/h·√s; 60 √s = 1 √h.
        let arw = noise_figures(&curve).white_density.unwrap() / 60.0;
        let want = TABLE3_ARW_DEG_PER_SQRT_H[k];
        assert!(
            (arw / want - 1.0).abs() < 0.05,
            "axis {k}: ARW {arw} deg/sqrt(h), Table 3 {want}"
        );
        let bs = std_of_averages(&cols[k], tau0, BIAS_STABILITY_AVERAGING_S).unwrap();
        let want = TABLE3_GYRO_BIAS_STABILITY_DEG_PER_H[k];
        assert!(
            (bs / want - 1.0).abs() < 0.10,
            "axis {k}: gyro bias stability {bs} deg/h, Table 3 {want}"
        );
        // Accelerometer: Table 3 is the 1σ of the 100 Hz samples (params module docs).
        let bs = std_of_averages(&cols[3 + k], tau0, tau0).unwrap();
        let want = TABLE3_ACCEL_NOISE_1SIGMA_M_S2[k];
        assert!(
            (bs / want - 1.0).abs() < 0.05,
            "axis {k}: accel 1 sigma {bs} m/s2, Table 3 {want}"
        );
        eprintln!(
            "axis {k}: ARW {arw:.5} deg/sqrt(h), gyro BS {:.4} deg/h, accel BS {:.4e} m/s2",
            std_of_averages(&cols[k], tau0, BIAS_STABILITY_AVERAGING_S).unwrap(),
            bs
        );
    }
}

#[test]
fn same_seed_gives_bit_identical_samples_and_another_seed_does_not() {
    for params in [SensorErrorParams::paper(), SensorErrorParams::prototype()] {
        let a = static_columns(params, 7, 5000);
        let b = static_columns(params, 7, 5000);
        let c = static_columns(params, 8, 5000);
        for i in 0..6 {
            let bits = |v: &Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&a[i]), bits(&b[i]), "column {i}");
            assert_ne!(bits(&a[i]), bits(&c[i]), "column {i}");
        }
    }
}

#[test]
fn a_clone_continues_the_same_sequence() {
    let mut model = SensorModel::new(SensorErrorParams::prototype(), 3).unwrap();
    for k in 0..100 {
        model.apply(&still(k));
    }
    let mut twin = model.clone();
    for k in 100..200 {
        assert_eq!(model.apply(&still(k)), twin.apply(&still(k)));
    }
}

#[test]
fn switching_the_accelerometer_noise_off_leaves_the_gyro_numbers_unchanged() {
    // Independent streams per process: one process's parameters never shift another's draws.
    let mut quiet = SensorErrorParams::paper();
    for a in quiet.accel.iter_mut() {
        a.vrw_m_per_s_per_sqrt_s = 0.0;
        a.bias_instability_sigma_m_s2 = 0.0;
    }
    let a = static_columns(SensorErrorParams::paper(), 11, 2000);
    let b = static_columns(quiet, 11, 2000);
    for i in 0..3 {
        assert_eq!(a[i], b[i], "gyro column {i}");
    }
    assert!(
        b[3].iter().all(|&v| v == 1.0e-3),
        "accel is the fixed bias alone"
    );
}

/// A named change to a parameter set.
type Edit = Box<dyn Fn(&mut SensorErrorParams)>;

#[test]
fn bad_parameters_are_refused_by_name() {
    let cases: Vec<(&str, Edit)> = vec![
        (
            "gyro[y].arw_deg_per_sqrt_h",
            Box::new(|p| p.gyro[1].arw_deg_per_sqrt_h = -0.01),
        ),
        ("sample_rate_hz", Box::new(|p| p.sample_rate_hz = 0.0)),
        (
            "accel[z].vrw_m_per_s_per_sqrt_s",
            Box::new(|p| p.accel[2].vrw_m_per_s_per_sqrt_s = f64::NAN),
        ),
        (
            "gyro[x].bias_correlation_time_s",
            Box::new(|p| p.gyro[0].bias_correlation_time_s = 0.0),
        ),
        (
            "accel[x].scale_factor_ma_per_g",
            Box::new(|p| p.accel[0].scale_factor_ma_per_g = 1.5),
        ),
        (
            "gyro[z].rate_random_walk_deg_per_h_per_sqrt_h",
            Box::new(|p| p.gyro[2].rate_random_walk_deg_per_h_per_sqrt_h = -0.1),
        ),
        (
            "accel[y].acceleration_random_walk_m_s2_per_sqrt_h",
            Box::new(|p| p.accel[1].acceleration_random_walk_m_s2_per_sqrt_h = f64::INFINITY),
        ),
        (
            "acquisition.adc_bits",
            Box::new(|p| p.acquisition.as_mut().unwrap().adc_bits = 40),
        ),
        (
            "temperature.self_heating_time_constant_s[4]",
            Box::new(|p| p.temperature.as_mut().unwrap().self_heating_time_constant_s[4] = -1.0),
        ),
    ];
    for (name, spoil) in cases {
        let mut p = SensorErrorParams::prototype();
        spoil(&mut p);
        let err = SensorModel::new(p, 1).unwrap_err();
        assert_eq!(err.name, name);
        assert!(err.to_string().contains(name), "{err}");
        assert!(p.validate().is_err());
    }
    assert!(SensorErrorParams::paper().validate().is_ok());
    assert!(SensorErrorParams::prototype().validate().is_ok());
}

#[test]
fn paper_preset_adds_only_noise_and_the_fixed_biases() {
    // Table 3 noise turned off, the paper preset is exactly ideal + 0.2 °/h + 1e-3 m/s².
    let mut p = SensorErrorParams::paper();
    for k in 0..3 {
        p.gyro[k].arw_deg_per_sqrt_h = 0.0;
        p.gyro[k].bias_instability_sigma_deg_per_h = 0.0;
        p.accel[k].vrw_m_per_s_per_sqrt_s = 0.0;
        p.accel[k].bias_instability_sigma_m_s2 = 0.0;
    }
    let mut model = SensorModel::new(p, 1).unwrap();
    let ideal = ImuSample {
        gyro: Vector3::new(0.1, -0.2, 0.3),
        accel: Vector3::new(140.0, -9.8, 3.0),
        ..still(0)
    };
    let out = model.apply(&ideal);
    let bias = fogmwd::sensor::FixedBias::paper();
    assert_eq!(out.gyro, ideal.gyro + bias.gyro);
    assert_eq!(out.accel, ideal.accel + bias.accel);
    assert_eq!(model.current_gyro_bias(), bias.gyro);
    assert_eq!(model.current_accel_bias(), bias.accel);
    assert!(!model.last_flags().any());
}

#[test]
fn over_many_seeds_the_bias_stability_averages_to_table_3() {
    // One 2 h record measures the 1σ of 30 s averages to about ±5 %; the mean over 16 records
    // pins the model itself to ±3 %.
    let n = (2.0 * 3600.0 * RATE_HZ) as usize;
    let seeds = 16;
    let mut sums = [0.0; 6];
    for seed in 0..seeds {
        let cols = static_columns(SensorErrorParams::paper(), 1000 + seed, n);
        for (k, c) in cols.iter().enumerate() {
            // Gyro: 30 s averages; accelerometer: the samples themselves (params module docs).
            let averaging = if k < 3 {
                BIAS_STABILITY_AVERAGING_S
            } else {
                1.0 / RATE_HZ
            };
            sums[k] += std_of_averages(c, 1.0 / RATE_HZ, averaging).unwrap();
        }
    }
    for k in 0..3 {
        let gyro = sums[k] / seeds as f64;
        let accel = sums[3 + k] / seeds as f64;
        eprintln!("axis {k}: mean gyro BS {gyro:.4} deg/h, mean accel BS {accel:.4e} m/s2");
        let want = TABLE3_GYRO_BIAS_STABILITY_DEG_PER_H[k];
        assert!(
            (gyro / want - 1.0).abs() < 0.03,
            "axis {k}: gyro {gyro} vs {want}"
        );
        let want = TABLE3_ACCEL_NOISE_1SIGMA_M_S2[k];
        assert!(
            (accel / want - 1.0).abs() < 0.03,
            "axis {k}: accel {accel} vs {want}"
        );
    }
}

#[test]
fn the_bias_random_walks_have_their_density_and_the_filter_assumes_it() {
    // Only the random walks on: each sample's bias step is N(0, K²Δt), from zero.
    let mut p = SensorErrorParams::paper();
    for k in 0..3 {
        p.gyro[k].constant_bias_deg_per_h = 0.0;
        p.gyro[k].arw_deg_per_sqrt_h = 0.0;
        p.gyro[k].bias_instability_sigma_deg_per_h = 0.0;
        p.gyro[k].rate_random_walk_deg_per_h_per_sqrt_h = 0.05 * (k + 1) as f64;
        p.accel[k].constant_bias_m_s2 = 0.0;
        p.accel[k].vrw_m_per_s_per_sqrt_s = 0.0;
        p.accel[k].acceleration_random_walk_m_s2_per_sqrt_h = 2.0e-5 * (k + 1) as f64;
    }
    let mut model = SensorModel::new(p, 7).unwrap();
    let n = (3600.0 * RATE_HZ) as usize;
    let (mut gyro_sq, mut accel_sq) = (Vector3::zeros(), Vector3::zeros());
    let (mut last_gyro, mut last_accel) = (Vector3::zeros(), Vector3::zeros());
    for k in 0..n {
        let s = model.apply(&still(k));
        // The output is the bias itself (no noise, still tool).
        assert_eq!(s.gyro, model.current_gyro_bias());
        let (g, a) = (model.current_gyro_bias(), model.current_accel_bias());
        gyro_sq += (g - last_gyro).component_mul(&(g - last_gyro));
        accel_sq += (a - last_accel).component_mul(&(a - last_accel));
        (last_gyro, last_accel) = (g, a);
    }
    let hours = n as f64 / RATE_HZ / 3600.0;
    for k in 0..3 {
        // Σ steps² / hours = K² in (unit)²/h; 360 000 steps pin it to ±0.5 % (1σ 0.24 %).
        let gyro = (gyro_sq[k] / hours).sqrt() / RAD_S_PER_DEG_H;
        let accel = (accel_sq[k] / hours).sqrt();
        let (want_g, want_a) = (0.05 * (k + 1) as f64, 2.0e-5 * (k + 1) as f64);
        assert!((gyro / want_g - 1.0).abs() < 0.005, "axis {k}: gyro {gyro}");
        assert!(
            (accel / want_a - 1.0).abs() < 0.005,
            "axis {k}: accel {accel}"
        );
    }
    // The filter takes the largest axis' density as its bias random walk (per √s).
    let t = fogmwd::survey::FilterTuning::for_tool(&p, &Default::default());
    let deg = std::f64::consts::PI / 180.0;
    assert!((t.process.gyro_bias_rw / (0.15 * deg / 3600.0 / 60.0) - 1.0).abs() < 1e-12);
    assert!((t.process.accel_bias_rw / (6.0e-5 / 60.0) - 1.0).abs() < 1e-12);
    // The paper's biases are random constants: no drift in the model, none in the filter of a
    // tool that does not vibrate; the shipped tuning (a vibrating tool) keeps its floor.
    use fogmwd::scenario::VibrationParams;
    use fogmwd::survey::{FilterTuning, VIBRATING_TOOL_ACCEL_BIAS_RW, VIBRATING_TOOL_GYRO_BIAS_RW};
    let paper = SensorErrorParams::paper();
    let still = FilterTuning::for_tool(&paper, &VibrationParams::none());
    assert_eq!(
        (still.process.gyro_bias_rw, still.process.accel_bias_rw),
        (0.0, 0.0)
    );
    let shipped = FilterTuning::for_sensor(&paper);
    assert_eq!(
        (shipped.process.gyro_bias_rw, shipped.process.accel_bias_rw),
        (VIBRATING_TOOL_GYRO_BIAS_RW, VIBRATING_TOOL_ACCEL_BIAS_RW)
    );
    let vibrating = VibrationParams {
        drilling_lateral_m_s: 5e-3,
        rest_m_s: 1e-3,
        ..VibrationParams::none()
    };
    assert_eq!(
        FilterTuning::for_tool(&paper, &vibrating).process,
        shipped.process
    );
}

#[test]
fn recorded_replay_removes_the_mean_adds_the_fixed_bias_and_refuses_another_rate() {
    use fogmwd::sensor::{FixedBias, RecordedNoise};
    let text = "# fogmwd recorded-noise v1\n# sample_rate_hz: 100\n".to_string()
        + fogmwd::sensor::recorded::COLUMNS
        + "\n0.01,10,0,0,0,0,9.8\n0.02,20,0,0,0,0,9.9\n0.03,30,0,0,0,0,10.0\n";
    let noise = RecordedNoise::parse(&text).unwrap();
    let bias = FixedBias::paper();
    let err = SensorModel::recorded(&noise, bias, 200.0).unwrap_err();
    assert!(err.to_string().contains("sample_rate_hz"), "{err}");
    let mut model = SensorModel::recorded(&noise, bias, 100.0).unwrap();
    let out: Vec<ImuSample> = (0..4).map(|k| model.apply(&still(k))).collect();
    // Row 1 minus the mean of 10, 20, 30 °/h is −10 °/h; then the fixed bias.
    assert!((out[0].gyro.x - (-10.0 * RAD_S_PER_DEG_H + bias.gyro.x)).abs() < 1e-15);
    assert!((out[2].accel.z - (0.1 + bias.accel.z)).abs() < 1e-12);
    // Three rows, four samples: the replay wrapped to its first row once.
    assert_eq!((out[3].gyro, out[3].accel), (out[0].gyro, out[0].accel));
    assert_eq!(model.recorded_wraps(), 1);
    // A non-uniform time column is refused with the row named.
    let bad = text.replace("0.03,", "0.035,");
    assert!(RecordedNoise::parse(&bad).unwrap_err().contains("row 3"));
}
