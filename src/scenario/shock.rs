//! Shocks while drilling (field effect `shocks`, docs/field.md "Vibration and shocks"): short
//! translations of the tool added to the truth, so truth and sensors carry the same motion.
//!
//! Arrivals: a Poisson process at `shock_rate_per_h`, kept only while the string moves (a
//! thinned Poisson process is Poisson at the rate times the drilling indicator). Time is cut
//! into [`SLOT_S`] slots and each slot's arrivals come from its own ChaCha8 stream of the field
//! seed ([`super::field::stream::SHOCK_SLOTS`] plus the slot's index), so any instant's shocks
//! are found without a stored list and every realisation is fixed by its seed.
//!
//! Pulse: the displacement `x(t) = −P τ²/(4π²) sin⁴(π s)`, `s = (t − t₀)/τ ∈ [0, 1]`, so
//! `a(t) = P (sin⁴ − 3 sin² cos²)(π s)`: a main lobe of peak `P` a third of [`DURATION_S`] wide
//! with two flanks of −P/4 (a shock's ring-down), smooth (acceleration and jerk continuous), and
//! the tool back where it was after it: no net velocity or displacement, the displacement never
//! above `|P| τ²/(4π²)` (0.09 mm for 10 g). `P` is fixed in the hole frame of the onset (axial
//! along the hole, lateral at a uniform angle from the high side; the hole frame turns at the
//! build rate, 1e-5 rad/s, nothing over 6 ms), each part's peak `σ·N(0, 1)`.
//!
//! Sensors: the 3-point rule of the interval means would alias a 6 ms pulse, so the pulse's
//! part of the mean specific force, `C_n^b (a_p + (2ω_ie + ω_en) × v_p)`, is integrated apart,
//! over the pulse's overlap with the interval split at quarters of the pulse, by 8-point
//! Gauss–Legendre on each piece (the integrand's highest frequency is 4π/τ: a quarter pulse is
//! a phase of π, where 8 points are exact to ~1e-15). The transport rate's own change with
//! `v_p` (`v_p/R ≈ 1e-8 rad/s`) is left out.

use super::field::{stream, FieldParams};
use super::hole::StandMemo;
use super::kinematics::Kinematics;
use super::Trajectory;
use crate::nav::angles::hole_frame_enu;
use crate::nav::earth;
use crate::sensor::params::STANDARD_GRAVITY_M_S2;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::f64::consts::PI;

/// Length of one shock (s): its main lobe a third of it (2 ms, the pulse width of MWD shock
/// records).
pub const DURATION_S: f64 = 0.006;
/// Length of one arrival slot (s).
pub const SLOT_S: f64 = 1.0;

/// One shock: its onset (s) and peak acceleration (ENU, m/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shock {
    pub onset: f64,
    pub peak: Vector3<f64>,
}

impl Shock {
    /// Displacement, velocity and acceleration (ENU) at `t` (zero outside the pulse).
    pub fn at(&self, t: f64) -> [Vector3<f64>; 3] {
        let s = (t - self.onset) / DURATION_S;
        if !(0.0..=1.0).contains(&s) {
            return [Vector3::zeros(); 3];
        }
        let (sn, cs) = (PI * s).sin_cos();
        let s2 = sn * sn;
        [
            -self.peak * (DURATION_S * DURATION_S / (4.0 * PI * PI) * s2 * s2),
            -self.peak * (DURATION_S / PI * s2 * sn * cs),
            self.peak * (s2 * s2 - 3.0 * s2 * cs * cs),
        ]
    }
}

/// The pulses' part of one sample interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ShockStep {
    /// Mean specific force over the interval (body, m/s²).
    pub accel_mean: Vector3<f64>,
    /// Mean over the interval of `(a_v + a_p)² − a_v²` per body axis (`a_v` the tones').
    pub mean_square: Vector3<f64>,
    /// Displacement from the interval's start to its end, and at its end (ENU, m).
    pub displacement_step: Vector3<f64>,
    pub displacement_end: Vector3<f64>,
    pub velocity_end: Vector3<f64>,
}

const GL8_NODES: [f64; 8] = [
    -0.960_289_856_497_536_3,
    -0.796_666_477_413_626_7,
    -0.525_532_409_916_329,
    -0.183_434_642_495_649_8,
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];
const GL8_WEIGHTS: [f64; 8] = [
    0.101_228_536_290_376_26,
    0.222_381_034_453_374_47,
    0.313_706_645_877_887_3,
    0.362_683_783_378_362,
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_47,
    0.101_228_536_290_376_26,
];

