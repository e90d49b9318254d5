//! `fmu_state_bytes`: see fmu/tests/support/mod.rs (the body, shared with `cargo test`).
#![no_main]

#[path = "../../fmu/tests/support/mod.rs"]
mod support;

libfuzzer_sys::fuzz_target!(|data: &[u8]| support::state_bytes(data));
