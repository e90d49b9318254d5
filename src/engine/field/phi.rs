//! `Φ`'s specific force under the field states and the velocity the velocity aids' attitude
//! rows take with it (docs/algorithms.md §10.4): one low-pass owns both, so the rows' velocity
//! is what `Φ`'s force integrates to.

use nalgebra::Vector3;

/// Time constant (s) of the low-pass of the along-hole kinematic acceleration that `Φ`'s
/// velocity–attitude block takes under the field states ([`phi_specific_force`]).
pub const PHI_FORCE_TIME_S: f64 = 1.0;

/// The specific force `Φ`'s velocity–attitude block `−[f^n×]` takes under the field states, for
/// an epoch of mean specific force `f_n` (ENU) and length `dt`, the tool axis `axis_n` (ENU,
/// unit) and the normal gravity `g`; `previous`: the last epoch's low-passed axial acceleration.
/// Returns `g e_U + axis_n a` and the new `a`, the kinematic acceleration along the tool axis
/// through a first-order low-pass of time constant [`PHI_FORCE_TIME_S`] (the ramps' starts and
/// stops).
///
/// Why: the vibration's share of `−[f^n×] φ` moves the velocity error by `−[Δv_vib×] φ`, a
/// difference that telescopes (micrometres per second), but the NHC's noise is the vibration's
/// own velocity, so with it in `Φ` the gain (through `P_vφ`) correlates with the noise it
/// weighs: under string rotation the updates rectify it into a heading drift, and against the
/// across-hole model's tight NHC it reads as heading information the filter does not have
/// (docs/field.md, "The vibration in `Φ`'s force across the hole"). A low-pass of the whole
/// force leaves the tones that the epoch means alias near zero frequency; across the hole the
/// tool does not accelerate but by its vibration and the path's `v²κ` (4e-6 m/s² here), so that
/// part is left out altogether. Gravity is the model's normal gravity at the INS's position.
pub fn phi_specific_force(
    f_n: &Vector3<f64>,
    dt: f64,
    axis_n: &Vector3<f64>,
    g: f64,
    previous: Option<f64>,
) -> (Vector3<f64>, f64) {
    let up = Vector3::new(0.0, 0.0, g);
    let axial = phi_low_pass(previous, axis_n.dot(&(f_n - up)), dt);
    (up + axis_n * axial, axial)
}

/// One epoch of `Φ`'s first-order low-pass ([`PHI_FORCE_TIME_S`]) from `previous` (`None`: the
/// first epoch, which passes `x` as it is) towards `x` over `dt`.
fn phi_low_pass(previous: Option<f64>, x: f64, dt: f64) -> f64 {
    match previous {
        None => x,
        Some(prev) => prev + (x - prev) * (dt / (PHI_FORCE_TIME_S + dt)),
    }
}

