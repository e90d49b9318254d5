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

    /// Joseph-form update (Bucy & Joseph 1968; Groves Eq. 3.58). Returns the estimated error
    /// state to feed back, or `None` (P unchanged) when the innovation fails the gate
    /// `νᵀS⁻¹ν > gate` or `S` is not positive definite.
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
    /// multiply-add), so the same values (tested), for `P Hᵀ`, `S`, the gain and the state.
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
        let Some(chol) = s.cholesky() else {
            return (
                UpdateOutcome {
                    nis: f64::INFINITY,
                    accepted: false,
                },
                None,
            );
        };
        let nis = obs.z.dot(&chol.solve(&obs.z));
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
        // K = P Hᵀ S⁻¹, via the Cholesky factor: Kᵀ = S⁻¹ H P.
        let k = chol.solve(&ph_t.transpose()).transpose();
        let x = k * obs.z;
        self.joseph(&k, &ph_t, &s);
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
