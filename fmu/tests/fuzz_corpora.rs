//! The FMU's fuzz targets (fuzz/fuzz_targets/fmu_*.rs) without cargo-fuzz, over the committed
//! corpora and a short mutation run ([`corpus_runner`]). The long coverage-guided runs are
//! `cargo fuzz run` (docs/reliability.md).

mod support;

#[path = "../../fuzz/corpus_runner.rs"]
mod corpus_runner;

use corpus_runner::{run, MUTATIONS};
use std::path::Path;

fn corpus(target: &str) -> Vec<Vec<u8>> {
    corpus_runner::corpus(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus"),
        target,
    )
}

#[test]
fn fmu_state_bytes() {
    let mut seeds = corpus("fmu_state_bytes");
    // The states of this build (the committed ones carry the GUID of the build that wrote them).
    let states: Vec<Vec<u8>> = (0..9).map(support::reference_state).collect();
    // FOGMWD_WRITE_FUZZ_SEEDS=1 writes them into the corpus, for `cargo fuzz run`.
    if std::env::var_os("FOGMWD_WRITE_FUZZ_SEEDS").is_some() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/fmu_state_bytes");
        for (k, s) in states.iter().enumerate() {
            std::fs::write(dir.join(format!("state-{k}")), s).unwrap();
        }
    }
    seeds.extend(states);
    run("fmu_state_bytes", &seeds, MUTATIONS, support::state_bytes);
}

#[test]
fn fmu_state_cbor() {
    let references: Vec<Vec<u8>> = (0..9).map(support::reference_state).collect();
    run(
        "fmu_state_cbor",
        &corpus("fmu_state_cbor"),
        MUTATIONS,
        |d| support::state_cbor(d, &references),
    );
}

#[test]
fn fmu_calls() {
    run(
        "fmu_calls",
        &corpus("fmu_calls"),
        MUTATIONS,
        support::call_sequence,
    );
}
