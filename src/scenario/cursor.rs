//! The iteration over a [`Trajectory`]'s epochs: the cursor that carries latitude, longitude
//! (and a tortuous hole's height) from sample to sample, and the per-interval quadrature of the
//! sensors (the module docs of [`super`]).

use super::fast::{FastPaths, Path};
use super::kinematics::TrigMemo;
use super::{shock, Epoch, Trajectory, GAUSS_NODES, GAUSS_WEIGHTS};
use crate::nav::earth;
use crate::nav::trig::sin_cos_near;
use crate::sensor::ImuSample;
use nalgebra::Vector3;

/// `k as f64` for a sample index or a count of samples, by the signed conversion: the same value
/// for any below 2⁶³, in one instruction where the unsigned one takes six (x86-64 without
/// AVX-512), and every sample converts two or three.
#[inline(always)]
pub(super) fn index_f64(k: usize) -> f64 {
    debug_assert!(k <= i64::MAX as usize);
    k as i64 as f64
}

/// Iterator over a [`Trajectory`]'s epochs; carries latitude and longitude between samples.
pub struct Epochs<'a> {
    pub(super) trajectory: &'a Trajectory,
    pub(super) cursor: EpochCursor,
    /// The build of [`EpochCursor::next_epoch`] chosen once for the iteration.
    pub(super) step: EpochStep,
}

/// A build of the cursor's step ([`EpochCursor::next_epoch`]'s choice, taken once).
#[derive(Clone, Copy)]
pub(super) struct EpochStep(unsafe fn(&mut EpochCursor, &Trajectory) -> Option<Epoch>);

impl EpochStep {
    /// The AVX build where the CPU has it (and the portable builds were not asked for).
    pub(super) fn chosen() -> Self {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            return EpochStep(EpochCursor::next_epoch_avx);
        }
        EpochStep(EpochCursor::next_epoch_portable)
    }
}

/// Where an iteration over a trajectory's epochs stands: the next sample index and the latitude
/// and longitude integrated so far. [`EpochCursor::next_epoch`] is the iterator's step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EpochCursor {
    pub(super) k: usize,
    pub(super) latitude: f64,
    pub(super) longitude: f64,
    /// `(L̇, λ̇)` at the start of the next interval.
    pub(super) rate_at_start: (f64, f64),
    pub(super) next_stop: usize,
    /// The drilled path's vertical depth and its rate at the start of the next interval: a
    /// tortuous hole's height is integrated with latitude and longitude (the ideal one is closed
    /// form).
    pub(super) tvd: f64,
    pub(super) tvd_rate: f64,
    #[serde(skip)]
    pub(super) memo: TrigMemo,
}

impl EpochCursor {
    /// Samples produced so far.
    pub fn samples_done(&self) -> usize {
        self.k
    }

    /// The next epoch of `tr` (the trajectory this cursor was made by), or `None` at the end.
    pub fn next_epoch(&mut self, tr: &Trajectory) -> Option<Epoch> {
        #[cfg(target_arch = "x86_64")]
        if crate::cpu::avx() {
            // SAFETY: the CPU has AVX (`cpu::avx` checked it).
            return unsafe { self.next_epoch_avx(tr) };
        }
        self.next_epoch_portable(tr)
    }

    /// [`EpochCursor::next_epoch_any`] out of line, so the choice above stays short.
    #[inline(never)]
    fn next_epoch_portable(&mut self, tr: &Trajectory) -> Option<Epoch> {
        self.next_epoch_any(tr)
    }

