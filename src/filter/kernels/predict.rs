//! The block prediction's AVX build ([`super::predict_blocks`]) on explicit four-lane
//! operations. Each lane is the reference's IEEE multiplies and adds in the same order (no
//! fused multiply-add), so the values are the same; what changes is that a product column
//! stays in registers from its first term to its one store: `A P₁ⱼ` and `B P₂ⱼ` are summed
//! side by side and added there, with no zeroed output array, no temporary copied out and no
//! separate addition pass.

use super::lanes::{column, column9, first3, load9, row8, store9, transpose9, Col};
use super::position_rows_accel_only;
use crate::filter::model::{DiscreteNoise, StateMat, Transition, N, SENSOR};
use std::arch::x86_64::*;
use std::mem::MaybeUninit;

/// `Φ`'s rows and columns but the chain's.
const C: usize = 9 + SENSOR;

/// `A y₁ + B y₂` for the column `y` of `P`'s first [`C`] rows (`y₁` its first nine, `y₂` the
/// sensor errors'): each product's sum in order, then the two added (the reference's
/// `A P₁ⱼ + B P₂ⱼ`). `A`'s and `B`'s columns are read in place but for their row 8 (`a8`,
/// `b8`, padded).
#[inline]
#[target_feature(enable = "avx")]
unsafe fn ab_column(
    (a, a8): (&[[f64; 9]; 9], &[__m256d; 9]),
    (b, b8): (&[[f64; 9]; 9], &[__m256d; 9]),
    y: &[f64; N],
) -> Col {
    let t = column9(a, a8, |k| y[k]);
    let u = column9(b, b8, |k| y[9 + k]);
    [
        _mm256_add_pd(t[0], u[0]),
        _mm256_add_pd(t[1], u[1]),
        _mm256_add_pd(t[2], u[2]),
    ]
}

/// Rows `0..4V` of column `j` of `M₁ Aᵀ + M₂ Bᵀ + Q` (`B`'s row `j` taken over its first three
/// entries when `B3`, the rest being zero), stored at `out`: `(M₁Aᵀ + M₂Bᵀ) + Q` as the
/// reference sums it.
#[inline]
#[target_feature(enable = "avx")]
unsafe fn upper_column<const V: usize, const B3: bool>(
    out: *mut f64,
    (m1, a): (&[Col; 9], &[[f64; 9]; 9]),
    (m2, b): (&[Col; 9], &[[f64; 9]; 9]),
    q: &Col,
    j: usize,
) {
    let t1 = column::<V, 9>(m1, |k| a[k][j]);
    let t2 = if B3 {
        column::<V, 3>(first3(m2), |k| b[k][j])
    } else {
        column::<V, 9>(m2, |k| b[k][j])
    };
    for v in 0..V {
        _mm256_storeu_pd(
            out.add(4 * v),
            _mm256_add_pd(_mm256_add_pd(t1[v], t2[v]), q[v]),
        );
    }
}

/// `P ← Φ P Φᵀ + Q_d` on `Φ`'s blocks, the same values as [`super::reference::predict_blocks`].
///
/// # Safety
/// The CPU must have AVX.
#[target_feature(enable = "avx")]
pub(super) unsafe fn predict_blocks_avx(pm: &mut StateMat, phi: &Transition, q: &DiscreteNoise) {
    if position_rows_accel_only(&phi.b) {
        predict_blocks_with::<true>(pm, phi, q);
    } else {
        predict_blocks_with::<false>(pm, phi, q);
    }
}