/// The velocity the velocity aids' attitude rows `−C_n^b [v×]` take under the field states:
/// the INS's velocity along the tool axis `axis_n` (ENU, unit) through `Φ`'s low-pass, each
/// epoch of length `dt` after [`phi_specific_force`]; `previous` the last epoch's. Returns the
/// velocity and the new low-passed axial speed.
///
/// Why: an attitude error `φ` moves the aids' residual by `[v×] φ` through the body axes and by
/// `−[v×] φ` through the velocity error the INS built integrating the kinematic acceleration by
/// its tilted axes, so that it cancels (an INS that starts from rest and integrates along its
/// own axis keeps its body velocity along it). The model's velocity error carries `−φ ×` the
/// integral of `Φ`'s force, the low-passed axial acceleration, which is the low-passed axial
/// velocity; rows on the INS's whole velocity left `φ × (v − LP v)` (43 % of the speed at the
/// end of a 2 s ramp, decaying over a second) as attitude information the data do not carry:
/// heading and tilt across the tool read from every ramp (docs/field.md, "The ramps in the
/// attitude rows").
pub fn phi_row_velocity(
    velocity_n: &Vector3<f64>,
    dt: f64,
    axis_n: &Vector3<f64>,
    previous: Option<f64>,
) -> (Vector3<f64>, f64) {
    let axial = phi_low_pass(previous, axis_n.dot(velocity_n), dt);
    (axis_n * axial, axial)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aiding::field::{FieldEstimate, MisalignedNhc};
    use crate::nav::NavState;
    use nalgebra::Matrix3;

    #[test]
    fn phis_force_is_gravity_and_the_low_passed_axial_acceleration() {
        let g = 9.79;
        let up = Vector3::new(0.0, 0.0, g);
        let axis = Vector3::new(0.3, -0.4, -0.5f64.sqrt() * 1.1).normalize();
        let across = axis.cross(&Vector3::x()).normalize();
        let dt = 0.1;
        // A still tool: gravity exactly, whatever the across-hole force does.
        let (f, a) = phi_specific_force(&up, dt, &axis, g, None);
        assert_eq!((f, a), (up, 0.0));
        let mut prev = Some(0.0);
        for k in 0..100 {
            let shake = across * (0.3 * (k as f64 * 1.7).sin());
            let (f, a) = phi_specific_force(&(up + shake), dt, &axis, g, prev);
            assert!((f - up).norm() < 1e-15, "epoch {k}: {}", f - up);
            prev = Some(a);
        }
        // A ramp along the axis passes with the low-pass's first-order lag: after τ, 1 − e⁻¹.
        let accel = 0.017;
        let mut a = 0.0;
        let steps = (PHI_FORCE_TIME_S / dt).round() as usize;
        for _ in 0..steps {
            let f_n = up + axis * accel + across * 0.2;
            let (f, next) = phi_specific_force(&f_n, dt, &axis, g, Some(a));
            a = next;
            assert!(((f - up) - axis * a).norm() < 1e-15);
        }
        let want = 1.0 - (1.0 + dt / PHI_FORCE_TIME_S).powi(-(steps as i32));
        assert!((a / accel - want).abs() < 1e-12, "{} vs {want}", a / accel);
        assert!((a / accel - (1.0 - (-1.0f64).exp())).abs() < 0.03);
    }

    /// An INS that starts from rest and drives a stand's ramps along its own (wrong) axis keeps
    /// its body velocity along that axis: an attitude error moves the NHC's residual by nothing
    /// through the kinematic acceleration. In the model that is the velocity error `Φ`'s force
    /// builds against the rows `−C_n^b [v×] φ`; they cancel with the rows on
    /// [`phi_row_velocity`], and not with the INS's whole velocity.
    #[test]
    fn an_attitude_error_moves_the_nhc_by_nothing_through_the_ramps_with_the_rows_velocity() {
        use crate::filter::model::{navigation_system, ATT, VEL};
        use crate::nav::angles::SurveyAngles;
        use crate::nav::Position;
        let attitude = SurveyAngles::from_degrees(27.0, 170.0, 40.0).q_bn();
        let axis = attitude * Vector3::y();
        let position = Position::from_degrees(35.0, 116.0, -1000.0);
        let g = crate::nav::earth::gravity(position.latitude, position.height);
        let up = Vector3::new(0.0, 0.0, g);
        let phi = Vector3::new(1e-3, -2e-3, 3e-3);
        let dt = 0.1;
        // Rest 1 s, a 2 s ramp to 2 m/min, 10 s of drilling, a 2 s ramp down, rest 3 s.
        let speed = |t: f64| {
            let v = 2.0 / 60.0;
            let ramp = |x: f64| (x / 2.0).clamp(0.0, 1.0);
            v * (ramp(t - 1.0) - ramp(t - 13.0))
        };
        let (mut accel_lp, mut speed_lp) = (None, None);
        let mut dv_kinematic = Vector3::zeros();
        let (mut worst_rows, mut worst_whole) = (0.0f64, 0.0f64);
        for k in 1..=180 {
            let t = k as f64 * dt;
            let velocity = axis * speed(t);
            let f_n = up + axis * ((speed(t) - speed(t - dt)) / dt);
            let (f_phi, a) = phi_specific_force(&f_n, dt, &axis, g, accel_lp);
            accel_lp = Some(a);
            let nav = NavState {
                time: t,
                position,
                velocity,
                attitude,
            };
            // The kinematic share of the velocity error: `Φ`'s block with its force less the
            // block with gravity alone.
            let block = |f: &Vector3<f64>| {
                navigation_system(&nav, f)
                    .0
                    .fixed_view::<3, 3>(VEL, ATT)
                    .into_owned()
            };
            dv_kinematic += (block(&f_phi) - block(&up)) * phi * dt;
            let (row_velocity, u) = phi_row_velocity(&velocity, dt, &axis, speed_lp);
            speed_lp = Some(u);
            let share = |row_velocity: Option<Vector3<f64>>| {
                let (obs, _) = MisalignedNhc {
                    sigma_m_s: 1e-3,
                    turn: Matrix3::identity(),
                    displacement_rate: Vector3::zeros(),
                    row_velocity,
                }
                .observe(&nav, &FieldEstimate::zeros());
                obs.h.fixed_columns::<3>(VEL) * dv_kinematic + obs.h.fixed_columns::<3>(ATT) * phi
            };
            worst_rows = worst_rows.max(share(Some(row_velocity)).norm());
            worst_whole = worst_whole.max(share(None).norm());
        }
        let scale = 2.0 / 60.0 * phi.norm();
        println!(
            "largest share / (v |φ|): rows {:.2e}, whole velocity {:.3}",
            worst_rows / scale,
            worst_whole / scale
        );
        assert!(
            worst_rows < 1e-9 * scale,
            "rows velocity: {}",
            worst_rows / scale
        );
        assert!(
            worst_whole > 0.2 * scale,
            "whole velocity: {}",
            worst_whole / scale
        );
    }
}
