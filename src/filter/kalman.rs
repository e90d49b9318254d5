//! Covariance propagation and the Joseph-form measurement update with an innovation gate.

use super::kernels;
use super::model::{DiscreteNoise, StateMat, StateVec, Transition, N};
use nalgebra::{SMatrix, SVector};

/// One linearised observation `z = H x + v`, `v ~ N(0, R)`, of the error state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation<const M: usize> {
    /// Innovation: the INS-derived (predicted) quantity minus the measured one, so that `z ≈ H x`.
    pub z: SVector<f64, M>,
    pub h: SMatrix<f64, M, N>,
    pub r: SMatrix<f64, M, M>,
}

/// What an update did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateOutcome {
    /// Normalised innovation squared `νᵀ S⁻¹ ν`.
    pub nis: f64,
    pub accepted: bool,
}

/// The error-state filter: covariance only, since closed-loop feedback zeroes the state after
/// every update (Groves §14.1.1).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Kalman {
    pub p: StateMat,
}

impl Kalman {
    pub fn new(p0: StateMat) -> Self {
        Kalman { p: p0 }
    }

    /// `P ← Φ P Φᵀ + Q_d`, kept symmetric.
    pub fn predict(&mut self, phi: &StateMat, qd: &StateMat) {
        let p = phi * self.p * phi.transpose() + qd;
        self.p = 0.5 * (p + p.transpose());
    }

    /// `P ← Φ P Φᵀ + Q_d` on `Φ`'s blocks that are not zero (`Φ = [[A, B, 0], [0, D, 0],
    /// [0, 0, I]]`, `D` diagonal): with `M₁ = A P₁₁ + B P₂₁` and `M₂ = A P₁₂ + B P₂₂` the new
    /// blocks are `M₁Aᵀ + M₂Bᵀ`, `M₂D`, `D P₂₂ D`, and the chain's cross-covariances
    /// `A P₁c + B P₂c`, `D P₂c` (its own block stands still). Written in place, nothing zeroed.
    pub fn predict_blocks(&mut self, phi: &Transition, q: &DiscreteNoise) {
        kernels::predict_blocks(&mut self.p, phi, q);
    }

