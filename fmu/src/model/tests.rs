//! Tests of the model's variable table against the core's defaults.

use super::*;

/// The table's start values are the core's defaults (the paper's setup): a change of a core
/// default must show up here, not silently make the FMU differ from `fogmwd simulate`.
/// When this fails after a change of a core default, update the start value in
/// fmu/src/variables.rs and regenerate: FOGMWD_WRITE_MODEL_DESCRIPTION=1 cargo test -p fogmwd-fmu.
#[test]
fn start_values_are_the_core_defaults() {
    let v = Values::start(crate::variables::VARIABLES);
    let t = FilterTuning::default();
    assert_eq!(v.r(vr::FILTER_RATE), t.filter_rate_hz);
    assert_eq!(v.r(vr::FILTER_ZUPT_SIGMA), t.zupt_sigma_m_s);
    assert_eq!(v.r(vr::FILTER_NHC_SIGMA), t.nhc_sigma_m_s);
    assert_eq!(v.r(vr::FILTER_TALLY_SIGMA), t.pipe_tally_sigma_m);
    assert_eq!(v.r(vr::FILTER_GATE_SCALE), t.gate_scale);
    let p = TrajectoryParams::default();
    assert_eq!(v.r(vr::INITIAL_LATITUDE), p.start_latitude_deg);
    assert_eq!(v.r(vr::INITIAL_LONGITUDE), p.start_longitude_deg);
    assert_eq!(v.r(vr::INITIAL_HEIGHT), p.start_height_m);
    assert_eq!(v.r(vr::INITIAL_INCLINATION), p.start_inclination_deg);
    assert_eq!(v.r(vr::INITIAL_AZIMUTH), p.start_azimuth_deg);
    assert_eq!(v.r(vr::INITIAL_TOOLFACE), p.start_toolface_deg);
    assert_eq!(v.r(vr::PIPE_LENGTH), p.pipe_length_m);
    assert_eq!(v.r(vr::DURATION), p.duration_s);
    assert_eq!(v.r(vr::SAMPLE_RATE), p.sample_rate_hz);
    let s = SensorErrorParams::paper();
    let b = FixedBias::paper();
    let arw = [vr::GYRO_ARW_X, vr::GYRO_ARW_Y, vr::GYRO_ARW_Z];
    let bi = [vr::GYRO_BI_X, vr::GYRO_BI_Y, vr::GYRO_BI_Z];
    let vrw = [vr::ACCEL_VRW_X, vr::ACCEL_VRW_Y, vr::ACCEL_VRW_Z];
    for k in 0..3 {
        assert_eq!(v.r(arw[k]), s.gyro[k].arw_deg_per_sqrt_h);
        assert_eq!(v.r(bi[k]), s.gyro[k].bias_instability_sigma_deg_per_h);
        assert_eq!(v.r(vr::GYRO_BI_TIME), s.gyro[k].bias_correlation_time_s);
        assert_eq!(v.r(vrw[k]), s.accel[k].vrw_m_per_s_per_sqrt_s);
        assert_eq!(v.r(vr::GYRO_BIAS), s.gyro[k].constant_bias_deg_per_h);
        assert_eq!(v.r(vr::ACCEL_BIAS), s.accel[k].constant_bias_m_s2);
        assert_eq!(deg_h_to_rad_s(v.r(vr::GYRO_BIAS)), b.gyro[k]);
        assert_eq!(v.r(vr::ACCEL_BIAS), b.accel[k]);
    }
}

/// The external mode in a field hole: the sensors' vibration response is drawn (unless the
/// inputs are raw readings) and the filter carries its field states; the ideal hole has neither.
#[test]
fn the_external_mode_takes_the_field_hole() {
    let external = |scenario: i32, sensor: bool| {
        let mut v = Values::start(crate::variables::VARIABLES);
        v.integer[vr::SOURCE as usize] = 0;
        v.integer[vr::SCENARIO as usize] = scenario;
        v.boolean[vr::SENSOR_ENABLED as usize] = sensor;
        Model::new(&v, None, 0.0).unwrap()
    };
    let drawn = |m: &Model| {
        matches!(
            m.source,
            Source::External {
                sensitivity: Some(_)
            }
        )
    };
    let field = external(1, true);
    assert!(drawn(&field));
    assert!(field.engine.field_gyro_g().is_some());
    let raw = external(1, false);
    assert!(!drawn(&raw));
    assert!(raw.engine.field_gyro_g().is_some());
    let ideal = external(0, true);
    assert!(!drawn(&ideal));
    assert!(ideal.engine.field_gyro_g().is_none());
}
