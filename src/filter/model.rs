//! The error model (paper Eq. 5–6, 9–13; docs/algorithms.md §3) and its discretization: the paper's
//! 15 states, three more for the FOGs' bias instability and three for the minimum-curvature
//! chain's position error.
//!
//! State order, the paper's Eq. 9 followed by the Gauss–Markov gyro biases and the chain:
//! `x = [δL δλ δh | δv_E δv_N δv_U | φ_E φ_N φ_U | ∇x ∇y ∇z | εx εy εz | βx βy βz | δc_E δc_N δc_U]`
//! (latitude and longitude errors in radians, height in metres, velocity in m/s, misalignment in
//! radians, accelerometer bias in m/s², gyro bias in rad/s, chain error in metres). `δc` is the
//! error of the last survey station of the tally's minimum-curvature chain (method M4): constant
//! between connections (`F` is zero there), it starts as the tie-in's own position error (the
//! chain and the INS start from the same point) and each stand adds its tally error along the
//! hole and its survey angles' error across it ([`crate::survey::Engine`] adds that noise at the
//! connection). As a state, the station updates see one error carried from station to station,
//! which it is; as white measurement noise of growing variance, the smoother took each station
//! for fresh information and its vertical error at the stations came out worse than the
//! filter's. `β` is the FOG's bias instability,
//! a first-order Gauss–Markov process per axis (`β̇ = −β/T + w`, steady 1σ `σ_β`): the paper's
//! Table 3 bias stability. Entered as white noise of the same low-frequency density `√(2T)·σ_β`
//! instead (the 15-state filter's way), it over-states by several times the tilt error the
//! aiding lets through between its corrections a few seconds apart, where the real process is
//! a ramp, not a random walk (30 Monte Carlo seeds: the inclination-axis misalignment's
//! normalised squared error was 0.2–0.5, 1 being consistent). Definitions (the reference form of
//! docs/algorithms.md §3, Titterton & Weston §12.3, Groves §14.2 in ENU): computed attitude
//! `C'_b^n = (I − φ×) C_b^n`; `δv = v' − v`; `δp = p' − p`; the INS integrates
//! `ω̃ − ε̂ = ω + ε` and `f̃ − ∇̂ = f + ∇`, so `ε`, `∇` are the residual sensor errors after the
//! current bias estimates (`ε` here stands for `ε + β` wherever the gyro error enters). The
//! biases `∇`, `ε` are random walks (a random constant when their driving noise is zero).
//!
//! ```text
//! φ̇  = −ω_in × φ + δω_in − C_b^n (ε + β) − C_b^n w_g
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

mod noise;
#[cfg(test)]
use noise::discrete_noise_any;
pub use noise::{
    discrete_noise, discretize, half_noise, noise_densities, noise_diagonal, DiscreteNoise,
    HalfNoise,
};

pub const N: usize = 21;
pub type StateMat = SMatrix<f64, N, N>;
pub type StateVec = SVector<f64, N>;
/// The states after the navigation errors (sensor errors and the chain), which evolve only by
/// themselves: `Φ`'s lower-right block (see [`Transition`]).
pub const S: usize = N - 9;
/// The sensor errors that drive the navigation errors (accelerometer bias, gyro bias, `β`); the
/// chain's three states after them drive nothing.
pub const SENSOR: usize = 9;
/// `Φ`'s upper-right block over the [`SENSOR`] columns: how the sensor errors drive the
/// navigation errors (the chain's columns are zero).
pub type NavSensor = SMatrix<f64, 9, SENSOR>;
/// Noise inputs: gyro white noise, accelerometer white noise, gyro-bias and accel-bias drive,
/// Gauss–Markov gyro-bias drive.
pub type NoiseMat = SMatrix<f64, N, 15>;

/// First index of each state group.
pub const POS: usize = 0;
pub const VEL: usize = 3;
pub const ATT: usize = 6;
pub const ACC: usize = 9;
pub const GYR: usize = 12;
pub const GM: usize = 15;
pub const CHAIN: usize = 18;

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
    /// Each FOG axis' bias instability `β` (first-order Gauss–Markov): steady-state 1σ (rad/s)
    /// and correlation time (s). Zero σ leaves the `β` states at zero.
    #[serde(default)]
    pub gyro_gm_sigma: [f64; 3],
    #[serde(default = "default_gm_time")]
    pub gyro_gm_time_s: [f64; 3],
}

fn unit_axes() -> [f64; 3] {
    [1.0; 3]
}

fn default_gm_time() -> [f64; 3] {
    [100.0; 3]
}

