//! The covariance's hot kernels: the block prediction `Φ P Φᵀ + Q_d` on fixed arrays, and the
//! update's symmetric downdate `P − G Gᵀ` ([`downdate`]) and the joint updates' Joseph step
//! `P − K Uᵀ + W Kᵀ` ([`joseph`]) on the upper triangle (`kernels/update.rs`). Column-major
//! (nalgebra's storage). The products sum each column as a column update
//! `out[:, j] += x[:, k] y[k, j]` over `k` in order: every entry is the same sum in the same
//! order as nalgebra's product of the same operands (its `gemm` is that column loop), so the
//! results are bit-identical to [`reference`], while the column loops run on whole columns
//! (vectorised) instead of strided views and their temporaries. The prediction's AVX build
//! (`kernels/predict.rs`) writes those loops in four-lane operations; without AVX the
//! prediction is [`reference`]'s.
//!
//! [`reference`] keeps the nalgebra forms they replaced, for the tests and the benchmark.

use super::model::{DiscreteNoise, NavSensor, StateMat, Transition, N, POS, SENSOR};
use nalgebra::SMatrix;

#[cfg(target_arch = "x86_64")]
mod lanes;
#[cfg(target_arch = "x86_64")]
mod predict;
#[cfg(target_arch = "x86_64")]
mod transition;
#[cfg(target_arch = "x86_64")]
pub(super) use transition::blocks_avx as transition_blocks_avx;
mod update;
#[cfg(target_arch = "x86_64")]
use predict::predict_blocks_avx;
#[cfg(test)]
use update::joseph_any;
pub use update::{downdate, joseph};

/// A block of 9-row columns, each padded to [`ROWS`] with zeros so that the column loops run
/// on whole vectors (column-major: `b[j][i]` is row `i`, column `j`). The padding rows only
/// ever hold zeros and products of zeros; no real row reads them.
type Cols<const C: usize> = [[f64; ROWS]; C];
const ROWS: usize = 12;

/// `X Y` with `X` 9 × 9: column `j` is `Σ_k X[:, k] Y[k, j]`, `k` in order.
#[inline(always)]
fn times<const C: usize>(x: &Cols<9>, y: &Cols<C>) -> Cols<C> {
    let mut out = [[0.0; ROWS]; C];
    for (o, yj) in out.iter_mut().zip(y) {
        for i in 0..ROWS {
            o[i] = x[0][i] * yj[0];
        }
        for k in 1..9 {
            for i in 0..ROWS {
                o[i] += x[k][i] * yj[k];
            }
        }
    }
    out
}

/// `M Xᵀ` with `X` 9 × `K`, of whose row `j` only the first `cols(j)` entries are not zero.
#[inline(always)]
fn times_transpose<const K: usize>(
    m: &Cols<K>,
    x: &Cols<K>,
    cols: impl Fn(usize) -> usize,
) -> Cols<9> {
    let mut out = [[0.0; ROWS]; 9];
    for (j, o) in out.iter_mut().enumerate() {
        for i in 0..ROWS {
            o[i] = m[0][i] * x[0][j];
        }
        for k in 1..cols(j) {
            for i in 0..ROWS {
                o[i] += m[k][i] * x[k][j];
            }
        }
    }
    out
}

#[inline(always)]
fn add<const C: usize>(a: &Cols<C>, b: &Cols<C>) -> Cols<C> {
    let mut out = *a;
    add_to(&mut out, b);
    out
}

/// [`add`] into its first operand, which is not copied.
#[inline(always)]
fn add_to<const C: usize>(a: &mut Cols<C>, b: &Cols<C>) {
    for (o, bj) in a.iter_mut().zip(b) {
        for i in 0..ROWS {
            o[i] += bj[i];
        }
    }
}

/// A 9-row column padded with zeros, as one value (no zeroed array to copy into).
#[inline(always)]
fn pad(c: &[f64; 9]) -> [f64; ROWS] {
    [
        c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8], 0.0, 0.0, 0.0,
    ]
}

/// A 9 × `C` matrix, padded.
#[inline(always)]
fn padded<const C: usize>(m: &[[f64; 9]; C]) -> Cols<C> {
    std::array::from_fn(|j| pad(&m[j]))
}

