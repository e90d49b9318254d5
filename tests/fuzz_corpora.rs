//! The core's fuzz targets (fuzz/fuzz_targets/{frames,recorded,psins,wellpath}.rs) without
//! cargo-fuzz, over the committed corpora and a short mutation run ([`corpus_runner`]). The
//! long coverage-guided runs are `cargo fuzz run` (docs/reliability.md).

#[path = "../fuzz/corpus_runner.rs"]
mod corpus_runner;
#[path = "support/fuzz.rs"]
mod fuzz;

use corpus_runner::{run, MUTATIONS};
use std::path::Path;

fn corpus(target: &str) -> Vec<Vec<u8>> {
    corpus_runner::corpus(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus"),
        target,
    )
}

#[test]
fn frames() {
    run("frames", &corpus("frames"), MUTATIONS, fuzz::frames);
}

#[test]
fn recorded() {
    run("recorded", &corpus("recorded"), MUTATIONS, fuzz::recorded);
}

#[test]
fn psins() {
    run("psins", &corpus("psins"), MUTATIONS, fuzz::psins);
}

#[test]
fn wellpath() {
    run("wellpath", &corpus("wellpath"), MUTATIONS, fuzz::wellpath);
}
