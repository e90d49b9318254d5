//! The covariance's hot kernels: the block prediction `Φ P Φᵀ + Q_d` on fixed arrays, and the
//! Joseph update's `P − K Uᵀ + W Kᵀ` on the upper triangle ([`joseph`]). Column-major
//! (nalgebra's storage). The prediction sums each product as a column update
//! `out[:, j] += x[:, k] y[k, j]` over `k` in order: every entry is the same sum in the same
//! order as nalgebra's product of the same operands (its `gemm` is that column loop), so the
//! results are bit-identical to [`reference`], while the column loops run on whole columns
//! (vectorised) instead of strided views and their temporaries.
//!
//! [`reference`] keeps the nalgebra forms they replaced, for the tests and the benchmark.

use super::model::{DiscreteNoise, NavSensor, StateMat, Transition, N, POS, SENSOR};
use nalgebra::SMatrix;

/// A block of 9-row columns, each padded to [`ROWS`] with zeros so that the column loops run
/// on whole vectors (column-major: `b[j][i]` is row `i`, column `j`). The padding rows only
/// ever hold zeros and products of zeros; no real row reads them.
type Cols<const C: usize> = [[f64; ROWS]; C];
const ROWS: usize = 12;

/// `X Y` with `X` 9 × 9: column `j` is `Σ_k X[:, k] Y[k, j]`, `k` in order. With `SPARSE`, `X`
/// is a `B` of the error model's shape (position rows zero outside the accelerometer-bias
/// columns `k < 3`, [`Transition::at`]): its products there are zero, and adding them gives what
/// leaving them out gives (the same values, up to the sign of a zero sum).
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
    for (o, bj) in out.iter_mut().zip(b) {
        for i in 0..ROWS {
            o[i] += bj[i];
        }
    }
    out
}

/// The 9 × `C` block of `p` at rows `r`…`r + 8`, columns `c`…, padded.
#[inline(always)]
fn load<const C: usize>(p: &[[f64; N]; N], r: usize, c: usize) -> Cols<C> {
    let mut out = [[0.0; ROWS]; C];
    for (j, o) in out.iter_mut().enumerate() {
        o[..9].copy_from_slice(&p[c + j][r..r + 9]);
    }
    out
}

/// A 9 × `C` matrix, padded.
#[inline(always)]
fn padded<const C: usize>(m: &[[f64; 9]; C]) -> Cols<C> {
    let mut out = [[0.0; ROWS]; C];
    for (o, mj) in out.iter_mut().zip(m) {
        o[..9].copy_from_slice(mj);
    }
    out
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
    if std::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked just above).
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
    let p11 = load::<9>(p, 0, 0);
    let p21 = load::<9>(p, 9, 0);
    let p12 = load::<9>(p, 0, 9);
    let p22 = load::<9>(p, 9, 9);
    let p1c = load::<{ N - C }>(p, 0, C);
    let p2c = load::<{ N - C }>(p, 9, C);
    let m1 = add(&times(&a, &p11), &times(&b, &p21));
    let m2 = add(&times(&a, &p12), &times(&b, &p22));
    let tl = add(
        &add(
            &times_transpose(&m1, &a, |_| 9),
            &times_transpose(&m2, &b, bt_cols),
        ),
        &padded(&q.nav.data.0),
    );
    let nc = add(&times(&a, &p1c), &times(&b, &p2c));
    let d: [f64; SENSOR] = std::array::from_fn(|k| phi.d[k]);
    let qs = &q.nav_sensor.data.0;
    let s = &mut pm.data.0;
    for j in 0..9 {
        for i in 0..9 {
            let v = 0.5 * (tl[j][i] + tl[i][j]);
            s[j][i] = v;
            let tr = m2[j][i] * d[j] + qs[j][i];
            s[9 + j][i] = tr;
            s[i][9 + j] = tr;
        }
    }
    let br = |i: usize, j: usize| {
        let x = d[i] * p22[j][i] * d[j];
        if i == j {
            x + q.sensor[i]
        } else {
            x
        }
    };
    for j in 0..SENSOR {
        for i in 0..SENSOR {
            s[9 + j][9 + i] = 0.5 * (br(i, j) + br(j, i));
        }
    }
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

