//! The geometric field effects of the simulated hole (docs/field.md): the tool's misalignment to
//! the hole axis and the BHA's sag, the hole's tortuosity about the planned arc, and rotary
//! drilling. Each effect's values are drawn from its own random stream of the run's field seed,
//! so an effect's draws do not depend on which other effects are on.
//!
//! Frames: the *hole frame* is the planned (or wandering) hole's direction with the toolface,
//! `C_n^h = C_n^b(I_h, A_h, T)` ([`crate::nav::angles`]); the BHA's sag lowers its inclination to
//! `I_h − sag·sin I_h` (the *aligned frame* `a`); the tool's body axes are the aligned axes turned
//! by the constant rotation vector `δ = [δx, 0, δz]` in body axes:
//! `C_n^b = C_a^b C_n^a` with `C_a^b = exp(−(δ×))`. The tool axis is then
//! `y_a − δz x_a + δx z_a` to first order: `δx` tilts it toward the high side at toolface 0,
//! `δz` toward the left.

use super::field::FieldParams;
use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// The per-run constants of the field effects, as drawn (0 where an effect is off).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct FieldDraws {
    /// Tool-to-hole misalignment about the tool's body x axis (rad): positive turns the tool
    /// axis toward body z (the high side at toolface 0), lowering the inclination there.
    pub misalignment_x_rad: f64,
    /// Tool-to-hole misalignment about the tool's body z axis (rad): positive turns the tool
    /// axis toward −x (the left, looking down-hole).
    pub misalignment_z_rad: f64,
    /// BHA sag at 90° inclination (rad): the tool axis is `sag·sin I` below the hole axis in the
    /// hole's vertical plane (positive is a droop: the tool reads a lower inclination).
    pub sag_rad: f64,
}

/// Stream keys: one ChaCha8 stream per effect, `field_seed ^ key`.
const MISALIGNMENT_STREAM: u64 = 0x4d49_5341_4c49_474e;
const TORTUOSITY_STREAM: u64 = 0x544f_5254_554f_5553;
const ROTATION_STREAM: u64 = 0x524f_5441_5249_4f4e;

/// Tones per axis of the tortuosity's wander.
pub const TORTUOSITY_TONES: usize = 8;

/// The shortest wavelength of the wander a BHA can drill (m): shorter waves are not hole
/// geometry (a stabilised BHA spans several metres).
pub const TORTUOSITY_MIN_WAVELENGTH_M: f64 = 1.0;

/// Below this `sin I` of the plan the lateral wander is not turned into azimuth at full
/// weight: `A_h = A_p + ε_l / √(sin² I_p + S²)` stays finite and smooth through the vertical.
const LATERAL_SIN_FLOOR: f64 = 0.087_155_742_747_658_17; // sin 5°

/// One axis's wander in MD: `ε(s) = Σᵢ aᵢ sin(kᵢ s + φᵢ)`, `(a rad, k rad/m, φ rad)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Wander([(f64, f64, f64); TORTUOSITY_TONES]);

impl Wander {
    /// `(ε, dε/ds)` at `s`.
    fn at(&self, s: f64) -> (f64, f64) {
        let (mut x, mut dx) = (0.0, 0.0);
        for &(a, k, phi) in self.0.iter() {
            let (sn, cs) = (k * s + phi).sin_cos();
            x += a * sn;
            dx += a * k * cs;
        }
        (x, dx)
    }
}

/// The hole's wander about the planned arc (docs/field.md, "Tortuosity"): two angles in the
/// planned hole frame, `ε_h` toward the high side (added to the inclination) and `ε_l` to the
/// right (added to the azimuth as `ε_l / sin I`), each a sum of [`TORTUOSITY_TONES`] tones with
/// wavelengths uniform in `[λ/2, 3λ/2]` and random phases, amplitudes `aᵢ = κ / (kᵢ √N)` so
/// the wander's curvature `√(ε_h'² + ε_l'²)` has RMS `κ` (each of the `2N` tones contributes
/// `(aᵢkᵢ)²/2 = κ²/(2N)` to its mean square).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct Tortuosity {
    high: Wander,
    lateral: Wander,
}

