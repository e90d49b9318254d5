//! The kernels against their references: the nalgebra forms and the dense products.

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

/// Every entry's bits.
fn bits(p: &StateMat) -> Vec<u64> {
    p.iter().map(|x| x.to_bits()).collect()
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
        let mut slow = p0;
        reference::predict_blocks(&mut slow, &phi, &q);
        // Same sums in the same order: equal values (`==`: a zero sum may differ in sign), and
        // with no zero entry in these inputs the same bits.
        assert_eq!(fast.as_slice(), slow.as_slice(), "trial {trial}");
        assert_eq!(bits(&fast), bits(&slow), "trial {trial}");
        // And ΦPΦᵀ + Q_d in full, to rounding (1e-13 of the entries' scale).
        let f = phi.full();
        let dense = f * p0 * f.transpose() + q.full();
        let err = scaled_difference(&dense, &fast);
        assert!(err < 1e-13, "trial {trial}: {err:e}");
        assert_eq!(fast, fast.transpose());
    }
}

#[test]
fn block_prediction_without_chain_coupling_leaves_the_chain_alone() {
    // A method without the chain state: the chain's rows and columns of `P` are zero but for
    // its own block, which `Φ` (identity there, no noise) keeps.
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    const C: usize = 9 + SENSOR;
    for trial in 0..20 {
        let phi = random_transition(&mut rng, trial % 2 == 0);
        let q = random_noise(&mut rng);
        let mut p0 = random_spd(&mut rng);
        for c in C..N {
            for i in 0..C {
                p0[(i, c)] = 0.0;
                p0[(c, i)] = 0.0;
            }
        }
        let mut fast = p0;
        predict_blocks(&mut fast, &phi, &q);
        let mut slow = p0;
        reference::predict_blocks(&mut slow, &phi, &q);
        assert_eq!(fast.as_slice(), slow.as_slice(), "trial {trial}");
        assert!(fast
            .fixed_view::<C, { N - C }>(0, C)
            .iter()
            .all(|x| *x == 0.0));
        assert_eq!(
            fast.fixed_view::<{ N - C }, { N - C }>(C, C),
            p0.fixed_view::<{ N - C }, { N - C }>(C, C)
        );
        assert_eq!(fast, fast.transpose());
    }
}

/// The prediction kernel's lane functions against nalgebra: `transpose9` is `Xᵀ` (padding
/// zero, whatever `X`'s padding rows hold) and `column9` is `X y`'s columns summed as
/// nalgebra's product sums them, bit for bit on random entries.
#[cfg(target_arch = "x86_64")]
#[test]
fn the_lane_transpose_and_column_sums_are_nalgebras() {
    use super::lanes::{column9, row8, transpose9, Col};
    use std::arch::x86_64::*;
    if !crate::cpu::avx() {
        return;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(29);
    for _ in 0..200 {
        let x = SMatrix::<f64, 9, 9>::from_fn(|_, _| rng.random::<f64>() - 0.5);
        let y = SVector::<f64, 9>::from_fn(|_, _| rng.random::<f64>() - 0.5);
        let junk: [f64; 3] = std::array::from_fn(|_| rng.random::<f64>());
        // SAFETY: the CPU has AVX (checked above).
        let (xt, xy) = unsafe {
            let cols: [Col; 9] = std::array::from_fn(|j| {
                let c = &x.data.0[j];
                [
                    _mm256_loadu_pd(c.as_ptr()),
                    _mm256_loadu_pd(c.as_ptr().add(4)),
                    _mm256_set_pd(junk[2], junk[1], junk[0], c[8]),
                ]
            });
            let t = transpose9(&cols);
            let sum = column9(&x.data.0, &row8(&x.data.0), |k| y[k]);
            let lanes = |v: &[__m256d]| {
                let mut out = [0.0; 12];
                for (i, r) in v.iter().enumerate() {
                    _mm256_storeu_pd(out.as_mut_ptr().add(4 * i), *r);
                }
                out
            };
            (t.map(|c| lanes(&c)), lanes(&sum))
        };
        let xt_ref = x.transpose();
        let xy_ref = x * y;
        for j in 0..9 {
            for i in 0..9 {
                assert_eq!(xt[j][i].to_bits(), xt_ref[(i, j)].to_bits());
            }
            assert_eq!(xt[j][9..], [0.0; 3]);
            assert_eq!(xy[j].to_bits(), xy_ref[j].to_bits());
        }
        assert_eq!(xy[9..], [0.0; 3]);
    }
}