impl ProcessNoise {
    /// Densities equal on every axis: the continuous noise covariance is then diagonal in the
    /// navigation frame whatever the attitude.
    pub fn is_isotropic(&self) -> bool {
        self.gyro_axis_scale == [1.0; 3] && self.accel_axis_scale == [1.0; 3]
    }

    /// `1/T` of each `β` state (the decay rate in `F`).
    pub fn gm_rate(&self) -> [f64; 3] {
        self.gyro_gm_time_s.map(|t| 1.0 / t)
    }

    /// Driving density² of each `β` state, `2σ²/T` (its steady variance is then `σ²`).
    pub fn gm_drive(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| 2.0 * self.gyro_gm_sigma[k].powi(2) / self.gyro_gm_time_s[k])
    }
}

/// The navigation-error block `F₁` (9 × 9) of `F` and the attitude `C_b^n` it was built at (the
/// one rotation matrix of an epoch: the sensor-error coupling and the noise use it too).
pub fn navigation_system(nav: &NavState, f_n: &Vector3<f64>) -> (SMatrix<f64, 9, 9>, Matrix3<f64>) {
    let p = &nav.position;
    let v = &nav.velocity;
    // The Earth quantities once (one sine and cosine of the latitude for all of them).
    let loc = earth::Local::at(p.latitude, p.height);
    let (sl, cl) = (loc.sin_lat, loc.cos_lat);
    let tl = sl / cl;
    let (rmh, rnh) = (loc.rmh, loc.rnh);
    let w_ie = loc.earth_rate();
    let w_en = loc.transport_rate(v);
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
    m_g[(2, 2)] = -loc.gravity_height_gradient(p.height);

    let v_x = v.cross_matrix();
    let mut f = SMatrix::<f64, 9, 9>::zeros();
    f.fixed_view_mut::<3, 3>(POS, POS).copy_from(&m_pp);
    f.fixed_view_mut::<3, 3>(POS, VEL).copy_from(&m_pv);
    f.fixed_view_mut::<3, 3>(VEL, POS)
        .copy_from(&(v_x * (2.0 * m_ie_p + m_en_p) + m_g));
    f.fixed_view_mut::<3, 3>(VEL, VEL)
        .copy_from(&(-(2.0 * w_ie + w_en).cross_matrix() + v_x * m_en_v));
    f.fixed_view_mut::<3, 3>(VEL, ATT)
        .copy_from(&f_n.cross_matrix());
    f.fixed_view_mut::<3, 3>(ATT, POS)
        .copy_from(&(m_ie_p + m_en_p));
    f.fixed_view_mut::<3, 3>(ATT, VEL).copy_from(&m_en_v);
    f.fixed_view_mut::<3, 3>(ATT, ATT)
        .copy_from(&(-w_in.cross_matrix()));
    (f, c_bn)
}

/// `F₂` restricted to the sensor errors that drive the navigation errors ([`SENSOR`] columns:
/// accelerometer bias, gyro bias, `β`): `C_b^n` into the velocity rows, `−C_b^n` twice into the
/// attitude rows.
fn sensor_coupling(c_bn: &Matrix3<f64>) -> NavSensor {
    let mut f2 = NavSensor::zeros();
    f2.fixed_view_mut::<3, 3>(VEL, ACC - 9).copy_from(c_bn);
    f2.fixed_view_mut::<3, 3>(ATT, GYR - 9).copy_from(&(-c_bn));
    f2.fixed_view_mut::<3, 3>(ATT, GM - 9).copy_from(&(-c_bn));
    f2
}

/// The system matrix `F` at a navigation state with navigation-frame specific force `f_n`; the
/// `β` states decay at the rates of `noise`. The dense form, for tests and references: the
/// engine builds `Φ` from the blocks ([`Transition::at`]).
pub fn system_matrix(nav: &NavState, f_n: &Vector3<f64>, noise: &ProcessNoise) -> StateMat {
    let (f1, c_bn) = navigation_system(nav, f_n);
    let mut f = StateMat::zeros();
    f.fixed_view_mut::<9, 9>(0, 0).copy_from(&f1);
    f.fixed_view_mut::<9, SENSOR>(0, 9)
        .copy_from(&sensor_coupling(&c_bn));
    for (k, r) in noise.gm_rate().into_iter().enumerate() {
        f[(GM + k, GM + k)] = -r;
    }
    f
}

