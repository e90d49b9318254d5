//! The field states: random constants the drilling features observe beside the 21-state error
//! model ([`super::model`]), kept as an augmented block so that the 21-state propagation does not
//! grow (`Φ` of the augmented block is the identity, so only `P_xa ← Φ P_xa` is added there, and
//! nothing at all when the states are off).
//!
//! `a = [μ_x, μ_z, s, G_xx, G_xy, G_xz, G_yx, …, G_zz, g]` (index [`MIS_X`], [`MIS_Z`],
//! [`SCALE`], [`GYRO_G`] `+ 3i + j`, [`SAG`]): the tool-to-hole misalignment fixed in the body
//! and the BHA's sag `g` (at 90° inclination) fixed in the hole's vertical plane, the hole's
//! direction in the tool's body axes being `(μ_x + g u_x, 1, μ_z + g u_z)` (normalised; body `y`
//! is the tool axis, `u` the upward vertical in body axes, [`crate::aiding::field`]), the depth
//! scale factor, the tally's course being `(1 + s)` times the hole's, and the FOGs'
//! g-sensitivity left after the DSP's compensation, gyro `i`'s bias being `Σ_j G_ij f^b_j`,
//! and the epoch-mean velocity aids' displacement noise `[d, d_prev]` ([`DISP`], [`DISP_PREV`]:
//! body `x`, tool axis, body `z`, m), the aided velocity's error being their time difference
//! over the epoch, so that its integral stays bounded ([`Augmented::next_displacement`]).
//! Errors are estimate − truth. The joint covariance is `[[P, P_xa], [P_xaᵀ, P_aa]]`; an update
//! with `H = [H_x, H_a]` is the 40-state Joseph update written on the blocks, and the
//! g-sensitivity drives the attitude error through `Γ` ([`GCoupling`]): the prediction is the
//! 40-state one, `[[Φ, Γ], [0, I]]` (docs/algorithms.md, "The estimator under field effects"), the displacement's shift apart.

use super::kalman::{Kalman, Observation, UpdateOutcome};
use super::model::{StateMat, StateVec, Transition, ATT, CHAIN, N, SENSOR, VEL};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// Number of field states.
pub const A: usize = 19;
/// Index of the misalignment's body-`x` and body-`z` angles and of the depth scale in `a`.
pub const MIS_X: usize = 0;
pub const MIS_Z: usize = 1;
pub const SCALE: usize = 2;
/// Index of `G_00` in `a`; `G_ij` (gyro `i`, specific-force axis `j`, rad/s per m/s²) is at
/// `GYRO_G + 3i + j`.
pub const GYRO_G: usize = 3;
/// Index of the BHA's sag at 90° inclination (rad) in `a`.
pub const SAG: usize = 12;
/// Index of the epoch's displacement noise (body `x`, `y`, `z`; m) in `a`, and of the previous
/// epoch's.
pub const DISP: usize = 13;
pub const DISP_PREV: usize = 16;

pub type FieldVec = SVector<f64, A>;
pub type FieldMat = SMatrix<f64, A, A>;
pub type CrossMat = SMatrix<f64, N, A>;
/// The rows of `Γ` and of the prediction's added covariance that can be non-zero: velocity and
/// attitude (`VEL..ATT + 3`).
pub const COUPLED: usize = 6;
pub type CouplingRows = SMatrix<f64, COUPLED, N>;

/// What a prediction with the field states' drive `Γ` adds to the 21 states' marginal, by the
/// rows `VEL..ATT + 3`: `added`, the covariance's terms `X Γᵀ + Γ Xᵀ + Γ P_aa Γᵀ`
/// ([`add_coupling_rows`]), and `cross = Γ P_xaᵀ` (before the step), the field states' share of
/// the covariance of the predicted error with the previous one, `Φ P + Γ P_xaᵀ`, which the
/// smoother's gain needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    pub added: CouplingRows,
    pub cross: CouplingRows,
}

/// The field states' estimate and their covariance blocks.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Augmented {
    /// `â = [μ̂_x, μ̂_z, ŝ, Ĝ (row-major), ĝ]` (rad, rad, 1, rad/s per m/s², rad).
    pub estimate: FieldVec,
    pub p_xa: CrossMat,
    pub p_aa: FieldMat,
    /// Random-walk density of each state (per √s); zero for the random constants.
    pub random_walk: FieldVec,
}

