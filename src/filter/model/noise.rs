//! The discrete process noise `Q_d` of the error model ([`super`]): its blocks, the trapezoid's
//! halves the prediction adds, and the dense reference.

use super::{NavSensor, NoiseMat, ProcessNoise, StateMat, StateVec, Transition};
use super::{ACC, ATT, GM, GYR, SENSOR, VEL};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// `Q_d` in the blocks that are not zero: the navigation errors' (9 × 9), their cross-covariance
/// with the [`SENSOR`] states (9 × 9), and the sensor states' diagonal. The chain has no noise
/// between connections.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteNoise {
    pub nav: SMatrix<f64, 9, 9>,
    pub nav_sensor: NavSensor,
    pub sensor: SVector<f64, SENSOR>,
}

impl DiscreteNoise {
    pub fn full(&self) -> StateMat {
        let mut q = StateMat::zeros();
        q.fixed_view_mut::<9, 9>(0, 0).copy_from(&self.nav);
        q.fixed_view_mut::<9, SENSOR>(0, 9)
            .copy_from(&self.nav_sensor);
        q.fixed_view_mut::<SENSOR, 9>(9, 0)
            .copy_from(&self.nav_sensor.transpose());
        for k in 0..SENSOR {
            q[(9 + k, 9 + k)] = self.sensor[k];
        }
        q
    }
}

/// The diagonal of `G Q Gᵀ`. With the same noise density on every axis, `C q I Cᵀ = q I`, so the
/// continuous noise covariance is diagonal whatever the attitude ([`noise_input`] is the full
/// form, checked against this in a test).
pub fn noise_diagonal(noise: &ProcessNoise) -> StateVec {
    let mut d = StateVec::zeros();
    let gm_drive = noise.gm_drive();
    for i in 0..3 {
        d[VEL + i] = noise.accel_vrw.powi(2);
        d[ATT + i] = noise.gyro_arw.powi(2);
        d[ACC + i] = noise.accel_bias_rw.powi(2);
        d[GYR + i] = noise.gyro_bias_rw.powi(2);
        d[GM + i] = gm_drive[i];
    }
    d
}

/// `Q_d ≈ ½(Φ D Φᵀ + D) Δt` with `D = G Q Gᵀ`: the trapezoid of the noise entering at the
/// step's start (carried through `Φ`) and at its end. It agrees with the exact integral to
/// second order in `Δt`, as `½(Φ D + D Φᵀ) Δt` does (Groves §3.2.3), and unlike that form it is
/// positive semidefinite: the INS position and the chain start with one shared error, so `P`
/// is nearly singular in their difference, and the other form's negative part (it puts noise
/// on position–velocity but none on position) made `P⁻` indefinite there. `D` is diagonal when
/// the noise is isotropic; otherwise its attitude and velocity blocks are `C_b^n diag(q) C_n^b`
/// at the attitude `c_bn` (the sensors' axes turned into the navigation frame). Evaluated on
/// `Φ`'s blocks: with `D = diag(D₁, D₂)` (`D₂` diagonal), `Φ D Φᵀ` is
/// `[[A D₁ Aᵀ + B D₂ Bᵀ, B D₂ D], [·, D D₂ D]]`.
pub fn discrete_noise(
    phi: &Transition,
    noise: &ProcessNoise,
    c_bn: &Matrix3<f64>,
    dt: f64,
) -> DiscreteNoise {
    #[cfg(target_arch = "x86_64")]
    if crate::cpu::avx() {
        // SAFETY: the CPU has AVX (`cpu::avx` checked it).
        return unsafe { discrete_noise_avx(phi, noise, c_bn, dt) };
    }
    discrete_noise_any(phi, noise, c_bn, dt)
}

/// [`discrete_noise_any`] compiled for AVX: the same IEEE operations lane by lane (no fused
/// multiply-add), so the same values as without (tested), in fewer instructions.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn discrete_noise_avx(
    phi: &Transition,
    noise: &ProcessNoise,
    c_bn: &Matrix3<f64>,
    dt: f64,
) -> DiscreteNoise {
    discrete_noise_any(phi, noise, c_bn, dt)
}

#[inline(always)]
pub(super) fn discrete_noise_any(
    phi: &Transition,
    noise: &ProcessNoise,
    c_bn: &Matrix3<f64>,
    dt: f64,
) -> DiscreteNoise {
    let d = noise_diagonal(noise);
    let mut nav = SMatrix::<f64, 9, 9>::from_diagonal(&d.fixed_rows::<9>(0).into_owned());
    if !noise.is_isotropic() {
        let block = |density: f64, scale: &[f64; 3]| {
            let q = Vector3::from_iterator(scale.iter().map(|s| (density * s).powi(2)));
            c_bn * Matrix3::from_diagonal(&q) * c_bn.transpose()
        };
        nav.fixed_view_mut::<3, 3>(ATT, ATT)
            .copy_from(&block(noise.gyro_arw, &noise.gyro_axis_scale));
        nav.fixed_view_mut::<3, 3>(VEL, VEL)
            .copy_from(&block(noise.accel_vrw, &noise.accel_axis_scale));
    }
    let sensor = d.fixed_rows::<SENSOR>(9).into_owned();
    // Position has no noise of its own: only velocity and attitude columns of A take part.
    let a_driven = phi.a.fixed_columns::<6>(VEL);
    let nav_driven = nav.fixed_view::<6, 6>(VEL, VEL);
    let b_scaled = NavSensor::from_fn(|i, j| phi.b[(i, j)] * sensor[j]);
    // With isotropic noise `nav` is diagonal: `A D₁` is a scaling of `A`'s columns.
    let a_scaled = if noise.is_isotropic() {
        SMatrix::<f64, 9, 6>::from_fn(|i, j| a_driven[(i, j)] * nav_driven[(j, j)])
    } else {
        a_driven * nav_driven
    };
    let top_left = crate::filter::kernels::two_products_transposed(
        &a_scaled,
        &a_driven.into_owned(),
        &b_scaled,
        &phi.b,
    );
    let top_right = NavSensor::from_fn(|i, j| b_scaled[(i, j)] * phi.d[j]);
    let q11 = 0.5 * (top_left + nav) * dt;
    DiscreteNoise {
        nav: 0.5 * (q11 + q11.transpose()),
        nav_sensor: 0.5 * top_right * dt,
        sensor: SVector::<f64, SENSOR>::from_fn(|k, _| {
            0.5 * (phi.d[k] * phi.d[k] + 1.0) * sensor[k] * dt
        }),
    }
}