    /// [`EpochCursor::next_epoch_any`] compiled for AVX: the same IEEE operations (no fused
    /// multiply-add), so the same epochs bit for bit.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn next_epoch_avx(&mut self, tr: &Trajectory) -> Option<Epoch> {
        self.next_epoch_any(tr)
    }

    #[inline(always)]
    fn next_epoch_any(&mut self, tr: &Trajectory) -> Option<Epoch> {
        if self.k >= tr.samples {
            return None;
        }
        // The ideal hole (and any without the field's terms) takes the path compiled without
        // them: the same numbers in the same order.
        Some(if self.memo.fast.field_free(tr) {
            self.step::<false>(tr, FastPaths::ALL)
        } else {
            self.step::<true>(tr, FastPaths::NONE)
        })
    }

    /// One epoch; `FIELD` as in [`Trajectory::kinematics_memo`]; `fast` the fast paths it may
    /// take (only without `FIELD`).
    #[inline(always)]
    pub(super) fn step<const FIELD: bool>(&mut self, tr: &Trajectory, fast: FastPaths) -> Epoch {
        let dt = tr.dt;
        let k0 = self.k;
        let t0 = index_f64(k0) * dt;
        self.k += 1;
        let t1 = index_f64(self.k) * dt;
        let path = match if FIELD {
            Path::General
        } else {
            tr.interval_path_memo(t0, t1, &mut self.memo.fast, self.k)
        } {
            Path::Rest if fast.rest => Path::Rest,
            Path::Cruise if fast.cruise => Path::Cruise,
            _ => Path::General,
        };
        if path == Path::Rest && self.memo.fast.rest_ends_at(k0) {
            // The interval at rest after one at rest: the same epoch at the new instant
            // ([`super::fast`]; latitude, longitude and the start's rate stay as they are, as
            // the general path leaves them at rest).
            let connection = self.connection::<false>(tr, t1);
            return self.memo.fast.repeat_rest(self.k, t1, connection);
        }
        if path == Path::Cruise && self.memo.fast.has_cruise_steps(tr) {
            return self.cruise_step(tr, t1);
        }

        // Latitude and longitude by the same 3-point Gauss–Legendre rule as the sensors (sixth
        // order in time); within one interval the radii's dependence on latitude is held at the
        // start value's neighbourhood (it changes the increment by ~1e-20 rad). The nodes take
        // their sines and cosines from the interval's end (the angles) and start (the latitude)
        // by short series: one set of trigonometry per sample instead of four.
        let (l0, n0) = (self.latitude, self.longitude);
        let (rate0, _) = self.rate_at_start;
        let (sin_l0, cos_l0) = self.memo.latitude.sin_cos(l0);
        // The vibration's tones by their phasors' recurrence ([`super::vibration::TonePhasors`]).
        let tones = tr
            .vibration
            .as_ref()
            .map(|v| v.interval_sums(&mut self.memo.tones, k0, dt, &GAUSS_NODES));
        let mut end = tr.kinematics_memo::<FIELD>(t1, &mut self.memo, tones.as_ref().map(|s| &s.1));
        let tortuous = FIELD && tr.tortuosity.is_some();
        let mut gyro = Vector3::zeros();
        let mut accel = Vector3::zeros();
        let mut vibration_mean_square = Vector3::zeros();
        let (mut dl, mut dn, mut dtvd) = (0.0, 0.0, 0.0);
        for (j, (x, w)) in GAUSS_NODES.iter().zip(GAUSS_WEIGHTS).enumerate() {
            let node_tones = tones.as_ref().map(|s| &s.0[j]);
            let mut k =
                tr.kinematics_near::<FIELD>(t0 + x * dt, &end, &mut self.memo.stands, node_tones);
            if tortuous {
                // The node's height only sets its gravity and radii: extrapolated like its
                // latitude; the sample's is the quadrature's.
                Trajectory::set_tvd(&mut k, self.tvd + self.tvd_rate * x * dt);
                dtvd += w * k.depth.speed * k.trig.ci;
            }
            let (sin_l, cos_l) = sin_cos_near(sin_l0, cos_l0, l0, l0 + rate0 * x * dt);
            let loc = earth::Local::with_trig(sin_l, cos_l, k.height);
            let (a, b) = Trajectory::position_rate(&k, &loc);
            dl += w * a;
            dn += w * b;
            let (g, f) = tr.sensors(&k, &loc);
            gyro += w * g;
            accel += w * f;
            if tr.vibration.is_some() {
                let a_b = k.trig.c_nb() * k.vibration_accel;
                vibration_mean_square += w * a_b.component_mul(&a_b);
            }
        }
        if let (true, Some(c_ab)) = (FIELD, &tr.misalignment) {
            // A constant turn of the body: ω_ib^b and f^b are the aligned frame's, turned.
            gyro = c_ab * gyro;
            accel = c_ab * accel;
        }
        if tortuous {
            self.tvd += dtvd * dt;
            self.tvd_rate = end.depth.speed * end.trig.ci;
            Trajectory::set_tvd(&mut end, self.tvd);
        }
        let mut l1 = l0 + dl * dt;
        let mut n1 = n0 + dn * dt;
        let (sin_l1, cos_l1) = self.memo.latitude.sin_cos(l1);
        let loc1 = earth::Local::with_trig(sin_l1, cos_l1, end.height);
        self.rate_at_start = Trajectory::position_rate(&end, &loc1);
        // Shocks (none in the ideal hole): their part of the sensors apart from the 3-point
        // rule, their motion in closed form on top of the smooth path's ([`shock`]).
        if FIELD && shock::any(&tr.field) {
            let loc0 = earth::Local::with_trig(sin_l0, cos_l0, end.height);
            if let Some(s) = tr.shock_step(t0, t1, &end, &loc0) {
                accel += s.accel_mean;
                vibration_mean_square += s.mean_square;
                let step = loc1.position_rate(&s.displacement_step);
                l1 += step.x;
                n1 += step.y;
                end.velocity += s.velocity_end;
                end.height += s.displacement_end.z;
            }
        }

        let connection = self.connection::<FIELD>(tr, t1);
        self.latitude = l1;
        self.longitude = n1;
        let epoch = Epoch {
            truth: tr.truth::<FIELD>(&end, t1, l1, n1, connection),
            imu: ImuSample {
                time: t1,
                dt,
                gyro,
                accel,
            },
            vibration_mean_square,
            truth_latitude_trig: self.memo.fine_latitude.sin_cos(l1),
        };
        if path == Path::Rest {
            self.memo.fast.set_rest(self.k, epoch);
        }
        epoch
    }

    /// Whether a pipe connection happens in the interval ending at `t1` (then the next stop is
    /// the one after).
    #[inline]
    pub(super) fn connection<const FIELD: bool>(&mut self, tr: &Trajectory, t1: f64) -> bool {
        let stop_start = if FIELD {
            tr.stop_window(self.next_stop).0
        } else {
            self.memo.fast.stop_start(&tr.profile, self.next_stop)
        };
        if stop_start <= t1 {
            self.next_stop += 1;
            return true;
        }
        false
    }
}

