//! The FMI 2.0 co-simulation plumbing of the workspace's FMUs (FogMwd and DrillModel), written
//! once: an FMU crate implements [`Model`] for its simulation type and invokes
//! [`export_fmi2!`] to export the 34 `fmi2*` functions. What is kept here (citing FMI 2.0, the
//! 2014 standard document):
//!
//! - every one of the 34 functions an importer looks up is exported (§2.1.2 common functions,
//!   §4.2 co-simulation functions); the unsupported ones log why and return `fmi2Error`;
//! - the state machine (§4.2.4) is one table, [`allowed`]: a call outside its states logs
//!   `fmi2X: illegal call sequence` and returns `fmi2Error`, changing nothing;
//! - a call refused for its arguments (unknown value reference, out-of-range or non-finite value,
//!   null pointer, wrong communication point, corrupted state bytes) changes nothing and leaves
//!   the instance usable (§2.1.3 allows the error state after `fmi2Error`; we never need it);
//! - no panic crosses the ABI: each body runs under `catch_unwind`, a panic is logged and returns
//!   `fmi2Fatal`, and the instance is then only good for `fmi2FreeInstance` (§2.1.3);
//! - no global mutable state: an instance owns everything it uses, so any number of instances
//!   may run at once, each in its own thread (§2.1.4: one instance is used by one thread at a time).
//!
//! The variable table ([`table`], the [`variables!`] macro), the `modelDescription.xml`
//! generator ([`description`]) and the saved-state encoding ([`state`]) are here too; each FMU
//! keeps only its own list of variables and its model.
// The FMI standard names its types, constants and functions in C style; we keep its spelling.
#![allow(non_snake_case, non_camel_case_types, non_upper_case_globals)]

pub mod api;
pub mod description;
pub mod state;
pub mod table;
pub mod types;

pub use description::{Description, EnumItem, Enumeration, Unit};
pub use table::{
    check_integer, check_real, lookup, Causality, Start, Ty, Values, Var, Variability,
};
pub use types::*;

use std::path::Path;

/// The default bound on the sensor samples one `fmi2DoStep` may integrate (10,000 s at
/// 100 Hz, about 2 s of work): a larger step is refused with `fmi2Error` before anything is
/// done, so no call can run for ever (`fmi2CancelStep` is not supported).
pub const MAX_SAMPLES_PER_STEP: u64 = 1_000_000;

/// What a step did beyond integrating.
#[derive(Debug, Default)]
pub struct StepReport {
    /// Messages for the logEvents category.
    pub events: Vec<String>,
    /// The model cannot reach `t + h` (it ended before): why, for the `fmi2Discard` message.
    /// The instance then stops at [`Model::time_reached`] in "step failed" (§4.2.4).
    pub ended: Option<String>,
}

/// The model side of an FMU: what an instance simulates. Everything that evolves is in `Self`
/// (saved and restored with the FMU state); the variable values are the instance's [`Values`].
pub trait Model: Clone + serde::Serialize + serde::de::DeserializeOwned + 'static {
    /// The FMU's name in messages ("not a FogMwd FMU state").
    const NAME: &'static str;
    /// Everything `modelDescription.xml` says (the table, units, log categories, types).
    const DESCRIPTION: Description;
    /// The variable table (`VARIABLES[vr].vr == vr`), made by [`variables!`].
    const VARIABLES: &'static [Var] = Self::DESCRIPTION.variables;
    /// Log categories (FMI 2.0 §2.2.4); one of them must be "logAll".
    const LOG_CATEGORIES: &'static [(&'static str, &'static str)] =
        Self::DESCRIPTION.log_categories;
    /// The 16 bytes that start a serialized state of this FMU ([`state`]).
    const STATE_MAGIC: &'static [u8; 16];
    /// Bump when `Self` (or anything in it) changes shape.
    const STATE_VERSION: u32;

    /// The GUID of the modelDescription.xml this binary was built for.
    fn guid() -> String {
        description::guid(&Self::DESCRIPTION)
    }

    /// Builds the simulation from the parameters at ExitInitializationMode (FMI 2.0 §4.2.4:
    /// fixed parameters are frozen then). The error names the parameter and its accepted range.
    fn initialize(
        values: &Values,
        resources: Option<&Path>,
        start_time: f64,
    ) -> Result<Self, String>;

    /// Writes the outputs into `values`.
    fn write_outputs(&self, values: &mut Values);

    /// Advances to `t_end` with the inputs in `values` (FMI 2.0 §4.2.2); the outputs are
    /// written by the caller afterwards.
    fn advance(&mut self, t_end: f64, values: &Values) -> StepReport;

    /// The time the model has reached (after an ended step, where it stopped).
    fn time_reached(&self) -> f64;

    /// Refuses `doStep(t, h)` before anything is integrated when it would cost more work than
    /// one call may do (the model's limit, [`MAX_SAMPLES_PER_STEP`] by default): the message
    /// names `h` and the limit. The instance is unchanged and usable after a refusal.
    fn check_step(&self, _t: f64, _h: f64, _values: &Values) -> Result<(), String> {
        Ok(())
    }

    /// Checks a model restored from serialized bytes against the rest of the saved state
    /// (its values, start time and time) before anything is applied: every length, index,
    /// range and invariant the model relies on ([`state::validate`] has checked the rest).
    fn check_restored(&self, _values: &Values, _start_time: f64, _time: f64) -> Result<(), String> {
        Ok(())
    }

    /// The range check of a Real set by the importer; the message names the variable.
    fn check_real(var: &Var, x: f64) -> Result<(), String> {
        check_real(var, x)
    }

    /// The range check of an Integer set by the importer.
    fn check_integer(var: &Var, x: i32) -> Result<(), String> {
        check_integer(var, x)
    }
}