    /// `P ← Φ P Φᵀ + Q_d` with the trapezoid `Q_d = ½(Φ D Φᵀ + D) Δt` of
    /// [`super::model::discrete_noise`], as `Φ (P + ½DΔt) Φᵀ + ½DΔt`
    /// ([`super::model::half_noise`]): `D` lies on the velocity and attitude block and the
    /// sensor states' diagonal, so the addition is a few entries and `Φ D Φᵀ` is never formed.
    /// Equal to [`Kalman::predict_blocks`] with that `Q_d` to rounding (tested).
    pub fn predict_trapezoid(&mut self, phi: &Transition, half: &DiscreteNoise) {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            // SAFETY: the CPU has AVX (`cpu::avx` checked it).
            return unsafe { self.predict_trapezoid_avx(phi, half) };
        }
        self.predict_trapezoid_any(phi, half);
    }

    /// [`Kalman::predict_trapezoid_any`] compiled for AVX: the additions four lanes at a time
    /// (the same sums).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn predict_trapezoid_avx(&mut self, phi: &Transition, half: &DiscreteNoise) {
        self.predict_trapezoid_any(phi, half);
    }

    #[inline(always)]
    fn predict_trapezoid_any(&mut self, phi: &Transition, half: &DiscreteNoise) {
        let p = &mut self.p;
        for j in 0..9 {
            for i in 0..9 {
                p[(i, j)] += half.nav[(i, j)];
            }
        }
        for k in 0..half.sensor.len() {
            p[(9 + k, 9 + k)] += half.sensor[k];
        }
        kernels::predict_blocks(p, phi, half);
    }

    /// The measurement update with an innovation gate. Returns the estimated error state to
    /// feed back, or `None` (P unchanged) when the innovation fails the gate `νᵀS⁻¹ν > gate` or
    /// `S` is not positive definite.
    ///
    /// With `S = L Lᵀ` (Cholesky) and `G = P Hᵀ L⁻ᵀ`, `K Uᵀ = P Hᵀ S⁻¹ H P = G Gᵀ` and
    /// `K z = G L⁻¹ z`: the update is `M` scalar updates of the whitened rows `L⁻¹ H`, each a
    /// symmetric rank-1 downdate, `P ← P − G Gᵀ`, formed on the upper triangle and mirrored
    /// (exactly symmetric). It equals the Joseph form `(I − KH) P (I − KH)ᵀ + K R Kᵀ` (Groves
    /// Eq. 3.58) to rounding (tested, 1e-12): that form's expansion `P − K Uᵀ + (K S − U) Kᵀ`
    /// ([`Kalman::joseph`]) adds to `P − K Uᵀ` only what rounding leaves of the optimal gain,
    /// and both cancel alike in `P − K Uᵀ` where an update removes most of a variance.
    pub fn update<const M: usize>(
        &mut self,
        obs: &Observation<M>,
        gate: f64,
    ) -> (UpdateOutcome, Option<StateVec>) {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            // SAFETY: the CPU has AVX (`cpu::avx` checked it).
            return unsafe { self.update_avx(obs, gate) };
        }
        self.update_any(obs, gate)
    }

    /// [`Kalman::update_any`] compiled for AVX: the same IEEE operations lane by lane (no fused
    /// multiply-add), so the same values (tested), for `P Hᵀ`, `S`, `G` and the downdate.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn update_avx<const M: usize>(
        &mut self,
        obs: &Observation<M>,
        gate: f64,
    ) -> (UpdateOutcome, Option<StateVec>) {
        self.update_any(obs, gate)
    }

    #[inline(always)]
    fn update_any<const M: usize>(
        &mut self,
        obs: &Observation<M>,
        gate: f64,
    ) -> (UpdateOutcome, Option<StateVec>) {
        // H is sparse (an identity block, or a few velocity and attitude columns): P Hᵀ and
        // H P Hᵀ from its non-zero columns only.
        let mut ph_t = SMatrix::<f64, N, M>::zeros();
        for j in 0..N {
            let hj = obs.h.column(j);
            if hj.iter().any(|v| *v != 0.0) {
                ph_t += self.p.column(j) * hj.transpose();
            }
        }
        let s = obs.h * ph_t + obs.r;
        let s = 0.5 * (s + s.transpose());
        let Some(l) = s.cholesky().map(|c| c.l()) else {
            return (
                UpdateOutcome {
                    nis: f64::INFINITY,
                    accepted: false,
                },
                None,
            );
        };
        // The whitened innovation `y = L⁻¹ z`: `νᵀ S⁻¹ ν = yᵀ y`.
        let y = forward_substitution(&l, &obs.z);
        let nis = y.dot(&y);
        // A NaN innovation fails the gate too.
        if nis.is_nan() || nis > gate {
            return (
                UpdateOutcome {
                    nis,
                    accepted: false,
                },
                None,
            );
        }
        let g = whitened_gain(&l, &ph_t);
        let x = g * y;
        kernels::downdate(&mut self.p, &g);
        (
            UpdateOutcome {
                nis,
                accepted: true,
            },
            Some(x),
        )
    }

    /// The Joseph-form covariance step of an update with gain `k`, `U = P Hᵀ` (`ph_t`) and
    /// innovation covariance `s` (also the augmented states' update, [`super::augmented`], and
    /// the smoother's replay of it).
    pub(crate) fn joseph<const M: usize>(
        &mut self,
        k: &SMatrix<f64, N, M>,
        ph_t: &SMatrix<f64, N, M>,
        s: &SMatrix<f64, M, M>,
    ) {
        // Joseph form (I − KH) P (I − KH)ᵀ + K R Kᵀ expanded with U = P Hᵀ and S = H U + R:
        // P − K Uᵀ − U Kᵀ + K S Kᵀ = P − K Uᵀ + (K S − U) Kᵀ, two rank-M products instead of the
        // factored form's four (the second term is what rounding leaves of the optimal gain),
        // written in place on the upper triangle and mirrored ([`kernels::joseph`]).
        let w = k * s - ph_t;
        kernels::joseph(&mut self.p, k, ph_t, &w);
    }
}

/// `L⁻¹ b` for a lower-triangular `L` of positive diagonal (a Cholesky factor), by forward
/// substitution.
#[inline(always)]
fn forward_substitution<const M: usize>(
    l: &SMatrix<f64, M, M>,
    b: &SVector<f64, M>,
) -> SVector<f64, M> {
    let mut y = *b;
    for m in 0..M {
        for n in 0..m {
            y[m] -= l[(m, n)] * y[n];
        }
        y[m] /= l[(m, m)];
    }
    y
}

