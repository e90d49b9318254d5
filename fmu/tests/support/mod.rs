//! An in-process FMI importer over the real `fmi2*` functions, and the bodies of the FMU's fuzz
//! targets. One copy serves both: `cargo fuzz` (fuzz/fuzz_targets/fmu_*.rs include this file)
//! for the long runs, and `fmu/tests/fuzz_corpora.rs` for the committed corpora and a short
//! deterministic mutation run in every `cargo test`.
//!
//! What every target asserts: no call returns `fmi2Fatal` (a panic caught at the ABI is still a
//! lost instance), no call takes longer than [`CALL_BUDGET`], a refused call leaves the instance
//! usable, and (call sequences) every call outside its states is refused by the state table.
#![allow(dead_code, non_upper_case_globals)]

use std::ffi::{CStr, CString};
use std::sync::Mutex;
use std::time::{Duration, Instant};
use FogMwd::variables::Ty;
use FogMwd::*;

/// The most one call may take here (the default `step.maxSamples` bound costs about 2 s on a
/// loaded machine; the targets lower it so that a step costs milliseconds).
pub const CALL_BUDGET: Duration = Duration::from_secs(10);

/// `step.maxSamples` in the targets: the refusal of a long step is what is exercised, cheaply.
pub const TARGET_MAX_SAMPLES: i32 = 2_000;

/// What the logger callback records: each message with its status.
pub type Log = Mutex<Vec<(fmi2Status, String)>>;

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    message: fmi2String,
) {
    let log = &*(env as *const Log);
    let text = CStr::from_ptr(message).to_string_lossy().into_owned();
    let mut log = log.lock().unwrap();
    if log.len() > 64 {
        log.remove(0);
    }
    log.push((status, text));
}

/// One instance with its logger.
pub struct Fmu {
    pub c: fmi2Component,
    log: Box<Log>,
    _cb: Box<fmi2CallbackFunctions>,
}

/// Callbacks whose logger appends to `log` (which must outlive the instance).
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    // The logger type is C-variadic, which stable Rust cannot define; a function taking the five
    // fixed arguments is called the same way on the platforms we build for (x86-64 System V).
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
    );
    type Variadic = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    );
    // SAFETY: same fixed arguments and C calling convention (see above).
    let logger = unsafe { std::mem::transmute::<Fixed, Variadic>(record as Fixed) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut _,
    }
}

/// A co-simulation instance of FogMwd with these callbacks (the caller keeps them alive).
pub fn instantiate(instance_name: &str, cb: &fmi2CallbackFunctions) -> fmi2Component {
    let name = CString::new(instance_name).unwrap();
    let guid = CString::new(variables::guid()).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            cb,
            fmi2False,
            fmi2False,
        )
    };
    assert!(!c.is_null());
    c
}

impl Fmu {
    pub fn new() -> Fmu {
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let cb = Box::new(callbacks(&log));
        let c = instantiate("fuzz", &cb);
        Fmu { c, log, _cb: cb }
    }

    /// The last message logged.
    pub fn last_message(&self) -> String {
        let log = self.log.lock().unwrap();
        log.last().map(|m| m.1.clone()).unwrap_or_default()
    }

    pub fn set_integer(&self, name: &str, x: i32) -> fmi2Status {
        let vr = [value_reference(name).unwrap()];
        unsafe { fmi2SetInteger(self.c, vr.as_ptr(), 1, [x].as_ptr()) }
    }

    pub fn set_real(&self, name: &str, x: f64) -> fmi2Status {
        let vr = [value_reference(name).unwrap()];
        unsafe { fmi2SetReal(self.c, vr.as_ptr(), 1, [x].as_ptr()) }
    }

    pub fn get_integer(&self, name: &str) -> i32 {
        let vr = [value_reference(name).unwrap()];
        let mut x = [0];
        assert_eq!(
            unsafe { fmi2GetInteger(self.c, vr.as_ptr(), 1, x.as_mut_ptr()) },
            fmi2OK
        );
        x[0]
    }