/// What a joint update did: its outcome, the 21-state and field-state corrections, and what the
/// smoother needs to replay the 21-state covariance step (`U_x = P Hᵀ` of the joint covariance,
/// and `S`).
pub struct JointUpdate<const M: usize> {
    pub outcome: UpdateOutcome,
    pub x: Option<(StateVec, FieldVec)>,
    pub u: SMatrix<f64, N, M>,
    pub s: SMatrix<f64, M, M>,
}

impl Augmented {
    /// Independent of the 21 states at the start, 1σ `sigma`.
    pub fn new(sigma: FieldVec, random_walk: FieldVec) -> Self {
        Augmented {
            estimate: FieldVec::zeros(),
            p_xa: CrossMat::zeros(),
            p_aa: FieldMat::from_diagonal(&sigma.component_mul(&sigma)),
            random_walk,
        }
    }

    /// The propagation over `dt` with the 21 states' `Φ` (its block form; the field states'
    /// own transition is the identity) and the field states' drive `Γ` of the 21 states (`None`:
    /// zero). Call it after `kf`'s own prediction (`Φ P Φᵀ + Q_d`): it adds the joint
    /// prediction's remaining terms `X Γᵀ + Γ Xᵀ + Γ P_aa Γᵀ` (`X = Φ P_xa`) to `kf.p` and
    /// returns them with the cross-covariance's share ([`Coupling`]).
    pub fn predict(
        &mut self,
        kf: &mut Kalman,
        phi: &Transition,
        gamma: Option<&CrossMat>,
        dt: f64,
    ) -> Option<Coupling> {
        let p = &self.p_xa;
        let top = phi.a * p.fixed_rows::<9>(0) + phi.b * p.fixed_rows::<SENSOR>(9);
        let mut out = CrossMat::zeros();
        out.fixed_rows_mut::<9>(0).copy_from(&top);
        for i in 9..N {
            for j in 0..A {
                out[(i, j)] = phi.d[i - 9] * p[(i, j)];
            }
        }
        let rows = gamma.map(|g| {
            let cross: CouplingRows = (g * self.p_xa.transpose())
                .fixed_rows::<COUPLED>(VEL)
                .into_owned();
            let g_paa = g * self.p_aa;
            let added = out * g.transpose() + g * out.transpose() + g_paa * g.transpose();
            let rows: CouplingRows = (0.5 * (added + added.transpose()))
                .fixed_rows::<COUPLED>(VEL)
                .into_owned();
            add_coupling_rows(&mut kf.p, &rows);
            out += g_paa;
            Coupling { added: rows, cross }
        });
        self.p_xa = out;
        for k in 0..A {
            self.p_aa[(k, k)] += self.random_walk[k].powi(2) * dt;
        }
        rows
    }

    /// The joint update of `z = H_x x + H_a a + v` with the χ² `gate`; `kf` holds the 21
    /// states' covariance.
    pub fn update<const M: usize>(
        &mut self,
        kf: &mut Kalman,
        obs: &Observation<M>,
        h_a: &SMatrix<f64, M, A>,
        gate: f64,
    ) -> JointUpdate<M> {
        let mut u = self.p_xa * h_a.transpose();
        for j in 0..N {
            let hj = obs.h.column(j);
            if hj.iter().any(|v| *v != 0.0) {
                u += kf.p.column(j) * hj.transpose();
            }
        }
        let u_a = self.p_xa.transpose() * obs.h.transpose() + self.p_aa * h_a.transpose();
        let s = obs.h * u + h_a * u_a + obs.r;
        let s = 0.5 * (s + s.transpose());
        let rejected = |nis| JointUpdate {
            outcome: UpdateOutcome {
                nis,
                accepted: false,
            },
            x: None,
            u,
            s,
        };
        let Some(chol) = s.cholesky() else {
            return rejected(f64::INFINITY);
        };
        let nis = obs.z.dot(&chol.solve(&obs.z));
        if nis.is_nan() || nis > gate {
            return rejected(nis);
        }
        let k_x = chol.solve(&u.transpose()).transpose();
        let k_a = chol.solve(&u_a.transpose()).transpose();
        let x = k_x * obs.z;
        let da = k_a * obs.z;
        // Joseph form on the blocks: P − K Uᵀ + (K S − U) Kᵀ.
        self.p_xa = self.p_xa - k_x * u_a.transpose() + (k_x * s - u) * k_a.transpose();
        let p_aa = self.p_aa - k_a * u_a.transpose() + (k_a * s - u_a) * k_a.transpose();
        self.p_aa = 0.5 * (p_aa + p_aa.transpose());
        kf.joseph(&k_x, &u, &s);
        JointUpdate {
            outcome: UpdateOutcome {
                nis,
                accepted: true,
            },
            x: Some((x, da)),
            u,
            s,
        }
    }