/// Whether `B` has the error model's shape (position rows zero outside the accelerometer-bias
/// columns).
fn position_rows_accel_only(b: &NavSensor) -> bool {
    b.fixed_view::<3, { SENSOR - 3 }>(POS, 3)
        .iter()
        .all(|x| *x == 0.0)
}

/// `P ← Φ P Φᵀ + Q_d` on `Φ`'s non-zero blocks (see [`super::Kalman::predict_blocks`]).
pub fn predict_blocks(pm: &mut StateMat, phi: &Transition, q: &DiscreteNoise) {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::avx() {
        // SAFETY: the CPU has AVX (`cpu::avx` checked it).
        unsafe { predict_blocks_avx(pm, phi, q) };
        return;
    }
    // Without AVX the padded columns gain nothing (measured: worse than nalgebra's products
    // under SSE2), and the nalgebra form gives the same values.
    reference::predict_blocks(pm, phi, q);
}

/// The padded columns back as a 9 × `C` matrix.
#[inline(always)]
fn unpadded<const C: usize>(m: &Cols<C>) -> SMatrix<f64, 9, C> {
    SMatrix::from_fn(|i, j| m[j][i])
}

/// `F F` for a 9 × 9 `F` on the padded columns (`Φ`'s second-order term, [`Transition::over`]):
/// the same sums in the same order as nalgebra's product. Inlined into its caller's build
/// (AVX there).
#[inline(always)]
pub(super) fn square(f: &SMatrix<f64, 9, 9>) -> SMatrix<f64, 9, 9> {
    let f = padded(&f.data.0);
    unpadded(&times(&f, &f))
}

/// `X₁ Y₁ᵀ + X₂ Bᵀ` (9 × 9) on the padded columns, with `X₁`, `Y₁` 9 × 6 and `X₂`, `B`
/// 9 × [`SENSOR`] (`B` of the error model's shape or any): `Q_d`'s navigation block before
/// its trapezoid ([`super::model::discrete_noise`]). The same sums in the same order as
/// nalgebra's products (`B`'s zero position entries add exact zeros there).
#[inline(always)]
pub(super) fn two_products_transposed(
    x1: &SMatrix<f64, 9, 6>,
    y1: &SMatrix<f64, 9, 6>,
    x2: &NavSensor,
    b: &NavSensor,
) -> SMatrix<f64, 9, 9> {
    let sparse = position_rows_accel_only(b);
    let t1 = times_transpose(&padded(&x1.data.0), &padded(&y1.data.0), |_| 6);
    let t2 = times_transpose(&padded(&x2.data.0), &padded(&b.data.0), |j| {
        if sparse && j < 3 {
            3
        } else {
            9
        }
    });
    unpadded(&add(&t1, &t2))
}

/// The nalgebra forms: the tests' and the benchmark's references of the prediction and of the
/// Joseph step.
pub mod reference {
    use super::*;
    use nalgebra::{Const, Matrix, Storage};

