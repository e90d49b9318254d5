//! The strapdown step's AVX build in explicit four-lane operations ([`super::lanes`]): each
//! component takes the IEEE operations of the portable step (`Strapdown::step_any`, whose
//! expressions are repeated here line for line) in the same order, without fused
//! multiply-add, so the state is the same bit for bit (tested). A 3-vector is one register:
//! a sum, product or quotient one instruction, a cross product two multiplies, a subtraction
//! and three permutations. The Earth quantities (radii, gravity, the latitude's sine and
//! cosine) stay scalar, by the same functions.

use super::earth::{self, Local, Position};
use super::lanes::*;
use super::strapdown::{NavState, PreviousIncrements, SMALL_ROTATION_RAD};
use super::trig::sin_cos_near;
use crate::sensor::ImuSample;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use std::arch::x86_64::__m128d;

/// Advances `s` by `sample` and keeps the sample's increments in `previous`, given `C_b^n` of
/// `s.attitude` and the sine and cosine of `s.position.latitude`.
///
/// # Safety
/// The CPU must have AVX.
#[inline]
#[target_feature(enable = "avx")]
pub(super) unsafe fn integrate(
    s: &mut NavState,
    previous: &mut Option<PreviousIncrements>,
    c_bn: &Matrix3<f64>,
    (sin_lat, cos_lat): (f64, f64),
    sample: &ImuSample,
) {
    let dt = sample.dt;
    let vdt = splat(dt);
    let d_theta = mul(load3(&sample.gyro), vdt);
    let d_vel = mul(load3(&sample.accel), vdt);
    let (prev_theta, prev_vel, prev_dv_enu) = match previous {
        Some(p) => (
            load3(&p.delta_angle),
            load3(&p.delta_velocity),
            load3(&p.delta_velocity_enu),
        ),
        None => (zero(), zero(), zero()),
    };

    let v0 = load3(&s.velocity);
    let p0 = s.position;
    let vel_mid = add(v0, mul(prev_dv_enu, splat(0.5)));
    let [vm_x, vm_y, vm_z, _] = lanes(vel_mid);
    let start = Local::with_trig(sin_lat, cos_lat, p0.height);
    // `start.position_rate(&vel_mid) * (0.5 * dt)`, its north and up components.
    let half_dt = 0.5 * dt;
    let (sin_mid, cos_mid) = sin_cos_near(
        start.sin_lat,
        start.cos_lat,
        p0.latitude,
        p0.latitude + vm_y / start.rmh * half_dt,
    );
    let mid = Local::with_trig(sin_mid, cos_mid, p0.height + vm_z * half_dt);
    // `mid.earth_rate()` and `mid.transport_rate(&vel_mid)`.
    let w_ie = v3(0.0, earth::OMEGA * cos_mid, earth::OMEGA * sin_mid);
    let w_en = v3(
        -vm_y / mid.rmh,
        vm_x / mid.rnh,
        vm_x * sin_mid / (cos_mid * mid.rnh),
    );
    let zeta = mul(add(w_ie, w_en), vdt);

    // The attitude first: its registers are free for the velocity's.
    let phi = add(d_theta, div(cross(prev_theta, d_theta), splat(12.0)));
    let (q_body, q_nav) = small_rotations(phi, neg(zeta));
    let attitude = normalized(quaternion_product(
        quaternion_product(q_nav, load4(&s.attitude)),
        q_body,
    ));
    store4(attitude, &mut s.attitude);

    let t_v = cross(d_theta, d_vel);
    let t_t_v = cross(d_theta, t_v);
    let rot_comp = add(
        add(mul(t_v, splat(0.5)), div(t_t_v, splat(6.0))),
        div(cross(d_theta, t_t_v), splat(24.0)),
    );
    let sculling = div(
        add(cross(prev_theta, d_vel), cross(prev_vel, d_theta)),
        splat(12.0),
    );
    let dv_body = add(add(d_vel, rot_comp), sculling);
    let c_dv = mat_vec(&columns(c_bn), dv_body);
    let z_c_dv = cross(zeta, c_dv);
    let dv_sf = add(
        sub(c_dv, mul(z_c_dv, splat(0.5))),
        div(cross(zeta, z_c_dv), splat(12.0)),
    );
    let gravity = v3(0.0, 0.0, -mid.g);
    let coriolis = cross(add(mul(w_ie, splat(2.0)), w_en), vel_mid);
    let velocity = add(add(v0, dv_sf), mul(sub(gravity, coriolis), vdt));

    let vel_mean = mul(add(v0, velocity), splat(0.5));
    let [mx, my, mz, _] = lanes(vel_mean);
    // `mid.position_rate(&vel_mean)` times `dt`.
    let position = Position {
        latitude: p0.latitude + my / mid.rmh * dt,
        longitude: p0.longitude + mx / (mid.rnh * mid.cos_lat) * dt,
        height: p0.height + mz * dt,
    };

    let p = previous.get_or_insert(PreviousIncrements {
        delta_angle: Vector3::zeros(),
        delta_velocity: Vector3::zeros(),
        delta_velocity_enu: Vector3::zeros(),
    });
    store3(d_theta, &mut p.delta_angle);
    store3(d_vel, &mut p.delta_velocity);
    store3(sub(velocity, v0), &mut p.delta_velocity_enu);
    s.time = sample.time;
    s.position = position;
    store3(velocity, &mut s.velocity);
}

/// [`super::strapdown::small_rotation`] of two 3-vectors in lanes (the body's and the
/// navigation frame's rotation): both series in one register.
#[inline]
#[target_feature(enable = "avx")]
unsafe fn small_rotations(a: V, b: V) -> (V, V) {
    let t2 = norms_squared(a, b);
    let series = half_angle_series(t2);
    let limit = SMALL_ROTATION_RAD * SMALL_ROTATION_RAD;
    let [t2_a, t2_b] = std::mem::transmute::<__m128d, [f64; 2]>(t2);
    let exact = |v: V| load4(&UnitQuaternion::from_scaled_axis(vector3(v)));
    (
        if t2_a >= limit {
            exact(a)
        } else {
            rotation_from_series::<0x00>(a, series)
        },
        if t2_b >= limit {
            exact(b)
        } else {
            rotation_from_series::<0x11>(b, series)
        },
    )
}
