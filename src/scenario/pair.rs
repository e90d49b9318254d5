//! The cruise's middle and end side by side: two lanes of `f64`, lane 0 the interval's middle,
//! lane 1 its end ([`super::cruise`]). The two points take the same formulas (the hole's motion,
//! the sensors, the position rates) on different inputs; in lanes each operation is one
//! instruction for both (SSE2, part of every x86-64), with the scalar functions' IEEE
//! operations in the same order (no fused multiply-add), so each lane is bit for bit what
//! [`steady_hole_motion`](super::kinematics::steady_hole_motion) and
//! [`sensors_at`](super::kinematics::sensors_at) give (tested). Elsewhere a lane pair is an
//! array of two, the same operations one lane at a time.

use crate::nav::angles::AngleTrig;
use crate::nav::earth::{Local, OMEGA};
use std::ops::{Add, Div, Mul, Neg, Sub};

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// Two `f64` lanes: the interval's middle (lane 0) and end (lane 1).
#[derive(Debug, Clone, Copy)]
pub(super) struct Pair(
    #[cfg(target_arch = "x86_64")] __m128d,
    #[cfg(not(target_arch = "x86_64"))] [f64; 2],
);

// SSE2 is part of the x86-64 baseline: its intrinsics are sound on every x86-64 CPU (the
// `unsafe` blocks are needed by the compilers before the intrinsics were made safe).
#[cfg(target_arch = "x86_64")]
#[allow(unused_unsafe)]
impl Pair {
    #[inline(always)]
    pub(super) fn new(middle: f64, end: f64) -> Self {
        Pair(unsafe { _mm_set_pd(end, middle) })
    }

    #[inline(always)]
    pub(super) fn splat(x: f64) -> Self {
        Pair(unsafe { _mm_set1_pd(x) })
    }

    #[inline(always)]
    pub(super) fn middle(self) -> f64 {
        unsafe { _mm_cvtsd_f64(self.0) }
    }

    #[inline(always)]
    pub(super) fn end(self) -> f64 {
        unsafe { _mm_cvtsd_f64(_mm_unpackhi_pd(self.0, self.0)) }
    }

    /// `[a.middle, b.middle]`.
    #[inline(always)]
    pub(super) fn middles(a: Self, b: Self) -> Self {
        Pair(unsafe { _mm_unpacklo_pd(a.0, b.0) })
    }

    /// `[a.end, b.end]`.
    #[inline(always)]
    pub(super) fn ends(a: Self, b: Self) -> Self {
        Pair(unsafe { _mm_unpackhi_pd(a.0, b.0) })
    }

    /// This pair's middle with `end` as its end.
    #[inline(always)]
    pub(super) fn with_end(self, end: f64) -> Self {
        Pair(unsafe { _mm_unpacklo_pd(self.0, _mm_set_sd(end)) })
    }
}

#[cfg(not(target_arch = "x86_64"))]
impl Pair {
    #[inline(always)]
    pub(super) fn new(middle: f64, end: f64) -> Self {
        Pair([middle, end])
    }

    #[inline(always)]
    pub(super) fn splat(x: f64) -> Self {
        Pair([x, x])
    }

    #[inline(always)]
    pub(super) fn middle(self) -> f64 {
        self.0[0]
    }

    #[inline(always)]
    pub(super) fn end(self) -> f64 {
        self.0[1]
    }

    #[inline(always)]
    pub(super) fn middles(a: Self, b: Self) -> Self {
        Pair([a.0[0], b.0[0]])
    }

    #[inline(always)]
    pub(super) fn ends(a: Self, b: Self) -> Self {
        Pair([a.0[1], b.0[1]])
    }

    #[inline(always)]
    pub(super) fn with_end(self, end: f64) -> Self {
        Pair([self.0[0], end])
    }
}

macro_rules! pair_op {
    ($trait:ident, $method:ident, $intrinsic:ident, $op:tt) => {
        impl $trait for Pair {
            type Output = Pair;

            #[inline(always)]
            #[allow(unused_unsafe)]
            fn $method(self, rhs: Pair) -> Pair {
                #[cfg(target_arch = "x86_64")]
                {
                    Pair(unsafe { $intrinsic(self.0, rhs.0) })
                }
                #[cfg(not(target_arch = "x86_64"))]
                {
                    Pair([self.0[0] $op rhs.0[0], self.0[1] $op rhs.0[1]])
                }
            }
        }
    };
}

pair_op!(Add, add, _mm_add_pd, +);
pair_op!(Sub, sub, _mm_sub_pd, -);
pair_op!(Mul, mul, _mm_mul_pd, *);
pair_op!(Div, div, _mm_div_pd, /);

impl Neg for Pair {
    type Output = Pair;

    /// The sign bit flipped, as the scalar negation.
    #[inline(always)]
    #[allow(unused_unsafe)]
    fn neg(self) -> Pair {
        #[cfg(target_arch = "x86_64")]
        {
            Pair(unsafe { _mm_xor_pd(self.0, _mm_set1_pd(-0.0)) })
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Pair([-self.0[0], -self.0[1]])
        }
    }
}

