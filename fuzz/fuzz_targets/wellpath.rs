//! `wellpath`: see tests/support/fuzz.rs (the body, shared with `cargo test`).
#![no_main]

#[path = "../../tests/support/fuzz.rs"]
mod fuzz;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz::wellpath(data));