// ---- the state machine (§4.2.4, Figure and table of co-simulation calling sequences) ----

/// Instance states as bits, so that [`allowed`] can give each function a mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(u32)]
pub enum State {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 4,
    StepFailed = 8,
    Terminated = 16,
    Error = 32,
    Fatal = 64,
}

const INST: u32 = State::Instantiated as u32;
const INIT: u32 = State::InitializationMode as u32;
const STEP: u32 = State::StepComplete as u32;
const FAIL: u32 = State::StepFailed as u32;
const TERM: u32 = State::Terminated as u32;
const ERR: u32 = State::Error as u32;
const FATAL: u32 = State::Fatal as u32;
const ALL: u32 = INST | INIT | STEP | FAIL | TERM | ERR | FATAL;

/// Which states each function may be called in: the one table of FMI 2.0 §4.2.4 (the
/// "step in progress" and "step canceled" states do not occur: doStep is synchronous).
pub fn allowed(function: &str) -> u32 {
    match function {
        "fmi2GetTypesPlatform" | "fmi2GetVersion" => ALL,
        "fmi2SetDebugLogging" => ALL & !FATAL,
        "fmi2FreeInstance" => ALL & !FATAL,
        "fmi2SetupExperiment" | "fmi2EnterInitializationMode" => INST,
        "fmi2ExitInitializationMode" => INIT,
        "fmi2Terminate" => STEP | FAIL,
        "fmi2Reset" => ALL & !FATAL,
        "fmi2GetReal" | "fmi2GetInteger" | "fmi2GetBoolean" | "fmi2GetString" => {
            INIT | STEP | FAIL | TERM | ERR
        }
        "fmi2SetReal" | "fmi2SetInteger" | "fmi2SetBoolean" | "fmi2SetString" => INST | INIT | STEP,
        "fmi2GetFMUstate"
        | "fmi2SetFMUstate"
        | "fmi2FreeFMUstate"
        | "fmi2SerializedFMUstateSize"
        | "fmi2SerializeFMUstate"
        | "fmi2DeSerializeFMUstate" => ALL & !FATAL,
        "fmi2GetDirectionalDerivative" => INIT | STEP | FAIL | TERM | ERR,
        "fmi2SetRealInputDerivatives" => INST | INIT | STEP,
        "fmi2GetRealOutputDerivatives" => STEP | FAIL | TERM | ERR,
        "fmi2DoStep" => STEP,
        "fmi2CancelStep" => 0,
        "fmi2GetStatus"
        | "fmi2GetRealStatus"
        | "fmi2GetIntegerStatus"
        | "fmi2GetBooleanStatus"
        | "fmi2GetStringStatus" => STEP | FAIL | TERM,
        _ => 0,
    }
}

/// What the FMU state (§2.1.8) saves: everything that evolves, nothing that belongs to the
/// importer (callbacks, instance name, logging).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
#[serde(bound = "M: Model")]
pub struct Saved<M> {
    pub state: State,
    pub values: Values,
    pub model: Option<M>,
    pub start_time: f64,
    pub time: f64,
    pub past_end: bool,
}

impl<M: Model> Saved<M> {
    /// The state right after fmi2Instantiate (and fmi2Reset): start values, no simulation.
    pub fn instantiated() -> Self {
        Saved {
            state: State::Instantiated,
            values: Values::start(M::VARIABLES),
            model: None,
            start_time: 0.0,
            time: 0.0,
            past_end: false,
        }
    }
}