    /// A stand's displacement error `δc += G δa` on the chain's error state (`g`: ENU metres per
    /// unit of each field state). Returns the chain's new rows of the 21-state covariance.
    pub fn chain_transition(
        &mut self,
        kf: &mut Kalman,
        g: &SMatrix<f64, 3, A>,
    ) -> SMatrix<f64, 3, N> {
        let rows = g * self.p_xa.transpose();
        let gpg = g * self.p_aa * g.transpose();
        let mut p = kf.p;
        for i in 0..3 {
            for j in 0..N {
                p[(CHAIN + i, j)] += rows[(i, j)];
            }
        }
        for i in 0..N {
            for j in 0..3 {
                p[(i, CHAIN + j)] += rows[(j, i)];
            }
        }
        for i in 0..3 {
            for j in 0..3 {
                p[(CHAIN + i, CHAIN + j)] += gpg[(i, j)];
            }
        }
        let gp_aa = g * self.p_aa;
        for i in 0..3 {
            for j in 0..A {
                self.p_xa[(CHAIN + i, j)] += gp_aa[(i, j)];
            }
        }
        kf.p = 0.5 * (p + p.transpose());
        kf.p.fixed_rows::<3>(CHAIN).into_owned()
    }

    /// A new epoch's displacement noise: `d_prev ← d`, `d ← φ d + √(1 − φ²) σ n` per axis (a
    /// first-order Gauss–Markov displacement of 1σ `sigma` sampled at the epochs, `phi` its
    /// correlation from one epoch to the next), `n` new white noise: `a ← T a`,
    /// `P_xa ← P_xa Tᵀ`, `P_aa ← T P_aa Tᵀ + Q`. The 21 states do not move.
    pub fn next_displacement(&mut self, phi: &Vector3<f64>, sigma: &Vector3<f64>) {
        let mut t = FieldMat::identity();
        let mut q = FieldMat::zeros();
        for i in 0..3 {
            let (d, prev) = (DISP + i, DISP_PREV + i);
            t[(prev, prev)] = 0.0;
            t[(prev, d)] = 1.0;
            t[(d, d)] = phi[i];
            q[(d, d)] = (1.0 - phi[i].powi(2)) * sigma[i].powi(2);
        }
        self.estimate = t * self.estimate;
        self.p_xa *= t.transpose();
        let p_aa = t * self.p_aa * t.transpose() + q;
        self.p_aa = 0.5 * (p_aa + p_aa.transpose());
    }

    /// Removes an estimated error from the estimate (closed loop).
    pub fn feed_back(&mut self, da: &FieldVec) {
        self.estimate -= da;
    }

    /// 1σ of each field state.
    pub fn sigma(&self) -> FieldVec {
        self.p_aa.diagonal().map(f64::sqrt)
    }

    /// The g-sensitivity estimate `Ĝ` (row = gyro, column = specific-force axis).
    pub fn gyro_g(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.estimate[GYRO_G + 3 * i + j])
    }
}

/// Adds the prediction's field-state terms, given by their rows `VEL..ATT + 3` (the matrix is
/// symmetric and zero outside those rows and columns), to the 21-state covariance `p`: one
/// function for the filter and the smoother's replay, so both add the same numbers.
pub fn add_coupling_rows(p: &mut StateMat, rows: &CouplingRows) {
    for r in 0..COUPLED {
        for j in 0..N {
            p[(VEL + r, j)] += rows[(r, j)];
            if !(VEL..VEL + COUPLED).contains(&j) {
                p[(j, VEL + r)] += rows[(r, j)];
            }
        }
    }
}

