//! Strapdown mechanization in ENU with latitude, longitude and height (paper Eq. 4,
//! docs/algorithms.md §2), integrating the increments of [`ImuSample`](crate::sensor::ImuSample).
//!
//! One step from `t_{k−1}` to `t_k` (Savage, *Strapdown Analytics*, 2nd ed., ch. 7 and 8;
//! Titterton & Weston, *Strapdown Inertial Navigation Technology*, 2nd ed., §11.2):
//!
//! * mid-interval navigation quantities from the state at `t_{k−1}` extrapolated by half of the
//!   previous step's velocity change, so gravity, Coriolis and `ω_in^n` are second-order accurate
//!   (the vertical channel amplifies any first-order bias in gravity);
//! * attitude: `C_b^n(k) = exp(−ζ×) C_b^n(k−1) exp(φ×)` with the body rotation vector
//!   `φ = Δθ_k + Δθ_{k−1} × Δθ_k / 12` (two-sample coning) and the navigation-frame rotation
//!   `ζ = ω_in^n dt`;
//! * velocity: the specific-force increment rotated into `n(k−1)` with rotation compensation
//!   `½Δθ×Δv + ⅙Δθ×(Δθ×Δv) + (1/24)Δθ×(Δθ×(Δθ×Δv))`, two-sample sculling
//!   `(Δθ_{k−1}×Δv_k + Δv_{k−1}×Δθ_k)/12` (together exact to third order in Δθ for constant rate
//!   and constant inertial specific force, which matters under string rotation), and the
//!   navigation-frame rotation over the interval, `(I − ½ζ× + (1/12)(ζ×)²)`, applied to the
//!   compensated increment (second-order exact for a specific force fixed in the navigation
//!   frame, as gravity's reaction is); plus
//!   `(g^n − (2ω_ie^n + ω_en^n) × v^n) dt` at the mid-point;
//! * position: mid-point rule with the mean of the old and new velocity.

use super::earth::{self, Position};
use super::trig::{sin_cos_near, FineSinCos};
use crate::sensor::ImuSample;
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};

/// The navigation solution: where the tool is, how it moves, how it is oriented.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NavState {
    /// Time of validity (s).
    pub time: f64,
    pub position: Position,
    /// Velocity over the Earth in ENU (m/s).
    pub velocity: Vector3<f64>,
    /// Attitude `q_b^n` (rotates body vectors into ENU).
    pub attitude: UnitQuaternion<f64>,
}

/// The strapdown integrator: the navigation state plus the previous step's increments that the
/// coning, sculling and mid-point extrapolation need.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Strapdown {
    state: NavState,
    previous: Option<PreviousIncrements>,
    /// Caches of pure functions of the state (not saved: a restored integrator recomputes
    /// them and continues bit for bit): the start latitude's sine and cosine (`FineSinCos`: the
    /// latitude moves little from sample to sample, so a grid point's `sin_cos` serves many
    /// and two terms of each series the rest), and `C_b^n` of the attitude,
    /// which the next step starts from and the engine's mean attitude reads.
    #[serde(skip)]
    latitude_trig: FineSinCos,
    #[serde(skip)]
    c_bn: AttitudeMatrix,
}

/// `C_b^n` of the state's attitude once derived; `None` until then or after a correction.
#[derive(Debug, Clone, Copy, Default)]
struct AttitudeMatrix(Option<Matrix3<f64>>);

impl PartialEq for AttitudeMatrix {
    /// A cache: any two are equal (it takes no part in its owner's equality).
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct PreviousIncrements {
    pub(super) delta_angle: Vector3<f64>,
    pub(super) delta_velocity: Vector3<f64>,
    /// Change of the ENU velocity over the previous step.
    pub(super) delta_velocity_enu: Vector3<f64>,
}

impl Strapdown {
    pub fn new(initial: NavState) -> Self {
        Strapdown {
            state: initial,
            previous: None,
            latitude_trig: FineSinCos::default(),
            c_bn: AttitudeMatrix::default(),
        }
    }

