//! The reliability defects of the FMU, each reproduced: a call that could run for ever, and
//! saved states that passed the checksum but killed the instance later. Each test failed
//! before the bound or the validation it checks existed (a state was accepted, a step ran).

mod support;

use std::time::Instant;
use support::{edited_state, Fmu};
use FogMwd::*;

/// Replaces the node at `path` (map keys and array indices) of a saved state's CBOR payload with
/// `value`, reseals the bytes (new length and checksum) and returns them.
fn with_node(bytes: &[u8], path: &[&str], value: ciborium::Value) -> Vec<u8> {
    let (header, payload) = fmi2::state::split_payload::<model::Model>(bytes).unwrap();
    let mut root: ciborium::Value = ciborium::from_reader(payload).unwrap();
    let mut node = &mut root;
    for key in path {
        node = match node {
            ciborium::Value::Map(m) => {
                &mut m
                    .iter_mut()
                    .find(|(k, _)| k.as_text() == Some(key))
                    .unwrap_or_else(|| panic!("no field {key}"))
                    .1
            }
            ciborium::Value::Array(a) => &mut a[key.parse::<usize>().unwrap()],
            other => panic!("{key}: not a map or array: {other:?}"),
        };
    }
    *node = value;
    let mut out = Vec::new();
    ciborium::into_writer(&root, &mut out).unwrap();
    fmi2::state::reseal(header, &out)
}

/// An instance in external-input mode with synthetic noise, after `steps` steps of 10 ms.
fn external(steps: usize) -> Fmu {
    let fmu = Fmu::new();
    fmu.initialize(0, 2, 1_000_000);
    for k in 0..steps {
        assert_eq!(fmi2DoStep(fmu.c, k as f64 * 0.01, 0.01, fmi2False), fmi2OK);
    }
    fmu
}

/// The instance refuses `bytes` with fmi2Error, says why (containing `why`), and still steps.
fn refused(bytes: &[u8], why: &str) {
    let fmu = external(2);
    let t = fmu.time().unwrap();
    let status = fmu.restore(bytes);
    let message = fmu.last_message();
    assert_eq!(status, fmi2Error, "accepted; last message: {message}");
    assert!(message.contains(why), "{message:?} does not say {why:?}");
    assert_eq!(fmu.time(), Some(t));
    assert_eq!(fmi2DoStep(fmu.c, t, 0.01, fmi2False), fmi2OK);
    assert_eq!(fmu.get_everything(), fmi2OK);
}

#[test]
fn a_huge_step_with_external_inputs_is_refused_at_once() {
    let fmu = external(1);
    for h in [1e12, 1e300, 1e5] {
        let start = Instant::now();
        assert_eq!(fmi2DoStep(fmu.c, 0.01, h, fmi2False), fmi2Error);
        assert!(
            start.elapsed().as_secs_f64() < 0.5,
            "h = {h}: {:?}",
            start.elapsed()
        );
        let m = fmu.last_message();
        assert!(m.contains(&format!("communicationStepSize = {h}")), "{m}");
        assert!(m.contains("step.maxSamples = 1000000"), "{m}");
    }
    // Nothing was integrated; the instance steps on from where it was.
    assert_eq!(fmu.get_integer("samples"), 1);
    assert_eq!(fmi2DoStep(fmu.c, 0.01, 0.01, fmi2False), fmi2OK);
    assert_eq!(fmu.get_integer("samples"), 2);
}

#[test]
fn the_step_bound_is_a_parameter() {
    let fmu = Fmu::new();
    fmu.initialize(0, 0, 100);
    // 100 samples at 100 Hz is the limit: 1 s is accepted, 1.01 s is not.
    assert_eq!(fmi2DoStep(fmu.c, 0.0, 1.0, fmi2False), fmi2OK);
    assert_eq!(fmi2DoStep(fmu.c, 1.0, 1.01, fmi2False), fmi2Error);
    assert!(fmu.last_message().contains("h up to 1 s"));
    assert_eq!(fmu.get_integer("samples"), 100);
    let fresh = Fmu::new();
    assert_eq!(fresh.set_integer("step.maxSamples", 0), fmi2Error);
    assert_eq!(fresh.set_integer("step.maxSamples", 100_000_001), fmi2Error);
    assert!(fresh.last_message().contains("step.maxSamples"));
}

