//! The 15-state error model (paper Eq. 5–6, 9–13; ALGORITHMS.md §4) and its discretization.
//!
//! State order, as the paper's Eq. 9:
//! `x = [δL δλ δh | δv_E δv_N δv_U | φ_E φ_N φ_U | ∇x ∇y ∇z | εx εy εz]`
//! (latitude and longitude errors in radians, height in metres, velocity in m/s, misalignment in
//! radians, accelerometer bias in m/s², gyro bias in rad/s). Definitions (the reference form of
//! ALGORITHMS.md §4, Titterton & Weston §12.3, Groves §14.2 in ENU): computed attitude
//! `C'_b^n = (I − φ×) C_b^n`; `δv = v' − v`; `δp = p' − p`; the INS integrates
//! `ω̃ − ε̂ = ω + ε` and `f̃ − ∇̂ = f + ∇`, so `ε`, `∇` are the residual sensor errors after the
//! current bias estimates. The biases are random walks (a random constant when their driving
//! noise is zero).
//!
//! ```text
//! φ̇  = −ω_in × φ + δω_in − C_b^n ε − C_b^n w_g
//! δv̇ = f^n × φ − (2ω_ie + ω_en) × δv + v × (2δω_ie + δω_en) + C_b^n ∇ + δg + C_b^n w_a
//! δL̇ = δv_N/R_Mh − v_N δh/R_Mh²
//! δλ̇ = δv_E secL/R_Nh + v_E secL tanL δL/R_Nh − v_E secL δh/R_Nh²
//! δḣ = δv_U
//! δω_ie = [0, −Ω sinL δL, Ω cosL δL]
//! δω_en = [−δv_N/R_Mh + v_N δh/R_Mh², δv_E/R_Nh − v_E δh/R_Nh²,
//!          δv_E tanL/R_Nh + v_E sec²L δL/R_Nh − v_E tanL δh/R_Nh²]
//! δg    = [0, 0, −(∂g/∂h) δh]
//! ```

use crate::nav::earth;
use crate::nav::NavState;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

pub const N: usize = 15;
pub type Mat15 = SMatrix<f64, N, N>;
pub type Vec15 = SVector<f64, N>;
/// Noise inputs: gyro white noise, accelerometer white noise, gyro-bias and accel-bias drive.
pub type NoiseMat = SMatrix<f64, N, 12>;

/// First index of each state group.
pub const POS: usize = 0;
pub const VEL: usize = 3;
pub const ATT: usize = 6;
pub const ACC: usize = 9;
pub const GYR: usize = 12;

/// Continuous-time white-noise densities driving the error model (filter tuning).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProcessNoise {
    /// Gyro angle random walk (rad/√s).
    pub gyro_arw: f64,
    /// Accelerometer velocity random walk (m/s/√s).
    pub accel_vrw: f64,
    /// Gyro-bias random-walk density (rad/s/√s).
    pub gyro_bias_rw: f64,
    /// Accelerometer-bias random-walk density (m/s²/√s).
    pub accel_bias_rw: f64,
    /// Each body axis' white-noise density as a fraction of `gyro_arw` / `accel_vrw` (which are
    /// the largest axis'); `[1, 1, 1]` is the same density on every axis.
    #[serde(default = "unit_axes")]
    pub gyro_axis_scale: [f64; 3],
    #[serde(default = "unit_axes")]
    pub accel_axis_scale: [f64; 3],
}

fn unit_axes() -> [f64; 3] {
    [1.0; 3]
}

impl ProcessNoise {
    /// Densities equal on every axis: the continuous noise covariance is then diagonal in the
    /// navigation frame whatever the attitude.
    pub fn is_isotropic(&self) -> bool {
        self.gyro_axis_scale == [1.0; 3] && self.accel_axis_scale == [1.0; 3]
    }
}

fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The system matrix `F` at a navigation state with navigation-frame specific force `f_n`.
pub fn system_matrix(nav: &NavState, f_n: &Vector3<f64>) -> Mat15 {
    let p = &nav.position;
    let v = &nav.velocity;
    let lat = p.latitude;
    let (sl, cl) = lat.sin_cos();
    let tl = sl / cl;
    let rmh = earth::meridian_radius(lat) + p.height;
    let rnh = earth::prime_vertical_radius(lat) + p.height;
    let w_ie = earth::earth_rate_enu(lat);
    let w_en = earth::transport_rate_enu(lat, p.height, v);
    let w_in = w_ie + w_en;
    let c_bn = nav.attitude.to_rotation_matrix().into_inner();
    let om = earth::OMEGA;

    // δω_ie = m_ie_p δp ; δω_en = m_en_p δp + m_en_v δv
    let m_ie_p = Matrix3::new(0.0, 0.0, 0.0, -om * sl, 0.0, 0.0, om * cl, 0.0, 0.0);
    let m_en_p = Matrix3::new(
        0.0,
        0.0,
        v.y / (rmh * rmh),
        0.0,
        0.0,
        -v.x / (rnh * rnh),
        v.x / (rnh * cl * cl),
        0.0,
        -v.x * tl / (rnh * rnh),
    );
    let m_en_v = Matrix3::new(
        0.0,
        -1.0 / rmh,
        0.0,
        1.0 / rnh,
        0.0,
        0.0,
        tl / rnh,
        0.0,
        0.0,
    );
    let m_pv = Matrix3::new(
        0.0,
        1.0 / rmh,
        0.0,
        1.0 / (rnh * cl),
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
    );
    let m_pp = Matrix3::new(
        0.0,
        0.0,
        -v.y / (rmh * rmh),
        v.x * tl / (rnh * cl),
        0.0,
        -v.x / (rnh * rnh * cl),
        0.0,
        0.0,
        0.0,
    );
    let mut m_g = Matrix3::zeros();
    m_g[(2, 2)] = -earth::gravity_height_gradient(lat, p.height);

    let v_x = skew(v);
    let mut f = Mat15::zeros();
    f.fixed_view_mut::<3, 3>(POS, POS).copy_from(&m_pp);
    f.fixed_view_mut::<3, 3>(POS, VEL).copy_from(&m_pv);
    f.fixed_view_mut::<3, 3>(VEL, POS)
        .copy_from(&(v_x * (2.0 * m_ie_p + m_en_p) + m_g));
    f.fixed_view_mut::<3, 3>(VEL, VEL)
        .copy_from(&(-skew(&(2.0 * w_ie + w_en)) + v_x * m_en_v));
    f.fixed_view_mut::<3, 3>(VEL, ATT).copy_from(&skew(f_n));
    f.fixed_view_mut::<3, 3>(VEL, ACC).copy_from(&c_bn);
    f.fixed_view_mut::<3, 3>(ATT, POS)
        .copy_from(&(m_ie_p + m_en_p));
    f.fixed_view_mut::<3, 3>(ATT, VEL).copy_from(&m_en_v);
    f.fixed_view_mut::<3, 3>(ATT, ATT)
        .copy_from(&(-skew(&w_in)));
    f.fixed_view_mut::<3, 3>(ATT, GYR).copy_from(&(-c_bn));
    f
}

/// The noise-input matrix `G` (columns: gyro noise, accel noise, gyro-bias drive, accel-bias drive).
pub fn noise_input(nav: &NavState) -> NoiseMat {
    let c_bn = nav.attitude.to_rotation_matrix().into_inner();
    let mut g = NoiseMat::zeros();
    g.fixed_view_mut::<3, 3>(ATT, 0).copy_from(&(-c_bn));
    g.fixed_view_mut::<3, 3>(VEL, 3).copy_from(&c_bn);
    g.fixed_view_mut::<3, 3>(GYR, 6)
        .copy_from(&Matrix3::identity());
    g.fixed_view_mut::<3, 3>(ACC, 9)
        .copy_from(&Matrix3::identity());
    g
}

/// The transition matrix in its block form: the biases are random walks, so
/// `Φ = [[A, B], [0, I]]` with `A` 9×9 (navigation errors) and `B` 9×6 (bias coupling).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    pub a: SMatrix<f64, 9, 9>,
    pub b: SMatrix<f64, 9, 6>,
}

impl Transition {
    /// `Φ ≈ I + FΔt + (FΔt)²/2` from `F = [[F₁, F₂], [0, 0]]`.
    pub fn from_system(f: &Mat15, dt: f64) -> Self {
        let f1 = f.fixed_view::<9, 9>(0, 0) * dt;
        let f2 = f.fixed_view::<9, 6>(0, 9) * dt;
        Transition {
            a: SMatrix::<f64, 9, 9>::identity() + f1 + 0.5 * f1 * f1,
            b: f2 + 0.5 * f1 * f2,
        }
    }

    pub fn full(&self) -> Mat15 {
        let mut phi = Mat15::identity();
        phi.fixed_view_mut::<9, 9>(0, 0).copy_from(&self.a);
        phi.fixed_view_mut::<9, 6>(0, 9).copy_from(&self.b);
        phi
    }
}

/// The diagonal of `G Q Gᵀ`. With the same noise density on every axis, `C q I Cᵀ = q I`, so the
/// continuous noise covariance is diagonal whatever the attitude ([`noise_input`] is the full
/// form, checked against this in a test).
pub fn noise_diagonal(noise: &ProcessNoise) -> Vec15 {
    let mut d = Vec15::zeros();
    for i in 0..3 {
        d[VEL + i] = noise.accel_vrw.powi(2);
        d[ATT + i] = noise.gyro_arw.powi(2);
        d[ACC + i] = noise.accel_bias_rw.powi(2);
        d[GYR + i] = noise.gyro_bias_rw.powi(2);
    }
    d
}