    /// Instantiated → step complete with `source` and `sensor.noise` set.
    pub fn initialize(&self, source: i32, noise: i32, max_samples: i32) {
        assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(self.c), fmi2OK);
        assert_eq!(self.set_integer("source", source), fmi2OK);
        assert_eq!(self.set_integer("sensor.noise", noise.min(2)), fmi2OK);
        assert_eq!(self.set_integer("step.maxSamples", max_samples), fmi2OK);
        assert_eq!(
            fmi2ExitInitializationMode(self.c),
            fmi2OK,
            "{}",
            self.last_message()
        );
    }

    /// The current FMU state, serialized.
    pub fn serialize(&self) -> Vec<u8> {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut s) }, fmi2OK);
        let mut size = 0usize;
        assert_eq!(
            unsafe { fmi2SerializedFMUstateSize(self.c, s, &mut size) },
            fmi2OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            unsafe { fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr() as *mut _, size) },
            fmi2OK
        );
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, fmi2OK);
        bytes
    }

    /// Deserializes `bytes` and, when accepted, makes it the instance's state.
    pub fn restore(&self, bytes: &[u8]) -> fmi2Status {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        let status = timed("fmi2DeSerializeFMUstate", || unsafe {
            fmi2DeSerializeFMUstate(self.c, bytes.as_ptr() as *const _, bytes.len(), &mut s)
        });
        if status != fmi2OK {
            assert!(s.is_null());
            return status;
        }
        let set = unsafe { fmi2SetFMUstate(self.c, s) };
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut s) }, fmi2OK);
        set
    }

    /// Every getter over every variable of its type (an out-of-range index would panic here).
    pub fn get_everything(&self) -> fmi2Status {
        let n = variables::VARIABLES.len();
        let all: Vec<u32> = (0..n as u32).collect();
        let mut worst = fmi2OK;
        for ty in [Ty::Real, Ty::Integer, Ty::Boolean, Ty::String] {
            let vrs: Vec<u32> = all
                .iter()
                .copied()
                .filter(|&r| variables::VARIABLES[r as usize].ty == ty)
                .collect();
            let status = unsafe {
                match ty {
                    Ty::Real => {
                        let mut x = vec![0.0; vrs.len()];
                        fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr())
                    }
                    Ty::Integer => {
                        let mut x = vec![0; vrs.len()];
                        fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr())
                    }
                    Ty::Boolean => {
                        let mut x = vec![0; vrs.len()];
                        fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr())
                    }
                    Ty::String => {
                        let mut x = vec![std::ptr::null(); vrs.len()];
                        fmi2GetString(self.c, vrs.as_ptr(), vrs.len(), x.as_mut_ptr())
                    }
                }
            };
            worst = worst.max(status);
        }
        worst
    }

    /// The time the instance has reached (`fmi2LastSuccessfulTime`), if it can say.
    pub fn time(&self) -> Option<f64> {
        let mut t = 0.0;
        (unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) } == fmi2OK)
            .then_some(t)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) };
    }
}

/// Runs one call, asserting that it neither is fatal nor overruns [`CALL_BUDGET`].
pub fn timed(what: &str, call: impl FnOnce() -> fmi2Status) -> fmi2Status {
    let start = Instant::now();
    let status = call();
    let took = start.elapsed();
    assert!(took < CALL_BUDGET, "{what} took {took:?}");
    assert_ne!(status, fmi2Fatal, "{what} returned fmi2Fatal");
    status
}

/// After an accepted state: a step, the getters and a new serialization must all work (the
/// instance is usable whatever state it was given). After a refused one, the instance's own
/// state is unchanged: it still steps.
fn exercise(fmu: &Fmu, accepted: bool) {
    let t = fmu.time();
    if let Some(t) = t {
        let s = timed("fmi2DoStep", || fmi2DoStep(fmu.c, t, 0.01, fmi2False));
        if !accepted {
            assert_eq!(s, fmi2OK, "{}", fmu.last_message());
        }
    }
    timed("get*", || fmu.get_everything());
    fmu.serialize();
}

/// Target `fmu_state_bytes`: arbitrary bytes given to `fmi2DeSerializeFMUstate`.
pub fn state_bytes(data: &[u8]) {
    let fmu = Fmu::new();
    fmu.initialize(0, 2, TARGET_MAX_SAMPLES);
    let status = fmu.restore(data);
    assert!(status == fmi2OK || status == fmi2Error);
    exercise(&fmu, status == fmi2OK);
}

/// The valid states the CBOR-aware target edits: one per source (external, built-in, frames)
/// and sensor noise (none, biases, synthetic), each after a few steps.
pub fn reference_state(which: u8) -> Vec<u8> {
    let fmu = Fmu::new();
    let source = i32::from(which % 3);
    let noise = i32::from(which / 3 % 3);
    fmu.initialize(source, noise, TARGET_MAX_SAMPLES);
    let mut t = 0.0;
    for _ in 0..3 {
        assert_eq!(fmi2DoStep(fmu.c, t, 0.05, fmi2False), fmi2OK);
        t += 0.05;
    }
    fmu.serialize()
}

/// A small byte reader for the targets' structured inputs.
pub struct Bytes<'a>(pub &'a [u8]);

