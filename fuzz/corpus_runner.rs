//! Runs a fuzz target's body without cargo-fuzz: over its committed corpus, then over a short
//! deterministic mutation run from it (libFuzzer-like byte edits from a fixed xorshift seed), so
//! that a regression fails `cargo test`. Included by `tests/fuzz_corpora.rs` (the core's
//! targets) and `fmu/tests/fuzz_corpora.rs` (the FMU's).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Mutated inputs per target on top of the corpus.
pub const MUTATIONS: usize = 300;

/// The committed corpus of `target` in `root` (the workspace's fuzz/corpus), sorted by name.
pub fn corpus(root: &Path, target: &str) -> Vec<Vec<u8>> {
    let dir = root.join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{}: empty corpus", dir.display());
    files.iter().map(|f| std::fs::read(f).unwrap()).collect()
}

/// xorshift64*: the same mutations on every machine and run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// A libFuzzer-like mutation: flip, set, insert, delete or copy bytes.
fn mutate(rng: &mut Rng, input: &[u8]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let i = rng.below(v.len() + 1);
        match rng.below(5) {
            0 if i < v.len() => v[i] ^= 1 << rng.below(8),
            1 if i < v.len() => v[i] = [0, 0xff, 0x7f, 0x80, 1][rng.below(5)],
            2 => v.insert(i, rng.next() as u8),
            3 if i < v.len() => {
                v.remove(i);
            }
            _ if !v.is_empty() => {
                let j = rng.below(v.len());
                let k = rng.below(v.len());
                v[k] = v[j];
            }
            _ => v.push(rng.next() as u8),
        }
    }
    v
}

/// Runs `target` over `seeds` and `mutations` mutants of them.
pub fn run(name: &str, seeds: &[Vec<u8>], mutations: usize, target: impl Fn(&[u8])) {
    for s in seeds {
        target(s);
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15 ^ name.len() as u64);
    for _ in 0..mutations {
        let pick = rng.below(seeds.len());
        let m = mutate(&mut rng, &seeds[pick]);
        target(&m);
    }
}