/// The noise-input matrix `G` (columns: gyro noise, accel noise, gyro-bias drive, accel-bias
/// drive, `β` drive).
pub fn noise_input(nav: &NavState) -> NoiseMat {
    let c_bn = nav.attitude.to_rotation_matrix().into_inner();
    let mut g = NoiseMat::zeros();
    g.fixed_view_mut::<3, 3>(ATT, 0).copy_from(&(-c_bn));
    g.fixed_view_mut::<3, 3>(VEL, 3).copy_from(&c_bn);
    g.fixed_view_mut::<3, 3>(GYR, 6)
        .copy_from(&Matrix3::identity());
    g.fixed_view_mut::<3, 3>(ACC, 9)
        .copy_from(&Matrix3::identity());
    g.fixed_view_mut::<3, 3>(GM, 12)
        .copy_from(&Matrix3::identity());
    g
}

/// The transition matrix in its block form: the sensor errors drive the navigation errors and
/// are driven by nothing but themselves, and the chain error stands still, so
/// `Φ = [[A, B, 0], [0, D, 0], [0, 0, I]]` with `A` 9×9 (navigation errors), `B` 9×[`SENSOR`]
/// (sensor-error coupling) and `D` diagonal (1 for the random-walk biases and the chain, the
/// decay for the `β` states; [`S`] entries, the chain's last).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    pub a: SMatrix<f64, 9, 9>,
    pub b: NavSensor,
    pub d: SVector<f64, S>,
}

impl Default for Transition {
    /// [`Transition::zeros`].
    fn default() -> Self {
        Self::zeros()
    }
}

/// The sensor states' diagonal of `Φ`, `1 + F₃Δt + ½(F₃Δt)²`, from `F₃Δt`.
fn second_order_decay(f3_dt: &SVector<f64, S>) -> SVector<f64, S> {
    f3_dt.map(|x| 1.0 + x + 0.5 * x * x)
}

impl Transition {
    /// `Φ ≈ I + FΔt + (FΔt)²/2` from `F = [[F₁, F₂], [0, F₃]]`, `F₃` diagonal (the chain's
    /// columns of `F₂` are zero).
    pub fn from_system(f: &StateMat, dt: f64) -> Self {
        let f1 = f.fixed_view::<9, 9>(0, 0).into_owned();
        let f2 = f.fixed_view::<9, SENSOR>(0, 9).into_owned();
        let f3 = f.fixed_view::<S, S>(9, 9).diagonal();
        Self::from_blocks(&f1, &f2, &f3, dt)
    }

    /// `Φ` at a navigation state from `F`'s blocks, never the dense `F`; also returns the
    /// attitude matrix `C_b^n` it was built at.
    pub fn at(
        nav: &NavState,
        f_n: &Vector3<f64>,
        noise: &ProcessNoise,
        dt: f64,
    ) -> (Self, Matrix3<f64>) {
        Self::over(nav, f_n, None, noise, dt)
    }

    /// [`Transition::at`] with the sensor errors coupled through the interval's mean attitude
    /// matrix `(1/Δt)∫C_b^n dt` instead of the end's `C_b^n`: a constant sensor error integrates
    /// into the navigation errors through that integral, and under string rotation (48° per
    /// 0.1 s epoch at 80 rpm) the end's attitude misplaces the lateral axes by half the epoch's
    /// turn. The returned matrix (for the noise) is still the end's rotation.
    pub fn over(
        nav: &NavState,
        f_n: &Vector3<f64>,
        c_bn_mean: Option<&Matrix3<f64>>,
        noise: &ProcessNoise,
        dt: f64,
    ) -> (Self, Matrix3<f64>) {
        let mut phi = Self::zeros();
        let c_bn = phi.set_over(nav, f_n, c_bn_mean, noise, dt);
        (phi, c_bn)
    }

    /// All blocks zero (to be set by [`Transition::set_over`]).
    pub fn zeros() -> Self {
        Transition {
            a: SMatrix::zeros(),
            b: NavSensor::zeros(),
            d: SVector::zeros(),
        }
    }