// The mirror and the transposes read and write `P` by index, both halves of one array.
#[allow(clippy::needless_range_loop)]
#[inline]
#[target_feature(enable = "avx")]
unsafe fn predict_blocks_with<const SPARSE: bool>(
    pm: &mut StateMat,
    phi: &Transition,
    q: &DiscreteNoise,
) {
    let (a_cols, b_cols) = (&phi.a.data.0, &phi.b.data.0);
    let (a8, b8) = (row8(a_cols), row8(b_cols));
    let (a, b) = ((a_cols, &a8), (b_cols, &b8));
    let s = &mut pm.data.0;
    // The chain's rows and columns are left alone when its cross-covariances are zero (a
    // method without the chain state: `P₀` and every update keep them zero, `Φ` keeps a zero
    // block zero).
    let chain_coupled = s[C..].iter().any(|col| col[..C].iter().any(|x| *x != 0.0));
    // Every product reads `P` before anything is written.
    // Written column by column into uninitialised arrays: zeroed first, they were cleared by
    // two calls of `memset`; by `array::from_fn`, built and copied.
    let mut m1 = MaybeUninit::<[Col; 9]>::uninit();
    let mut m2 = MaybeUninit::<[Col; 9]>::uninit();
    let (m1p, m2p) = (m1.as_mut_ptr() as *mut Col, m2.as_mut_ptr() as *mut Col);
    for j in 0..9 {
        m1p.add(j).write(ab_column(a, b, &s[j]));
        m2p.add(j).write(ab_column(a, b, &s[9 + j]));
    }
    // SAFETY: every column was written.
    let (m1, m2) = (m1.assume_init(), m2.assume_init());
    let mut nc = [[_mm256_setzero_pd(); 3]; N - C];
    if chain_coupled {
        for (j, o) in nc.iter_mut().enumerate() {
            *o = ab_column(a, b, &s[C + j]);
        }
    }
    // The navigation block's upper triangle, column `j` over the whole vectors holding rows
    // `0..=j` (below the diagonal, and in rows 9–11 of column 8, partial sums that the mirror
    // and the coupling's transpose overwrite).
    // (`M₂ Bᵀ`: with `SPARSE`, row `j < 3` of `B` has its first three entries only.)
    for j in 0..9 {
        let qn = load9(q.nav.data.0[j].as_ptr());
        let out = s[j].as_mut_ptr();
        let (x, y) = ((&m1, a_cols), (&m2, b_cols));
        match j {
            0..=2 if SPARSE => upper_column::<1, true>(out, x, y, &qn, j),
            0..=3 => upper_column::<1, false>(out, x, y, &qn, j),
            4..=7 => upper_column::<2, false>(out, x, y, &qn, j),
            _ => upper_column::<3, false>(out, x, y, &qn, j),
        }
    }
    for j in 0..9 {
        for i in j + 1..9 {
            s[j][i] = s[i][j];
        }
    }
    // `M₂ D + Q₁₂` and its transpose, which is stored from 4 × 4 blocks transposed in
    // registers (not entry by entry).
    let tr: [Col; 9] = std::array::from_fn(|j| {
        let dj = _mm256_set1_pd(phi.d[j]);
        let qs = load9(q.nav_sensor.data.0[j].as_ptr());
        [
            _mm256_add_pd(_mm256_mul_pd(m2[j][0], dj), qs[0]),
            _mm256_add_pd(_mm256_mul_pd(m2[j][1], dj), qs[1]),
            _mm256_add_pd(_mm256_mul_pd(m2[j][2], dj), qs[2]),
        ]
    });
    let tr_t = transpose9(&tr);
    for j in 0..9 {
        store9(s[9 + j].as_mut_ptr(), &tr[j]);
        store9(s[j].as_mut_ptr().add(9), &tr_t[j]);
    }
    // `½(D P₂₂ D + (D P₂₂ D)ᵀ)`: entry `(i, j)` is `½(d_i p_ij d_j + d_j p_ji d_i)`, and entry
    // `(j, i)` the same two terms added the other way round, the same number, so the block is
    // symmetric; on the diagonal `d_j p_jj d_j + q_j`. With `X = D P₂₂ D` entry by entry
    // (`(d_i p_ij) d_j`), the block is `½(X + Xᵀ)`, `Xᵀ` transposed in registers; `X` and its
    // diagonal are read before the block is written.
    let d: [f64; SENSOR] = std::array::from_fn(|k| phi.d[k]);
    // Rows 9–11 of `X` are products of the chain's entries of `D` and `P` (`d_i`, `i < 12`;
    // rows `i < 21`, in bounds), which nothing stores: loaded as whole vectors (a zero-padded
    // load let the compiler emit a form of `vmovq` that callgrind cannot decode).
    let dp = phi.d.as_slice().as_ptr();
    let dv = [0, 4, 8].map(|r| _mm256_loadu_pd(dp.add(r)));
    let x: [Col; SENSOR] = std::array::from_fn(|j| {
        let pj = s[9 + j].as_ptr().add(9);
        let dj = _mm256_set1_pd(d[j]);
        std::array::from_fn(|v| {
            _mm256_mul_pd(_mm256_mul_pd(dv[v], _mm256_loadu_pd(pj.add(4 * v))), dj)
        })
    });
    let diagonal: [f64; SENSOR] =
        std::array::from_fn(|j| d[j] * s[9 + j][9 + j] * d[j] + q.sensor[j]);
    let x_t = transpose9(&x);
    let half = _mm256_set1_pd(0.5);
    for j in 0..SENSOR {
        let col: Col =
            std::array::from_fn(|v| _mm256_mul_pd(half, _mm256_add_pd(x[j][v], x_t[j][v])));
        store9(s[9 + j].as_mut_ptr().add(9), &col);
        s[9 + j][9 + j] = diagonal[j];
    }
    if !chain_coupled {
        return;
    }
    for (j, ncj) in nc.iter().enumerate() {
        store9(s[C + j].as_mut_ptr(), ncj);
        for i in 0..9 {
            s[i][C + j] = s[C + j][i];
            let sc = d[i] * s[C + j][9 + i];
            s[C + j][9 + i] = sc;
            s[9 + i][C + j] = sc;
        }
    }
}
