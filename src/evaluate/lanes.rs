//! The eight maxima raised in four-lane operations: the same comparisons as
//! [`super::raise`] on each lane (`|x|` by clearing the sign bit, as `f64::abs`; a NaN `|x|`
//! or one above the maximum rises, a NaN maximum stays below any number), the maxima that do
//! not rise written back as they were.

use super::MaxErrors;

/// That the CPU has AVX: [`Avx::detect`] (where [`crate::cpu::avx`] chooses the AVX builds), or
/// a caller compiled for AVX ([`Avx::assumed`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct Avx(());

impl Avx {
    #[inline]
    pub(super) fn detect() -> Option<Avx> {
        (cfg!(target_arch = "x86_64") && crate::cpu::avx()).then_some(Avx(()))
    }

    /// # Safety
    /// The CPU must have AVX.
    #[inline(always)]
    pub(super) unsafe fn assumed() -> Avx {
        Avx(())
    }
}

/// Raises each of `m`'s maxima to the magnitude of `x`'s value in its slot where it rises, in
/// lanes with `avx`.
#[inline(always)]
pub(super) fn raise_all(m: &mut MaxErrors, x: &[f64; 8], avx: Option<Avx>) {
    #[cfg(target_arch = "x86_64")]
    if avx.is_some() {
        // SAFETY: the CPU has AVX (`Avx`).
        return unsafe { raise_avx(m, None, x) };
    }
    let _ = avx;
    raise_all_portable(m, x);
}

/// Raises the after-connection maxima `after` as [`raise_all`], and the whole run's `whole`
/// only in the slots where `after` rose (the after-connection maxima never exceed the whole
/// run's: what does not raise one cannot raise the other).
#[inline(always)]
pub(super) fn raise_both(
    after: &mut MaxErrors,
    whole: &mut MaxErrors,
    x: &[f64; 8],
    avx: Option<Avx>,
) {
    #[cfg(target_arch = "x86_64")]
    if avx.is_some() {
        // SAFETY: the CPU has AVX (`Avx`).
        return unsafe { raise_avx(after, Some(whole), x) };
    }
    let _ = avx;
    raise_both_portable(after, whole, x);
}

pub(super) fn raise_all_portable(m: &mut MaxErrors, x: &[f64; 8]) {
    for (m, &x) in m.slots_mut().into_iter().zip(x) {
        super::raise(m, x);
    }
}

pub(super) fn raise_both_portable(after: &mut MaxErrors, whole: &mut MaxErrors, x: &[f64; 8]) {
    let slots = after.slots_mut().into_iter().zip(whole.slots_mut());
    for ((after, whole), &x) in slots.zip(x) {
        if super::raise(after, x) {
            super::raise(whole, x);
        }
    }
}

// The maxima are read and written as eight consecutive numbers in `values()`' order.
const _: () = assert!(std::mem::size_of::<MaxErrors>() == 8 * std::mem::size_of::<f64>());
const _: () = assert!(std::mem::offset_of!(MaxErrors, inclination_deg) == 0);
const _: () = assert!(std::mem::offset_of!(MaxErrors, velocity_m_s) == 7 * 8);

/// [`raise_all_portable`] (`then` `None`) or [`raise_both_portable`] (`then` the whole run's
/// maxima) four slots at a time.
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub(super) unsafe fn raise_avx(m: &mut MaxErrors, then: Option<&mut MaxErrors>, x: &[f64; 8]) {
    use std::arch::x86_64::*;
    let magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
    let first = (m as *mut MaxErrors).cast::<f64>();
    let second = then.map(|w| (w as *mut MaxErrors).cast::<f64>());
    for h in [0, 4] {
        // SAFETY: `MaxErrors` is eight `f64` in `repr(C)` (asserted above) and `x` eight.
        unsafe {
            let a = _mm256_and_pd(_mm256_loadu_pd(x.as_ptr().add(h)), magnitude);
            let nan = _mm256_cmp_pd::<_CMP_UNORD_Q>(a, a);
            let rises = |m: __m256d| _mm256_or_pd(nan, _mm256_cmp_pd::<_CMP_GT_OQ>(a, m));
            let m1 = _mm256_loadu_pd(first.add(h));
            let r1 = rises(m1);
            _mm256_storeu_pd(first.add(h), _mm256_blendv_pd(m1, a, r1));
            if let Some(second) = second {
                let m2 = _mm256_loadu_pd(second.add(h));
                let r2 = _mm256_and_pd(r1, rises(m2));
                _mm256_storeu_pd(second.add(h), _mm256_blendv_pd(m2, a, r2));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A value for a slot: ordinary numbers of either sign and spread magnitudes, ±0, ±∞ and
    /// NaN of either sign, and values equal to a maximum's.
    fn value(rng: &mut ChaCha8Rng, near: f64) -> f64 {
        match rng.random_range(0..10) {
            0 => 0.0,
            1 => -0.0,
            2 => f64::INFINITY * if rng.random() { 1.0 } else { -1.0 },
            3 => f64::NAN,
            4 => -f64::NAN,
            5 => near,
            6 => -near,
            _ => (rng.random::<f64>() - 0.5) * 10f64.powi(rng.random_range(-3..4)),
        }
    }

    fn maxima(rng: &mut ChaCha8Rng) -> MaxErrors {
        let mut m = MaxErrors::default();
        for s in m.slots_mut() {
            *s = match rng.random_range(0..8) {
                0 => 0.0,
                1 => f64::NAN,
                2 => f64::INFINITY,
                _ => rng.random::<f64>() * 10f64.powi(rng.random_range(-3..4)),
            };
        }
        m
    }

    fn bits(m: &MaxErrors) -> [u64; 8] {
        m.values().map(f64::to_bits)
    }

    /// The four-lane raise against the slot-by-slot one, every bit of both maxima.
    #[test]
    fn the_lanes_raise_as_the_slots() {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            let mut rng = ChaCha8Rng::seed_from_u64(17);
            let mut rose = 0;
            for case in 0..100_000 {
                let (after, whole) = (maxima(&mut rng), maxima(&mut rng));
                let near = after.values()[case % 8];
                let x: [f64; 8] = std::array::from_fn(|_| value(&mut rng, near));
                let (mut a1, mut w1) = (after, whole);
                raise_both_portable(&mut a1, &mut w1, &x);
                let (mut a2, mut w2) = (after, whole);
                // SAFETY: the CPU has AVX.
                unsafe { raise_avx(&mut a2, Some(&mut w2), &x) };
                assert_eq!(bits(&a1), bits(&a2), "case {case}");
                assert_eq!(bits(&w1), bits(&w2), "case {case}");
                let mut o1 = whole;
                raise_all_portable(&mut o1, &x);
                let mut o2 = whole;
                // SAFETY: the CPU has AVX.
                unsafe { raise_avx(&mut o2, None, &x) };
                assert_eq!(bits(&o1), bits(&o2), "case {case}");
                rose += usize::from(bits(&o1) != bits(&whole));
            }
            assert!(rose > 10_000, "{rose}");
        }
    }
}
