//! The bodies of the 34 FMI 2.0 functions, generic over the [`Model`]; [`crate::export_fmi2!`]
//! exports one `extern "C"` wrapper per function. A component pointer is an [`Instance`] of the
//! one model type of the library that made it.

use crate::table::{lookup, Causality, Ty, Values, Var};
use crate::types::*;
use crate::{allowed, state, Model, Saved, State};
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;

/// One FMU instance.
pub struct Instance<M: Model> {
    name: CString,
    callbacks: fmi2CallbackFunctions,
    logging_on: bool,
    categories: u32,
    resources: Option<PathBuf>,
    sim: Saved<M>,
    /// Strings handed out by fmi2GetString, valid until the next call (§2.1.7).
    strings_out: Vec<CString>,
}

/// Log categories as bits, in the order of [`Model::LOG_CATEGORIES`].
fn all_categories<M: Model>() -> u32 {
    (1 << M::LOG_CATEGORIES.len()) - 1
}

/// Magic at the head of a heap FMU state, to refuse pointers that are not ours: the first eight
/// bytes of the model's serialized-state magic, so two FMUs in one process refuse each other's.
fn heap_magic<M: Model>() -> u64 {
    let m = M::STATE_MAGIC;
    u64::from_be_bytes([m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7]])
}

#[repr(C)]
struct StateBox<M: Model> {
    magic: u64,
    saved: Saved<M>,
}

impl<M: Model> Instance<M> {
    /// Sends one message through the importer's logger (FMI 2.0 §2.1.5): a call that does not
    /// return fmi2OK always says why; events only when logging is on for their category.
    pub fn log(&self, status: fmi2Status, category: &str, message: &str) {
        let wanted = match status {
            fmi2Warning | fmi2Discard | fmi2Error | fmi2Fatal => true,
            _ => {
                let bit = M::LOG_CATEGORIES
                    .iter()
                    .position(|(c, _)| *c == category)
                    .map_or(0, |i| 1 << i);
                self.logging_on && self.categories & bit != 0
            }
        };
        if !wanted {
            return;
        }
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let text =
            CString::new(message.replace('\0', " ").replace('%', "%%")).expect("NULs removed");
        let cat = CString::new(category).expect("static category");
        // SAFETY: the importer's logger, with NUL-terminated strings that outlive the call.
        unsafe {
            logger(
                self.callbacks.componentEnvironment,
                self.name.as_ptr(),
                status,
                cat.as_ptr(),
                text.as_ptr(),
            );
        }
    }

    fn error(&self, message: &str) -> fmi2Status {
        self.log(fmi2Error, "logStatusError", message);
        fmi2Error
    }

    fn discard(&self, message: &str) -> fmi2Status {
        self.log(fmi2Discard, "logStatusDiscard", message);
        fmi2Discard
    }
}

/// Turns the component pointer into the instance, checks the state table, and runs `body` with
/// panics caught (FMI 2.0 §2.1.3: fmi2Fatal when the instance is beyond repair).
fn with_instance<M: Model>(
    c: fmi2Component,
    function: &'static str,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Error;
    }
    // SAFETY: `c` came from fmi2Instantiate of this library (so of this model type) and is used
    // by one thread at a time (§2.1.4).
    let inst = unsafe { &mut *(c as *mut Instance<M>) };
    if allowed(function) & inst.sim.state as u32 == 0 {
        return inst.error(&format!(
            "{function}: illegal call sequence (not allowed in state {:?}; FMI 2.0 section 4.2.4)",
            inst.sim.state
        ));
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(status) => status,
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            inst.sim.state = State::Fatal;
            inst.log(
                fmi2Fatal,
                "logStatusFatal",
                &format!("{function}: internal error: {what}; the instance can only be freed"),
            );
            fmi2Fatal
        }
    }
}

/// Reads a C string argument; `None` for a null pointer or invalid UTF-8.
unsafe fn c_str<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        None
    } else {
        CStr::from_ptr(s).to_str().ok()
    }
}

/// The slice of `n` elements at `p`, or an error for a null pointer with `n > 0`.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts(p, n))
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        Some(std::slice::from_raw_parts_mut(p, n))
    }
}