/// Whether `field` has shocks at all.
pub(super) fn any(field: &FieldParams) -> bool {
    field.shock_rate_per_h > 0.0 && (field.shock_axial_g > 0.0 || field.shock_lateral_g > 0.0)
}

impl Trajectory {
    /// Calls `f` with every shock whose onset is in `[from, to)`, in time order.
    pub fn shocks_between(&self, from: f64, to: f64, mut f: impl FnMut(Shock)) {
        let p = &self.field;
        if !any(p) || to <= 0.0 {
            return;
        }
        let rate = p.shock_rate_per_h / 3600.0;
        let first = (from.max(0.0) / SLOT_S).floor() as u64;
        let last = (to / SLOT_S).floor() as u64;
        for slot in first..=last {
            let mut rng = ChaCha8Rng::seed_from_u64(self.field_seed);
            rng.set_stream(stream::SHOCK_SLOTS + slot);
            let end = (slot + 1) as f64 * SLOT_S;
            let mut t = slot as f64 * SLOT_S;
            loop {
                // Exponential gaps; 1 − U is in (0, 1].
                t -= (1.0 - rng.random::<f64>()).ln() / rate;
                if t >= end {
                    break;
                }
                // Every arrival takes its three draws, kept or not, so the stream's use is fixed.
                let axial: f64 = rng.sample(StandardNormal);
                let lateral: f64 = rng.sample(StandardNormal);
                let angle = 2.0 * PI * rng.random::<f64>();
                if t < from || t >= to || self.profile.at(t).speed <= 0.0 {
                    continue;
                }
                let k = self.kinematics(t);
                let [h, l, u] = hole_frame_enu(k.angles.inclination, k.angles.azimuth);
                let g = STANDARD_GRAVITY_M_S2;
                let (s, c) = angle.sin_cos();
                let peak = u * (p.shock_axial_g * g * axial)
                    + (h * c + l * s) * (p.shock_lateral_g * g * lateral);
                f(Shock { onset: t, peak });
            }
        }
    }

    /// The pulses' part of the interval `(t0, t1]` whose end kinematics is `end`, at the Earth
    /// quantities `loc` of its start; `None` when no pulse overlaps it.
    pub(super) fn shock_step(
        &self,
        t0: f64,
        t1: f64,
        end: &Kinematics,
        loc: &earth::Local,
    ) -> Option<ShockStep> {
        let mut out: Option<ShockStep> = None;
        let dt = t1 - t0;
        self.shocks_between(t0 - DURATION_S, t1, |shock| {
            let o = out.get_or_insert(ShockStep {
                accel_mean: Vector3::zeros(),
                mean_square: Vector3::zeros(),
                displacement_step: Vector3::zeros(),
                displacement_end: Vector3::zeros(),
                velocity_end: Vector3::zeros(),
            });
            let [x1, v1, _] = shock.at(t1);
            let [x0, _, _] = shock.at(t0);
            o.displacement_step += x1 - x0;
            o.displacement_end += x1;
            o.velocity_end += v1;
            let a = t0.max(shock.onset);
            let b = t1.min(shock.onset + DURATION_S);
            if b <= a {
                return;
            }
            let pieces = ((b - a) / (0.25 * DURATION_S)).ceil().max(1.0);
            let h = (b - a) / pieces;
            let w_ie = loc.earth_rate();
            for j in 0..pieces as usize {
                let mid = a + (j as f64 + 0.5) * h;
                for (x, w) in GL8_NODES.iter().zip(GL8_WEIGHTS) {
                    let t = mid + 0.5 * h * x;
                    let k = self.kinematics_near::<true>(t, end, &mut StandMemo::default(), None);
                    let [_, vp, ap] = shock.at(t);
                    let w_en = loc.transport_rate(&k.velocity);
                    let c_nb = k.trig.c_nb();
                    let f = c_nb * (ap + (2.0 * w_ie + w_en).cross(&vp));
                    let av = c_nb * k.vibration_accel;
                    let weight = 0.5 * h * w / dt;
                    o.accel_mean += weight * f;
                    let ap_b = c_nb * ap;
                    o.mean_square += weight * (2.0 * av + ap_b).component_mul(&ap_b);
                }
            }
        });
        out
    }
}
