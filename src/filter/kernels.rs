//! The covariance's hot kernels: the block prediction `Φ P Φᵀ + Q_d` on fixed arrays, and the
//! update's symmetric downdate `P − G Gᵀ` ([`downdate`]) and the joint updates' Joseph step
//! `P − K Uᵀ + W Kᵀ` ([`joseph`]) on the upper triangle (`kernels/update.rs`). Column-major
//! (nalgebra's storage). The prediction sums each product as a column update
//! `out[:, j] += x[:, k] y[k, j]` over `k` in order: every entry is the same sum in the same
//! order as nalgebra's product of the same operands (its `gemm` is that column loop), so the
//! results are bit-identical to [`reference`], while the column loops run on whole columns
//! (vectorised) instead of strided views and their temporaries.
//!
//! [`reference`] keeps the nalgebra forms they replaced, for the tests and the benchmark.

use super::model::{DiscreteNoise, NavSensor, StateMat, Transition, N, POS, SENSOR};
use nalgebra::SMatrix;

mod update;
#[cfg(test)]
use update::joseph_any;
pub use update::{downdate, joseph};

/// A block of 9-row columns, each padded to [`ROWS`] with zeros so that the column loops run
/// on whole vectors (column-major: `b[j][i]` is row `i`, column `j`). The padding rows only
/// ever hold zeros and products of zeros; no real row reads them.
type Cols<const C: usize> = [[f64; ROWS]; C];
const ROWS: usize = 12;

/// A 9 × `C` block of `P` as the right operand of [`times`], read in place: only its entries
/// are read (as scalars), never whole columns, so it needs no padded copy.
type Block<'a, const C: usize> = [&'a [f64; 9]; C];

/// The 9 × `C` block of `p` at rows `r`…`r + 8`, columns `c`…, in place.
#[inline(always)]
fn block<const C: usize>(p: &[[f64; N]; N], r: usize, c: usize) -> Block<'_, C> {
    // Rows `r..r + 9` of a 21-row column: the length is known, so the conversion cannot fail.
    std::array::from_fn(|j| p[c + j][r..r + 9].try_into().expect("nine rows"))
}

/// `X Y` with `X` 9 × 9: column `j` is `Σ_k X[:, k] Y[k, j]`, `k` in order. With `SPARSE`, `X`
/// is a `B` of the error model's shape (position rows zero outside the accelerometer-bias
/// columns `k < 3`, [`Transition::at`]): its products there are zero, and adding them gives what
/// leaving them out gives (the same values, up to the sign of a zero sum).
#[inline(always)]
fn times<const C: usize>(x: &Cols<9>, y: &Cols<C>) -> Cols<C> {
    times_block(
        x,
        &std::array::from_fn(|j| y[j][..9].try_into().expect("nine rows")),
    )
}

