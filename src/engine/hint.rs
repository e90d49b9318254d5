//! The azimuth hint of the survey angles, derived only when asked for.

use crate::nav::angles::{SurveyAngles, VERTICAL_SIN_THRESHOLD};
use nalgebra::UnitQuaternion;

/// The azimuth the survey angles fall back on at the vertical: the last step's solution's
/// ([`SurveyAngles::from_c_nb`]). [`super::Engine::advance`] leaves it as the attitude it is the
/// azimuth of when that attitude is clearly away from the vertical (the fallback is then not
/// used, so the earlier hint is not needed), and derives it only when asked for. Saved (FMU
/// state) as the number it stands for.
#[derive(Debug, Clone, Copy)]
pub(super) struct AzimuthHint {
    value: f64,
    /// The value is `from_q_bn(attitude, value).azimuth`, not yet derived.
    of_attitude: Option<UnitQuaternion<f64>>,
}

impl AzimuthHint {
    pub(super) fn value(value: f64) -> Self {
        AzimuthHint {
            value,
            of_attitude: None,
        }
    }

    /// The hint's value.
    pub(super) fn get(&self) -> f64 {
        match &self.of_attitude {
            Some(q) => SurveyAngles::from_q_bn(q, self.value).azimuth,
            None => self.value,
        }
    }

    /// The hint to extract the angles of `attitude` with: what [`AzimuthHint::get`] returns, or
    /// any number when `attitude` is the one it is pending on (clearly off the vertical, so the
    /// hint is not read).
    pub(super) fn for_attitude(&self, attitude: &UnitQuaternion<f64>) -> f64 {
        match &self.of_attitude {
            Some(q) if q == attitude => self.value,
            _ => self.get(),
        }
    }

    /// The hint after a step that ends at `attitude`: that attitude's azimuth. Inlined at every
    /// sample: off the vertical it is a comparison and the attitude kept (written in place).
    #[inline(always)]
    pub(super) fn follow(&mut self, attitude: &UnitQuaternion<f64>) {
        if clearly_off_the_vertical(attitude) {
            self.of_attitude = Some(*attitude);
        } else {
            *self = self.near_the_vertical(attitude);
        }
    }

    /// [`AzimuthHint::after`] near the vertical: the azimuth derived now.
    #[inline(never)]
    fn near_the_vertical(self, attitude: &UnitQuaternion<f64>) -> Self {
        let hint = self.for_attitude(attitude);
        AzimuthHint::value(SurveyAngles::from_q_bn(attitude, hint).azimuth)
    }
}

/// Whether the body `y` axis' horizontal part is far above [`VERTICAL_SIN_THRESHOLD`] (twice
/// it, far beyond the rounding of the quaternion's rotation matrix), where the survey angles do
/// not use the azimuth hint.
#[inline(always)]
fn clearly_off_the_vertical(q: &UnitQuaternion<f64>) -> bool {
    // `C_b^n`'s (0, 1) and (1, 1) entries: the body y axis' east and north components.
    let (w, i, j, k) = (q.w, q.i, q.j, q.k);
    let east = 2.0 * (i * j - w * k);
    let north = 1.0 - 2.0 * (i * i + k * k);
    east * east + north * north > (2.0 * VERTICAL_SIN_THRESHOLD).powi(2)
}

impl serde::Serialize for AzimuthHint {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.get().serialize(s)
    }
}

impl<'de> serde::Deserialize<'de> for AzimuthHint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        f64::deserialize(d).map(AzimuthHint::value)
    }
}
