//! `fmu_state_cbor`: CBOR-aware edits of valid states behind a valid header; see
//! fmu/tests/support/mod.rs (the body, shared with `cargo test`).
#![no_main]

#[path = "../../fmu/tests/support/mod.rs"]
mod support;

use std::sync::OnceLock;

static REFERENCES: OnceLock<Vec<Vec<u8>>> = OnceLock::new();

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let references = REFERENCES.get_or_init(|| (0..9).map(support::reference_state).collect());
    support::state_cbor(data, references)
});