/// [`times`] with `Y` a block of `P` in place.
#[inline(always)]
fn times_block<const C: usize>(x: &Cols<9>, y: &Block<'_, C>) -> Cols<C> {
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

/// Rows `0..R` of column `j` of `M Xᵀ` (`X` 9 × `K`, the first `cols` entries of its row `j`
/// taken), into `o`: [`times_transpose`]'s sum for those rows, in the same order.
#[inline(always)]
fn times_transpose_rows<const R: usize, const K: usize>(
    o: &mut [f64; ROWS],
    m: &Cols<K>,
    x: &Cols<K>,
    j: usize,
    cols: usize,
) {
    for i in 0..R {
        o[i] = m[0][i] * x[0][j];
    }
    for k in 1..cols {
        for i in 0..R {
            o[i] += m[k][i] * x[k][j];
        }
    }
}

/// The upper triangle of `M₁ Aᵀ + M₂ Bᵀ + Q` (symmetric: `Φ P Φᵀ`'s navigation block): of column
/// `j` only rows `i ≤ j` are used, so each column is summed over the whole vectors that hold
/// them (4, 8 or 12 rows) instead of 12. Each entry is [`times_transpose`]'s and [`add`]'s sum
/// in their order; the rows below the diagonal hold partial or no sums and are not read.
#[inline(always)]
fn upper_product_sum(
    m1: &Cols<9>,
    a: &Cols<9>,
    m2: &Cols<9>,
    b: &Cols<9>,
    bt_cols: impl Fn(usize) -> usize,
    q: &Cols<9>,
) -> Cols<9> {
    #[inline(always)]
    fn column<const R: usize>(
        o: &mut [f64; ROWS],
        t: &mut [f64; ROWS],
        (m1, a, m2, b, q): (&Cols<9>, &Cols<9>, &Cols<9>, &Cols<9>, &Cols<9>),
        j: usize,
        b_cols: usize,
    ) {
        times_transpose_rows::<R, 9>(o, m1, a, j, 9);
        times_transpose_rows::<R, 9>(t, m2, b, j, b_cols);
        for i in 0..R {
            o[i] = (o[i] + t[i]) + q[j][i];
        }
    }
    let mut out = [[0.0; ROWS]; 9];
    let mut t = [0.0; ROWS];
    let ops = (m1, a, m2, b, q);
    for (j, o) in out.iter_mut().enumerate() {
        match j {
            0..=3 => column::<4>(o, &mut t, ops, j, bt_cols(j)),
            4..=7 => column::<8>(o, &mut t, ops, j, bt_cols(j)),
            _ => column::<ROWS>(o, &mut t, ops, j, bt_cols(j)),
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

/// The 9 × `C` block of `p` at rows `r`…`r + 8`, columns `c`…, padded.
#[inline(always)]
fn load<const C: usize>(p: &[[f64; N]; N], r: usize, c: usize) -> Cols<C> {
    std::array::from_fn(|j| pad(p[c + j][r..r + 9].try_into().expect("nine rows")))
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

/// [`predict_blocks_any`] compiled for AVX: four lanes per operation, the same IEEE operations
/// on each (no fused multiply-add: Rust never contracts), so the same results as without.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn predict_blocks_avx(pm: &mut StateMat, phi: &Transition, q: &DiscreteNoise) {
    predict_blocks_any(pm, phi, q);
}

#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
#[inline(always)]
fn predict_blocks_any(pm: &mut StateMat, phi: &Transition, q: &DiscreteNoise) {
    if position_rows_accel_only(&phi.b) {
        predict_blocks_with::<true>(pm, phi, q);
    } else {
        predict_blocks_with::<false>(pm, phi, q);
    }
}

#[inline(always)]
fn predict_blocks_with<const SPARSE: bool>(pm: &mut StateMat, phi: &Transition, q: &DiscreteNoise) {
    const C: usize = 9 + SENSOR;
    let a = padded(&phi.a.data.0);
    let b = padded(&phi.b.data.0);
    // `M Bᵀ`: column `j < 3` takes row `j` of `B`, whose non-zero entries (when sparse) are the
    // first three.
    let bt_cols = |j: usize| if SPARSE && j < 3 { 3 } else { 9 };
    let p = &pm.data.0;
    // The chain's cross-covariances with the other states are zero for a method without the
    // chain state (`P₀` and every update leave them zero), and `Φ` keeps a zero block zero:
    // then the chain's rows and columns need no product and are left as they are (`A·0 + B·0`
    // is a zero, up to its sign).
    let chain_coupled = p[C..].iter().any(|col| col[..C].iter().any(|x| *x != 0.0));
    // `P`'s blocks as right operands are read in place; the two the output's writes overlap
    // are copied.
    let p22 = load::<9>(p, 9, 9);
    let p2c = chain_coupled.then(|| load::<{ N - C }>(p, 9, C));
    // `A P₁ⱼ + B P₂ⱼ`, the sum formed in the first product's array ([`add`]'s sums).
    let mut m1 = times_block(&a, &block(p, 0, 0));
    add_to(&mut m1, &times_block(&b, &block(p, 9, 0)));
    let mut m2 = times_block(&a, &block(p, 0, 9));
    add_to(&mut m2, &times(&b, &p22));
    // Symmetric: its upper triangle only, mirrored below.
    let tl = upper_product_sum(&m1, &a, &m2, &b, bt_cols, &padded(&q.nav.data.0));
    let nc = p2c
        .as_ref()
        .map(|p2c| add(&times_block(&a, &block(p, 0, C)), &times(&b, p2c)));
    let d: [f64; SENSOR] = std::array::from_fn(|k| phi.d[k]);
    let qs = &q.nav_sensor.data.0;
    let s = &mut pm.data.0;
    for j in 0..9 {
        for i in 0..9 {
            s[j][i] = if i <= j { tl[j][i] } else { tl[i][j] };
            let tr = m2[j][i] * d[j] + qs[j][i];
            s[9 + j][i] = tr;
            s[i][9 + j] = tr;
        }
    }
    // `½(D P₂₂ D + (D P₂₂ D)ᵀ)`: entry `(i, j)` is `½(d_i p_ij d_j + d_j p_ji d_i)`, and entry
    // `(j, i)` the same two terms added the other way round, which is the same number: the
    // whole block is formed column by column (whole vectors, no branch), symmetric as the
    // upper triangle mirrored was. On the diagonal `½(y + y)` is `y = d_i p_ii d_i + q_i`
    // exactly. Where `D` is exactly 1 (the random-walk biases) the products by it are exact.
    let p22t: [[f64; 9]; 9] = std::array::from_fn(|j| std::array::from_fn(|i| p22[i][j]));
    for j in 0..SENSOR {
        let mut col = [0.0; SENSOR];
        for i in 0..SENSOR {
            col[i] = 0.5 * (d[i] * p22[j][i] * d[j] + d[j] * p22t[j][i] * d[i]);
        }
        col[j] = d[j] * p22[j][j] * d[j] + q.sensor[j];
        s[9 + j][9..9 + SENSOR].copy_from_slice(&col);
    }
    let (Some(nc), Some(p2c)) = (nc, p2c) else {
        return;
    };
    for j in 0..N - C {
        for i in 0..9 {
            s[C + j][i] = nc[j][i];
            s[i][C + j] = nc[j][i];
            let sc = d[i] * p2c[j][i];
            s[C + j][9 + i] = sc;
            s[9 + i][C + j] = sc;
        }
    }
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