/// The g-sensitivity's drive of the navigation errors over one filter epoch. With the error
/// `δG = Ĝ − G`, the INS's corrected rate carries `−δG f^b`, so `φ̇ = … + C_b^n δG f^b`: the
/// column of `F` for `δG_ij` is `C_b^n e_i f^b_j` on the attitude rows. Its integral over the
/// epoch is summed sample by sample, `K_ij = Σ C̄_k e_i Δv_j,k` (`C̄_k` the mean of the
/// sample's attitudes at its start and end, the trapezoid of `∫ C_b^n dt`, and `Δv_k` its
/// velocity increment), not taken at the epoch's end: in a rotating string the body axes turn
/// by tens of degrees in an epoch (48° at 80 rpm). Over the epoch `Γ = ½(I + Φ_nav) [0; 0; K]` on the velocity and attitude rows,
/// `F_xaΔt + ½ F₁Δt F_xaΔt` to second order, as `Φ`'s own sensor block (docs/algorithms.md §3.5).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct GCoupling {
    k: SMatrix<f64, 3, 9>,
}

impl GCoupling {
    /// One sample: the mean `c_bn` of its attitudes at its start and end, and its velocity
    /// increment `dv` (body).
    pub fn sample(&mut self, c_bn: &Matrix3<f64>, dv: &Vector3<f64>) {
        for i in 0..3 {
            for j in 0..3 {
                let mut col = self.k.column_mut(3 * i + j);
                col += c_bn.column(i) * dv[j];
            }
        }
    }

    /// `Γ` (rad or m/s per unit of each field state) of the epoch summed so far, with the
    /// epoch's `Φ`; the misalignment's, the scale's and the sag's columns are zero.
    pub fn gamma(&self, phi: &Transition) -> CrossMat {
        let mut half = SMatrix::<f64, COUPLED, 3>::zeros();
        half.copy_from(&phi.a.fixed_view::<COUPLED, 3>(VEL, ATT));
        for k in 0..3 {
            half[(ATT - VEL + k, k)] += 1.0;
        }
        let rows = 0.5 * half * self.k;
        let mut g = CrossMat::zeros();
        g.fixed_view_mut::<COUPLED, 9>(VEL, GYRO_G).copy_from(&rows);
        g
    }
}

/// `z` from a field-state-free observation: the same rows with zero `H_a`.
pub fn no_field_rows<const M: usize>() -> SMatrix<f64, M, A> {
    SMatrix::<f64, M, A>::zeros()
}