/// Exports the 34 FMI 2.0 functions (`#[no_mangle] extern "C"`) for the model type `$model`:
/// each is a thin wrapper over the generic body in [`api`]. Invoke it once, at the root of the
/// FMU's cdylib crate (two invocations in one library would export each symbol twice).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[no_mangle]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::api::get_types_platform()
        }

        #[no_mangle]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::api::get_version()
        }

        /// FMI 2.0 §2.1.5: creates an instance; returns NULL (after logging) when it cannot.
        ///
        /// # Safety
        /// Pointers as in the FMI 2.0 standard: NUL-terminated strings, a valid callback struct.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: $crate::fmi2String,
            fmuType: $crate::fmi2Type,
            fmuGUID: $crate::fmi2String,
            fmuResourceLocation: $crate::fmi2String,
            functions: *const $crate::fmi2CallbackFunctions,
            visible: $crate::fmi2Boolean,
            loggingOn: $crate::fmi2Boolean,
        ) -> $crate::fmi2Component {
            $crate::api::instantiate::<$model>(
                instanceName,
                fmuType,
                fmuGUID,
                fmuResourceLocation,
                functions,
                visible,
                loggingOn,
            )
        }

        /// # Safety
        /// `c` from [`fmi2Instantiate`], not used afterwards.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::fmi2Component) {
            $crate::api::free_instance::<$model>(c)
        }

        /// # Safety
        /// FMI 2.0 pointers.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::fmi2Component,
            loggingOn: $crate::fmi2Boolean,
            nCategories: usize,
            categories: *const $crate::fmi2String,
        ) -> $crate::fmi2Status {
            $crate::api::set_debug_logging::<$model>(c, loggingOn, nCategories, categories)
        }

        #[no_mangle]
        pub extern "C" fn fmi2SetupExperiment(
            c: $crate::fmi2Component,
            toleranceDefined: $crate::fmi2Boolean,
            tolerance: $crate::fmi2Real,
            startTime: $crate::fmi2Real,
            stopTimeDefined: $crate::fmi2Boolean,
            stopTime: $crate::fmi2Real,
        ) -> $crate::fmi2Status {
            $crate::api::setup_experiment::<$model>(
                c,
                toleranceDefined,
                tolerance,
                startTime,
                stopTimeDefined,
                stopTime,
            )
        }

        #[no_mangle]
        pub extern "C" fn fmi2EnterInitializationMode(
            c: $crate::fmi2Component,
        ) -> $crate::fmi2Status {
            $crate::api::enter_initialization_mode::<$model>(c)
        }

        #[no_mangle]
        pub extern "C" fn fmi2ExitInitializationMode(
            c: $crate::fmi2Component,
        ) -> $crate::fmi2Status {
            $crate::api::exit_initialization_mode::<$model>(c)
        }

        #[no_mangle]
        pub extern "C" fn fmi2Terminate(c: $crate::fmi2Component) -> $crate::fmi2Status {
            $crate::api::terminate::<$model>(c)
        }

        #[no_mangle]
        pub extern "C" fn fmi2Reset(c: $crate::fmi2Component) -> $crate::fmi2Status {
            $crate::api::reset::<$model>(c)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2Real,
        ) -> $crate::fmi2Status {
            $crate::api::get_real::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2Integer,
        ) -> $crate::fmi2Status {
            $crate::api::get_integer::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2Boolean,
        ) -> $crate::fmi2Status {
            $crate::api::get_boolean::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::fmi2String,
        ) -> $crate::fmi2Status {
            $crate::api::get_string::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2Real,
        ) -> $crate::fmi2Status {
            $crate::api::set_real::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2Integer,
        ) -> $crate::fmi2Status {
            $crate::api::set_integer::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2Boolean,
        ) -> $crate::fmi2Status {
            $crate::api::set_boolean::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// FMI 2.0 pointers: `nvr` value references and as many values.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::fmi2Component,
            vr: *const $crate::fmi2ValueReference,
            nvr: usize,
            value: *const $crate::fmi2String,
        ) -> $crate::fmi2Status {
            $crate::api::set_string::<$model>(c, vr, nvr, value)
        }

        /// # Safety
        /// `FMUstate` points to a state slot (null or a state of this FMU).
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::fmi2Component,
            FMUstate: *mut $crate::fmi2FMUstate,
        ) -> $crate::fmi2Status {
            $crate::api::get_fmu_state::<$model>(c, FMUstate)
        }

        /// # Safety
        /// `FMUstate` from [`fmi2GetFMUstate`] or [`fmi2DeSerializeFMUstate`].
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::fmi2Component,
            FMUstate: $crate::fmi2FMUstate,
        ) -> $crate::fmi2Status {
            $crate::api::set_fmu_state::<$model>(c, FMUstate)
        }

        /// # Safety
        /// `FMUstate` points to a state slot.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::fmi2Component,
            FMUstate: *mut $crate::fmi2FMUstate,
        ) -> $crate::fmi2Status {
            $crate::api::free_fmu_state::<$model>(c, FMUstate)
        }

        /// # Safety
        /// FMI 2.0 pointers.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::fmi2Component,
            FMUstate: $crate::fmi2FMUstate,
            size: *mut usize,
        ) -> $crate::fmi2Status {
            $crate::api::serialized_fmu_state_size::<$model>(c, FMUstate, size)
        }

        /// # Safety
        /// FMI 2.0 pointers: `serializedState` holds `size` bytes.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::fmi2Component,
            FMUstate: $crate::fmi2FMUstate,
            serializedState: *mut $crate::fmi2Byte,
            size: usize,
        ) -> $crate::fmi2Status {
            $crate::api::serialize_fmu_state::<$model>(c, FMUstate, serializedState, size)
        }

        /// # Safety
        /// FMI 2.0 pointers: `serializedState` holds `size` bytes.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::fmi2Component,
            serializedState: *const $crate::fmi2Byte,
            size: usize,
            FMUstate: *mut $crate::fmi2FMUstate,
        ) -> $crate::fmi2Status {
            $crate::api::deserialize_fmu_state::<$model>(c, serializedState, size, FMUstate)
        }

        /// # Safety
        /// FMI 2.0 pointers (not read: unsupported).
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::fmi2Component,
            _vUnknown_ref: *const $crate::fmi2ValueReference,
            _nUnknown: usize,
            _vKnown_ref: *const $crate::fmi2ValueReference,
            _nKnown: usize,
            _dvKnown: *const $crate::fmi2Real,
            _dvUnknown: *mut $crate::fmi2Real,
        ) -> $crate::fmi2Status {
            $crate::api::get_directional_derivative::<$model>(c)
        }

        /// # Safety
        /// FMI 2.0 pointers (not read: unsupported).
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::fmi2Component,
            _vr: *const $crate::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2Integer,
            _value: *const $crate::fmi2Real,
        ) -> $crate::fmi2Status {
            $crate::api::set_real_input_derivatives::<$model>(c)
        }

        /// # Safety
        /// FMI 2.0 pointers (not read: unsupported).
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::fmi2Component,
            _vr: *const $crate::fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::fmi2Integer,
            _value: *mut $crate::fmi2Real,
        ) -> $crate::fmi2Status {
            $crate::api::get_real_output_derivatives::<$model>(c)
        }

        /// FMI 2.0 §4.2.2: integrates from `currentCommunicationPoint` to
        /// `+ communicationStepSize`.
        #[no_mangle]
        pub extern "C" fn fmi2DoStep(
            c: $crate::fmi2Component,
            currentCommunicationPoint: $crate::fmi2Real,
            communicationStepSize: $crate::fmi2Real,
            noSetFMUStatePriorToCurrentPoint: $crate::fmi2Boolean,
        ) -> $crate::fmi2Status {
            $crate::api::do_step::<$model>(
                c,
                currentCommunicationPoint,
                communicationStepSize,
                noSetFMUStatePriorToCurrentPoint,
            )
        }

        #[no_mangle]
        pub extern "C" fn fmi2CancelStep(c: $crate::fmi2Component) -> $crate::fmi2Status {
            $crate::api::cancel_step::<$model>(c)
        }

        /// # Safety
        /// FMI 2.0 pointers.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::fmi2Component,
            s: $crate::fmi2StatusKind,
            value: *mut $crate::fmi2Status,
        ) -> $crate::fmi2Status {
            $crate::api::get_status::<$model>(c, s, value)
        }

        /// # Safety
        /// FMI 2.0 pointers.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::fmi2Component,
            s: $crate::fmi2StatusKind,
            value: *mut $crate::fmi2Real,
        ) -> $crate::fmi2Status {
            $crate::api::get_real_status::<$model>(c, s, value)
        }

        /// # Safety
        /// FMI 2.0 pointers.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::fmi2Component,
            s: $crate::fmi2StatusKind,
            value: *mut $crate::fmi2Integer,
        ) -> $crate::fmi2Status {
            $crate::api::get_integer_status::<$model>(c, s, value)
        }

        /// # Safety
        /// FMI 2.0 pointers.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::fmi2Component,
            s: $crate::fmi2StatusKind,
            value: *mut $crate::fmi2Boolean,
        ) -> $crate::fmi2Status {
            $crate::api::get_boolean_status::<$model>(c, s, value)
        }

        /// # Safety
        /// FMI 2.0 pointers.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::fmi2Component,
            s: $crate::fmi2StatusKind,
            value: *mut $crate::fmi2String,
        ) -> $crate::fmi2Status {
            $crate::api::get_string_status::<$model>(c, s, value)
        }
    };
}