/// The Joseph step `P ← P − K Uᵀ + W Kᵀ` (see [`super::Kalman::joseph`]) on the upper triangle:
/// entry `(i, j)`, `i ≤ j`, is [`reference::joseph`]'s `E_ij` and is mirrored to `(j, i)`.
/// The reference averages `E_ij` and `E_ji`, which differ only by rounding (the exact
/// expression is symmetric), so the two agree to rounding of the entries' terms; this runs
/// column by column on whole contiguous columns, without the reference's strided pairs.
pub fn joseph<const M: usize>(
    pm: &mut StateMat,
    k: &SMatrix<f64, N, M>,
    ph_t: &SMatrix<f64, N, M>,
    w: &SMatrix<f64, N, M>,
) {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX (checked just above).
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
fn joseph_any<const M: usize>(
    pm: &mut StateMat,
    k: &SMatrix<f64, N, M>,
    ph_t: &SMatrix<f64, N, M>,
    w: &SMatrix<f64, N, M>,
) {
    let (kc, uc, wc) = (&k.data.0, &ph_t.data.0, &w.data.0);
    let p = &mut pm.data.0;
    for j in 0..N {
        // Column `j` in full (fixed length: vectorised): it is still the prior's, as only
        // columns left of it were written so far. Of it, rows `i ≤ j` are kept, mirrored to
        // row `j`; the rows below are written when their own column comes.
        let mut ku = [0.0; N];
        let mut wk = [0.0; N];
        for i in 0..N {
            ku[i] = kc[0][i] * uc[0][j];
            wk[i] = wc[0][i] * kc[0][j];
        }
        for m in 1..M {
            for i in 0..N {
                ku[i] += kc[m][i] * uc[m][j];
                wk[i] += wc[m][i] * kc[m][j];
            }
        }
        let col = &mut p[j];
        for i in 0..N {
            col[i] = (col[i] - ku[i]) + wk[i];
        }
        let e = *col;
        for i in 0..j {
            p[i][j] = e[i];
        }
    }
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

    /// The block prediction on nalgebra views and products.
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
            .copy_from(&(0.5 * (tl + tl.transpose())));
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
mod tests {
    use super::*;
    use crate::filter::model::{StateVec, S};
    use nalgebra::SVector;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random symmetric positive definite `P` spread over many orders of magnitude, as the
    /// filter's is (position in rad², biases in (rad/s)²).
    fn random_spd(rng: &mut ChaCha8Rng) -> StateMat {
        let l = StateMat::from_fn(|_, _| rng.random::<f64>() - 0.5);
        let scale = StateVec::from_fn(|_, _| 10f64.powf(-12.0 * rng.random::<f64>()));
        let p = l * l.transpose() + StateMat::identity() * 0.1;
        // Exactly symmetric, as the filter keeps it.
        StateMat::from_fn(|i, j| {
            let (i, j) = (i.min(j), i.max(j));
            scale[i] * p[(i, j)] * scale[j]
        })
    }

    /// A random `Φ`, its `B` with the error model's zero position rows or dense.
    fn random_transition(rng: &mut ChaCha8Rng, sparse: bool) -> Transition {
        let a = SMatrix::<f64, 9, 9>::from_fn(|i, j| {
            0.1 * (rng.random::<f64>() - 0.5) + if i == j { 1.0 } else { 0.0 }
        });
        let mut b = NavSensor::from_fn(|_, _| 0.1 * (rng.random::<f64>() - 0.5));
        if sparse {
            b.fixed_view_mut::<3, { SENSOR - 3 }>(POS, 3).fill(0.0);
        }
        let d = SVector::<f64, S>::from_fn(|i, _| if (6..9).contains(&i) { 0.99 } else { 1.0 });
        Transition { a, b, d }
    }

    fn random_noise(rng: &mut ChaCha8Rng) -> DiscreteNoise {
        let g = SMatrix::<f64, 9, 9>::from_fn(|_, _| 1e-4 * (rng.random::<f64>() - 0.5));
        DiscreteNoise {
            nav: g * g.transpose(),
            nav_sensor: NavSensor::from_fn(|_, _| 1e-9 * (rng.random::<f64>() - 0.5)),
            sensor: SVector::<f64, SENSOR>::from_fn(|_, _| 1e-10 * rng.random::<f64>()),
        }
    }

    /// Largest entry difference relative to the largest entry of its row and column (the
    /// entries of `P` span many orders of magnitude).
    fn scaled_difference(a: &StateMat, b: &StateMat) -> f64 {
        let d = a.diagonal().map(|x| x.abs().sqrt());
        StateMat::from_fn(|i, j| (a[(i, j)] - b[(i, j)]).abs() / (d[i] * d[j]).max(1e-300)).max()
    }

    #[test]
    fn joseph_triangle_equals_the_reference_to_rounding() {
        let mut rng = ChaCha8Rng::seed_from_u64(21);
        for trial in 0..40 {
            let p0 = random_spd(&mut rng);
            // A sparse H of one to three rows (velocity and attitude columns, or an identity
            // block), the filter's shapes, and an R of the innovation's scale.
            let m_rows = 1 + trial % 3;
            let cols: Vec<usize> = if trial % 2 == 0 {
                (3..9).collect()
            } else {
                (0..3).collect()
            };
            let mut h = SMatrix::<f64, 3, N>::zeros();
            for r in 0..m_rows {
                for &c in &cols {
                    h[(r, c)] = rng.random::<f64>() - 0.5;
                }
            }
            let h = h.rows(0, m_rows).into_owned();
            let hph = &h * p0 * h.transpose();
            let r = nalgebra::DMatrix::<f64>::from_diagonal_element(m_rows, m_rows, 1e-3)
                * hph.diagonal().max();
            let s = &hph + r;
            let u = p0 * h.transpose();
            let k = &u * s.clone().try_inverse().unwrap();
            let w = &k * &s - &u;
            let (mut fast, mut slow) = (p0, p0);
            macro_rules! run {
                ($m:literal) => {{
                    let k = SMatrix::<f64, N, $m>::from_iterator(k.iter().copied());
                    let u = SMatrix::<f64, N, $m>::from_iterator(u.iter().copied());
                    let w = SMatrix::<f64, N, $m>::from_iterator(w.iter().copied());
                    joseph(&mut fast, &k, &u, &w);
                    reference::joseph(&mut slow, &k, &u, &w);
                    let mut portable = p0;
                    joseph_any(&mut portable, &k, &u, &w);
                    assert_eq!(portable.as_slice(), fast.as_slice(), "trial {trial}");
                }};
            }
            match m_rows {
                1 => run!(1),
                2 => run!(2),
                _ => run!(3),
            }
            assert_eq!(fast, fast.transpose(), "trial {trial}");
            // The reference's average of E_ij and E_ji against E_ij: rounding of the terms (of
            // the prior's scale `√(P_ii P_jj)`; the update may cancel most of them).
            let d = p0.diagonal().map(f64::sqrt);
            let err =
                StateMat::from_fn(|i, j| (fast[(i, j)] - slow[(i, j)]).abs() / (d[i] * d[j])).max();
            assert!(err < 1e-13, "trial {trial}: {err:e}");
            assert_eq!(fast.diagonal(), slow.diagonal(), "trial {trial}");
        }
    }

    #[test]
    fn block_prediction_equals_the_reference_bit_for_bit_and_the_dense_product() {
        let mut rng = ChaCha8Rng::seed_from_u64(17);
        for trial in 0..40 {
            let phi = random_transition(&mut rng, trial % 2 == 0);
            let q = random_noise(&mut rng);
            let p0 = random_spd(&mut rng);
            let mut fast = p0;
            predict_blocks(&mut fast, &phi, &q);
            let mut portable = p0;
            predict_blocks_any(&mut portable, &phi, &q);
            let mut slow = p0;
            reference::predict_blocks(&mut slow, &phi, &q);
            // Same sums in the same order: equal values (`==`: a zero sum may differ in sign).
            assert_eq!(fast.as_slice(), slow.as_slice(), "trial {trial}");
            assert_eq!(portable.as_slice(), slow.as_slice(), "trial {trial}");
            // And ΦPΦᵀ + Q_d in full, to rounding (1e-13 of the entries' scale).
            let f = phi.full();
            let dense = f * p0 * f.transpose() + q.full();
            let err = scaled_difference(&dense, &fast);
            assert!(err < 1e-13, "trial {trial}: {err:e}");
            assert_eq!(fast, fast.transpose());
        }
    }
}
