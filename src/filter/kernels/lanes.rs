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

/// Row 8 of each of the `K` 9-row columns of `X`, padded (`[x₈, 0, 0, 0]`): with
/// [`column9`], `X`'s columns are not copied padded in full.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn row8<const K: usize>(x: &[[f64; 9]; K]) -> [__m256d; K] {
    std::array::from_fn(|k| _mm256_set_pd(0.0, 0.0, 0.0, x[k][8]))
}

/// `Σ_k X[:, k] y(k)`, `k < K` in order, as [`column`] over all three vectors, with rows 0–7
/// read from `X`'s unpadded columns in place and row 8 from [`row8`]'s `x8`.
#[allow(clippy::needless_range_loop)]
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn column9<const K: usize>(
    x: &[[f64; 9]; K],
    x8: &[__m256d; K],
    y: impl Fn(usize) -> f64,
) -> Col {
    let p = x[0].as_ptr();
    let y0 = _mm256_set1_pd(y(0));
    let mut o = [
        _mm256_mul_pd(_mm256_loadu_pd(p), y0),
        _mm256_mul_pd(_mm256_loadu_pd(p.add(4)), y0),
        _mm256_mul_pd(x8[0], y0),
    ];
    for k in 1..K {
        let p = x[k].as_ptr();
        let yk = _mm256_set1_pd(y(k));
        o[0] = _mm256_add_pd(o[0], _mm256_mul_pd(_mm256_loadu_pd(p), yk));
        o[1] = _mm256_add_pd(o[1], _mm256_mul_pd(_mm256_loadu_pd(p.add(4)), yk));
        o[2] = _mm256_add_pd(o[2], _mm256_mul_pd(x8[k], yk));
    }
    o
}

/// The 4 × 4 block of four columns' vectors (`r[c]`, column `c`'s four rows) transposed: `t[i]`
/// is row `i` over the four columns. Shuffles only, no arithmetic.
#[inline]
#[target_feature(enable = "avx")]
unsafe fn transpose4(r: [__m256d; 4]) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(r[0], r[1]);
    let t1 = _mm256_unpackhi_pd(r[0], r[1]);
    let t2 = _mm256_unpacklo_pd(r[2], r[3]);
    let t3 = _mm256_unpackhi_pd(r[2], r[3]);
    [
        _mm256_permute2f128_pd(t0, t2, 0x20),
        _mm256_permute2f128_pd(t1, t3, 0x20),
        _mm256_permute2f128_pd(t0, t2, 0x31),
        _mm256_permute2f128_pd(t1, t3, 0x31),
    ]
}

/// `Xᵀ` of a 9 × 9 matrix held as columns of three vectors, by 4 × 4 blocks in registers:
/// column `i` of the result is row `i` of `X`, padded with zeros (the absent columns 9–11);
/// `X`'s rows 9–11, whatever they hold, would be the result's columns 9–11 and are dropped.
#[allow(clippy::needless_range_loop)]
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn transpose9(x: &[Col; 9]) -> [Col; 9] {
    let zero = _mm256_setzero_pd();
    let vector = |c: usize, v: usize| if c < 9 { x[c][v] } else { zero };
    let mut out = [[zero; 3]; 9];
    // Rows `4 rb..` of `X` (the result's columns) against columns `4 cb..` (its vector `cb`).
    for rb in 0..3 {
        for cb in 0..3 {
            let t = transpose4(std::array::from_fn(|c| vector(4 * cb + c, rb)));
            for (r, tr) in t.into_iter().enumerate() {
                if 4 * rb + r < 9 {
                    out[4 * rb + r][cb] = tr;
                }
            }
        }
    }
    out
}

/// The first three columns.
#[inline]
pub(super) fn first3(x: &[Col]) -> &[Col; 3] {
    x.first_chunk().expect("three columns")
}