    pub fn state(&self) -> &NavState {
        &self.state
    }

    /// Mutable access for closed-loop corrections (the filter's feedback).
    pub fn state_mut(&mut self) -> &mut NavState {
        self.c_bn = AttitudeMatrix(None);
        &mut self.state
    }

    /// `C_b^n` of the current attitude (`to_rotation_matrix`), derived once per attitude.
    pub fn attitude_matrix(&mut self) -> &Matrix3<f64> {
        let q = &self.state.attitude;
        (self.c_bn.0).get_or_insert_with(|| q.to_rotation_matrix().into_inner())
    }

    /// Integrates one sample: advances the state from `sample.time − sample.dt` to `sample.time`.
    pub fn step(&mut self, sample: &ImuSample) {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            // SAFETY: the CPU has AVX (`cpu::avx` checked it).
            unsafe { self.step_avx(sample) };
            return;
        }
        self.step_any(sample);
    }

    /// [`Strapdown::step_any`] in explicit four-lane operations
    /// ([`super::strapdown_avx`]): the same IEEE operations per component in the same order
    /// (no fused multiply-add), so the same state bit for bit (tested), in fewer instructions
    /// for the 3-vector and quaternion arithmetic. Called directly by a caller that is
    /// itself an AVX build (the engine's), without [`Strapdown::step`]'s test and call.
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    pub(crate) unsafe fn step_avx(&mut self, sample: &ImuSample) {
        // The cached matrix read in place.
        let q = &self.state.attitude;
        let c_bn = (self.c_bn.0).get_or_insert_with(|| q.to_rotation_matrix().into_inner());
        let trig = self.latitude_trig.sin_cos(self.state.position.latitude);
        super::strapdown_avx::integrate(&mut self.state, &mut self.previous, c_bn, trig, sample);
        self.c_bn = AttitudeMatrix(None);
    }

    #[inline(always)]
    fn step_any(&mut self, sample: &ImuSample) {
        let dt = sample.dt;
        let d_theta = sample.delta_angle();
        let d_vel = sample.delta_velocity();
        let (prev_theta, prev_vel, prev_dv_enu) = match self.previous {
            Some(p) => (p.delta_angle, p.delta_velocity, p.delta_velocity_enu),
            None => (Vector3::zeros(), Vector3::zeros(), Vector3::zeros()),
        };

        let c_bn = *self.attitude_matrix();
        let s = self.state;
        let vel_mid = s.velocity + 0.5 * prev_dv_enu;
        let (sin_lat, cos_lat) = self.latitude_trig.sin_cos(s.position.latitude);
        let start = earth::Local::with_trig(sin_lat, cos_lat, s.position.height);
        let half_step = start.position_rate(&vel_mid) * (0.5 * dt);
        // The mid-point latitude is within ~1e-10 rad of the start's: its sine and cosine from
        // the start's by short series.
        let (sin_mid, cos_mid) = sin_cos_near(
            start.sin_lat,
            start.cos_lat,
            s.position.latitude,
            s.position.latitude + half_step.x,
        );
        let mid = earth::Local::with_trig(sin_mid, cos_mid, s.position.height + half_step.z);
        let w_ie = mid.earth_rate();
        let w_en = mid.transport_rate(&vel_mid);
        let zeta = (w_ie + w_en) * dt;

        // Series of the rotation compensation, exact to third order in Δθ together with the
        // two-sample sculling term for constant rate and constant inertial specific force.
        let t_v = d_theta.cross(&d_vel);
        let t_t_v = d_theta.cross(&t_v);
        let rot_comp = 0.5 * t_v + t_t_v / 6.0 + d_theta.cross(&t_t_v) / 24.0;
        let sculling = (prev_theta.cross(&d_vel) + prev_vel.cross(&d_theta)) / 12.0;
        let dv_body = d_vel + rot_comp + sculling;
        let c_dv = c_bn * dv_body;
        let dv_sf = c_dv - 0.5 * zeta.cross(&c_dv) + zeta.cross(&zeta.cross(&c_dv)) / 12.0;
        let gravity = Vector3::new(0.0, 0.0, -mid.g);
        let coriolis = (2.0 * w_ie + w_en).cross(&vel_mid);
        let velocity = s.velocity + dv_sf + (gravity - coriolis) * dt;

        let phi = d_theta + prev_theta.cross(&d_theta) / 12.0;
        let q_body = small_rotation(&phi);
        let q_nav = small_rotation(&-zeta);
        let mut attitude = q_nav * s.attitude * q_body;
        attitude.renormalize();

        // Mid-point rule; the radii at the extrapolated mid-point differ from those at the
        // mean-velocity mid-point by O(dt²), far below rounding of the increment.
        let vel_mean = 0.5 * (s.velocity + velocity);
        let rate = mid.position_rate(&vel_mean);
        let position = Position {
            latitude: s.position.latitude + rate.x * dt,
            longitude: s.position.longitude + rate.y * dt,
            height: s.position.height + vel_mean.z * dt,
        };

        self.previous = Some(PreviousIncrements {
            delta_angle: d_theta,
            delta_velocity: d_vel,
            delta_velocity_enu: velocity - s.velocity,
        });
        self.state = NavState {
            time: sample.time,
            position,
            velocity,
            attitude,
        };
        self.c_bn = AttitudeMatrix(None);
    }
}

