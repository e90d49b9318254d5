//! Which builds the hot kernels run: the AVX ones where the CPU has AVX, unless the environment
//! asks for the portable ones (`FOGMWD_PORTABLE_KERNELS=1`). Each AVX build compiles the same
//! source with the same IEEE operations (no fused multiply-add) and is tested bit for bit
//! against its portable build, so the choice never changes a result. The switch is for tools
//! that do not decode every AVX encoding: valgrind 3.19 stops (`SIGILL`) at some register forms
//! of `vmovq` that the compiler may emit, depending on inlining.

use std::sync::atomic::{AtomicU8, Ordering};

/// The environment variable that selects the portable builds when set to `1`.
pub const PORTABLE_KERNELS_ENV: &str = "FOGMWD_PORTABLE_KERNELS";

const UNKNOWN: u8 = 0;
const PORTABLE: u8 = 1;
const AVX: u8 = 2;
static CHOICE: AtomicU8 = AtomicU8::new(UNKNOWN);

/// Whether the AVX builds run: the CPU has AVX and the portable builds were not asked for.
/// Decided once per process (the first call reads the environment).
#[inline]
pub fn avx() -> bool {
    match CHOICE.load(Ordering::Relaxed) {
        AVX => true,
        PORTABLE => false,
        _ => decide(),
    }
}

#[cold]
fn decide() -> bool {
    let portable_asked = std::env::var_os(PORTABLE_KERNELS_ENV).is_some_and(|v| v == "1");
    let avx = !portable_asked && cpu_has_avx();
    CHOICE.store(if avx { AVX } else { PORTABLE }, Ordering::Relaxed);
    avx
}

/// Whether the AVX2 builds run: [`avx`] and the CPU has AVX2 (the standard library caches
/// the CPU's answer).
#[inline]
pub fn avx2() -> bool {
    avx() && cpu_has_avx2()
}

#[cfg(target_arch = "x86_64")]
fn cpu_has_avx2() -> bool {
    std::is_x86_feature_detected!("avx2")
}

#[cfg(not(target_arch = "x86_64"))]
fn cpu_has_avx2() -> bool {
    false
}

#[cfg(target_arch = "x86_64")]
fn cpu_has_avx() -> bool {
    std::is_x86_feature_detected!("avx")
}

#[cfg(not(target_arch = "x86_64"))]
fn cpu_has_avx() -> bool {
    false
}