#[test]
fn the_built_in_trajectory_still_ends_a_long_step_with_discard() {
    // The run ends with the trajectory: a step past its end costs its remaining samples only.
    let fmu = Fmu::new();
    assert_eq!(fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(fmu.c), fmi2OK);
    assert_eq!(fmu.set_real("plan.duration", 2.0), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(fmu.c), fmi2OK);
    assert_eq!(fmi2DoStep(fmu.c, 0.0, 1e300, fmi2False), fmi2Discard);
    assert_eq!(fmu.get_integer("samples"), 200);
}

#[test]
fn a_state_whose_time_is_far_ahead_of_its_model_is_refused() {
    let bytes = external(2).serialize();
    let t = 0.02 + 3e6;
    refused(
        &with_node(&bytes, &["time"], ciborium::Value::Float(t)),
        "time = 3000000.02 s",
    );
}

#[test]
fn a_state_with_a_tiny_sample_period_is_refused() {
    let bytes = external(2).serialize();
    refused(
        &with_node(&bytes, &["model", "dt"], ciborium::Value::Float(1e-300)),
        "model dt = 1e-300 s",
    );
}

#[test]
fn a_state_without_real_values_is_refused() {
    let bytes = external(2).serialize();
    refused(
        &with_node(&bytes, &["values", "real"], ciborium::Value::Array(vec![])),
        "values.real has 0 entries",
    );
}

#[test]
fn a_state_whose_noise_stream_points_past_its_block_is_refused() {
    let bytes = external(2).serialize();
    let path = [
        "model",
        "sensor",
        "Model",
        "source",
        "Synthetic",
        "gyro_gm",
        "0",
        "noise",
        "next",
    ];
    refused(
        &with_node(&bytes, &path, ciborium::Value::Integer(45_000.into())),
        "normal stream position 45000",
    );
}

#[test]
fn a_state_with_a_negative_accelerometer_range_is_refused() {
    let bytes = external(2).serialize();
    let path = ["model", "sensor", "Model", "params", "accel_range_g"];
    refused(
        &with_node(&bytes, &path, ciborium::Value::Float(-1.0)),
        "accel_range_g",
    );
}

#[test]
fn a_state_in_step_complete_without_a_model_is_refused() {
    let bytes = external(2).serialize();
    refused(
        &with_node(&bytes, &["model"], ciborium::Value::Null),
        "no model in state StepComplete",
    );
}

#[test]
fn a_state_with_a_parameter_out_of_range_is_refused() {
    // `values.real[sampleRate]` as fmi2SetReal would refuse it.
    let bytes = external(2).serialize();
    let vr = value_reference("sampleRate").unwrap().to_string();
    refused(
        &with_node(
            &bytes,
            &["values", "real", &vr],
            ciborium::Value::Float(0.0),
        ),
        "invalid sampleRate: 0",
    );
}

#[test]
fn valid_states_of_every_source_and_noise_are_accepted_and_step_on() {
    for which in 0..9 {
        let bytes = support::reference_state(which);
        let fmu = Fmu::new();
        fmu.initialize(0, 2, 1_000_000);
        assert_eq!(
            fmu.restore(&bytes),
            fmi2OK,
            "{which}: {}",
            fmu.last_message()
        );
        let t = fmu.time().unwrap();
        assert_eq!(fmi2DoStep(fmu.c, t, 0.01, fmi2False), fmi2OK);
        // An unedited payload decoded and resealed is accepted as the same state. (Not always
        // the same bytes: serde writes a flattened struct as an indefinite-length CBOR map,
        // the generic re-encoding as a definite-length one.)
        let again = Fmu::new();
        again.initialize(0, 2, 1_000_000);
        assert_eq!(
            again.restore(&edited_state(&bytes, &[])),
            fmi2OK,
            "{which} resealed: {}",
            again.last_message()
        );
        assert_eq!(again.time(), Some(t), "{which} resealed");
    }
}