/// `file:///a/b%20c/` → `/a/b c/` (RFC 8089, as importers give `fmuResourceLocation`, §2.1.6).
pub fn resource_dir(uri: &str) -> Option<PathBuf> {
    let rest = uri
        .strip_prefix("file://localhost")
        .or_else(|| uri.strip_prefix("file://"))
        .or_else(|| uri.strip_prefix("file:"))?;
    let bytes = rest.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let Ok(b) = u8::from_str_radix(std::str::from_utf8(&bytes[i + 1..i + 3]).ok()?, 16) {
                out.push(b);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    Some(PathBuf::from(String::from_utf8(out).ok()?))
}

// ======================= common functions (§2.1) =======================

static TYPES_PLATFORM: &[u8] = b"default\0";
static VERSION: &[u8] = b"2.0\0";

pub fn get_types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr() as *const c_char
}

pub fn get_version() -> *const c_char {
    VERSION.as_ptr() as *const c_char
}

/// FMI 2.0 §2.1.5: creates an instance; returns NULL (after logging) when it cannot.
///
/// # Safety
/// Pointers as in the FMI 2.0 standard: NUL-terminated strings, a valid callback struct.
pub unsafe fn instantiate<M: Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        let callbacks = *functions;
        let name = c_str(instanceName).unwrap_or("");
        let inst = Box::new(Instance::<M> {
            name: CString::new(name).unwrap_or_default(),
            callbacks,
            logging_on: loggingOn != fmi2False,
            categories: all_categories::<M>(),
            resources: c_str(fmuResourceLocation).and_then(resource_dir),
            sim: Saved::instantiated(),
            strings_out: Vec::new(),
        });
        if name.is_empty() {
            inst.error(
                "fmi2Instantiate: instanceName is null or empty (accepted: a non-empty string)",
            );
            return std::ptr::null_mut();
        }
        if fmuType != fmi2CoSimulation {
            inst.error(&format!(
                "fmi2Instantiate: fmuType = {fmuType} (accepted: fmi2CoSimulation = 1; this FMU has no model exchange)"
            ));
            return std::ptr::null_mut();
        }
        let guid = M::guid();
        if c_str(fmuGUID) != Some(guid.as_str()) {
            inst.error(&format!(
                "fmi2Instantiate: GUID {:?} does not match this binary's {guid} (the modelDescription.xml is from another build)",
                c_str(fmuGUID).unwrap_or("(null)")
            ));
            return std::ptr::null_mut();
        }
        Box::into_raw(inst) as fmi2Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` from [`instantiate`] of the same model, not used afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: created by Box::into_raw in instantiate; the importer frees it once.
        drop(Box::from_raw(c as *mut Instance<M>));
    }));
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", |inst: &mut Instance<M>| {
        let Some(cats) = slice(categories, nCategories) else {
            return inst.error("fmi2SetDebugLogging: categories is null with nCategories > 0");
        };
        let mut mask = 0;
        for &cat in cats {
            let Some(name) = c_str(cat) else {
                return inst.error("fmi2SetDebugLogging: a category is null");
            };
            match M::LOG_CATEGORIES.iter().position(|(c, _)| *c == name) {
                Some(i) => mask |= 1 << i,
                None => {
                    return inst.error(&format!(
                        "fmi2SetDebugLogging: unknown log category {name:?} (accepted: {})",
                        M::LOG_CATEGORIES
                            .iter()
                            .map(|c| c.0)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ))
                }
            }
        }
        inst.logging_on = loggingOn != fmi2False;
        // §2.1.5: nCategories = 0 means all categories; so does "logAll".
        let log_all = M::LOG_CATEGORIES
            .iter()
            .position(|(c, _)| *c == "logAll")
            .map_or(0, |i| 1 << i);
        inst.categories = if cats.is_empty() || mask & log_all != 0 {
            all_categories::<M>()
        } else {
            mask
        };
        fmi2OK
    })
}

pub fn setup_experiment<M: Model>(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetupExperiment", |inst: &mut Instance<M>| {
        if !startTime.is_finite() {
            return inst.error(&format!(
                "fmi2SetupExperiment: startTime = {startTime} (accepted: finite)"
            ));
        }
        if stopTimeDefined != fmi2False && !(stopTime.is_finite() && stopTime >= startTime) {
            return inst.error(&format!(
                "fmi2SetupExperiment: stopTime = {stopTime} (accepted: finite, at least startTime = {startTime})"
            ));
        }
        inst.sim.start_time = startTime;
        inst.sim.time = startTime;
        fmi2OK
    })
}

pub fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2EnterInitializationMode",
        |inst: &mut Instance<M>| {
            inst.sim.state = State::InitializationMode;
            fmi2OK
        },
    )
}

pub fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2ExitInitializationMode", |inst: &mut Instance<M>| {
        match M::initialize(
            &inst.sim.values,
            inst.resources.as_deref(),
            inst.sim.start_time,
        ) {
            Ok(model) => {
                model.write_outputs(&mut inst.sim.values);
                inst.sim.model = Some(model);
                inst.sim.state = State::StepComplete;
                fmi2OK
            }
            // The parameters stay settable: the instance remains in initialization mode.
            Err(e) => inst.error(&format!("fmi2ExitInitializationMode: {e}")),
        }
    })
}

pub fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Terminate", |inst: &mut Instance<M>| {
        inst.sim.state = State::Terminated;
        fmi2OK
    })
}

/// §2.1.6: back to the state right after fmi2Instantiate (start values, no simulation).
pub fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Reset", |inst: &mut Instance<M>| {
        inst.sim = Saved::instantiated();
        fmi2OK
    })
}

// ---- getting and setting values (§2.1.7) ----

fn unknown_vr<M: Model>(function: &str, vr: u32, ty: Ty) -> String {
    format!(
        "{function}: unknown value reference {vr} for type {ty:?} (accepted: the {ty:?} value references of modelDescription.xml, 0 to {})",
        M::VARIABLES.len() - 1
    )
}

/// May this variable be set now? (§4.2.4: fixed parameters until ExitInitializationMode,
/// inputs in any state where setting is allowed; outputs never.)
fn settable<M: Model>(inst: &Instance<M>, function: &str, var: &Var) -> Result<(), String> {
    match var.causality {
        Causality::Output => Err(format!(
            "{function}: {} is an output and cannot be set",
            var.name
        )),
        Causality::Parameter if inst.sim.state == State::StepComplete => Err(format!(
            "{function}: {} is a fixed parameter and cannot be set after initialization (FMI 2.0 section 4.2.4)",
            var.name
        )),
        _ => Ok(()),
    }
}

/// Checks every value reference first, then reads them all.
unsafe fn get<M: Model, C>(
    c: fmi2Component,
    function: &'static str,
    ty: Ty,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut C,
    read: impl Fn(&Values, usize) -> C,
) -> fmi2Status {
    with_instance(c, function, |inst: &mut Instance<M>| {
        let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
            return inst.error(&format!("{function}: vr or value is null with nvr > 0"));
        };
        for &r in vrs {
            if lookup(M::VARIABLES, r, ty).is_none() {
                return inst.error(&unknown_vr::<M>(function, r, ty));
            }
        }
        for (o, &r) in out.iter_mut().zip(vrs) {
            *o = read(&inst.sim.values, r as usize);
        }
        fmi2OK
    })
}

/// # Safety
/// FMI 2.0 pointers: `nvr` value references and as many values.
pub unsafe fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    get::<M, _>(c, "fmi2GetReal", Ty::Real, vr, nvr, value, |v, i| v.real[i])
}

/// # Safety
/// FMI 2.0 pointers: `nvr` value references and as many values.
pub unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    get::<M, _>(c, "fmi2GetInteger", Ty::Integer, vr, nvr, value, |v, i| {
        v.integer[i]
    })
}

/// # Safety
/// FMI 2.0 pointers: `nvr` value references and as many values.
pub unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    get::<M, _>(c, "fmi2GetBoolean", Ty::Boolean, vr, nvr, value, |v, i| {
        fmi2Boolean::from(v.boolean[i])
    })
}

/// # Safety
/// FMI 2.0 pointers: `nvr` value references and as many values.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2GetString", |inst: &mut Instance<M>| {
        let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
            return inst.error("fmi2GetString: vr or value is null with nvr > 0");
        };
        for &r in vrs {
            if lookup(M::VARIABLES, r, Ty::String).is_none() {
                return inst.error(&unknown_vr::<M>("fmi2GetString", r, Ty::String));
            }
        }
        inst.strings_out = vrs
            .iter()
            .map(|&r| CString::new(inst.sim.values.string[r as usize].clone()).unwrap_or_default())
            .collect();
        for (o, s) in out.iter_mut().zip(&inst.strings_out) {
            *o = s.as_ptr();
        }
        fmi2OK
    })
}

/// Checks every value first, then writes them all: a refused call changes nothing.
#[allow(clippy::too_many_arguments)]
unsafe fn set<M: Model, C>(
    c: fmi2Component,
    function: &'static str,
    ty: Ty,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const C,
    check: impl Fn(&Var, &C) -> Result<(), String>,
    store: impl Fn(&mut Values, usize, &C),
) -> fmi2Status {
    with_instance(c, function, |inst: &mut Instance<M>| {
        let (Some(vrs), Some(vals)) = (slice(vr, nvr), slice(value, nvr)) else {
            return inst.error(&format!("{function}: vr or value is null with nvr > 0"));
        };
        for (&r, x) in vrs.iter().zip(vals) {
            let Some(var) = lookup(M::VARIABLES, r, ty) else {
                return inst.error(&unknown_vr::<M>(function, r, ty));
            };
            if let Err(e) = settable(inst, function, var) {
                return inst.error(&e);
            }
            if let Err(e) = check(var, x) {
                return inst.error(&format!("{function}: {e}"));
            }
        }
        for (&r, x) in vrs.iter().zip(vals) {
            store(&mut inst.sim.values, r as usize, x);
        }
        fmi2OK
    })
}

/// # Safety
/// FMI 2.0 pointers: `nvr` value references and as many values.
pub unsafe fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    set::<M, _>(
        c,
        "fmi2SetReal",
        Ty::Real,
        vr,
        nvr,
        value,
        |var, x| M::check_real(var, *x),
        |v, i, x| v.real[i] = *x,
    )
}

/// # Safety
/// FMI 2.0 pointers: `nvr` value references and as many values.
pub unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    set::<M, _>(
        c,
        "fmi2SetInteger",
        Ty::Integer,
        vr,
        nvr,
        value,
        |var, x| M::check_integer(var, *x),
        |v, i, x| v.integer[i] = *x,
    )
}

/// # Safety
/// FMI 2.0 pointers: `nvr` value references and as many values.
pub unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    set::<M, c_int>(
        c,
        "fmi2SetBoolean",
        Ty::Boolean,
        vr,
        nvr,
        value,
        |_, _| Ok(()),
        |v, i, x| v.boolean[i] = *x != fmi2False,
    )
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2SetString", |inst: &mut Instance<M>| {
        let (Some(vrs), Some(vals)) = (slice(vr, nvr), slice(value, nvr)) else {
            return inst.error("fmi2SetString: vr or value is null with nvr > 0");
        };
        let mut strings = Vec::with_capacity(nvr);
        for (&r, &x) in vrs.iter().zip(vals) {
            let Some(var) = lookup(M::VARIABLES, r, Ty::String) else {
                return inst.error(&unknown_vr::<M>("fmi2SetString", r, Ty::String));
            };
            if let Err(e) = settable(inst, "fmi2SetString", var) {
                return inst.error(&e);
            }
            let Some(s) = c_str(x) else {
                return inst.error(&format!(
                    "fmi2SetString: {} is null or not UTF-8 (accepted: a UTF-8 string)",
                    var.name
                ));
            };
            strings.push(s.to_string());
        }
        for (&r, s) in vrs.iter().zip(strings) {
            inst.sim.values.string[r as usize] = s;
        }
        fmi2OK
    })
}

// ---- FMU state (§2.1.8) ----

/// Stores `saved` in the slot: overwritten in place when the slot holds a state of ours
/// (§2.1.8), a new heap state otherwise.
unsafe fn store_state<M: Model>(slot: *mut fmi2FMUstate, saved: Saved<M>) {
    let existing = *slot as *mut StateBox<M>;
    if !existing.is_null() && (*existing).magic == heap_magic::<M>() {
        (*existing).saved = saved;
    } else {
        *slot = Box::into_raw(Box::new(StateBox {
            magic: heap_magic::<M>(),
            saved,
        })) as fmi2FMUstate;
    }
}

/// # Safety
/// `FMUstate` points to a state slot (null or a state of this FMU).
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, FMUstate: *mut fmi2FMUstate) -> fmi2Status {
    with_instance(c, "fmi2GetFMUstate", |inst: &mut Instance<M>| {
        if FMUstate.is_null() {
            return inst.error("fmi2GetFMUstate: FMUstate is null");
        }
        store_state(FMUstate, inst.sim.clone());
        fmi2OK
    })
}

unsafe fn state_ref<'a, M: Model>(s: fmi2FMUstate) -> Option<&'a StateBox<M>> {
    let b = s as *const StateBox<M>;
    if b.is_null() || (*b).magic != heap_magic::<M>() {
        None
    } else {
        Some(&*b)
    }
}

/// # Safety
/// `FMUstate` from [`get_fmu_state`] or [`deserialize_fmu_state`].
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    with_instance(
        c,
        "fmi2SetFMUstate",
        |inst: &mut Instance<M>| match state_ref::<M>(FMUstate) {
            Some(b) => {
                inst.sim = b.saved.clone();
                fmi2OK
            }
            None => inst.error("fmi2SetFMUstate: FMUstate is null or not a state of this FMU"),
        },
    )
}

/// # Safety
/// `FMUstate` points to a state slot.
pub unsafe fn free_fmu_state<M: Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", |inst: &mut Instance<M>| {
        if FMUstate.is_null() || (*FMUstate).is_null() {
            return fmi2OK; // §2.1.8: freeing nothing is a no-op.
        }
        if state_ref::<M>(*FMUstate).is_none() {
            return inst.error("fmi2FreeFMUstate: not a state of this FMU");
        }
        let mut b = Box::from_raw(*FMUstate as *mut StateBox<M>);
        b.magic = 0; // a second free of the same pointer is then refused, not a double free
        drop(b);
        *FMUstate = std::ptr::null_mut();
        fmi2OK
    })
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    with_instance(c, "fmi2SerializedFMUstateSize", |inst: &mut Instance<M>| {
        if size.is_null() {
            return inst.error("fmi2SerializedFMUstateSize: size is null");
        }
        let Some(b) = state_ref::<M>(FMUstate) else {
            return inst
                .error("fmi2SerializedFMUstateSize: FMUstate is null or not a state of this FMU");
        };
        match state::encode(&b.saved) {
            Ok(bytes) => {
                *size = bytes.len();
                fmi2OK
            }
            Err(e) => inst.error(&format!("fmi2SerializedFMUstateSize: {e}")),
        }
    })
}

/// # Safety
/// FMI 2.0 pointers: `serializedState` holds `size` bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with_instance(c, "fmi2SerializeFMUstate", |inst: &mut Instance<M>| {
        let Some(b) = state_ref::<M>(FMUstate) else {
            return inst
                .error("fmi2SerializeFMUstate: FMUstate is null or not a state of this FMU");
        };
        let bytes = match state::encode(&b.saved) {
            Ok(bytes) => bytes,
            Err(e) => return inst.error(&format!("fmi2SerializeFMUstate: {e}")),
        };
        if bytes.len() != size {
            return inst.error(&format!(
                "fmi2SerializeFMUstate: size = {size} (accepted: {} as given by fmi2SerializedFMUstateSize)",
                bytes.len()
            ));
        }
        let Some(out) = slice_mut(serializedState as *mut u8, size) else {
            return inst.error("fmi2SerializeFMUstate: serializedState is null");
        };
        out.copy_from_slice(&bytes);
        fmi2OK
    })
}

/// # Safety
/// FMI 2.0 pointers: `serializedState` holds `size` bytes.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    with_instance(c, "fmi2DeSerializeFMUstate", |inst: &mut Instance<M>| {
        if FMUstate.is_null() {
            return inst.error("fmi2DeSerializeFMUstate: FMUstate is null");
        }
        let Some(bytes) = slice(serializedState as *const u8, size) else {
            return inst.error("fmi2DeSerializeFMUstate: serializedState is null");
        };
        match state::decode::<M>(bytes) {
            Ok(saved) => {
                store_state(FMUstate, saved);
                fmi2OK
            }
            Err(e) => inst.error(&format!("fmi2DeSerializeFMUstate: {e}")),
        }
    })
}

pub fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2GetDirectionalDerivative",
        |inst: &mut Instance<M>| {
            inst.error(
            "fmi2GetDirectionalDerivative: not supported (providesDirectionalDerivative = false)",
        )
        },
    )
}

// ======================= co-simulation functions (§4.2) =======================

pub fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2SetRealInputDerivatives",
        |inst: &mut Instance<M>| {
            inst.error("fmi2SetRealInputDerivatives: not supported (canInterpolateInputs = false: inputs are held over each step)")
        },
    )
}

pub fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2GetRealOutputDerivatives",
        |inst: &mut Instance<M>| {
            inst.error("fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder = 0)")
        },
    )
}

/// FMI 2.0 §4.2.2: integrates from `currentCommunicationPoint` to `+ communicationStepSize`
/// (the model says how: [`Model::advance`]).
pub fn do_step<M: Model>(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2DoStep", |inst: &mut Instance<M>| {
        let (t, h) = (currentCommunicationPoint, communicationStepSize);
        if !(h.is_finite() && h > 0.0) {
            return inst.error(&format!(
                "fmi2DoStep: communicationStepSize = {h} (accepted: finite, greater than 0 s)"
            ));
        }
        let now = inst.sim.time;
        if !(t.is_finite() && (t - now).abs() <= 1e-9 * now.abs().max(1.0)) {
            return inst.error(&format!(
                "fmi2DoStep: currentCommunicationPoint = {t} (accepted: the end of the previous step, {now} s)"
            ));
        }
        if !(t + h).is_finite() {
            return inst.error(&format!(
                "fmi2DoStep: communicationStepSize = {h} (accepted: t + h finite, t = {t} s)"
            ));
        }
        let sim = &mut inst.sim;
        let Some(model) = sim.model.as_mut() else {
            return inst.error("fmi2DoStep: no model (the instance state has no simulation)");
        };
        if let Err(e) = model.check_step(t, h, &sim.values) {
            return inst.error(&format!("fmi2DoStep: {e}"));
        }
        let report = model.advance(t + h, &sim.values);
        model.write_outputs(&mut sim.values);
        for e in &report.events {
            inst.log(fmi2OK, "logEvents", e);
        }
        let sim = &mut inst.sim;
        if let Some(why) = report.ended {
            sim.time = sim.model.as_ref().map_or(sim.time, |m| m.time_reached());
            sim.past_end = true;
            // §4.2.4: a discarded step leaves the instance in "step failed" (outputs readable,
            // fmi2Terminated status true, no further doStep).
            sim.state = State::StepFailed;
            return inst.discard(&format!("fmi2DoStep: {why}"));
        }
        sim.time = t + h;
        fmi2OK
    })
}

pub fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2CancelStep", |inst: &mut Instance<M>| {
        inst.error("fmi2CancelStep: not supported (doStep is synchronous, never fmi2Pending)")
    })
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    with_instance(c, "fmi2GetStatus", |inst: &mut Instance<M>| {
        inst.error("fmi2GetStatus: not supported (doStep is synchronous: no pending status)")
    })
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2GetRealStatus", |inst: &mut Instance<M>| {
        if value.is_null() {
            return inst.error("fmi2GetRealStatus: value is null");
        }
        if s != fmi2LastSuccessfulTime {
            return inst.error(&format!(
                "fmi2GetRealStatus: status kind {s} (accepted: fmi2LastSuccessfulTime = 2)"
            ));
        }
        *value = inst.sim.time;
        fmi2OK
    })
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    with_instance(c, "fmi2GetIntegerStatus", |inst: &mut Instance<M>| {
        inst.error("fmi2GetIntegerStatus: not supported (no integer status kinds in FMI 2.0)")
    })
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2GetBooleanStatus", |inst: &mut Instance<M>| {
        if value.is_null() {
            return inst.error("fmi2GetBooleanStatus: value is null");
        }
        if s != fmi2Terminated {
            return inst.error(&format!(
                "fmi2GetBooleanStatus: status kind {s} (accepted: fmi2Terminated = 3)"
            ));
        }
        // §4.2.3: true once the model has ended (the master should stop).
        *value = fmi2Boolean::from(inst.sim.past_end);
        fmi2OK
    })
}

/// # Safety
/// FMI 2.0 pointers.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    with_instance(c, "fmi2GetStringStatus", |inst: &mut Instance<M>| {
        inst.error(
            "fmi2GetStringStatus: not supported (no pending status message: doStep is synchronous)",
        )
    })
}
