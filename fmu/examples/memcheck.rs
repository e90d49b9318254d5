//! The lifecycle loop that `tests/memcheck.sh` runs under valgrind: the built FMU library
//! (`libFogMwd.so`, loaded with `dlopen` as an importer loads it) through N cycles of
//! instantiate / setup / initialize / doStep / get / set / get-serialize-deserialize-set state /
//! reset / re-initialize / terminate / free, checking every status.
//!
//!     memcheck LIBRARY N

use std::ffi::{c_char, c_int, c_void, CString};
use FogMwd::*;

extern "C" {
    fn dlopen(filename: *const c_char, flags: c_int) -> *mut c_void;
    fn dlsym(handle: *mut c_void, symbol: *const c_char) -> *mut c_void;
    fn dlclose(handle: *mut c_void) -> c_int;
}
const RTLD_NOW: c_int = 2;

/// The library's function `name` (used inside `unsafe`: the caller gives it its type).
macro_rules! load {
    ($lib:expr, $name:ident) => {{
        let sym = CString::new(stringify!($name)).unwrap();
        let p = dlsym($lib, sym.as_ptr());
        assert!(!p.is_null(), "{} not exported", stringify!($name));
        p
    }};
}

fn check(what: &str, status: fmi2Status) {
    assert_eq!(status, fmi2OK, "{what}");
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (path, n) = match &args[..] {
        [_, path, n] => (path.clone(), n.parse::<usize>().expect("N: a count")),
        _ => panic!("usage: memcheck LIBRARY N"),
    };
    let cpath = CString::new(path.clone()).unwrap();
    let lib = unsafe { dlopen(cpath.as_ptr(), RTLD_NOW) };
    assert!(!lib.is_null(), "cannot load {path}");
    type Inst = unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    type Free = unsafe extern "C" fn(fmi2Component);
    type Setup =
        extern "C" fn(fmi2Component, fmi2Boolean, f64, f64, fmi2Boolean, f64) -> fmi2Status;
    type Plain = extern "C" fn(fmi2Component) -> fmi2Status;
    type Step = extern "C" fn(fmi2Component, f64, f64, fmi2Boolean) -> fmi2Status;
    type GetR = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut f64) -> fmi2Status;
    type SetI = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const i32) -> fmi2Status;
    type GetS = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    type SetS = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    type Size = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    type Ser = unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut i8, usize) -> fmi2Status;
    type De =
        unsafe extern "C" fn(fmi2Component, *const i8, usize, *mut fmi2FMUstate) -> fmi2Status;
    // SAFETY: each pointer is the export of the function whose signature it is given.
    let (instantiate, free, setup, enter, exit, step, terminate, reset) = unsafe {
        (
            std::mem::transmute::<*mut c_void, Inst>(load!(lib, fmi2Instantiate)),
            std::mem::transmute::<*mut c_void, Free>(load!(lib, fmi2FreeInstance)),
            std::mem::transmute::<*mut c_void, Setup>(load!(lib, fmi2SetupExperiment)),
            std::mem::transmute::<*mut c_void, Plain>(load!(lib, fmi2EnterInitializationMode)),
            std::mem::transmute::<*mut c_void, Plain>(load!(lib, fmi2ExitInitializationMode)),
            std::mem::transmute::<*mut c_void, Step>(load!(lib, fmi2DoStep)),
            std::mem::transmute::<*mut c_void, Plain>(load!(lib, fmi2Terminate)),
            std::mem::transmute::<*mut c_void, Plain>(load!(lib, fmi2Reset)),
        )
    };
    let (get_real, set_integer, get_state, set_state, free_state, size, serialize, deserialize) = unsafe {
        (
            std::mem::transmute::<*mut c_void, GetR>(load!(lib, fmi2GetReal)),
            std::mem::transmute::<*mut c_void, SetI>(load!(lib, fmi2SetInteger)),
            std::mem::transmute::<*mut c_void, GetS>(load!(lib, fmi2GetFMUstate)),
            std::mem::transmute::<*mut c_void, SetS>(load!(lib, fmi2SetFMUstate)),
            std::mem::transmute::<*mut c_void, GetS>(load!(lib, fmi2FreeFMUstate)),
            std::mem::transmute::<*mut c_void, Size>(load!(lib, fmi2SerializedFMUstateSize)),
            std::mem::transmute::<*mut c_void, Ser>(load!(lib, fmi2SerializeFMUstate)),
            std::mem::transmute::<*mut c_void, De>(load!(lib, fmi2DeSerializeFMUstate)),
        )
    };
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let name = CString::new("memcheck").unwrap();
    let guid = CString::new(variables::guid()).unwrap();
    let source = [value_reference("source").unwrap()];
    let outputs: Vec<u32> = ["inclination", "azimuth", "latitude"]
        .iter()
        .filter_map(|n| value_reference(n))
        .collect();
    for cycle in 0..n {
        let c = unsafe {
            instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null());
        for round in 0..2 {
            check("setup", setup(c, 0, 0.0, 0.0, 0, 0.0));
            check("enter", enter(c));
            // External inputs, then the built-in trajectory (frames allocate nothing more).
            let s = [(cycle + round) as i32 % 2];
            check("source", unsafe {
                set_integer(c, source.as_ptr(), 1, s.as_ptr())
            });
            check("exit", exit(c));
            let mut t = 0.0;
            for _ in 0..5 {
                check("step", step(c, t, 0.05, 0));
                t += 0.05;
            }
            let mut y = vec![0.0; outputs.len()];
            check("get", unsafe {
                get_real(c, outputs.as_ptr(), y.len(), y.as_mut_ptr())
            });
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            check("get state", unsafe { get_state(c, &mut st) });
            check("get state again", unsafe { get_state(c, &mut st) });
            let mut len = 0usize;
            check("size", unsafe { size(c, st, &mut len) });
            let mut bytes = vec![0i8; len];
            check("serialize", unsafe {
                serialize(c, st, bytes.as_mut_ptr(), len)
            });
            let mut back: fmi2FMUstate = std::ptr::null_mut();
            check("deserialize", unsafe {
                deserialize(c, bytes.as_ptr(), len, &mut back)
            });
            check("set state", unsafe { set_state(c, back) });
            // A refused state allocates nothing that stays.
            bytes[len / 2] ^= 1;
            let mut bad: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(
                unsafe { deserialize(c, bytes.as_ptr(), len, &mut bad) },
                fmi2Error
            );
            check("step after", step(c, t, 0.05, 0));
            check("free state", unsafe { free_state(c, &mut st) });
            check("free state", unsafe { free_state(c, &mut back) });
            check("terminate", terminate(c));
            check("reset", reset(c));
        }
        unsafe { free(c) };
    }
    unsafe { dlclose(lib) };
    println!("{n} cycles");
}
