//! Sines and cosines without calling `sin_cos` at every angle: from a nearby angle's by series
//! ([`sin_cos_near`], [`NearStep`]) and from a fixed grid's ([`GridSinCos`]). The trajectory and
//! the strapdown take their per-sample trigonometry here; each form is a pure function of its
//! inputs, so a restored run continues bit for bit.

/// Below this angle difference (rad) [`sin_cos_near`] uses its series: their first omitted terms
/// are `δ⁹/9!` and `δ¹⁰/10!`, below 3e-24 here.
pub const NEAR_LIMIT_RAD: f64 = 1e-2;

/// `(sin b, cos b)` at the angle `b` from `(sin a, cos a)` at a nearby angle `a` (see
/// [`AngleTrig::near`](crate::nav::angles::AngleTrig::near)); equal angles return the given values unchanged.
pub fn sin_cos_near(sin_a: f64, cos_a: f64, a: f64, b: f64) -> (f64, f64) {
    let d = b - a;
    if d == 0.0 {
        return (sin_a, cos_a);
    }
    if d.abs() >= NEAR_LIMIT_RAD {
        return b.sin_cos();
    }
    NearStep::new(d).apply(sin_a, cos_a)
}

/// Below this `d²` (`|d| < 2⁻²⁶`) [`NearStep::new`]'s factors `1 − d²/6 (…)` and `1 − d²/12 (…)`
/// round to 1 (their terms are below 2⁻⁵⁴): a latitude's step over a sample is of 1e-9 rad.
const SHORT_STEP_SQUARED: f64 = 1.0 / (1u64 << 52) as f64;

/// A turn by a small angle `d` (below [`NEAR_LIMIT_RAD`]) as [`sin_cos_near`] applies it: `sin d`
/// and `cos d − 1` by their series, taken once where many angles turn by the same `d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearStep {
    sin_d: f64,
    cos_d_minus_1: f64,
}

impl NearStep {
    pub fn new(d: f64) -> Self {
        let d2 = d * d;
        if d2 < SHORT_STEP_SQUARED {
            // The series' factors round to 1 here (`1 − d²/6` and `1 − d²/12` too: their terms
            // are below 2⁻⁵⁴, half an ulp below 1): the same two values, without them.
            return NearStep {
                sin_d: d,
                cos_d_minus_1: -0.5 * d2,
            };
        }
        NearStep {
            sin_d: d
                * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0)))),
            cos_d_minus_1: -0.5
                * d2
                * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0)))),
        }
    }

    /// `(sin(a + d), cos(a + d))` from `(sin a, cos a)`.
    #[inline]
    pub fn apply(&self, sin_a: f64, cos_a: f64) -> (f64, f64) {
        (
            sin_a + (sin_a * self.cos_d_minus_1 + cos_a * self.sin_d),
            cos_a + (cos_a * self.cos_d_minus_1 - sin_a * self.sin_d),
        )
    }
}

/// The sine and cosine of an angle from these of the nearest lower multiple of [`GRID_RAD`]
/// (toward zero) by [`sin_cos_near`]'s series: a pure function of the angle (no history, so a
/// restored iteration continues bit for bit), within an ulp or two of `sin_cos` and about a
/// fifth of its work once the grid point's own are held. The last angle asked for and the last
/// grid point are kept.
#[derive(Debug, Clone, Copy)]
pub struct GridSinCos {
    angle: f64,
    sin: f64,
    cos: f64,
    node: f64,
    node_sin: f64,
    node_cos: f64,
}

/// The grid of [`GridSinCos`] (rad): a power of two, so the grid points are exact, and below
/// [`NEAR_LIMIT_RAD`].
pub const GRID_RAD: f64 = 1.0 / 128.0;

impl Default for GridSinCos {
    fn default() -> Self {
        GridSinCos {
            angle: f64::NAN,
            sin: f64::NAN,
            cos: f64::NAN,
            node: f64::NAN,
            node_sin: f64::NAN,
            node_cos: f64::NAN,
        }
    }
}