/// The hole's angles off the plan at one MD and their MD-rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct WanderState {
    pub(super) inclination: f64,
    pub(super) azimuth: f64,
    pub(super) inclination_rate: f64,
    pub(super) azimuth_rate: f64,
}

impl Tortuosity {
    /// `None` without tortuosity; the wavelength is checked by [`check_tortuosity`].
    pub(super) fn draw(field: &FieldParams, seed: u64) -> Option<Self> {
        let kappa = field.tortuosity_rad_per_m;
        if kappa == 0.0 {
            return None;
        }
        let lambda = field.tortuosity_wavelength_m;
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ TORTUOSITY_STREAM);
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut wander = || {
            Wander(std::array::from_fn(|_| {
                let wavelength = lambda * (0.5 + rng.random::<f64>());
                let k = two_pi / wavelength;
                let phase = two_pi * rng.random::<f64>();
                (kappa / (k * (TORTUOSITY_TONES as f64).sqrt()), k, phase)
            }))
        };
        let high = wander();
        let lateral = wander();
        Some(Tortuosity { high, lateral })
    }

    /// The wander at `md` on a plan of inclination `planned_inclination` (rad) building at
    /// `build` (rad/m).
    pub(super) fn at(&self, md: f64, planned_inclination: f64, build: f64) -> WanderState {
        let (eh, deh) = self.high.at(md);
        let (el, del) = self.lateral.at(md);
        let (s, c) = planned_inclination.sin_cos();
        let q = s * s + LATERAL_SIN_FLOOR * LATERAL_SIN_FLOOR;
        let inv = 1.0 / q.sqrt();
        // d(1/√q)/ds = −(sin I cos I · build) / q^{3/2}.
        let dinv = -s * c * build * inv / q;
        WanderState {
            inclination: eh,
            azimuth: el * inv,
            inclination_rate: deh,
            azimuth_rate: del * inv + el * dinv,
        }
    }
}

/// The tortuosity's wavelength is a hole's (at least [`TORTUOSITY_MIN_WAVELENGTH_M`]) when the
/// hole wanders.
pub(crate) fn check_tortuosity(field: &FieldParams) -> Result<(), crate::error::ParamError> {
    if field.tortuosity_rad_per_m != 0.0
        && field.tortuosity_wavelength_m < TORTUOSITY_MIN_WAVELENGTH_M
    {
        return Err(crate::error::ParamError::new(
            "tortuosity_wavelength_m",
            field.tortuosity_wavelength_m,
            format!(
                "at least {TORTUOSITY_MIN_WAVELENGTH_M} m when tortuosity_rad_per_m is not 0 (a \
                 BHA does not drill shorter waves)"
            ),
        ));
    }
    Ok(())
}

/// Rotary drilling (docs/field.md, "Rotary drilling"): each stand is rotated with probability
/// `1 − sliding_fraction` (its own draw on the rotation's stream), the string then turning at
/// `rotary_rpm` scaled by `speed / cruise speed` so it starts and stops with the speed profile's
/// smooth ramps; the toolface turned so far is `ω/v` times the MD drilled in rotated stands.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub(super) struct Rotation {
    /// Toolface turned per metre drilled in a rotated stand (rad/m): `ω / v`.
    pub(super) rad_per_m: f64,
    sliding_fraction: f64,
    seed: u64,
}

impl Rotation {
    /// `None` without rotation (no rpm, or every stand slid).
    pub(super) fn draw(field: &FieldParams, seed: u64, cruise_speed: f64) -> Option<Self> {
        if field.rotary_rpm == 0.0 || field.sliding_fraction >= 1.0 {
            return None;
        }
        let omega = field.rotary_rpm * 2.0 * std::f64::consts::PI / 60.0;
        Some(Rotation {
            rad_per_m: omega / cruise_speed,
            sliding_fraction: field.sliding_fraction,
            seed,
        })
    }

    /// Whether stand `k` (0-based: MD from `k·L` to `(k+1)·L`) is rotated.
    pub(super) fn rotated(&self, stand: u64) -> bool {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed ^ ROTATION_STREAM);
        rng.set_stream(stand);
        rng.random::<f64>() >= self.sliding_fraction
    }
}

