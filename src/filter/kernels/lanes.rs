//! Four-lane helpers of the kernels' AVX builds: 9-row columns as three `__m256d` (rows 9–11
//! zero), loaded, stored and summed as the portable loops sum them (a multiply, then an add,
//! term by term in order; no fused multiply-add).

use std::arch::x86_64::*;

/// A 9-row column as three four-lane vectors, rows 9–11 zero in an operand (in a product,
/// what the zero rows give; never stored as a real row).
pub(super) type Col = [__m256d; 3];

/// Rows 0–8 of a column, padded.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn load9(c: *const f64) -> Col {
    [
        _mm256_loadu_pd(c),
        _mm256_loadu_pd(c.add(4)),
        _mm256_set_pd(0.0, 0.0, 0.0, *c.add(8)),
    ]
}

/// A 9 × 9 column-major matrix, padded.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn padded(m: &[[f64; 9]; 9]) -> [Col; 9] {
    let mut out = [[_mm256_setzero_pd(); 3]; 9];
    for (o, c) in out.iter_mut().zip(m) {
        *o = load9(c.as_ptr());
    }
    out
}

/// Rows 0–8 of `x` into a column at `c` (the padding rows are not stored).
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn store9(c: *mut f64, x: &Col) {
    _mm256_storeu_pd(c, x[0]);
    _mm256_storeu_pd(c.add(4), x[1]);
    _mm_store_sd(c.add(8), _mm256_castpd256_pd128(x[2]));
}

/// `Σ_k X[:, k] y(k)`, `k < K` in order, over the first `V` vectors of the columns. Constant
/// bounds only: the loops unroll and the sums stay in registers (an iterator's bound did not:
/// the prediction kernel took four times its instructions).
#[allow(clippy::needless_range_loop)]
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn column<const V: usize, const K: usize>(
    x: &[Col; K],
    y: impl Fn(usize) -> f64,
) -> [__m256d; V] {
    let y0 = _mm256_set1_pd(y(0));
    let mut o = [_mm256_setzero_pd(); V];
    for v in 0..V {
        o[v] = _mm256_mul_pd(x[0][v], y0);
    }
    for k in 1..K {
        let yk = _mm256_set1_pd(y(k));
        for v in 0..V {
            o[v] = _mm256_add_pd(o[v], _mm256_mul_pd(x[k][v], yk));
        }
    }
    o
}

/// The first three columns.
#[inline]
pub(super) fn first3(x: &[Col]) -> &[Col; 3] {
    x.first_chunk().expect("three columns")
}