impl Bytes<'_> {
    pub fn u8(&mut self) -> u8 {
        match self.0.split_first() {
            Some((&b, rest)) => {
                self.0 = rest;
                b
            }
            None => 0,
        }
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

/// Values a CBOR edit puts in place of a node: the boundaries the validators must hold.
fn replacement(b: &mut Bytes) -> ciborium::Value {
    use ciborium::Value as V;
    match b.u8() % 16 {
        0 => V::Null,
        1 => V::Integer(0.into()),
        2 => V::Integer((-1).into()),
        3 => V::Integer(45_000.into()),
        4 => V::Integer(u64::MAX.into()),
        5 => V::Float(f64::NAN),
        6 => V::Float(1e300),
        7 => V::Float(-1.0),
        8 => V::Float(1e-300),
        9 => V::Array(vec![]),
        10 => V::Map(vec![]),
        11 => V::Text(String::new()),
        12 => V::Bool(true),
        13 => V::Float(3e6),
        14 => V::Integer(i64::from(b.u32() as i32).into()),
        _ => V::Float(f64::from_bits(
            u64::from(b.u32()) << 32 | u64::from(b.u32()),
        )),
    }
}

/// Visits the nodes in pre-order and edits node number `target`; false if there are fewer.
fn edit_node(v: &mut ciborium::Value, target: &mut usize, b: &mut Bytes) -> bool {
    use ciborium::Value as V;
    if *target == 0 {
        match (b.u8() % 4, &mut *v) {
            // Shorten a sequence or drop a field.
            (0, V::Array(a)) if !a.is_empty() => {
                a.pop();
            }
            (0, V::Map(m)) if !m.is_empty() => {
                let k = b.u8() as usize % m.len();
                m.remove(k);
            }
            // Move a number a little, or by a lot.
            (1, V::Float(x)) => *x += 3e6,
            (1, V::Integer(i)) => *i = (i128::from(*i) + 45_000).try_into().unwrap_or(0.into()),
            (2, V::Float(x)) => *x = -*x,
            _ => *v = replacement(b),
        }
        return true;
    }
    *target -= 1;
    match v {
        V::Array(a) => a.iter_mut().any(|x| edit_node(x, target, b)),
        V::Map(m) => m.iter_mut().any(|(_, x)| edit_node(x, target, b)),
        V::Tag(_, x) => edit_node(x, target, b),
        _ => false,
    }
}

fn count_nodes(v: &ciborium::Value) -> usize {
    use ciborium::Value as V;
    1 + match v {
        V::Array(a) => a.iter().map(count_nodes).sum(),
        V::Map(m) => m.iter().map(|(_, x)| count_nodes(x)).sum(),
        V::Tag(_, x) => count_nodes(x),
        _ => 0,
    }
}

/// `bytes` (a valid state) with `edits` applied to its CBOR payload, resealed so that the
/// checksum passes.
pub fn edited_state(bytes: &[u8], data: &[u8]) -> Vec<u8> {
    let (header, payload) = fmi2::state::split_payload::<FogMwd::model::Model>(bytes).unwrap();
    let mut value: ciborium::Value = ciborium::from_reader(payload).unwrap();
    let mut b = Bytes(data);
    let n = count_nodes(&value);
    let edits = 1 + b.u8() % 4;
    for _ in 0..edits {
        if b.is_empty() {
            break;
        }
        let mut target = b.u32() as usize % n;
        edit_node(&mut value, &mut target, &mut b);
    }
    let mut out = Vec::new();
    ciborium::into_writer(&value, &mut out).unwrap();
    fmi2::state::reseal(header, &out)
}

/// Target `fmu_state_cbor`: CBOR-aware edits of a valid state behind a valid header.
pub fn state_cbor(data: &[u8], references: &[Vec<u8>]) {
    let Some((&which, edits)) = data.split_first() else {
        return;
    };
    let bytes = edited_state(&references[which as usize % references.len()], edits);
    state_bytes(&bytes);
}

/// Communication step sizes a call sequence uses: ordinary, long, refused.
const STEPS: [f64; 10] = [
    0.01,
    0.05,
    0.5,
    1.0,
    150.0,
    1e4,
    1e12,
    1e300,
    -1.0,
    f64::NAN,
];

/// Target `fmu_calls`: a random sequence of FMI calls on one instance, with the FMI 2.0 state
/// table (§4.2.4) as the oracle: a call outside its states must return fmi2Error and change
/// nothing; no call may be fatal or overrun its budget.
pub fn call_sequence(data: &[u8]) {
    let fmu = Fmu::new();
    let mut b = Bytes(data);
    let mut state = State::Instantiated;
    let mut saved: Vec<(fmi2FMUstate, State)> = Vec::new();
    let mut t = 0.0f64;
    let mut calls = 0;
    while !b.is_empty() && calls < 64 {
        calls += 1;
        let op = b.u8() % 16;
        let (name, status) = match op {
            0 => (
                "fmi2SetupExperiment",
                fmi2SetupExperiment(fmu.c, 0, 0.0, 0.0, 0, 0.0),
            ),
            1 => (
                "fmi2EnterInitializationMode",
                fmi2EnterInitializationMode(fmu.c),
            ),
            2 => {
                // Bound the work of every step before the model is built.
                fmu.set_integer("step.maxSamples", TARGET_MAX_SAMPLES);
                (
                    "fmi2ExitInitializationMode",
                    fmi2ExitInitializationMode(fmu.c),
                )
            }
            3..=5 => {
                let h = STEPS[b.u8() as usize % STEPS.len()];
                let s = timed("fmi2DoStep", || fmi2DoStep(fmu.c, t, h, fmi2False));
                if s == fmi2OK {
                    t += h;
                }
                ("fmi2DoStep", s)
            }
            6 => ("fmi2Terminate", fmi2Terminate(fmu.c)),
            7 => ("fmi2Reset", fmi2Reset(fmu.c)),
            8 => {
                let (name, x) = match b.u8() % 4 {
                    0 => ("source", i32::from(b.u8() % 4)),
                    1 => ("sensor.noise", i32::from(b.u8() % 4)),
                    2 => ("method", i32::from(b.u8() % 6)),
                    _ => ("step.maxSamples", i32::from(b.u8()) * 10),
                };
                ("fmi2SetInteger", fmu.set_integer(name, x))
            }
            9 => {
                let (name, x) = match b.u8() % 3 {
                    0 => ("sampleRate", [0.5, 100.0, 1e4, 2e4][b.u8() as usize % 4]),
                    1 => (
                        "imu.angularRate[1]",
                        [0.1, 25.0, f64::NAN][b.u8() as usize % 3],
                    ),
                    _ => ("plan.duration", [1.0, 2.0, 1e7][b.u8() as usize % 3]),
                };
                ("fmi2SetReal", fmu.set_real(name, x))
            }
            10 => {
                let mut s: fmi2FMUstate = std::ptr::null_mut();
                let status = unsafe { fmi2GetFMUstate(fmu.c, &mut s) };
                if status == fmi2OK {
                    saved.push((s, state));
                }
                ("fmi2GetFMUstate", status)
            }
            11 if !saved.is_empty() => {
                let (s, st) = saved[b.u8() as usize % saved.len()];
                let status = unsafe { fmi2SetFMUstate(fmu.c, s) };
                if status == fmi2OK {
                    state = st;
                    t = fmu.time().unwrap_or(0.0);
                }
                ("fmi2SetFMUstate", status)
            }
            12 if !saved.is_empty() => {
                // A round trip through the bytes must give a state that is accepted.
                let (s, _) = saved[b.u8() as usize % saved.len()];
                let mut size = 0usize;
                assert_eq!(
                    unsafe { fmi2SerializedFMUstateSize(fmu.c, s, &mut size) },
                    fmi2OK
                );
                let mut bytes = vec![0u8; size];
                assert_eq!(
                    unsafe { fmi2SerializeFMUstate(fmu.c, s, bytes.as_mut_ptr() as *mut _, size) },
                    fmi2OK
                );
                let mut back: fmi2FMUstate = std::ptr::null_mut();
                let status = unsafe {
                    fmi2DeSerializeFMUstate(fmu.c, bytes.as_ptr() as *const _, size, &mut back)
                };
                assert_eq!(
                    status,
                    fmi2OK,
                    "a saved state refused: {}",
                    fmu.last_message()
                );
                assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut back) }, fmi2OK);
                ("fmi2DeSerializeFMUstate", status)
            }
            13 => ("fmi2CancelStep", fmi2CancelStep(fmu.c)),
            14 => {
                let mut x = 0;
                let s = unsafe { fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut x) };
                ("fmi2GetBooleanStatus", s)
            }
            _ => ("fmi2GetReal", fmu.get_everything()),
        };
        assert_ne!(status, fmi2Fatal, "{name}: {}", fmu.last_message());
        let allowed = fmi2::allowed(name) & state as u32 != 0;
        if !allowed {
            assert_eq!(status, fmi2Error, "{name} allowed in {state:?}");
            assert!(fmu.last_message().contains("illegal call sequence"));
            continue;
        }
        state = match (name, status) {
            ("fmi2EnterInitializationMode", fmi2OK) => State::InitializationMode,
            ("fmi2ExitInitializationMode", fmi2OK) => State::StepComplete,
            ("fmi2DoStep", fmi2Discard) => State::StepFailed,
            ("fmi2Terminate", fmi2OK) => State::Terminated,
            ("fmi2Reset", fmi2OK) => {
                t = 0.0;
                State::Instantiated
            }
            _ => state,
        };
    }
    for (mut s, _) in saved {
        assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut s) }, fmi2OK);
    }
}