/// `Q_d ≈ ½(Φ D + D Φᵀ) Δt` with `D = G Q Gᵀ` (trapezoidal; Groves §3.2.3). `D` is diagonal when
/// the noise is isotropic; otherwise its attitude and velocity blocks are `C_b^n diag(q) C_n^b`
/// at the attitude `c_bn` (the sensors' axes turned into the navigation frame).
pub fn discrete_noise(
    phi: &Transition,
    noise: &ProcessNoise,
    c_bn: &Matrix3<f64>,
    dt: f64,
) -> Mat15 {
    let d = noise_diagonal(noise);
    let mut phi_d = phi.full();
    if noise.is_isotropic() {
        for j in 0..N {
            phi_d.column_mut(j).scale_mut(d[j]);
        }
    } else {
        let mut full = Mat15::from_diagonal(&d);
        let block = |density: f64, scale: &[f64; 3]| {
            let q = Vector3::from_iterator(scale.iter().map(|s| (density * s).powi(2)));
            c_bn * Matrix3::from_diagonal(&q) * c_bn.transpose()
        };
        full.fixed_view_mut::<3, 3>(ATT, ATT)
            .copy_from(&block(noise.gyro_arw, &noise.gyro_axis_scale));
        full.fixed_view_mut::<3, 3>(VEL, VEL)
            .copy_from(&block(noise.accel_vrw, &noise.accel_axis_scale));
        phi_d *= full;
    }
    0.5 * (phi_d + phi_d.transpose()) * dt
}

/// `Φ ≈ I + FΔt + (FΔt)²/2` and `Q_d ≈ ½(Φ G Q Gᵀ + G Q Gᵀ Φᵀ) Δt` in full (the reference the
/// block form is tested against).
pub fn discretize(f: &Mat15, g: &NoiseMat, noise: &ProcessNoise, dt: f64) -> (Mat15, Mat15) {
    let fdt = f * dt;
    let phi = Mat15::identity() + fdt + 0.5 * fdt * fdt;
    let mut q = SVector::<f64, 12>::zeros();
    for i in 0..3 {
        q[i] = (noise.gyro_arw * noise.gyro_axis_scale[i]).powi(2);
        q[3 + i] = (noise.accel_vrw * noise.accel_axis_scale[i]).powi(2);
        q[6 + i] = noise.gyro_bias_rw.powi(2);
        q[9 + i] = noise.accel_bias_rw.powi(2);
    }
    let gqg = g * SMatrix::<f64, 12, 12>::from_diagonal(&q) * g.transpose();
    let phi_gqg = phi * gqg;
    let qd = 0.5 * (phi_gqg + phi_gqg.transpose()) * dt;
    (phi, qd)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::angles::SurveyAngles;
    use crate::nav::earth::Position;

    #[test]
    fn block_discretization_equals_the_full_one() {
        let nav = NavState {
            time: 0.0,
            position: Position::from_degrees(35.0, 116.0, -1000.0),
            velocity: Vector3::new(0.01, -0.03, -0.02),
            attitude: SurveyAngles::from_degrees(33.0, 150.0, 20.0).q_bn(),
        };
        let f_n = Vector3::new(0.01, -0.02, 9.8);
        let noise = ProcessNoise {
            gyro_arw: 1e-5,
            accel_vrw: 1e-4,
            gyro_bias_rw: 1e-8,
            accel_bias_rw: 1e-6,
            gyro_axis_scale: [1.0; 3],
            accel_axis_scale: [1.0; 3],
        };
        let f = system_matrix(&nav, &f_n);
        let c_bn = nav.attitude.to_rotation_matrix().into_inner();
        let t = Transition::from_system(&f, 0.1);
        // Isotropic (the diagonal path) and per-axis densities (the rotated blocks).
        for (gs, acs) in [([1.0; 3], [1.0; 3]), ([0.8, 1.0, 0.6], [0.45, 0.8, 1.0])] {
            let noise = ProcessNoise {
                gyro_axis_scale: gs,
                accel_axis_scale: acs,
                ..noise
            };
            let (phi, qd) = discretize(&f, &noise_input(&nav), &noise, 0.1);
            assert!((t.full() - phi).abs().max() < 1e-15);
            let block = discrete_noise(&t, &noise, &c_bn, 0.1);
            assert!((block - qd).abs().max() < 1e-20, "{gs:?} {acs:?}");
        }
    }
}