/// Below this rotation angle (rad) [`small_rotation`] takes its series: the first terms left
/// out are below 3e-21 here. A sample turns by at most
/// 0.084 rad at 80 rpm (10 ms), the navigation frame by about 1e-6 rad.
pub(super) const SMALL_ROTATION_RAD: f64 = 0.1;

/// `UnitQuaternion::from_scaled_axis(v)`: `[cos(θ/2), sin(θ/2)/θ · v]`, `θ = |v|`, by the
/// series in `(θ/2)²` below [`SMALL_ROTATION_RAD`] (no square root, division or `sin_cos`;
/// within rounding of the exact form, tested).
fn small_rotation(v: &Vector3<f64>) -> UnitQuaternion<f64> {
    let t2 = v.norm_squared();
    if t2 >= SMALL_ROTATION_RAD * SMALL_ROTATION_RAD {
        return UnitQuaternion::from_scaled_axis(*v);
    }
    let (cos_half, sinc_half) = half_angle_series(t2);
    UnitQuaternion::new_unchecked(Quaternion::new(
        cos_half,
        sinc_half * v.x,
        sinc_half * v.y,
        sinc_half * v.z,
    ))
}

/// `(cos(θ/2), sin(θ/2)/θ)` from `θ²` below [`SMALL_ROTATION_RAD`]², by their series in
/// `x = (θ/2)²`.
#[inline(always)]
pub(super) fn half_angle_series(t2: f64) -> (f64, f64) {
    let x = 0.25 * t2;
    let cos_half =
        1.0 - x * 0.5 * (1.0 - x / 12.0 * (1.0 - x / 30.0 * (1.0 - x / 56.0 * (1.0 - x / 90.0))));
    let sinc_half = 0.5 * (1.0 - x / 6.0 * (1.0 - x / 20.0 * (1.0 - x / 42.0 * (1.0 - x / 72.0))));
    (cos_half, sinc_half)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::angles::SurveyAngles;

    #[test]
    fn small_rotation_equals_the_exact_quaternion() {
        // Angles from the navigation frame's 1e-9 rad to beyond the series' limit, on several
        // axes; the quaternions agree to a few ulps (and are unit to rounding).
        for (k, angle) in [
            0.0, 1e-9, 7e-7, 1e-4, 0.003, 0.02, 0.084, 0.099_999, 0.1, 0.3,
        ]
        .into_iter()
        .enumerate()
        {
            let axis = Vector3::new(0.3 - 0.1 * k as f64, 0.7, -0.2 + 0.05 * k as f64).normalize();
            let v = axis * angle;
            let exact = UnitQuaternion::from_scaled_axis(v);
            let series = small_rotation(&v);
            let d = (exact.coords - series.coords).amax();
            assert!(d < 4e-16, "angle {angle}: {d:e}");
            assert!((series.coords.norm() - 1.0).abs() < 4e-16, "angle {angle}");
        }
    }

    #[test]
    fn the_attitude_matrix_is_that_of_the_attitude_after_steps_and_corrections() {
        let position = Position::from_degrees(35.0, 116.0, -1000.0);
        let mut ins = Strapdown::new(NavState {
            time: 0.0,
            position,
            velocity: Vector3::zeros(),
            attitude: SurveyAngles::from_degrees(20.0, 180.0, 0.0).q_bn(),
        });
        let exact = |ins: &Strapdown| ins.state().attitude.to_rotation_matrix().into_inner();
        for k in 1..=3 {
            let c = *ins.attitude_matrix();
            assert_eq!(c, exact(&ins));
            ins.step(&ImuSample {
                time: k as f64 * 0.01,
                dt: 0.01,
                gyro: Vector3::new(0.1, -0.2, 8.0),
                accel: Vector3::new(0.0, 9.8, 0.1),
            });
            let c = *ins.attitude_matrix();
            assert_eq!(c, exact(&ins));
            ins.state_mut().attitude =
                UnitQuaternion::from_scaled_axis(Vector3::new(1e-3, 0.0, 0.0))
                    * ins.state().attitude;
            let c = *ins.attitude_matrix();
            assert_eq!(c, exact(&ins));
        }
    }

    #[cfg(target_arch = "x86_64")]
    /// Every bit of the integrator's state and increments.
    fn bits(ins: &Strapdown) -> Vec<u64> {
        let s = ins.state();
        let mut v = vec![
            s.time,
            s.position.latitude,
            s.position.longitude,
            s.position.height,
        ];
        v.extend(s.velocity.iter().chain(s.attitude.coords.iter()));
        if let Some(p) = ins.previous {
            v.extend(p.delta_angle.iter().chain(&p.delta_velocity));
            v.extend(p.delta_velocity_enu.iter());
        }
        v.into_iter().map(f64::to_bits).collect()
    }

    #[cfg(target_arch = "x86_64")]
    /// Steps the AVX build (called directly: `FOGMWD_PORTABLE_KERNELS` would route `step` to
    /// the portable one) and the portable one from `start` through `samples`, every bit of
    /// both the same after each step; `correct` alters both states alike between steps (the
    /// filter's feedback). Returns the number of steps.
    fn assert_builds_agree(
        start: NavState,
        samples: impl Iterator<Item = ImuSample>,
        mut correct: impl FnMut(usize, &mut NavState),
    ) -> usize {
        assert!(
            std::is_x86_feature_detected!("avx"),
            "the AVX build is not tested"
        );
        let (mut fast, mut portable) = (Strapdown::new(start), Strapdown::new(start));
        let mut n = 0;
        for (k, sample) in samples.enumerate() {
            // SAFETY: the CPU has AVX (asserted above).
            unsafe { fast.step_avx(&sample) };
            portable.step_any(&sample);
            assert_eq!(bits(&fast), bits(&portable), "step {k}");
            correct(k, fast.state_mut());
            correct(k, portable.state_mut());
            n += 1;
        }
        n
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx_build_steps_as_the_portable_one_on_random_samples() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
        let mut u = move |a: f64| a * (2.0 * rng.random::<f64>() - 1.0);
        let start = NavState {
            time: 0.0,
            position: Position::from_degrees(35.0, 116.0, -1000.0),
            velocity: Vector3::new(0.01, -0.02, 0.03),
            attitude: SurveyAngles::from_degrees(50.0, 120.0, 10.0).q_bn(),
        };
        // Rates to 12 rad/s, so some steps turn by more than `SMALL_ROTATION_RAD` (the exact
        // quaternion), specific forces to 3 g, steps of 5 to 20 ms; some rates and forces
        // exactly zero, and every 37th step a correction of the attitude and velocity.
        let mut t = 0.0;
        let samples: Vec<ImuSample> = (0..20_000)
            .map(|k| {
                let dt = 0.0125 + u(0.0075);
                t += dt;
                let mut gyro = Vector3::new(u(12.0), u(12.0), u(12.0));
                let mut accel = Vector3::new(u(30.0), u(30.0), 9.8 + u(20.0));
                if k % 11 == 0 {
                    gyro[k % 3] = 0.0;
                    accel[(k + 1) % 3] = -0.0;
                }
                ImuSample {
                    time: t,
                    dt,
                    gyro,
                    accel,
                }
            })
            .collect();
        let turned = samples
            .iter()
            .filter(|s| (s.gyro * s.dt).norm() >= SMALL_ROTATION_RAD)
            .count();
        assert!(turned > 100, "{turned} steps beyond the series");
        let correct = |k: usize, s: &mut NavState| {
            if k % 37 == 0 {
                let turn = Vector3::new(1e-3, -2e-3, 0.5e-3) * (k % 5) as f64;
                s.attitude = UnitQuaternion::from_scaled_axis(turn) * s.attitude;
                s.velocity -= Vector3::new(0.1, -0.05, 0.02);
            }
        };
        assert_eq!(
            assert_builds_agree(start, samples.into_iter(), correct),
            20_000
        );
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx_build_steps_as_the_portable_one_in_a_rotating_and_a_vibrating_well() {
        use crate::scenario::{Trajectory, TrajectoryParams, VibrationParams};
        // Build, turn and a string rotating at 60 deg/s (coning and sculling every sample).
        let rotating = Trajectory::new(TrajectoryParams {
            start_inclination_deg: 5.0,
            start_azimuth_deg: 350.0,
            build_rate_deg_per_30m: 10.0,
            turn_rate_deg_per_30m: 8.0,
            toolface_rate_deg_per_s: 60.0,
            duration_s: 300.0,
            ..Default::default()
        })
        .unwrap();
        // Lateral vibration to 20 Hz on a string rotating at 30 deg/s.
        let vibrating = Trajectory::with_vibration(
            TrajectoryParams {
                toolface_rate_deg_per_s: 30.0,
                duration_s: 300.0,
                ..Default::default()
            },
            VibrationParams {
                drilling_lateral_m_s: 0.02,
                rest_m_s: 0.005,
                band_low_hz: 2.0,
                band_high_hz: 20.0,
                seed: 3,
            },
        )
        .unwrap();
        for tr in [rotating, vibrating] {
            let start = crate::simulation::initial_state(&tr.initial());
            let n = assert_builds_agree(start, tr.epochs().map(|e| e.imu), |_, _| {});
            assert_eq!(n, 30_000);
        }
    }

    /// A tool at rest senses gravity up and Earth rate; integrating that for an hour keeps it
    /// at rest to rounding.
    #[test]
    fn stationary_tool_stays_put() {
        let position = Position::from_degrees(35.0, 116.0, -1000.0);
        let angles = SurveyAngles::from_degrees(20.0, 180.0, 0.0);
        let c_nb = angles.c_nb();
        let gyro = c_nb * earth::earth_rate_enu(position.latitude);
        let accel = c_nb * -earth::gravity_enu(position.latitude, position.height);
        let mut ins = Strapdown::new(NavState {
            time: 0.0,
            position,
            velocity: Vector3::zeros(),
            attitude: angles.q_bn(),
        });
        for k in 1..=360_000 {
            ins.step(&ImuSample {
                time: k as f64 * 0.01,
                dt: 0.01,
                gyro,
                accel,
            });
        }
        let s = ins.state();
        let offset = s.position.enu_offset_from(&position);
        assert!(offset.norm() < 1e-3, "drifted {offset}");
        assert!(s.velocity.norm() < 1e-6, "{}", s.velocity);
        let back = SurveyAngles::from_q_bn(&s.attitude, angles.azimuth);
        assert!((back.inclination - angles.inclination).abs() < 1e-10);
        assert!((back.azimuth - angles.azimuth).abs() < 1e-10);
    }
}
