//! The read-out chain of the prototype (paper Fig. 3) and the temperature compensation (§2.1),
//! as specifications.

use fogmwd::sensor::params::STANDARD_GRAVITY_M_S2;
use fogmwd::sensor::temperature::six_position_ideal;
use fogmwd::sensor::{
    CalibrationRecorder, ImuSample, SensorErrorParams, SensorModel, TemperatureCompensation,
};
use nalgebra::Vector3;

const DT: f64 = 0.01;

/// The prototype with every random process off, so each test sees one effect alone.
fn noiseless_prototype() -> SensorErrorParams {
    let mut p = SensorErrorParams::prototype();
    for k in 0..3 {
        p.gyro[k].arw_deg_per_sqrt_h = 0.0;
        p.gyro[k].bias_instability_sigma_deg_per_h = 0.0;
        p.accel[k].vrw_m_per_s_per_sqrt_s = 0.0;
        p.accel[k].bias_instability_sigma_m_s2 = 0.0;
        p.accel[k].turn_on_bias_sigma_m_s2 = 0.0;
        p.gyro[k].rate_random_walk_deg_per_h_per_sqrt_h = 0.0;
        p.accel[k].acceleration_random_walk_m_s2_per_sqrt_h = 0.0;
    }
    p
}

fn sample(k: usize, gyro: Vector3<f64>, accel: Vector3<f64>) -> ImuSample {
    ImuSample {
        time: (k + 1) as f64 * DT,
        dt: DT,
        gyro,
        accel,
    }
}

#[test]
fn accelerations_beyond_15_g_are_clipped_and_flagged_on_that_axis_only() {
    let p = noiseless_prototype();
    let range = p.accel_range_g * STANDARD_GRAVITY_M_S2;
    let mut model = SensorModel::new(p, 1).unwrap();
    let within = model.apply(&sample(
        0,
        Vector3::zeros(),
        Vector3::new(0.0, 14.0 * 9.8, 0.0),
    ));
    assert!(!model.last_flags().any());
    assert!((within.accel.y - 14.0 * 9.8).abs() < 0.05 * 9.8);
    let beyond = model.apply(&sample(
        1,
        Vector3::zeros(),
        Vector3::new(0.0, 20.0 * 9.8, -1.0),
    ));
    let flags = model.last_flags();
    assert_eq!(flags.accel_saturated, [false, true, false]);
    // Clipped at the range, up to the scale-factor and bias errors that follow the clip.
    assert!(
        (beyond.accel.y - range).abs() < 0.01 * range,
        "{}",
        beyond.accel.y
    );
    let again = model.apply(&sample(
        2,
        Vector3::zeros(),
        Vector3::new(0.0, 30.0 * 9.8, -1.0),
    ));
    assert_eq!(
        again.accel.y, beyond.accel.y,
        "the output stays at the clip"
    );
    model.apply(&sample(3, Vector3::zeros(), Vector3::new(0.0, 1.0, -1.0)));
    assert!(
        !model.last_flags().any(),
        "flags describe the last sample only"
    );
}

#[test]
fn accelerometer_words_are_quantized_to_the_adc_step() {
    let p = noiseless_prototype();
    let acq = p.acquisition.unwrap();
    let mut model = SensorModel::new(p, 1).unwrap();
    // One A/D step in m/s² at the unit's scale factor and the chain's gain.
    let volts_per_m_s2 = 1e-3 * p.accel[0].scale_factor_ma_per_g / STANDARD_GRAVITY_M_S2
        * acq.sampling_resistor_ohm
        * acq.amplifier_gain;
    let lsb_m_s2 = 2.0 * acq.adc_full_scale_v / 2f64.powi(acq.adc_bits as i32) / volts_per_m_s2;
    // A slow ramp over many steps: the output changes in whole steps only.
    let mut outputs = Vec::new();
    for k in 0..400 {
        let a = 1.0 + k as f64 * 0.05 * lsb_m_s2;
        outputs.push(
            model
                .apply(&sample(k, Vector3::zeros(), Vector3::new(a, 0.0, 0.0)))
                .accel
                .x,
        );
    }
    let mut levels = outputs.clone();
    levels.dedup();
    assert!(
        levels.len() > 10 && levels.len() < 30,
        "{} levels",
        levels.len()
    );
    // The DSP decodes a word with the unit's nominal scale factor, so one word is one step of the
    // nominal chain whatever the true scale factor (its error acts on the signal, not the step).
    let sf = 1.0;
    for w in levels.windows(2) {
        let steps = (w[1] - w[0]) / (lsb_m_s2 * sf);
        assert!((steps - 1.0).abs() < 1e-6, "step of {steps} LSB");
    }
    // Quantization error stays within half a step of the unquantized chain.
    let mut fine = p;
    fine.acquisition.as_mut().unwrap().adc_bits = 32;
    let mut reference = SensorModel::new(fine, 1).unwrap();
    for (k, out) in outputs.iter().enumerate() {
        let a = 1.0 + k as f64 * 0.05 * lsb_m_s2;
        let r = reference.apply(&sample(k, Vector3::zeros(), Vector3::new(a, 0.0, 0.0)));
        assert!((out - r.accel.x).abs() <= 0.5 * lsb_m_s2 * sf * (1.0 + 1e-6));
    }
}