/// A 3-vector at the two points, by component.
pub(super) type Pair3 = [Pair; 3];

/// [`AngleTrig`] at the two points.
#[derive(Debug, Clone, Copy)]
pub(super) struct TrigPair {
    pub(super) si: Pair,
    pub(super) ci: Pair,
    pub(super) sa: Pair,
    pub(super) ca: Pair,
    pub(super) st: Pair,
    pub(super) ct: Pair,
}

impl TrigPair {
    #[inline(always)]
    pub(super) fn new(m: &AngleTrig, e: &AngleTrig) -> Self {
        TrigPair {
            si: Pair::new(m.si, e.si),
            ci: Pair::new(m.ci, e.ci),
            sa: Pair::new(m.sa, e.sa),
            ca: Pair::new(m.ca, e.ca),
            st: Pair::new(m.st, e.st),
            ct: Pair::new(m.ct, e.ct),
        }
    }

    /// [`steady_hole_motion`](super::kinematics::steady_hole_motion) at both points: the
    /// velocity and acceleration of a point moving at `speed` along the hole turning at the
    /// MD-rates `build` and `turn`.
    #[inline(always)]
    pub(super) fn steady_hole_motion(&self, build: f64, turn: f64, speed: f64) -> (Pair3, Pair3) {
        let TrigPair { si, ci, sa, ca, .. } = *self;
        let (b, t, s) = (Pair::splat(build), Pair::splat(turn), Pair::splat(speed));
        let u = [si * sa, si * ca, -ci];
        let v2 = Pair::splat(speed * speed);
        let du_dmd = [
            b * (ci * sa) + t * (si * ca),
            b * (ci * ca) + t * -(si * sa),
            b * si,
        ];
        (
            [s * u[0], s * u[1], s * u[2]],
            [v2 * du_dmd[0], v2 * du_dmd[1], v2 * du_dmd[2]],
        )
    }

    /// [`sensors_at`](super::kinematics::sensors_at) at both points: `ω_ib^b` and `f^b` of the
    /// tool at these attitudes turning at the angle `rates`, moving at `v` with the
    /// acceleration `a`, with the Earth quantities `loc` there. The same operations in the same
    /// order as the scalar function (its docs).
    #[inline(always)]
    pub(super) fn sensors(
        &self,
        v: &Pair3,
        a: &Pair3,
        [inclination_rate, azimuth_rate, toolface_rate]: [f64; 3],
        loc: &LocalPair,
    ) -> (Pair3, Pair3) {
        let TrigPair {
            si,
            ci,
            sa,
            ca,
            st,
            ct,
        } = *self;
        let omega = Pair::splat(OMEGA);
        let two = Pair::splat(2.0);
        let w_ie = [omega * loc.cos_lat, omega * loc.sin_lat];
        let w_en = [
            -v[1] / loc.rmh,
            v[0] / loc.rnh,
            v[0] * loc.sin_lat / (loc.cos_lat * loc.rnh),
        ];
        let w_in = [w_en[0], w_ie[0] + w_en[1], w_ie[1] + w_en[2]];
        let c = [w_en[0], two * w_ie[0] + w_en[1], two * w_ie[1] + w_en[2]];
        let f_n = [
            a[0] + (c[1] * v[2] - c[2] * v[1]),
            a[1] + (c[2] * v[0] - c[0] * v[2]),
            a[2] + (c[0] * v[1] - c[1] * v[0]) + loc.g,
        ];
        let m = [
            [ct * ca - st * sa * ci, -ct * sa - st * ca * ci, -st * si],
            [sa * si, ca * si, -ci],
            [st * ca + ct * sa * ci, -st * sa + ct * ca * ci, ct * si],
        ];
        let (ir, ar, tr) = (
            Pair::splat(inclination_rate),
            Pair::splat(azimuth_rate),
            Pair::splat(toolface_rate),
        );
        let w_nb = [ct * ir + st * si * ar, ci * ar + tr, st * ir - ct * si * ar];
        let row = |r: &[Pair; 3], x: &[Pair; 3]| r[0] * x[0] + r[1] * x[1] + r[2] * x[2];
        (
            [
                row(&m[0], &w_in) + w_nb[0],
                row(&m[1], &w_in) + w_nb[1],
                row(&m[2], &w_in) + w_nb[2],
            ],
            [row(&m[0], &f_n), row(&m[1], &f_n), row(&m[2], &f_n)],
        )
    }
}

/// [`Local`] at the two points.
#[derive(Debug, Clone, Copy)]
pub(super) struct LocalPair {
    pub(super) sin_lat: Pair,
    pub(super) cos_lat: Pair,
    pub(super) rmh: Pair,
    pub(super) rnh: Pair,
    pub(super) g: Pair,
}