/// `G = U L⁻ᵀ` (each row of `U` solved against `Lᵀ`), column by column: column `m` is
/// `(U[:, m] − Σ_{n<m} L[m, n] G[:, n]) / L[m, m]`.
#[inline(always)]
fn whitened_gain<const M: usize>(
    l: &SMatrix<f64, M, M>,
    u: &SMatrix<f64, N, M>,
) -> SMatrix<f64, N, M> {
    let mut g = *u;
    for m in 0..M {
        for n in 0..m {
            let lmn = l[(m, n)];
            for i in 0..N {
                g[(i, m)] -= lmn * g[(i, n)];
            }
        }
        let lmm = l[(m, m)];
        for i in 0..N {
            g[(i, m)] /= lmm;
        }
    }
    g
}

/// Upper χ² quantiles with `m` degrees of freedom at probability 1 − 1e-4 (m = 1, 2, 3), for
/// the default innovation gate. Source: standard χ² tables (e.g. NIST/SEMATECH e-Handbook 1.3.6.7.4).
pub fn chi2_gate_9999(m: usize) -> f64 {
    match m {
        1 => 15.137,
        2 => 18.421,
        3 => 21.108,
        _ => 13.8 + 2.9 * m as f64,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::kernels::reference::SparseB;
    use crate::filter::model::{POS, SENSOR};
    use nalgebra::SMatrix;

    /// A full, well-conditioned covariance: `L Lᵀ` of a lower triangle with no zero entry.
    fn test_covariance() -> StateMat {
        let l = StateMat::from_fn(|i, j| {
            if j <= i {
                ((i * 5 + j) % 9) as f64 * 0.1 + 0.3
            } else {
                0.0
            }
        });
        l * l.transpose()
    }

    /// The dense Joseph update `(I − KH) P (I − KH)ᵀ + K R Kᵀ`, `K = P Hᵀ S⁻¹`, its state
    /// `K z` and `zᵀ S⁻¹ z`.
    fn dense_joseph<const M: usize>(
        p: &StateMat,
        obs: &Observation<M>,
    ) -> (StateMat, StateVec, f64) {
        let h = obs.h;
        let s = h * p * h.transpose() + obs.r;
        let s_inv = s.try_inverse().unwrap();
        let k = p * h.transpose() * s_inv;
        let i_kh = StateMat::identity() - k * h;
        let pj = i_kh * p * i_kh.transpose() + k * obs.r * k.transpose();
        (pj, k * obs.z, obs.z.dot(&(s_inv * obs.z)))
    }

    /// The filter's observation shapes on a covariance whose entries span 14 orders of
    /// magnitude, with diagonal and correlated `R`, from a loose to a tight measurement: the
    /// downdate against the dense Joseph form to 1e-12 of `√(P_ii P_jj)`, exactly symmetric and
    /// still positive definite.
    #[test]
    fn the_whitened_downdate_equals_the_joseph_form() {
        use crate::filter::model::{ATT, CHAIN, VEL};
        // Well conditioned once equilibrated (the update, not the prior, is under test).
        let base = test_covariance() + StateMat::identity();
        let scale = StateVec::from_fn(|i, _| 10f64.powf(-(((i * 7) % 15) as f64) * 0.5));
        let p0 = StateMat::from_fn(|i, j| scale[i] * base[(i, j)] * scale[j]);
        let d = p0.diagonal().map(f64::sqrt);
        let scaled = |a: &StateMat, b: &StateMat| {
            StateMat::from_fn(|i, j| (a[(i, j)] - b[(i, j)]).abs() / (d[i] * d[j])).max()
        };
        fn check<const M: usize>(
            p0: &StateMat,
            h: SMatrix<f64, M, N>,
            correlated: bool,
            scaled: &dyn Fn(&StateMat, &StateMat) -> f64,
        ) {
            let hph = h * p0 * h.transpose();
            for tight in [1.0, 1e-3, 1e-8] {
                // A correlation of 0.3 between the rows when `correlated`.
                let r = SMatrix::<f64, M, M>::from_fn(|i, j| {
                    let v = tight * (hph[(i, i)] * hph[(j, j)]).sqrt();
                    match (i == j, correlated) {
                        (true, _) => v,
                        (false, true) => 0.3 * v,
                        (false, false) => 0.0,
                    }
                });
                let z =
                    SVector::<f64, M>::from_fn(|i, _| (0.7 - 0.4 * i as f64) * hph[(i, i)].sqrt());
                let obs = Observation { z, h, r };
                let (pj, xj, nis_j) = dense_joseph(p0, &obs);
                let mut kf = Kalman::new(*p0);
                let (out, x) = kf.update(&obs, f64::INFINITY);
                let x = x.unwrap();
                let err = scaled(&kf.p, &pj);
                assert!(err < 1e-12, "M {M}, r {tight:e}: {err:e}");
                let d = p0.diagonal().map(f64::sqrt);
                let x_err = (x - xj).component_div(&d).amax();
                assert!(x_err < 1e-12, "M {M}, r {tight:e}: x {x_err:e}");
                assert!(
                    (out.nis - nis_j).abs() < 1e-12 * nis_j,
                    "M {M}, r {tight:e}"
                );
                assert_eq!(kf.p, kf.p.transpose());
                // Positive definite as the Joseph form is (the factor of the equilibrated
                // matrices: the entries span 14 orders of magnitude).
                let equilibrated = |p: &StateMat| {
                    let d = p.diagonal().map(|x| 1.0 / x.sqrt());
                    StateMat::from_fn(|i, j| d[i] * p[(i, j)] * d[j])
                };
                assert!(equilibrated(&pj).cholesky().is_some());
                assert!(
                    equilibrated(&kf.p).cholesky().is_some(),
                    "M {M}, r {tight:e}: not positive definite"
                );
            }
        }
        let coeff = |i: usize, j: usize| ((i * 3 + j * 7) % 5) as f64 * 0.3 - 0.55;
        // NHC and pipe speed: velocity and attitude columns.
        let nhc = SMatrix::<f64, 2, N>::from_fn(|i, j| {
            if (VEL..ATT + 3).contains(&j) {
                coeff(i, j)
            } else {
                0.0
            }
        });
        let speed = SMatrix::<f64, 3, N>::from_fn(|i, j| {
            if (VEL..ATT + 3).contains(&j) {
                coeff(i, j)
            } else {
                0.0
            }
        });
        // ZUPT and the station position: identity blocks.
        let zupt = SMatrix::<f64, 3, N>::from_fn(|i, j| if j == VEL + i { 1.0 } else { 0.0 });
        let station = SMatrix::<f64, 3, N>::from_fn(|i, j| if j == POS + i { 1.0 } else { 0.0 });
        // The along-hole station: one row on position and the chain.
        let along = SMatrix::<f64, 1, N>::from_fn(|_, j| match j {
            0..=2 => 0.4 + 0.1 * j as f64,
            _ if j >= CHAIN => -0.5,
            _ => 0.0,
        });
        for correlated in [false, true] {
            check(&p0, nhc, correlated, &scaled);
            check(&p0, speed, correlated, &scaled);
            check(&p0, zupt, correlated, &scaled);
            check(&p0, station, correlated, &scaled);
        }
        check(&p0, along, false, &scaled);
    }

    #[test]
    fn the_downdate_leaves_the_states_the_observation_does_not_reach() {
        use crate::filter::model::{CHAIN, VEL};
        // M3's chain: zero rows and columns but for its own block.
        let mut p0 = test_covariance();
        for c in CHAIN..N {
            for i in 0..CHAIN {
                p0[(i, c)] = 0.0;
                p0[(c, i)] = 0.0;
            }
        }
        let h = SMatrix::<f64, 2, N>::from_fn(|i, j| {
            if (VEL..VEL + 6).contains(&j) {
                0.2 * (i + j) as f64 - 1.0
            } else {
                0.0
            }
        });
        let obs = Observation {
            z: nalgebra::Vector2::new(0.3, -0.2),
            h,
            r: SMatrix::<f64, 2, 2>::new(0.5, 0.1, 0.1, 0.4),
        };
        let mut kf = Kalman::new(p0);
        let (_, x) = kf.update(&obs, f64::INFINITY);
        let x = x.unwrap();
        assert!(x.fixed_rows::<3>(CHAIN).iter().all(|v| *v == 0.0));
        assert_eq!(
            kf.p.fixed_view::<3, N>(CHAIN, 0),
            p0.fixed_view::<3, N>(CHAIN, 0)
        );
        let (pj, _, _) = dense_joseph(&p0, &obs);
        assert!((kf.p - pj).abs().max() < 1e-12 * pj.abs().max());
    }

    #[test]
    fn factored_joseph_update_equals_the_dense_joseph_form() {
        let p0 = test_covariance();
        let h = SMatrix::<f64, 2, N>::from_fn(|i, j| ((i * 3 + j * 7) % 5) as f64 - 2.0);
        let obs = Observation {
            z: nalgebra::Vector2::new(0.3, -0.2),
            h,
            r: SMatrix::<f64, 2, 2>::new(0.5, 0.1, 0.1, 0.4),
        };
        let mut kf = Kalman::new(p0);
        let (_, x) = kf.update(&obs, f64::INFINITY);
        let s = h * p0 * h.transpose() + obs.r;
        let k = p0 * h.transpose() * s.try_inverse().unwrap();
        let i_kh = StateMat::identity() - k * h;
        let dense = i_kh * p0 * i_kh.transpose() + k * obs.r * k.transpose();
        assert!((kf.p - dense).abs().max() < 1e-12 * dense.abs().max());
        assert!((x.unwrap() - k * obs.z).abs().max() < 1e-12);
    }

    #[test]
    fn the_avx_build_of_the_update_equals_the_portable_one() {
        let p0 = test_covariance();
        // NHC-like: two rows on the velocity and attitude columns.
        let h = SMatrix::<f64, 2, N>::from_fn(|i, j| {
            if (3..9).contains(&j) {
                ((i * 3 + j * 7) % 5) as f64 * 0.3 - 0.6
            } else {
                0.0
            }
        });
        let obs = Observation {
            z: nalgebra::Vector2::new(0.03, -0.02),
            h,
            r: SMatrix::<f64, 2, 2>::new(0.5, 0.1, 0.1, 0.4),
        };
        let (mut fast, mut portable) = (Kalman::new(p0), Kalman::new(p0));
        let (a, xa) = fast.update(&obs, f64::INFINITY);
        let (b, xb) = portable.update_any(&obs, f64::INFINITY);
        assert_eq!(a, b);
        assert!(a.accepted);
        assert_eq!(xa.unwrap().as_slice(), xb.unwrap().as_slice());
        assert_eq!(fast.p.as_slice(), portable.p.as_slice());
    }

    #[test]
    fn block_prediction_equals_the_dense_one() {
        let a = SMatrix::<f64, 9, 9>::from_fn(|i, j| {
            ((i * 7 + j * 3) % 11) as f64 * 0.01 + if i == j { 1.0 } else { 0.0 }
        });
        let b = SMatrix::<f64, 9, SENSOR>::from_fn(|i, j| ((i + 2 * j) % 5) as f64 * 0.02);
        // Random-walk biases (1), decaying β states, the chain (1).
        let d = SVector::<f64, { N - 9 }>::from_fn(|i, _| {
            if (6..9).contains(&i) {
                0.9 + 0.01 * i as f64
            } else {
                1.0
            }
        });
        let mut phi = Transition { a, b, d };
        let l = StateMat::from_fn(|i, j| {
            if j <= i {
                ((i * 3 + j) % 7) as f64 * 0.1 + 0.5
            } else {
                0.0
            }
        });
        let p0 = l * l.transpose();
        let q = DiscreteNoise {
            nav: SMatrix::<f64, 9, 9>::from_diagonal_element(1e-3),
            nav_sensor: SMatrix::<f64, 9, SENSOR>::from_fn(|i, j| 1e-5 * (i + j) as f64),
            sensor: SVector::<f64, SENSOR>::from_element(1e-3),
        };
        let qd = q.full();
        let mut dense = Kalman::new(p0);
        dense.predict(&phi.full(), &qd);
        let mut blocks = Kalman::new(p0);
        blocks.predict_blocks(&phi, &q);
        assert!((dense.p - blocks.p).abs().max() < 1e-12 * dense.p.abs().max());
        // B shaped as the error model makes it (position rows only in the accelerometer-bias
        // columns): the products that leave its zero blocks out give the dense result exactly.
        phi.b.fixed_view_mut::<3, { SENSOR - 3 }>(POS, 3).fill(0.0);
        assert!(SparseB::of(&phi.b).position_rows_accel_only);
        let mut dense = Kalman::new(p0);
        dense.predict(&phi.full(), &qd);
        let mut blocks = Kalman::new(p0);
        blocks.predict_blocks(&phi, &q);
        assert!((dense.p - blocks.p).abs().max() < 1e-12 * dense.p.abs().max());
        let m = SMatrix::<f64, SENSOR, 5>::from_fn(|i, j| (i * 5 + j) as f64 * 0.37 - 4.0);
        let sparse = SparseB::of(&phi.b);
        assert_eq!(sparse.times(&m), phi.b * m);
        let m2 = SMatrix::<f64, 9, SENSOR>::from_fn(|i, j| (i * 3 + j * 7) as f64 * 0.11 - 2.0);
        assert_eq!(sparse.right_times_transpose(&m2), m2 * phi.b.transpose());
    }
}
