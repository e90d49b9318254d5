//! The C ABI called from Rust: the state table and the logger (the fmpy tests in
//! tests/python/test_fmu.py cover the rest through a real importer).

use std::ffi::{c_char, CStr};
use std::sync::Mutex;
use FogMwd::*;

mod support;
use support::{callbacks, instantiate};

#[test]
fn illegal_call_sequence_returns_error_and_logs() {
    let log = Mutex::new(Vec::new());
    let cb = callbacks(&log);
    let c = instantiate("test", &cb);
    assert_eq!(fmi2DoStep(c, 0.0, 0.01, fmi2True), fmi2Error);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2Error);
    assert_eq!(fmi2Terminate(c), fmi2Error);
    {
        let log = log.lock().unwrap();
        assert_eq!(log.len(), 3);
        assert!(log[0].1.starts_with("fmi2DoStep: illegal call sequence"));
        assert!(log[1]
            .1
            .starts_with("fmi2ExitInitializationMode: illegal call sequence"));
        assert!(log[2].1.starts_with("fmi2Terminate: illegal call sequence"));
    }
    // Nothing changed: the normal sequence still works.
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
    assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
    assert_eq!(fmi2DoStep(c, 0.0, 0.05, fmi2True), fmi2OK);
    let vr = [value_reference("samples").unwrap()];
    let mut n = [0];
    assert_eq!(
        unsafe { fmi2GetInteger(c, vr.as_ptr(), 1, n.as_mut_ptr()) },
        fmi2OK
    );
    assert_eq!(n, [5]);
    assert_eq!(fmi2Terminate(c), fmi2OK);
    assert_eq!(fmi2DoStep(c, 0.05, 0.01, fmi2True), fmi2Error);
    assert_eq!(fmi2Reset(c), fmi2OK);
    assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn version_and_platform_are_fmi_2_0() {
    let v = unsafe { CStr::from_ptr(fmi2GetVersion() as *const c_char) };
    assert_eq!(v.to_str().unwrap(), "2.0");
    let p = unsafe { CStr::from_ptr(fmi2GetTypesPlatform() as *const c_char) };
    assert_eq!(p.to_str().unwrap(), "default");
}