#[test]
fn fog_quantization_error_does_not_accumulate_in_angle() {
    let mut p = noiseless_prototype();
    // Constant bias and scale factor, so the expected angle is exact.
    p.temperature = None;
    let quantum_rad = (p.gyro_angle_quantum_arcsec / 3600.0).to_radians();
    let mut model = SensorModel::new(p, 1).unwrap();
    let rate = Vector3::new(0.37 * quantum_rad / DT, 0.0, 0.0);
    let mut angle = 0.0;
    let n = 10_000;
    for k in 0..n {
        let s = model.apply(&sample(k, rate, Vector3::zeros()));
        // Every output is a whole number of quanta.
        let counts = s.gyro.x * DT / quantum_rad;
        assert!((counts - counts.round()).abs() < 1e-6);
        angle += s.gyro.x * DT;
    }
    let sensed = model.current_scale_factor_errors().0.x;
    let want =
        rate.x * n as f64 * DT * (1.0 + sensed) + model.current_gyro_bias().x * n as f64 * DT;
    // The misalignment couples nothing here (only x turns); within one quantum after 10⁴ samples.
    assert!(
        (angle - want).abs() <= quantum_rad,
        "{} quanta off",
        (angle - want) / quantum_rad
    );
}

#[test]
fn multiplexer_skew_delays_x_by_two_offsets_and_y_by_one() {
    let mut p = noiseless_prototype();
    p.accel_misalignment_rad = nalgebra::Matrix3::zeros();
    for a in p.accel.iter_mut() {
        a.constant_bias_m_s2 = 0.0;
        a.scale_factor_error_ppm = 0.0;
    }
    p.temperature = None;
    let offset = p.acquisition.unwrap().mux_channel_offset_s;
    let mut model = SensorModel::new(p, 1).unwrap();
    // The same ramp on all three channels: slope 2 m/s² per second.
    let slope = 2.0;
    let mut last = Vector3::zeros();
    for k in 0..200 {
        let t = (k + 1) as f64 * DT;
        let a = 1.0 + slope * t;
        last = model
            .apply(&sample(k, Vector3::zeros(), Vector3::repeat(a)))
            .accel;
    }
    let ideal = 1.0 + slope * 200.0 * DT;
    let lsb = 2.5e-5; // well above one A/D step (≈ 2.5e-6·g)
    assert!((last.z - ideal).abs() < lsb, "z is read at the frame time");
    assert!(
        (ideal - last.y - slope * offset).abs() < lsb,
        "y lags one offset"
    );
    assert!(
        (ideal - last.x - 2.0 * slope * offset).abs() < lsb,
        "x lags two offsets"
    );
    // No skew without the acquisition chain.
    let mut direct = noiseless_prototype();
    direct.acquisition = None;
    direct.temperature = None;
    direct.accel_misalignment_rad = nalgebra::Matrix3::zeros();
    for a in direct.accel.iter_mut() {
        a.constant_bias_m_s2 = 0.0;
        a.scale_factor_error_ppm = 0.0;
    }
    let mut model = SensorModel::new(direct, 1).unwrap();
    let mut out = Vector3::zeros();
    for k in 0..200 {
        let a = 1.0 + slope * (k + 1) as f64 * DT;
        out = model
            .apply(&sample(k, Vector3::zeros(), Vector3::repeat(a)))
            .accel;
    }
    assert!((out.x - out.z).abs() < 1e-12);
}