impl Iterator for Epochs<'_> {
    type Item = Epoch;

    fn next(&mut self) -> Option<Epoch> {
        // SAFETY: the AVX build is chosen only where the CPU has AVX ([`EpochStep::chosen`]).
        unsafe { (self.step.0)(&mut self.cursor, self.trajectory) }
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.trajectory.samples - self.cursor.k;
        (left, Some(left))
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;

    /// The AVX build against the portable one, every epoch's every bit: the fast paths' wells
    /// (cruise, rest, the general path's ramps) and a field hole (the general path with the
    /// field's terms).
    #[test]
    fn the_avx_build_gives_the_portable_ones_epochs_bit_for_bit() {
        if !std::is_x86_feature_detected!("avx") {
            return;
        }
        let mut wells = super::super::tests::fast_path_wells();
        wells.push(
            Trajectory::new(super::super::TrajectoryParams {
                duration_s: 900.0,
                ..Default::default()
            })
            .unwrap()
            .with_field(super::super::field::FieldParams::field(), 3)
            .unwrap(),
        );
        for (w, tr) in wells.iter().enumerate() {
            let (mut avx, mut portable) = (tr.cursor(), tr.cursor());
            for k in 0..=tr.len() {
                // SAFETY: the CPU has AVX (checked above).
                let a = unsafe { avx.next_epoch_avx(tr) };
                let b = portable.next_epoch_portable(tr);
                assert_eq!(format!("{a:?}"), format!("{b:?}"), "well {w}, sample {k}");
            }
            assert_eq!(avx, portable);
        }
    }
}