impl LocalPair {
    #[inline(always)]
    pub(super) fn new(m: &Local, e: &Local) -> Self {
        LocalPair {
            sin_lat: Pair::new(m.sin_lat, e.sin_lat),
            cos_lat: Pair::new(m.cos_lat, e.cos_lat),
            rmh: Pair::new(m.rmh, e.rmh),
            rnh: Pair::new(m.rnh, e.rnh),
            g: Pair::new(m.g, e.g),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::kinematics::{sensors_at, steady_hole_motion};
    use nalgebra::Vector3;
    use rand::{RngExt, SeedableRng};

    fn bits(v: &Vector3<f64>) -> [u64; 3] {
        [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
    }

    fn lane(p: &Pair3, end: bool) -> Vector3<f64> {
        let pick = |x: Pair| if end { x.end() } else { x.middle() };
        Vector3::new(pick(p[0]), pick(p[1]), pick(p[2]))
    }

    /// Each lane of the pairs' motion and sensors against the scalar functions, bit for bit:
    /// random attitudes (some angles exactly 0 or ±π/2, whose sines and cosines hold zeros of
    /// either sign), velocities and accelerations (some components zero), latitudes, heights
    /// and angle rates (some zero).
    #[test]
    fn the_pairs_motion_and_sensors_are_the_scalar_ones_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(29);
        let mut u = move |a: f64| a * (2.0 * rng.random::<f64>() - 1.0);
        let mut checked = 0;
        for k in 0..20_000usize {
            let mut angle = |j: usize| match (k + j) % 13 {
                0 => 0.0,
                1 => -std::f64::consts::FRAC_PI_2,
                _ => u(4.0),
            };
            let trig = |a: [f64; 3]| {
                AngleTrig::from_sin_cos(a[0].sin_cos(), a[1].sin_cos(), a[2].sin_cos())
            };
            let t_m = trig([angle(0), angle(1), angle(2)]);
            let t_e = trig([angle(3), angle(4), angle(5)]);
            let (build, turn) = (u(0.01), if k % 5 == 0 { 0.0 } else { u(0.01) });
            let speed = u(0.2);
            let pair = TrigPair::new(&t_m, &t_e);
            let (v, a) = pair.steady_hole_motion(build, turn, speed);
            let motion_m = steady_hole_motion(&t_m, build, turn, speed);
            let motion_e = steady_hole_motion(&t_e, build, turn, speed);
            for (end, (vs, as_)) in [(false, motion_m), (true, motion_e)] {
                assert_eq!(bits(&lane(&v, end)), bits(&vs), "velocity, sample {k}");
                assert_eq!(bits(&lane(&a, end)), bits(&as_), "acceleration, sample {k}");
            }
            // The sensors on their own inputs (not only the motion's).
            let mut vector = |scale: f64| {
                let mut x = Vector3::new(u(scale), u(scale), u(scale));
                if k % 7 == 0 {
                    x[k % 3] = if k % 2 == 0 { 0.0 } else { -0.0 };
                }
                x
            };
            let (v_m, v_e, a_m, a_e) = (vector(0.5), vector(0.5), vector(3.0), vector(3.0));
            let v_p = [0, 1, 2].map(|i| Pair::new(v_m[i], v_e[i]));
            let a_p = [0, 1, 2].map(|i| Pair::new(a_m[i], a_e[i]));
            let loc_m = Local::at(u(1.5), u(3000.0));
            let loc_e = Local::at(u(1.5), u(3000.0));
            let rates = [u(1e-3), if k % 3 == 0 { 0.0 } else { u(1e-3) }, u(3.0)];
            let (g, f) = pair.sensors(&v_p, &a_p, rates, &LocalPair::new(&loc_m, &loc_e));
            let (g_m, f_m) = sensors_at(&t_m, &v_m, &a_m, rates, &loc_m);
            let (g_e, f_e) = sensors_at(&t_e, &v_e, &a_e, rates, &loc_e);
            assert_eq!(
                bits(&lane(&g, false)),
                bits(&g_m),
                "middle's gyro, sample {k}"
            );
            assert_eq!(
                bits(&lane(&f, false)),
                bits(&f_m),
                "middle's accel, sample {k}"
            );
            assert_eq!(bits(&lane(&g, true)), bits(&g_e), "end's gyro, sample {k}");
            assert_eq!(bits(&lane(&f, true)), bits(&f_e), "end's accel, sample {k}");
            checked += 1;
        }
        assert_eq!(checked, 20_000);
    }

    #[test]
    fn a_pair_keeps_its_lanes() {
        let p = Pair::new(1.5, -2.25);
        assert_eq!((p.middle(), p.end()), (1.5, -2.25));
        assert_eq!(p.with_end(7.0).end(), 7.0);
        assert_eq!(p.with_end(7.0).middle(), 1.5);
        let q = Pair::new(3.0, 4.0);
        assert_eq!(
            (Pair::middles(p, q).middle(), Pair::middles(p, q).end()),
            (1.5, 3.0)
        );
        assert_eq!(
            (Pair::ends(p, q).middle(), Pair::ends(p, q).end()),
            (-2.25, 4.0)
        );
        assert_eq!((-p).middle().to_bits(), (-1.5f64).to_bits());
        assert_eq!((-Pair::splat(0.0)).end().to_bits(), (-0.0f64).to_bits());
    }
}
