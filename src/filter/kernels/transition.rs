//! `Φ`'s blocks ([`crate::filter::model::Transition::over`]) in four-lane operations on the
//! padded 9-row columns ([`super::lanes`]): each entry takes the portable build's IEEE
//! operations in the same order, the exact zeros' products and sums included (so the signs
//! of zeros too), so the blocks are the same bit for bit (tested). `F₁²` and `F₁C` are the
//! column sums of nalgebra's products, `A` and `B` formed in registers and stored once.

use super::lanes::{column, store9, Col};
use crate::filter::model::{Transition, S};
use nalgebra::{Matrix3, SMatrix, SVector};
use std::arch::x86_64::*;

/// `A = I + F₁Δt + ½(F₁Δt)²` and `B = F₂Δt + ½(F₁Δt F₂Δt + F₂Δt F₃Δt)` into `t.a` and
/// `t.b`, from `F₁`, the coupling's attitude matrix `c` (`F₂`'s blocks `C`, `−C`, `−C` before
/// the `Δt`) and `F₃Δt` (`f3_dt`).
///
/// # Safety
/// The CPU must have AVX.
#[inline]
#[target_feature(enable = "avx")]
pub(in crate::filter) unsafe fn blocks_avx(
    t: &mut Transition,
    f1: &SMatrix<f64, 9, 9>,
    c: &Matrix3<f64>,
    f3_dt: &SVector<f64, S>,
    dt: f64,
) {
    let vdt = _mm256_set1_pd(dt);
    let zero = _mm256_setzero_pd();
    let f1 = &f1.data.0;
    // `F₁Δt`, padded (rows 9–11 zero).
    let mut f: [Col; 9] = [[zero; 3]; 9];
    for (o, col) in f.iter_mut().zip(f1) {
        let p = col.as_ptr();
        *o = [
            _mm256_mul_pd(_mm256_loadu_pd(p), vdt),
            _mm256_mul_pd(_mm256_loadu_pd(p.add(4)), vdt),
            _mm256_mul_pd(_mm256_set_pd(0.0, 0.0, 0.0, *p.add(8)), vdt),
        ];
    }
    // Entry `(k, j)` of `F₁Δt` (the products' broadcasts), read from the padded columns.
    let fs = f.as_ptr() as *const f64;
    let entry = |k: usize, j: usize| *fs.add(12 * j + k);
    let half = _mm256_set1_pd(0.5);
    // `A`: `(I + F₁Δt) + ½ (F₁Δt)²`, column by column.
    for j in 0..9 {
        let sq = column::<3, 9>(&f, |k| entry(k, j));
        let mut unit = [0.0; 12];
        unit[j] = 1.0;
        let u = unit.as_ptr();
        let mut a: Col = [zero; 3];
        for v in 0..3 {
            let i_f = _mm256_add_pd(_mm256_loadu_pd(u.add(4 * v)), f[j][v]);
            a[v] = _mm256_add_pd(i_f, _mm256_mul_pd(half, sq[v]));
        }
        store9(t.a.data.0[j].as_mut_ptr(), &a);
    }
    // `C Δt`.
    let c = c * dt;
    let vel: &[Col; 3] = f[3..6].try_into().expect("three columns");
    let att: &[Col; 3] = f[6..9].try_into().expect("three columns");
    let sign = _mm256_set1_pd(-0.0);
    for k in 0..3 {
        let ck = c.column(k);
        // Column `k` of `F₁Δt`'s velocity columns times `CΔt`, and minus its attitude
        // columns times `CΔt` (`F₁F₂`'s columns for the accelerometer bias, and for the
        // gyro bias and `β`).
        let f1_c_vel = column::<3, 3>(vel, |m| c[(m, k)]);
        let mut f1_c_att = column::<3, 3>(att, |m| c[(m, k)]);
        for x in f1_c_att.iter_mut() {
            *x = _mm256_xor_pd(*x, sign);
        }
        // `F₂Δt`'s column: `CΔt`'s column `k` in the velocity rows 3–5, or its negation in
        // the attitude rows 6–8, zeros elsewhere.
        let f2_acc: Col = [
            _mm256_set_pd(ck[0], 0.0, 0.0, 0.0),
            _mm256_set_pd(0.0, 0.0, ck[2], ck[1]),
            zero,
        ];
        let f2_gyr: Col = [
            zero,
            _mm256_set_pd(-ck[1], -ck[0], 0.0, 0.0),
            _mm256_set_pd(0.0, 0.0, 0.0, -ck[2]),
        ];
        for (j, f2, f1_f2) in [
            (k, &f2_acc, &f1_c_vel),
            (3 + k, &f2_gyr, &f1_c_att),
            (6 + k, &f2_gyr, &f1_c_att),
        ] {
            let f3 = _mm256_set1_pd(f3_dt[j]);
            let mut b: Col = [zero; 3];
            for v in 0..3 {
                let f2_f3 = _mm256_mul_pd(f2[v], f3);
                b[v] = _mm256_add_pd(f2[v], _mm256_mul_pd(half, _mm256_add_pd(f1_f2[v], f2_f3)));
            }
            store9(t.b.data.0[j].as_mut_ptr(), &b);
        }
    }
}
