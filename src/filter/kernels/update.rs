//! The update's kernels on the upper triangle of `P`, column by column on each contiguous
//! column's rows up to the diagonal, mirrored below it: the symmetric downdate `P − G Gᵀ` of
//! [`crate::filter::Kalman::update`] and the Joseph step of the joint updates
//! ([`crate::filter::Kalman::joseph`]).

use crate::filter::model::{StateMat, N};
use nalgebra::SMatrix;

/// `P ← P − G Gᵀ` (`G` = `N × M`, the whitened gain of [`crate::filter::Kalman::update`]) on the
/// upper triangle: entry `(i, j)`, `i ≤ j`, is `P_ij − Σ_m G_im G_jm` (`m` in order) and is
/// mirrored to `(j, i)`, so `P` stays exactly symmetric. A column `j` whose row of `G` is zero
/// (a state the observation does not see and that is uncorrelated with those it does, as M3's
/// chain) keeps its entries: `P_ij − 0` is `P_ij`.
pub fn downdate<const M: usize>(pm: &mut StateMat, g: &SMatrix<f64, N, M>) {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::avx() {
        // SAFETY: the CPU has AVX (`cpu::avx` checked it).
        unsafe { downdate_avx(pm, g) };
        return;
    }
    downdate_any(pm, g);
}

/// [`downdate_any`] compiled for AVX (the same IEEE operations lane by lane, no fused
/// multiply-add), so the same results as without.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn downdate_avx<const M: usize>(pm: &mut StateMat, g: &SMatrix<f64, N, M>) {
    downdate_any(pm, g);
}

#[inline(always)]
pub(super) fn downdate_any<const M: usize>(pm: &mut StateMat, g: &SMatrix<f64, N, M>) {
    let gc = &g.data.0;
    let p = &mut pm.data.0;
    for j in 0..N {
        if (0..M).all(|m| gc[m][j] == 0.0) {
            continue;
        }
        // As the Joseph step's columns: rows `i ≤ j` over the whole vectors that hold them.
        match j {
            0..=3 => downdate_column::<4, M>(p, gc, j),
            4..=7 => downdate_column::<8, M>(p, gc, j),
            8..=11 => downdate_column::<12, M>(p, gc, j),
            12..=15 => downdate_column::<16, M>(p, gc, j),
            16..=19 => downdate_column::<20, M>(p, gc, j),
            _ => downdate_column::<N, M>(p, gc, j),
        }
    }
}

/// Rows `0..R` (`R > j`) of the downdate's column `j`; rows `i ≤ j` are mirrored to row `j`.
#[inline(always)]
fn downdate_column<const R: usize, const M: usize>(
    p: &mut [[f64; N]; N],
    gc: &[[f64; N]; M],
    j: usize,
) {
    let mut gg = [0.0; R];
    for i in 0..R {
        gg[i] = gc[0][i] * gc[0][j];
    }
    for gm in &gc[1..] {
        for i in 0..R {
            gg[i] += gm[i] * gm[j];
        }
    }
    // Columns left of `j` and column `j` apart: the mirror reads the column in place.
    let (left, right) = p.split_at_mut(j);
    let col = &mut right[0];
    for i in 0..R {
        col[i] -= gg[i];
    }
    for (i, c) in left.iter_mut().enumerate() {
        c[j] = col[i];
    }
}

/// The Joseph step `P ← P − K Uᵀ + W Kᵀ` (see [`crate::filter::Kalman::joseph`]) on the upper triangle:
/// entry `(i, j)`, `i ≤ j`, is [`super::reference::joseph`]'s `E_ij` and is mirrored to `(j, i)`.
/// The reference averages `E_ij` and `E_ji`, which differ only by rounding (the exact
/// expression is symmetric), so the two agree to rounding of the entries' terms; this runs
/// column by column on each contiguous column's rows up to the diagonal, without the
/// reference's strided pairs.
pub fn joseph<const M: usize>(
    pm: &mut StateMat,
    k: &SMatrix<f64, N, M>,
    ph_t: &SMatrix<f64, N, M>,
    w: &SMatrix<f64, N, M>,
) {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::avx() {
        // SAFETY: the CPU has AVX (`cpu::avx` checked it).
        unsafe { joseph_avx(pm, k, ph_t, w) };
        return;
    }
    joseph_any(pm, k, ph_t, w);
}

/// [`joseph_any`] compiled for AVX (the same IEEE operations lane by lane, no fused
/// multiply-add), so the same results as without.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn joseph_avx<const M: usize>(
    pm: &mut StateMat,
    k: &SMatrix<f64, N, M>,
    ph_t: &SMatrix<f64, N, M>,
    w: &SMatrix<f64, N, M>,
) {
    joseph_any(pm, k, ph_t, w);
}

#[inline(always)]
pub(super) fn joseph_any<const M: usize>(
    pm: &mut StateMat,
    k: &SMatrix<f64, N, M>,
    ph_t: &SMatrix<f64, N, M>,
    w: &SMatrix<f64, N, M>,
) {
    let (kc, uc, wc) = (&k.data.0, &ph_t.data.0, &w.data.0);
    let p = &mut pm.data.0;
    for j in 0..N {
        // Column `j`'s rows `i ≤ j`, summed over the whole vectors that hold them (4, 8, …, 20
        // rows, then all 21): the column is still the prior's, as only columns left of it were
        // written so far. The rows kept are mirrored to row `j`; the rows below are written
        // when their own column comes.
        match j {
            0..=3 => joseph_column::<4, M>(p, kc, uc, wc, j),
            4..=7 => joseph_column::<8, M>(p, kc, uc, wc, j),
            8..=11 => joseph_column::<12, M>(p, kc, uc, wc, j),
            12..=15 => joseph_column::<16, M>(p, kc, uc, wc, j),
            16..=19 => joseph_column::<20, M>(p, kc, uc, wc, j),
            _ => joseph_column::<N, M>(p, kc, uc, wc, j),
        }
    }
}

/// Rows `0..R` (`R > j`) of the Joseph step's column `j`, `(P − K Uᵀ) + W Kᵀ` with each
/// product summed over `m` in order; rows `i ≤ j` are mirrored to row `j`.
#[inline(always)]
fn joseph_column<const R: usize, const M: usize>(
    p: &mut [[f64; N]; N],
    kc: &[[f64; N]; M],
    uc: &[[f64; N]; M],
    wc: &[[f64; N]; M],
    j: usize,
) {
    let mut ku = [0.0; R];
    let mut wk = [0.0; R];
    for i in 0..R {
        ku[i] = kc[0][i] * uc[0][j];
        wk[i] = wc[0][i] * kc[0][j];
    }
    for m in 1..M {
        for i in 0..R {
            ku[i] += kc[m][i] * uc[m][j];
            wk[i] += wc[m][i] * kc[m][j];
        }
    }
    let col = &mut p[j];
    for i in 0..R {
        col[i] = (col[i] - ku[i]) + wk[i];
    }
    let e = *col;
    for i in 0..j {
        p[i][j] = e[i];
    }
}