    /// `Φ`'s sensor-coupling block `B` with its structure (see [`times`]): products with such
    /// a `B` leave its zero terms out; any other `B` is multiplied in full.
    pub(crate) struct SparseB<'a> {
        b: &'a NavSensor,
        pub(crate) position_rows_accel_only: bool,
    }

    impl<'a> SparseB<'a> {
        pub(crate) fn of(b: &'a NavSensor) -> Self {
            SparseB {
                b,
                position_rows_accel_only: position_rows_accel_only(b),
            }
        }

        /// `B M`.
        pub(crate) fn times<const C: usize, S: Storage<f64, Const<SENSOR>, Const<C>>>(
            &self,
            m: &Matrix<f64, Const<SENSOR>, Const<C>, S>,
        ) -> SMatrix<f64, 9, C> {
            if !self.position_rows_accel_only {
                return self.b * m;
            }
            let mut out = SMatrix::<f64, 9, C>::zeros();
            out.fixed_rows_mut::<3>(POS)
                .copy_from(&(self.b.fixed_view::<3, 3>(POS, 0) * m.fixed_rows::<3>(0)));
            out.fixed_rows_mut::<6>(3)
                .copy_from(&(self.b.fixed_rows::<6>(3) * m));
            out
        }

        /// `M Bᵀ`.
        pub(crate) fn right_times_transpose(
            &self,
            m: &SMatrix<f64, 9, SENSOR>,
        ) -> SMatrix<f64, 9, 9> {
            if !self.position_rows_accel_only {
                return m * self.b.transpose();
            }
            let mut out = SMatrix::<f64, 9, 9>::zeros();
            out.fixed_columns_mut::<3>(POS).copy_from(
                &(m.fixed_columns::<3>(0) * self.b.fixed_view::<3, 3>(POS, 0).transpose()),
            );
            out.fixed_columns_mut::<6>(3)
                .copy_from(&(m * self.b.fixed_rows::<6>(3).transpose()));
            out
        }
    }

    /// The block prediction on nalgebra views and products, its symmetric navigation block
    /// taken from the upper triangle (as the kernel does).
    pub fn predict_blocks(pm: &mut StateMat, phi: &Transition, q: &DiscreteNoise) {
        const C: usize = 9 + SENSOR;
        let p = &*pm;
        let p11 = p.fixed_view::<9, 9>(0, 0);
        let p12 = p.fixed_view::<9, SENSOR>(0, 9);
        let p21 = p.fixed_view::<SENSOR, 9>(9, 0);
        let p22 = p.fixed_view::<SENSOR, SENSOR>(9, 9);
        let p1c = p.fixed_view::<9, { N - C }>(0, C);
        let p2c = p.fixed_view::<SENSOR, { N - C }>(9, C);
        let b = SparseB::of(&phi.b);
        let m1 = phi.a * p11 + b.times(&p21);
        let m2 = phi.a * p12 + b.times(&p22);
        let tl = m1 * phi.a.transpose() + b.right_times_transpose(&m2) + q.nav;
        let d = phi.d.fixed_rows::<SENSOR>(0);
        let tr =
            SMatrix::<f64, 9, SENSOR>::from_fn(|i, j| m2[(i, j)] * d[j] + q.nav_sensor[(i, j)]);
        let br = SMatrix::<f64, SENSOR, SENSOR>::from_fn(|i, j| {
            let x = d[i] * p22[(i, j)] * d[j];
            if i == j {
                x + q.sensor[i]
            } else {
                x
            }
        });
        let nc = phi.a * p1c + b.times(&p2c);
        let sc = SMatrix::<f64, SENSOR, { N - C }>::from_fn(|i, j| d[i] * p2c[(i, j)]);
        let p = pm;
        p.fixed_view_mut::<9, 9>(0, 0)
            .copy_from(&SMatrix::<f64, 9, 9>::from_fn(|i, j| {
                tl[(i.min(j), i.max(j))]
            }));
        p.fixed_view_mut::<9, SENSOR>(0, 9).copy_from(&tr);
        p.fixed_view_mut::<SENSOR, 9>(9, 0)
            .copy_from(&tr.transpose());
        p.fixed_view_mut::<SENSOR, SENSOR>(9, 9)
            .copy_from(&(0.5 * (br + br.transpose())));
        p.fixed_view_mut::<9, { N - C }>(0, C).copy_from(&nc);
        p.fixed_view_mut::<{ N - C }, 9>(C, 0)
            .copy_from(&nc.transpose());
        p.fixed_view_mut::<SENSOR, { N - C }>(9, C).copy_from(&sc);
        p.fixed_view_mut::<{ N - C }, SENSOR>(C, 9)
            .copy_from(&sc.transpose());
    }

    /// The Joseph step entry by entry on nalgebra indexing.
    pub fn joseph<const M: usize>(
        pm: &mut StateMat,
        k: &SMatrix<f64, N, M>,
        ph_t: &SMatrix<f64, N, M>,
        w: &SMatrix<f64, N, M>,
    ) {
        let entry = |p: &StateMat, i: usize, j: usize| {
            let mut ku = k[(i, 0)] * ph_t[(j, 0)];
            let mut wk = w[(i, 0)] * k[(j, 0)];
            for m in 1..M {
                ku += k[(i, m)] * ph_t[(j, m)];
                wk += w[(i, m)] * k[(j, m)];
            }
            (p[(i, j)] - ku) + wk
        };
        for j in 0..N {
            for i in 0..j {
                let v = 0.5 * (entry(pm, i, j) + entry(pm, j, i));
                pm[(i, j)] = v;
                pm[(j, i)] = v;
            }
            let v = entry(pm, j, j);
            pm[(j, j)] = 0.5 * (v + v);
        }
    }
}

#[cfg(test)]
mod tests;