/// `½ D Δt` with `D = G Q Gᵀ` in [`DiscreteNoise`]'s blocks (its cross block zero): the
/// trapezoid's half of the noise at each end of the step. `Φ P Φᵀ + Q_d` with
/// [`discrete_noise`]'s `Q_d = ½(Φ D Φᵀ + D) Δt` is `Φ (P + ½DΔt) Φᵀ + ½DΔt`, the same sum
/// without `Φ D Φᵀ`'s own products ([`super::Kalman::predict_trapezoid`]); the two differ by
/// rounding only. `D₁`'s per-axis blocks `C_b^n diag(q) C_n^b` are formed entry by entry and
/// exactly symmetric.
pub fn half_noise(noise: &ProcessNoise, c_bn: &Matrix3<f64>, dt: f64) -> DiscreteNoise {
    *HalfNoise::new(noise, dt).at(c_bn)
}

/// [`half_noise`] for one tuning and step `Δt`, its terms that depend on them alone formed once
/// (the densities' squares and halves): [`HalfNoise::at`] writes the attitude's blocks in
/// place (with isotropic noise, none) and gives the same values as `half_noise`.
#[derive(Debug, Clone, PartialEq)]
pub struct HalfNoise {
    dt: f64,
    isotropic: bool,
    /// Each axis' `q_k ½Δt`, gyro and accelerometer.
    gyro: [f64; 3],
    accel: [f64; 3],
    half: DiscreteNoise,
}

impl HalfNoise {
    pub fn new(noise: &ProcessNoise, dt: f64) -> Self {
        let d = noise_diagonal(noise);
        let h = 0.5 * dt;
        let mut nav = SMatrix::<f64, 9, 9>::zeros();
        for i in 0..9 {
            nav[(i, i)] = d[i] * h;
        }
        let q = |density: f64, scale: &[f64; 3]| scale.map(|s| (density * s).powi(2) * h);
        HalfNoise {
            dt,
            isotropic: noise.is_isotropic(),
            gyro: q(noise.gyro_arw, &noise.gyro_axis_scale),
            accel: q(noise.accel_vrw, &noise.accel_axis_scale),
            half: DiscreteNoise {
                nav,
                nav_sensor: NavSensor::zeros(),
                sensor: SVector::<f64, SENSOR>::from_fn(|k, _| d[9 + k] * h),
            },
        }
    }

    /// The step `Δt` the terms are for.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// `½ D Δt` at the attitude `c_bn`.
    pub fn at(&mut self, c_bn: &Matrix3<f64>) -> &DiscreteNoise {
        if !self.isotropic {
            let block = |q: &[f64; 3]| {
                let mut m = Matrix3::zeros();
                for j in 0..3 {
                    for i in 0..=j {
                        let v = (0..3)
                            .map(|k| c_bn[(i, k)] * q[k] * c_bn[(j, k)])
                            .sum::<f64>();
                        m[(i, j)] = v;
                        m[(j, i)] = v;
                    }
                }
                m
            };
            let nav = &mut self.half.nav;
            nav.fixed_view_mut::<3, 3>(ATT, ATT)
                .copy_from(&block(&self.gyro));
            nav.fixed_view_mut::<3, 3>(VEL, VEL)
                .copy_from(&block(&self.accel));
        }
        &self.half
    }
}

/// `Φ ≈ I + FΔt + (FΔt)²/2` and `Q_d ≈ ½(Φ G Q Gᵀ Φᵀ + G Q Gᵀ) Δt` in full (the reference the
/// block form is tested against).
pub fn discretize(
    f: &StateMat,
    g: &NoiseMat,
    noise: &ProcessNoise,
    dt: f64,
) -> (StateMat, StateMat) {
    let fdt = f * dt;
    let phi = StateMat::identity() + fdt + 0.5 * fdt * fdt;
    let gqg = g * SMatrix::<f64, 15, 15>::from_diagonal(&noise_densities(noise)) * g.transpose();
    let qd = 0.5 * (phi * gqg * phi.transpose() + gqg) * dt;
    (phi, qd)
}

/// The 15 noise inputs' densities `Q` in [`super::noise_input`]'s order: gyro and accelerometer
/// white noise per axis, the two bias random walks and the bias instability's drive.
pub fn noise_densities(noise: &ProcessNoise) -> SVector<f64, 15> {
    let mut q = SVector::<f64, 15>::zeros();
    let gm_drive = noise.gm_drive();
    for i in 0..3 {
        q[i] = (noise.gyro_arw * noise.gyro_axis_scale[i]).powi(2);
        q[3 + i] = (noise.accel_vrw * noise.accel_axis_scale[i]).powi(2);
        q[6 + i] = noise.gyro_bias_rw.powi(2);
        q[9 + i] = noise.accel_bias_rw.powi(2);
        q[12 + i] = gm_drive[i];
    }
    q
}