/// Runs the prototype on a six-position table for `duration_s`, recording 1 s calibration rows,
/// and returns the rows plus, per second, the true temperatures and the readings.
#[allow(clippy::type_complexity)]
fn six_position_run(
    params: SensorErrorParams,
    seed: u64,
    duration_s: f64,
    dwell_s: f64,
) -> (
    Vec<fogmwd::sensor::CalibrationRow>,
    Vec<([f64; 6], [f64; 6])>,
) {
    let mut model = SensorModel::new(params, seed).unwrap();
    let mut rec = CalibrationRecorder::new(100);
    let mut truth = Vec::new();
    let n = (duration_s / DT).round() as usize;
    for k in 0..n {
        let ideal = six_position_ideal((k + 1) as f64 * DT, DT, dwell_s);
        let raw = model.apply(&ideal);
        let t = model.temperature_readings_c().unwrap();
        rec.push(&raw, &ideal, &t);
        if (k + 1) % 100 == 0 {
            truth.push((model.true_temperatures_c().unwrap(), t));
        }
    }
    (rec.rows().to_vec(), truth)
}

/// Residual fraction (RMS after / RMS before) of the temperature-induced accelerometer bias and
/// scale-factor error per axis, on a held-out run, after the regression of a calibration run.
fn held_out_residuals() -> [(f64, f64); 3] {
    // Calibration: power-on at 25 °C, 3 h of self-heating on a six-position table.
    let calibration = SensorErrorParams::prototype();
    let (rows, _) = six_position_run(calibration, 100, 3.0 * 3600.0, 60.0);
    let comp = TemperatureCompensation::fit(&rows).unwrap();
    // Held out: another unit power-on (seed), a cooler start, faster and larger warm-up, a
    // steeper ramp and another dwell pattern.
    let mut held_out = SensorErrorParams::prototype();
    let t = held_out.temperature.as_mut().unwrap();
    t.ambient_c = 22.0;
    t.ramp_c_per_h = 1.5;
    for i in 0..6 {
        t.self_heating_rise_c[i] *= 1.2;
        t.self_heating_time_constant_s[i] *= 0.8;
    }
    let reference_c = t.reference_c;
    let p0 = SensorErrorParams::prototype();
    let (_, truth) = six_position_run(held_out, 200, 2.0 * 3600.0, 90.0);
    // Temperature-induced part: relative to the reference temperature; the compensation's part is
    // its model minus its value with every sensor at the reference.
    let at_ref = [reference_c; 6];
    let (b_ref, s_ref) = comp.accel_bias_and_scale(&at_ref);
    let g = STANDARD_GRAVITY_M_S2;
    let mut out = [(0.0, 0.0); 3];
    for k in 0..3 {
        let a = &p0.accel[k];
        let (mut before_b, mut after_b, mut before_s, mut after_s) = (0.0, 0.0, 0.0, 0.0);
        for (true_c, readings) in &truth {
            // The drift the model injected (Table 1 coefficients times the true ΔT of the
            // accelerometer's location), against what the regression predicts from the readings.
            let dt_c = true_c[3 + k] - reference_c;
            let drift_b = a.bias_temperature_coefficient_ug_per_c * 1e-6 * g * dt_c;
            let drift_s = a.scale_factor_temperature_coefficient_ppm_per_c * 1e-6 * dt_c;
            let (b, s) = comp.accel_bias_and_scale(readings);
            before_b += drift_b * drift_b;
            after_b += (drift_b - (b[k] - b_ref[k])).powi(2);
            before_s += drift_s * drift_s;
            after_s += (drift_s - (s[k] - s_ref[k])).powi(2);
        }
        out[k] = ((after_b / before_b).sqrt(), (after_s / before_s).sqrt());
        eprintln!(
            "accel {k}: residual temperature-induced bias {:.2} %, scale factor {:.2} %",
            100.0 * out[k].0,
            100.0 * out[k].1
        );
    }
    out
}

#[test]
fn temperature_regression_removes_at_least_95_percent_of_the_drift_on_a_held_out_run() {
    for (k, (rb, rs)) in held_out_residuals().into_iter().enumerate() {
        println!(
            "axis {k}: temperature-induced residual after compensation: bias {:.2} %, scale factor {:.2} %",
            100.0 * rb,
            100.0 * rs
        );
        assert!(rb < 0.05, "axis {k}: bias residual {:.1} %", 100.0 * rb);
        assert!(
            rs < 0.05,
            "axis {k}: scale-factor residual {:.1} %",
            100.0 * rs
        );
    }
}