/// The joint covariance (40 × 40) of a filter and its field states, for tests.
pub fn joint(kf: &Kalman, aug: &Augmented) -> SMatrix<f64, { N + A }, { N + A }> {
    let mut p = SMatrix::<f64, { N + A }, { N + A }>::zeros();
    p.fixed_view_mut::<N, N>(0, 0).copy_from(&kf.p);
    p.fixed_view_mut::<N, A>(0, N).copy_from(&aug.p_xa);
    p.fixed_view_mut::<A, N>(N, 0)
        .copy_from(&aug.p_xa.transpose());
    p.fixed_view_mut::<A, A>(N, N).copy_from(&aug.p_aa);
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::model::DiscreteNoise;
    use nalgebra::SVector;

    fn spd(seed: usize) -> SMatrix<f64, { N + A }, { N + A }> {
        let l = SMatrix::<f64, { N + A }, { N + A }>::from_fn(|i, j| {
            if j <= i {
                ((i * 5 + j * 3 + seed) % 9) as f64 * 0.1 + if i == j { 0.5 } else { 0.0 }
            } else {
                0.0
            }
        });
        l * l.transpose()
    }

    fn split(p: &SMatrix<f64, { N + A }, { N + A }>) -> (Kalman, Augmented) {
        let kf = Kalman::new(p.fixed_view::<N, N>(0, 0).into_owned());
        let mut aug = Augmented::new(FieldVec::zeros(), FieldVec::zeros());
        aug.p_xa = p.fixed_view::<N, A>(0, N).into_owned();
        aug.p_aa = p.fixed_view::<A, A>(N, N).into_owned();
        (kf, aug)
    }

    #[test]
    fn the_block_update_is_the_joint_joseph_update() {
        let p0 = spd(1);
        let (mut kf, mut aug) = split(&p0);
        let h = SMatrix::<f64, 2, N>::from_fn(|i, j| ((i * 3 + j * 7) % 5) as f64 - 2.0);
        let h_a = SMatrix::<f64, 2, A>::from_fn(|i, j| (i + 2 * j) as f64 * 0.3 - 0.4);
        let obs = Observation {
            z: nalgebra::Vector2::new(0.3, -0.2),
            h,
            r: SMatrix::<f64, 2, 2>::new(0.5, 0.1, 0.1, 0.4),
        };
        let out = aug.update(&mut kf, &obs, &h_a, f64::INFINITY);
        let (x, da) = out.x.unwrap();
        let mut hj = SMatrix::<f64, 2, { N + A }>::zeros();
        hj.fixed_view_mut::<2, N>(0, 0).copy_from(&h);
        hj.fixed_view_mut::<2, A>(0, N).copy_from(&h_a);
        let s = hj * p0 * hj.transpose() + obs.r;
        let k = p0 * hj.transpose() * s.try_inverse().unwrap();
        let i_kh = SMatrix::<f64, { N + A }, { N + A }>::identity() - k * hj;
        let dense = i_kh * p0 * i_kh.transpose() + k * obs.r * k.transpose();
        let got = joint(&kf, &aug);
        assert!((got - dense).abs().max() < 1e-10 * dense.abs().max());
        let xj = k * obs.z;
        assert!((xj.fixed_rows::<N>(0) - x).abs().max() < 1e-12);
        assert!((xj.fixed_rows::<A>(N) - da).abs().max() < 1e-12);
    }

    #[test]
    fn the_block_prediction_and_chain_transition_are_the_joint_ones() {
        let p0 = spd(4);
        let (mut kf, mut aug) = split(&p0);
        let a = SMatrix::<f64, 9, 9>::from_fn(|i, j| {
            ((i * 7 + j * 3) % 11) as f64 * 0.01 + if i == j { 1.0 } else { 0.0 }
        });
        let b = SMatrix::<f64, 9, SENSOR>::from_fn(|i, j| ((i + 2 * j) % 5) as f64 * 0.02);
        let d = SVector::<f64, { N - 9 }>::from_fn(|i, _| if i < 9 { 0.95 } else { 1.0 });
        let phi = Transition { a, b, d };
        let q = DiscreteNoise {
            nav: SMatrix::<f64, 9, 9>::from_diagonal_element(1e-3),
            nav_sensor: SMatrix::<f64, 9, SENSOR>::zeros(),
            sensor: SVector::<f64, SENSOR>::from_element(1e-3),
        };
        // A drive of the velocity and attitude errors by the g-sensitivity states (two samples
        // of a turning tool), and a random walk on some field states.
        let mut coupling = GCoupling::default();
        coupling.sample(
            &Matrix3::new(0.6, -0.8, 0.0, 0.8, 0.6, 0.0, 0.0, 0.0, 1.0),
            &Vector3::new(0.3, -0.5, 0.9),
        );
        coupling.sample(
            &Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0),
            &Vector3::new(-0.4, 0.2, 0.8),
        );
        let gamma = coupling.gamma(&phi);
        assert!(gamma.fixed_rows::<3>(0).iter().all(|v| *v == 0.0));
        assert!(gamma.fixed_rows::<{ N - 9 }>(9).iter().all(|v| *v == 0.0));
        assert!(gamma.fixed_columns::<GYRO_G>(0).iter().all(|v| *v == 0.0));
        assert!(gamma.column(SAG).iter().all(|v| *v == 0.0));
        aug.random_walk = FieldVec::from_fn(|i, _| 1e-2 * (i % 3) as f64);
        kf.predict_blocks(&phi, &q);
        let p_xa0 = aug.p_xa;
        let coupling = aug.predict(&mut kf, &phi, Some(&gamma), 0.1).unwrap();
        let rows = coupling.added;
        let cross = (gamma * p_xa0.transpose())
            .fixed_rows::<COUPLED>(VEL)
            .into_owned();
        assert_eq!(coupling.cross, cross);
        assert!(cross.abs().max() > 0.0);
        let mut phi_j = SMatrix::<f64, { N + A }, { N + A }>::identity();
        phi_j.fixed_view_mut::<N, N>(0, 0).copy_from(&phi.full());
        phi_j.fixed_view_mut::<N, A>(0, N).copy_from(&gamma);
        let mut q_j = SMatrix::<f64, { N + A }, { N + A }>::zeros();
        q_j.fixed_view_mut::<N, N>(0, 0).copy_from(&q.full());
        for k in 0..A {
            q_j[(N + k, N + k)] = aug.random_walk[k].powi(2) * 0.1;
        }
        let dense = phi_j * p0 * phi_j.transpose() + q_j;
        assert!((joint(&kf, &aug) - dense).abs().max() < 1e-10 * dense.abs().max());
        // The rows returned replay the added terms exactly.
        let (mut replay, _) = split(&p0);
        replay.predict_blocks(&phi, &q);
        add_coupling_rows(&mut replay.p, &rows);
        assert_eq!(replay.p, kf.p);
        // No drive: the 21 states' covariance is theirs alone.
        let before = kf.p;
        assert!(aug.predict(&mut kf, &phi, None, 0.1).is_none());
        assert_eq!(kf.p, before);
        // δc += G δa.
        let g = SMatrix::<f64, 3, A>::from_fn(|i, j| ((i * 5 + j * 2) % 7) as f64 * 0.4 - 1.0);
        let before = joint(&kf, &aug);
        let rows = aug.chain_transition(&mut kf, &g);
        let mut t = SMatrix::<f64, { N + A }, { N + A }>::identity();
        t.fixed_view_mut::<3, A>(CHAIN, N).copy_from(&g);
        let dense = t * before * t.transpose();
        assert!((joint(&kf, &aug) - dense).abs().max() < 1e-10 * dense.abs().max());
        assert_eq!(rows, kf.p.fixed_rows::<3>(CHAIN).into_owned());
    }

    /// The displacement shift is the linear map it states: `d_prev` takes `d`'s estimate,
    /// variance and correlations, `d` keeps `φ` of them and gains the new noise, the 21 states
    /// and the other field states do not move, and the result stays symmetric.
    #[test]
    fn the_displacement_shift_moves_d_into_d_prev() {
        let p0 = spd(7);
        let (kf, mut aug) = split(&p0);
        aug.estimate = FieldVec::from_fn(|i, _| 0.1 * i as f64 - 0.5);
        let before = aug;
        let (phi, sigma) = (Vector3::new(0.0, 0.9, -0.2), Vector3::new(1e-3, 0.02, 2e-3));
        aug.next_displacement(&phi, &sigma);
        let mut t = SMatrix::<f64, { N + A }, { N + A }>::identity();
        let mut q = SMatrix::<f64, { N + A }, { N + A }>::zeros();
        for i in 0..3 {
            let (d, prev) = (N + DISP + i, N + DISP_PREV + i);
            t[(prev, prev)] = 0.0;
            t[(prev, d)] = 1.0;
            t[(d, d)] = phi[i];
            q[(d, d)] = (1.0 - phi[i] * phi[i]) * sigma[i] * sigma[i];
        }
        let dense = t * p0 * t.transpose() + q;
        let got = joint(&kf, &aug);
        assert!((got - dense).abs().max() < 1e-12 * dense.abs().max());
        for i in 0..3 {
            assert_eq!(aug.estimate[DISP_PREV + i], before.estimate[DISP + i]);
            assert_eq!(aug.estimate[DISP + i], phi[i] * before.estimate[DISP + i]);
            assert_eq!(
                aug.p_aa[(DISP_PREV + i, DISP_PREV + i)],
                before.p_aa[(DISP + i, DISP + i)]
            );
        }
        for k in 0..DISP {
            assert_eq!(aug.estimate[k], before.estimate[k]);
            assert_eq!(aug.p_xa.column(k), before.p_xa.column(k));
        }
        assert_eq!(kf.p, p0.fixed_view::<N, N>(0, 0).into_owned());
    }
}
