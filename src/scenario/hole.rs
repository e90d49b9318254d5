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
}