    /// [`Transition::over`] written into `self` (the blocks stored in place, not returned and
    /// copied); returns the end's `C_b^n`.
    pub fn set_over(
        &mut self,
        nav: &NavState,
        f_n: &Vector3<f64>,
        c_bn_mean: Option<&Matrix3<f64>>,
        noise: &ProcessNoise,
        dt: f64,
    ) -> Matrix3<f64> {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            // SAFETY: the CPU has AVX (`cpu::avx` checked it).
            return unsafe { self.over_avx(nav, f_n, c_bn_mean, noise, dt) };
        }
        self.over_any::<false>(nav, f_n, c_bn_mean, noise, dt)
    }

    /// [`Transition::over_any`] compiled for AVX, `A` and `B` in four-lane operations
    /// ([`super::kernels::transition_blocks_avx`]; the same values bit for bit, tested).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn over_avx(
        &mut self,
        nav: &NavState,
        f_n: &Vector3<f64>,
        c_bn_mean: Option<&Matrix3<f64>>,
        noise: &ProcessNoise,
        dt: f64,
    ) -> Matrix3<f64> {
        self.over_any::<true>(nav, f_n, c_bn_mean, noise, dt)
    }

    /// `AVX`: `A` and `B` by the AVX kernel (only from [`Transition::over_avx`]).
    #[inline(always)]
    fn over_any<const AVX: bool>(
        &mut self,
        nav: &NavState,
        f_n: &Vector3<f64>,
        c_bn_mean: Option<&Matrix3<f64>>,
        noise: &ProcessNoise,
        dt: f64,
    ) -> Matrix3<f64> {
        let (f1, c_bn) = navigation_system(nav, f_n);
        let c_coupling = c_bn_mean.copied().unwrap_or(c_bn);
        let mut f3 = SVector::<f64, S>::zeros();
        for (k, r) in noise.gm_rate().into_iter().enumerate() {
            f3[GM - 9 + k] = -r;
        }
        #[cfg(target_arch = "x86_64")]
        if AVX {
            let f3_dt = f3 * dt;
            self.d = second_order_decay(&f3_dt);
            // SAFETY: `AVX` only from `over_avx`.
            unsafe { super::kernels::transition_blocks_avx(self, &f1, &c_coupling, &f3_dt, dt) };
            return c_bn;
        }
        let f1 = f1 * dt;
        let c = c_coupling * dt;
        // `B = F₂Δt + ½(F₁Δt F₂Δt + F₂Δt F₃Δt)` on `F₂`'s three blocks (`C`, `−C`, `−C`, see
        // [`sensor_coupling`]): `F₁F₂` is `F₁`'s velocity columns times `C` and its attitude
        // columns times `−C` (the products `from_blocks` forms, without their zero terms).
        let f1_c_vel = f1.fixed_columns::<3>(VEL) * c;
        let f1_c_att = -(f1.fixed_columns::<3>(ATT) * c);
        let mut f2 = NavSensor::zeros();
        f2.fixed_view_mut::<3, 3>(VEL, ACC - 9).copy_from(&c);
        f2.fixed_view_mut::<3, 3>(ATT, GYR - 9).copy_from(&(-c));
        f2.fixed_view_mut::<3, 3>(ATT, GM - 9).copy_from(&(-c));
        let mut f1_f2 = NavSensor::zeros();
        f1_f2.fixed_columns_mut::<3>(ACC - 9).copy_from(&f1_c_vel);
        f1_f2.fixed_columns_mut::<3>(GYR - 9).copy_from(&f1_c_att);
        f1_f2.fixed_columns_mut::<3>(GM - 9).copy_from(&f1_c_att);
        let f3 = f3 * dt;
        let f2_f3 = NavSensor::from_fn(|i, j| f2[(i, j)] * f3[j]);
        *self = Transition {
            a: SMatrix::<f64, 9, 9>::identity() + f1 + 0.5 * super::kernels::square(&f1),
            b: f2 + 0.5 * (f1_f2 + f2_f3),
            d: second_order_decay(&f3),
        };
        c_bn
    }

    fn from_blocks(f1: &SMatrix<f64, 9, 9>, f2: &NavSensor, f3: &SVector<f64, S>, dt: f64) -> Self {
        let f1 = f1 * dt;
        let f2 = f2 * dt;
        let f3 = f3 * dt;
        let f2_f3 = NavSensor::from_fn(|i, j| f2[(i, j)] * f3[j]);
        Transition {
            a: SMatrix::<f64, 9, 9>::identity() + f1 + 0.5 * f1 * f1,
            b: f2 + 0.5 * (f1 * f2 + f2_f3),
            d: second_order_decay(&f3),
        }
    }

    pub fn full(&self) -> StateMat {
        let mut phi = StateMat::zeros();
        phi.fixed_view_mut::<9, 9>(0, 0).copy_from(&self.a);
        phi.fixed_view_mut::<9, SENSOR>(0, 9).copy_from(&self.b);
        for k in 0..S {
            phi[(9 + k, 9 + k)] = self.d[k];
        }
        phi
    }

    /// The decay of the `β` states over the step (their nominal values decay with them).
    pub fn gm_decay(&self) -> Vector3<f64> {
        self.d.fixed_rows::<3>(GM - 9).into_owned()
    }
}

#[cfg(test)]
mod tests;