/// The count of rotated stands before the last stand asked for, so a run asks the stream once
/// per stand (not saved with a cursor: it refills itself, and takes no part in equality).
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct StandMemo {
    /// `Some((stand, rotated stands before it, it rotated))`.
    last: Option<(u64, u64, bool)>,
}

impl PartialEq for StandMemo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl StandMemo {
    /// `(rotated stands before `stand`, `stand` rotated)`.
    pub(super) fn lookup(&mut self, rotation: &Rotation, stand: u64) -> (u64, bool) {
        let (before, rotated) = match self.last {
            Some((k, before, rotated)) if k == stand => (before, rotated),
            Some((k, before, rotated)) if k + 1 == stand => {
                (before + u64::from(rotated), rotation.rotated(stand))
            }
            _ => (
                (0..stand).filter(|&j| rotation.rotated(j)).count() as u64,
                rotation.rotated(stand),
            ),
        };
        self.last = Some((stand, before, rotated));
        (before, rotated)
    }
}

impl FieldDraws {
    /// The draws of `field`'s magnitudes for `seed`. Each effect draws its unit normals whether
    /// or not its magnitudes are 0, so its values do not depend on the other effects.
    pub fn draw(field: &FieldParams, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ MISALIGNMENT_STREAM);
        let mut normal = || -> f64 { rng.sample(StandardNormal) };
        let (nx, nz, ns) = (normal(), normal(), normal());
        let mis = field.misalignment_sigma_deg.to_radians();
        let sag = field.sag_sigma_deg.to_radians();
        FieldDraws {
            misalignment_x_rad: mis * nx,
            misalignment_z_rad: mis * nz,
            sag_rad: sag * ns,
        }
    }

    /// `C_a^b = exp(−(δ×))`: aligned-frame vectors into the tool's body axes; `None` without
    /// misalignment (the identity, skipped).
    pub fn misalignment_matrix(&self) -> Option<Matrix3<f64>> {
        let delta = Vector3::new(self.misalignment_x_rad, 0.0, self.misalignment_z_rad);
        if delta == Vector3::zeros() {
            return None;
        }
        Some(*Rotation3::from_scaled_axis(-delta).matrix())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::field::FieldEffect;

    #[test]
    fn draws_have_their_sigma_and_do_not_depend_on_other_effects() {
        let field = FieldParams::field();
        let n = 4000;
        let (mut sx, mut sz, mut ss, mut cross) = (0.0, 0.0, 0.0, 0.0);
        for seed in 0..n {
            let d = FieldDraws::draw(&field, seed);
            sx += d.misalignment_x_rad.powi(2);
            sz += d.misalignment_z_rad.powi(2);
            ss += d.sag_rad.powi(2);
            cross += d.misalignment_x_rad * d.misalignment_z_rad;
            let alone = FieldDraws::draw(&field.only(&[FieldEffect::Misalignment]), seed);
            assert_eq!(alone, d, "seed {seed}");
        }
        let rms = |s: f64| (s / n as f64).sqrt().to_degrees();
        // 4000 draws: the sample σ is within 3.5 % (3σ of its own 1/√(2n) spread) of the true one.
        assert!((rms(sx) / 0.1 - 1.0).abs() < 0.035, "{}", rms(sx));
        assert!((rms(sz) / 0.1 - 1.0).abs() < 0.035, "{}", rms(sz));
        assert!((rms(ss) / 0.2 - 1.0).abs() < 0.035, "{}", rms(ss));
        // Independent angles: correlation within 3/√n.
        let rho = cross / (sx * sz).sqrt();
        assert!(rho.abs() < 3.0 / (n as f64).sqrt(), "{rho}");
        assert!(FieldDraws::draw(&FieldParams::ideal(), 3)
            .misalignment_matrix()
            .is_none());
    }

    #[test]
    fn misalignment_turns_the_tool_axis_as_documented() {
        let d = FieldDraws {
            misalignment_x_rad: 1e-3,
            misalignment_z_rad: -2e-3,
            sag_rad: 0.0,
        };
        let c_ab = d.misalignment_matrix().unwrap();
        // Row 1 is the tool axis in aligned axes: [−δz, 1, δx] to first order.
        let axis = c_ab.row(1).transpose();
        assert!(
            (axis - Vector3::new(2e-3, 1.0, 1e-3)).norm() < 3e-6,
            "{axis}"
        );
        assert!((c_ab * c_ab.transpose() - Matrix3::identity()).norm() < 1e-15);
    }

    #[test]
    fn the_wander_has_its_rms_curvature_band_and_rates() {
        let field = FieldParams::field();
        let (kappa, lambda) = (field.tortuosity_rad_per_m, field.tortuosity_wavelength_m);
        let mut sq = 0.0;
        let mut n = 0usize;
        for seed in 0..40 {
            let t = Tortuosity::draw(&field, seed).unwrap();
            for &(a, k, phi) in t.high.0.iter().chain(t.lateral.0.iter()) {
                let wavelength = 2.0 * std::f64::consts::PI / k;
                assert!(
                    (0.5 * lambda..=1.5 * lambda).contains(&wavelength),
                    "{wavelength}"
                );
                assert!(a > 0.0 && (0.0..2.0 * std::f64::consts::PI).contains(&phi));
            }
            // The curvature along 2 km of hole (hundreds of wavelengths), off the vertical
            // where the lateral wander is azimuth / sin I exactly.
            let inc = 1.2;
            for j in 0..20_000 {
                let w = t.at(j as f64 * 0.1, inc, 0.0);
                let q = (inc.sin().powi(2) + LATERAL_SIN_FLOOR.powi(2)).sqrt();
                sq += w.inclination_rate.powi(2) + (w.azimuth_rate * q).powi(2);
                n += 1;
            }
        }
        let rms = (sq / n as f64).sqrt();
        // 40 seeds of 16 tones: the spread of the realisations' mean square is ~4 %.
        assert!(
            (rms / kappa - 1.0).abs() < 0.08,
            "RMS curvature {rms} vs {kappa}"
        );
        // The rates are the MD-derivatives of the angles (a building plan: the 1/sin I term).
        let t = Tortuosity::draw(&field, 3).unwrap();
        let (h, build) = (1e-4, 0.004);
        for md in [0.3, 17.0, 95.5] {
            let at = |s: f64| t.at(s, 0.4 + build * s, build);
            let (a, b, c) = (at(md - h), at(md), at(md + h));
            let di = (c.inclination - a.inclination) / (2.0 * h);
            let da = (c.azimuth - a.azimuth) / (2.0 * h);
            assert!(
                (di - b.inclination_rate).abs() < 1e-10,
                "{di} {}",
                b.inclination_rate
            );
            assert!(
                (da - b.azimuth_rate).abs() < 1e-10,
                "{da} {}",
                b.azimuth_rate
            );
        }
        assert!(Tortuosity::draw(&FieldParams::ideal(), 1).is_none());
        let mut short = field;
        short.tortuosity_wavelength_m = 0.5;
        let e = check_tortuosity(&short).unwrap_err();
        assert_eq!(e.name, "tortuosity_wavelength_m", "{e}");
    }

    #[test]
    fn stands_are_rotated_at_one_minus_the_sliding_fraction() {
        let mut field = FieldParams::field();
        field.sliding_fraction = 0.3;
        let mut rotated = 0usize;
        let n = 200 * 50;
        for seed in 0..200 {
            let r = Rotation::draw(&field, seed, 1.0).unwrap();
            let alone = Rotation::draw(&field.only(&[FieldEffect::Rotation]), seed, 1.0).unwrap();
            for stand in 0..50 {
                rotated += usize::from(r.rotated(stand));
                assert_eq!(r.rotated(stand), alone.rotated(stand));
            }
        }
        let p = rotated as f64 / n as f64;
        // Binomial: σ = √(0.21/10000) = 0.0046.
        assert!((p - 0.7).abs() < 0.015, "{p}");
        // The memo counts as a fresh count does, in order and out of order.
        let r = Rotation::draw(&field, 9, 1.0).unwrap();
        let mut memo = StandMemo::default();
        for stand in [0, 1, 2, 3, 3, 7, 8, 2, 40] {
            let fresh = (0..stand).filter(|&j| r.rotated(j)).count() as u64;
            assert_eq!(memo.lookup(&r, stand), (fresh, r.rotated(stand)), "{stand}");
        }
        field.sliding_fraction = 1.0;
        assert!(Rotation::draw(&field, 1, 1.0).is_none());
    }
}