impl PartialEq for GridSinCos {
    /// A cache: any two are equal (it takes no part in its owner's equality).
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl GridSinCos {
    /// Whether nothing was asked for yet (a restored owner's memo).
    pub fn is_empty(&self) -> bool {
        self.angle.is_nan()
    }

    pub fn sin_cos(&mut self, angle: f64) -> (f64, f64) {
        if angle.to_bits() == self.angle.to_bits() {
            return (self.sin, self.cos);
        }
        // Truncation toward zero, exact below 2⁶³ grid steps; beyond, `sin_cos_near` takes
        // the far angle in full.
        let node = ((angle * (1.0 / GRID_RAD)) as i64) as f64 * GRID_RAD;
        if node.to_bits() != self.node.to_bits() {
            (self.node_sin, self.node_cos) = node.sin_cos();
            self.node = node;
        }
        (self.sin, self.cos) = sin_cos_near(self.node_sin, self.node_cos, node, angle);
        self.angle = angle;
        (self.sin, self.cos)
    }
}

/// [`GridSinCos`] on a grid of [`FINE_GRID_RAD`], for an angle that moves little from call to
/// call (a latitude, by 1e-9 rad a sample): its difference from the grid point is short enough
/// for two terms of each series (the first omitted, `δ⁵/5!`, below 1e-32), about half the work
/// of [`GridSinCos`]'s, and a grid point's own `sin_cos` is taken once per 1e-6 rad of travel.
/// A pure function of the angle, like [`GridSinCos`] (not bit for bit the same values: its own
/// rounding, within an ulp or two of `sin_cos`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FineSinCos(GridSinCos);

/// The grid of [`FineSinCos`] (rad): a power of two, so the grid points are exact.
pub const FINE_GRID_RAD: f64 = 1.0 / (1u64 << 20) as f64;

/// `2⁶³`: the grid steps below it convert to `i64` exactly.
const TWO_POW_63: f64 = 9_223_372_036_854_775_808.0;

impl FineSinCos {
    /// Whether nothing was asked for yet (a restored owner's memo).
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    #[inline]
    pub fn sin_cos(&mut self, angle: f64) -> (f64, f64) {
        let m = &mut self.0;
        if angle.to_bits() == m.angle.to_bits() {
            return (m.sin, m.cos);
        }
        let steps = angle * (1.0 / FINE_GRID_RAD);
        let in_range = steps.abs() < TWO_POW_63;
        if !in_range {
            // Beyond 2⁶³ grid steps, or not a number: in full.
            return angle.sin_cos();
        }
        // SAFETY: `steps` is finite and within `i64`'s range (just checked), so the truncation
        // toward zero is exact and defined (without the saturating conversion's tests).
        let node = unsafe { steps.to_int_unchecked::<i64>() } as f64 * FINE_GRID_RAD;
        // Exact (the two are within a grid step, far below the angle unless it is within one
        // step of zero, where the node is zero).
        let d = angle - node;
        if node.to_bits() != m.node.to_bits() {
            (m.node_sin, m.node_cos) = node.sin_cos();
            m.node = node;
        }
        let d2 = d * d;
        let step = NearStep {
            sin_d: d * (1.0 - d2 * (1.0 / 6.0)),
            cos_d_minus_1: -0.5 * d2 * (1.0 - d2 * (1.0 / 12.0)),
        };
        (m.sin, m.cos) = step.apply(m.node_sin, m.node_cos);
        m.angle = angle;
        (m.sin, m.cos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearby_sines_and_cosines_agree_with_the_full_ones() {
        let mut worst = 0.0f64;
        for base in [0.3, 0.61, 1.2, 2.9, -2.0, 3.1] {
            let (s, c) = f64::sin_cos(base);
            for k in -40..=40 {
                let d = (k as f64 / 40.0).powi(3) * 1.2 * NEAR_LIMIT_RAD;
                let (sn, cn) = sin_cos_near(s, c, base, base + d);
                let (se, ce) = (base + d).sin_cos();
                worst = worst.max((sn - se).abs()).max((cn - ce).abs());
            }
            assert_eq!(sin_cos_near(s, c, base, base), (s, c));
        }
        assert!(worst < 4e-16, "{worst:e}");
    }

    #[test]
    fn the_short_steps_series_is_the_full_one_bit_for_bit() {
        let full = |d: f64| {
            let d2 = d * d;
            (
                d * (1.0
                    - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0)))),
                -0.5 * d2
                    * (1.0
                        - d2 * (1.0 / 12.0)
                            * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0)))),
            )
        };
        let mut shorts = 0;
        for k in 0..4000 {
            // From 1e-20 to 1e-6 rad, both signs: across the threshold 2⁻²⁶ ≈ 1.5e-8.
            let d = 10f64.powf(-20.0 + 14.0 * (k as f64) / 4000.0)
                * if k % 2 == 0 { 1.0 } else { -1.0 };
            shorts += usize::from(d * d < SHORT_STEP_SQUARED);
            let s = NearStep::new(d);
            let (sin_d, cos_d_minus_1) = full(d);
            assert_eq!(s.sin_d.to_bits(), sin_d.to_bits(), "{d:e}");
            assert_eq!(s.cos_d_minus_1.to_bits(), cos_d_minus_1.to_bits(), "{d:e}");
        }
        assert!(shorts > 1000 && shorts < 4000, "{shorts}");
    }

    #[test]
    fn fine_grid_sines_and_cosines_agree_with_the_full_ones_whatever_came_before() {
        let mut worst = 0.0f64;
        let mut memo = FineSinCos::default();
        // A latitude's walk (steps of 1e-9 rad across several grid points), wide jumps, both
        // signs, around zero and beyond the grid's range.
        let angles: Vec<f64> = (0..20_000)
            .map(|k| 0.61 + k as f64 * 1.3e-9)
            .chain((0..20_000).map(|k| -1.4 + k as f64 * 1.7e-4))
            .chain([
                0.0,
                -0.0,
                1e-300,
                FINE_GRID_RAD,
                -FINE_GRID_RAD,
                1e6 + 0.3,
                1e300,
            ])
            .collect();
        for &a in &angles {
            let (s, c) = memo.sin_cos(a);
            let (se, ce) = a.sin_cos();
            worst = worst.max((s - se).abs()).max((c - ce).abs());
            let fresh = FineSinCos::default().sin_cos(a);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (fresh.0.to_bits(), fresh.1.to_bits()),
                "{a}"
            );
        }
        assert!(worst < 4e-16, "{worst:e}");
        assert!(FineSinCos::default().sin_cos(f64::NAN).0.is_nan());
    }

    #[test]
    fn grid_sines_and_cosines_agree_with_the_full_ones_whatever_came_before() {
        let mut worst = 0.0f64;
        let mut memo = GridSinCos::default();
        let angles: Vec<f64> = (0..20_000)
            .map(|k| -7.0 + k as f64 * 7.3e-4)
            .chain([0.0, -0.0, 1e-300, GRID_RAD, -GRID_RAD, 1e6 + 0.3, 1e300])
            .collect();
        for &a in &angles {
            let (s, c) = memo.sin_cos(a);
            let (se, ce) = a.sin_cos();
            worst = worst.max((s - se).abs()).max((c - ce).abs());
            // The same angle from a fresh memo: bit for bit, so history does not matter.
            let fresh = GridSinCos::default().sin_cos(a);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (fresh.0.to_bits(), fresh.1.to_bits())
            );
        }
        assert!(worst < 4e-16, "{worst:e}");
        assert!(GridSinCos::default().sin_cos(f64::NAN).0.is_nan());
    }
}
