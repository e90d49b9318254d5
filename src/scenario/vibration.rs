//! Vibration of the tool in the hole: a translation perpendicular to (while drilling) and along
//! (at rest) the hole axis, added to the drilled path's kinematics so the truth and the sensors
//! both carry it.
//!
//! Why: the filter's non-holonomic and zero-velocity updates assume the tool's lateral velocity
//! (drilling) and its whole velocity (at rest) are zero *plus white noise* (docs/algorithms.md §5,
//! "vibration"). A simulated tool that never vibrates makes those updates exact, so the filter's
//! σ is larger than the Monte Carlo spread by construction. With vibration of the assumed RMS the
//! truth has the physics the filter models and its consistency can be checked.
//!
//! Model: each of the three hole-frame axes (high side, lateral, along hole) carries
//! `ξ(t) = Σᵢ aᵢ sin(ωᵢ t + φᵢ)`, [`TONES`] tones with frequencies uniform in the band and random
//! phases, amplitudes `aᵢ = √(2/N)/ωᵢ` so the velocity `ξ̇` has unit RMS. The displacement stays
//! bounded (≈ σ/ω, a fraction of a millimetre) as a tool's in a borehole does, while the velocity
//! sampled at the filter's 10 Hz is close to white (a 2–20 Hz band's autocorrelation at 0.1 s lag
//! is −0.08). The envelope follows the drilling: lateral RMS from `rest` to `drilling_lateral`
//! and axial RMS from `rest` to 0 as the speed goes from 0 to the cruise speed, through the
//! speed profile's smooth ramps (so the acceleration stays finite). Rotation of the hole frame
//! with the build and turn enters the velocity and acceleration exactly; the vibration is a pure
//! translation (no angular vibration).

use crate::error::{check_range, ParamError};
use crate::nav::angles::AngleTrig;
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Tones per axis: enough for near-Gaussian amplitude statistics (central limit).
pub const TONES: usize = 16;

/// What shapes the vibration; [`VibrationParams::none`] is the paper's vibration-free tool.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VibrationParams {
    /// RMS velocity of each lateral axis while drilling at cruise speed (m/s).
    pub drilling_lateral_m_s: f64,
    /// RMS velocity of each axis at rest (m/s): mud pumps, a string that is never quite still.
    pub rest_m_s: f64,
    /// Frequency band of the tones (Hz); it must stay below half the sample rate.
    pub band_low_hz: f64,
    pub band_high_hz: f64,
    /// Seed of the tones' frequencies and phases: one realisation per seed.
    pub seed: u64,
}

impl VibrationParams {
    pub fn none() -> Self {
        VibrationParams {
            drilling_lateral_m_s: 0.0,
            rest_m_s: 0.0,
            band_low_hz: 2.0,
            band_high_hz: 20.0,
            seed: 0,
        }
    }

    pub fn is_none(&self) -> bool {
        self.drilling_lateral_m_s == 0.0 && self.rest_m_s == 0.0
    }

    /// The expected RMS displacement per axis of a velocity of RMS `velocity_rms_m_s` drawn as
    /// this model draws it (m): tones uniform in the band, each of the same velocity amplitude,
    /// so each weighs `1/ω²` and `E[1/f²] = 1/(f₁f₂)` over the band gives `σ_v/(2π√(f₁f₂))`.
    /// One realisation's 16 tones scatter about it (a relative spread of about 40 % in the mean
    /// square per axis; the low tones weigh most).
    pub fn displacement_rms_m(&self, velocity_rms_m_s: f64) -> f64 {
        velocity_rms_m_s
            / (2.0 * std::f64::consts::PI * (self.band_low_hz * self.band_high_hz).sqrt())
    }

    /// The same vibration statistics, another realisation.
    pub fn with_seed(self, seed: u64) -> Self {
        VibrationParams { seed, ..self }
    }

    pub fn validate(&self, sample_rate_hz: f64) -> Result<(), ParamError> {
        check_range(
            "vibration.drilling_lateral_m_s",
            self.drilling_lateral_m_s,
            0.0,
            1.0,
            "m/s",
        )?;
        check_range("vibration.rest_m_s", self.rest_m_s, 0.0, 1.0, "m/s")?;
        check_range(
            "vibration.band_low_hz",
            self.band_low_hz,
            0.01,
            0.2 * sample_rate_hz,
            "Hz (up to a fifth of the sample rate)",
        )?;
        check_range(
            "vibration.band_high_hz",
            self.band_high_hz,
            self.band_low_hz,
            0.2 * sample_rate_hz,
            "Hz (from band_low_hz up to a fifth of the sample rate)",
        )?;
        Ok(())
    }
}

impl Default for VibrationParams {
    fn default() -> Self {
        Self::none()
    }
}

/// One axis's sum of tones: `(amplitude m, angular frequency rad/s, phase rad)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
struct Tones([(f64, f64, f64); TONES]);

impl Tones {
    /// `(ξ, ξ̇, ξ̈)` at `t`.
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let (mut x, mut v, mut a) = (0.0, 0.0, 0.0);
        for &(amp, w, phase) in self.0.iter() {
            let (s, c) = (w * t + phase).sin_cos();
            x += amp * s;
            v += amp * w * c;
            a -= amp * w * w * s;
        }
        (x, v, a)
    }
}

/// A realisation of [`VibrationParams`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Vibration {
    params: VibrationParams,
    /// High side, lateral, along hole.
    axes: [Tones; 3],
}

/// The hole frame at one instant and its first two time derivatives, ENU.
pub(crate) struct HoleFrame {
    pub axes: [[Vector3<f64>; 3]; 3],
}

/// `(ξ, ξ̇, ξ̈)` of each axis's sum of tones (high side, lateral, along hole) at one instant.
pub(crate) type ToneSums = [(f64, f64, f64); 3];

/// Samples between two exact evaluations of [`TonePhasors`]: each step's rotation adds an ulp
/// or two to a phasor, so it stays within ~1e-14 of the rotated value; the full evaluation's
/// own argument `ω t + φ` is rounded by ~1e-10 rad late in a run.
pub(crate) const TONE_ANCHOR_SAMPLES: usize = 64;

/// `(sin, cos)` of every tone (axis by axis).
type Phasors = [[(f64, f64); TONES]; 3];

/// The epoch cursor's tones: each tone's phasor `(sin, cos)(ω t_k + φ)` at the sample instant
/// `t_k = k·dt`, advanced one sample by the fixed rotation `ω dt` and taken to an interval's
/// quadrature nodes `t_k + x_j dt` by the fixed rotations `ω x_j dt`: four complex products per
/// tone and sample instead of four sines and cosines. Every [`TONE_ANCHOR_SAMPLES`] samples the
/// phasor is evaluated in full (the rounding does not accumulate), and a memo that lost its
/// state (a restored cursor) starts again from the last such sample: what it returns depends
/// on `k` alone, not on the memo's history.
#[derive(Debug, Clone, Copy)]
pub(crate) struct TonePhasors {
    /// The sample of `now`; `usize::MAX`: empty.
    k: usize,
    now: Phasors,
    step: Phasors,
    nodes: [Phasors; 3],
}

impl Default for TonePhasors {
    fn default() -> Self {
        let zero = [[(0.0, 0.0); TONES]; 3];
        TonePhasors {
            k: usize::MAX,
            now: zero,
            step: zero,
            nodes: [zero; 3],
        }
    }
}

impl PartialEq for TonePhasors {
    /// A cache: any two are equal (it takes no part in its owner's equality).
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// `a·b` of two phasors `(sin, cos)`.
#[inline]
fn rotate((sa, ca): (f64, f64), (sb, cb): (f64, f64)) -> (f64, f64) {
    (sa * cb + ca * sb, ca * cb - sa * sb)
}

/// Vibration displacement, velocity and acceleration (ENU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VibrationState {
    pub displacement: Vector3<f64>,
    pub velocity: Vector3<f64>,
    pub accel: Vector3<f64>,
}

impl Vibration {
    pub fn new(params: VibrationParams) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed ^ 0x5649_4252_4154_494f);
        let two_pi = 2.0 * std::f64::consts::PI;
        let mut tones = || {
            Tones(std::array::from_fn(|_| {
                let f = params.band_low_hz
                    + (params.band_high_hz - params.band_low_hz) * rng.random::<f64>();
                let w = two_pi * f;
                let phase = two_pi * rng.random::<f64>();
                ((2.0 / TONES as f64).sqrt() / w, w, phase)
            }))
        };
        let axes = [tones(), tones(), tones()];
        Vibration { params, axes }
    }

    pub fn params(&self) -> &VibrationParams {
        &self.params
    }

    /// The state at `t`, with the drilling fraction `s = speed/cruise` and its first two rates,
    /// and the hole frame `frame` (axes high side, lateral, along hole, each with its two rates).
    pub(crate) fn at(&self, t: f64, s: [f64; 3], frame: &HoleFrame) -> VibrationState {
        self.at_sums(&self.sums_at(t), s, frame)
    }

    /// The tone sums at `t`, each tone's sine and cosine taken in full.
    pub(crate) fn sums_at(&self, t: f64) -> ToneSums {
        std::array::from_fn(|j| self.axes[j].at(t))
    }

    /// Every tone's phasor at `t`, in full (as [`Tones::at`] takes it).
    fn phasors_at(&self, t: f64) -> Phasors {
        self.axes
            .map(|tones| tones.0.map(|(_, w, phase)| (w * t + phase).sin_cos()))
    }

    /// The tone sums of the phasors `p`, summed as [`Tones::at`] sums.
    fn sums_of(&self, p: &Phasors) -> ToneSums {
        std::array::from_fn(|j| {
            let (mut x, mut v, mut a) = (0.0, 0.0, 0.0);
            for (&(amp, w, _), &(s, c)) in self.axes[j].0.iter().zip(&p[j]) {
                x += amp * s;
                v += amp * w * c;
                a -= amp * w * w * s;
            }
            (x, v, a)
        })
    }

    /// The tone sums over the interval `(k·dt, (k+1)·dt]`: at its quadrature nodes
    /// `k·dt + x_j dt` (`nodes`) and at its end, by the recurrence of [`TonePhasors`] (`memo`;
    /// within ~1e-10 of [`Vibration::sums_at`], the rounding of the latter's own argument).
    pub(crate) fn interval_sums(
        &self,
        memo: &mut TonePhasors,
        k: usize,
        dt: f64,
        nodes: &[f64; 3],
    ) -> ([ToneSums; 3], ToneSums) {
        if memo.k == usize::MAX {
            memo.step = self.phasors_at_zero_phase(dt);
            memo.nodes = nodes.map(|x| self.phasors_at_zero_phase(x * dt));
        }
        if memo.k != k {
            let anchor = k - k % TONE_ANCHOR_SAMPLES;
            memo.now = self.phasors_at(anchor as f64 * dt);
            for _ in anchor..k {
                memo.now = Self::rotated(&memo.now, &memo.step);
            }
            memo.k = k;
        }
        let at_nodes = memo
            .nodes
            .map(|offset| self.sums_of(&Self::rotated(&memo.now, &offset)));
        let next = k + 1;
        memo.now = if next % TONE_ANCHOR_SAMPLES == 0 {
            self.phasors_at(next as f64 * dt)
        } else {
            Self::rotated(&memo.now, &memo.step)
        };
        memo.k = next;
        (at_nodes, self.sums_of(&memo.now))
    }

    /// Every tone's rotation by `ω τ`.
    fn phasors_at_zero_phase(&self, tau: f64) -> Phasors {
        self.axes
            .map(|tones| tones.0.map(|(_, w, _)| (w * tau).sin_cos()))
    }

    fn rotated(p: &Phasors, by: &Phasors) -> Phasors {
        std::array::from_fn(|j| std::array::from_fn(|i| rotate(p[j][i], by[j][i])))
    }

    /// [`Vibration::at`] with the tone sums `sums` at its instant given.
    pub(crate) fn at_sums(
        &self,
        sums: &ToneSums,
        s: [f64; 3],
        frame: &HoleFrame,
    ) -> VibrationState {
        let p = &self.params;
        let lateral = p.drilling_lateral_m_s - p.rest_m_s;
        // Envelopes (RMS velocity) and their rates, per axis.
        let env = [
            [p.rest_m_s + lateral * s[0], lateral * s[1], lateral * s[2]],
            [p.rest_m_s + lateral * s[0], lateral * s[1], lateral * s[2]],
            [
                p.rest_m_s * (1.0 - s[0]),
                -p.rest_m_s * s[1],
                -p.rest_m_s * s[2],
            ],
        ];
        let mut out = VibrationState {
            displacement: Vector3::zeros(),
            velocity: Vector3::zeros(),
            accel: Vector3::zeros(),
        };
        for ((&(x, xd, xdd), [e, ed, edd]), [n, nd, ndd]) in sums.iter().zip(env).zip(frame.axes) {
            // The scalar q = e·ξ along a moving unit axis n: d = q n.
            let q = e * x;
            let qd = ed * x + e * xd;
            let qdd = edd * x + 2.0 * ed * xd + e * xdd;
            out.displacement += q * n;
            out.velocity += qd * n + q * nd;
            out.accel += qdd * n + 2.0 * qd * nd + q * ndd;
        }
        out
    }
}

impl HoleFrame {
    /// Axes at the inclination and azimuth whose sines and cosines `trig` holds, with `di, da`
    /// their rates along MD (rad/m), the speed `v` and acceleration `acc` along the hole (so
    /// `İ = di·v`, `Ï = di·acc`).
    pub fn new(trig: &AngleTrig, di: f64, da: f64, v: f64, acc: f64) -> Self {
        let AngleTrig { si, ci, sa, ca, .. } = *trig;
        // Values (nav::angles owns the frame) and partial derivatives in (I, A).
        let [h, l, u] = trig.hole_frame_enu();
        let h_i = Vector3::new(-si * sa, -si * ca, ci);
        let h_a = Vector3::new(ci * ca, -ci * sa, 0.0);
        let h_ii = -h;
        let h_ia = Vector3::new(-si * ca, si * sa, 0.0);
        let h_aa = Vector3::new(-ci * sa, -ci * ca, 0.0);
        let l_a = Vector3::new(-sa, -ca, 0.0);
        let l_aa = -l;
        let u_i = h;
        let u_a = Vector3::new(si * ca, -si * sa, 0.0);
        let u_ii = h_i;
        let u_ia = h_a;
        let u_aa = Vector3::new(-si * sa, -si * ca, 0.0);
        let zero = Vector3::zeros();
        let rates = |x_i: Vector3<f64>,
                     x_a: Vector3<f64>,
                     x_ii: Vector3<f64>,
                     x_ia: Vector3<f64>,
                     x_aa: Vector3<f64>| {
            let d_md = x_i * di + x_a * da;
            let dd_md = x_ii * di * di + 2.0 * x_ia * di * da + x_aa * da * da;
            (d_md * v, dd_md * v * v + d_md * acc)
        };
        let (hd, hdd) = rates(h_i, h_a, h_ii, h_ia, h_aa);
        let (ld, ldd) = rates(zero, l_a, zero, zero, l_aa);
        let (ud, udd) = rates(u_i, u_a, u_ii, u_ia, u_aa);
        HoleFrame {
            axes: [[h, hd, hdd], [l, ld, ldd], [u, ud, udd]],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trig(i: f64, a: f64) -> AngleTrig {
        AngleTrig::of(&crate::nav::angles::SurveyAngles::new(i, a, 0.0))
    }

    fn params() -> VibrationParams {
        VibrationParams {
            drilling_lateral_m_s: 5e-3,
            rest_m_s: 1e-3,
            band_low_hz: 2.0,
            band_high_hz: 20.0,
            seed: 7,
        }
    }

    #[test]
    fn velocity_and_acceleration_are_the_derivatives_of_the_displacement() {
        let vib = Vibration::new(params());
        // A building, turning hole, mid-ramp: every term of the product rule is non-zero.
        let state = |t: f64| {
            let s = [0.5 + 0.1 * t, 0.1, 0.0];
            let v = 0.03 + 0.002 * t;
            let md = 0.03 * t + 0.001 * t * t;
            let (i, a) = (0.4 + 0.01 * md, 1.0 + 0.02 * md);
            let frame = HoleFrame::new(&trig(i, a), 0.01, 0.02, v, 0.002);
            vib.at(t, s, &frame)
        };
        // Tones up to 20 Hz: a small step keeps the central difference's truncation (h²·x⁽³⁾/6,
        // x⁽³⁾ ≈ σω² ≈ 80 m/s³) below 1e-10.
        let h = 1e-6;
        for t in [0.3, 1.7, 2.9] {
            let (a, b, c) = (state(t - h), state(t), state(t + h));
            let vel_fd = (c.displacement - a.displacement) / (2.0 * h);
            let acc_fd = (c.velocity - a.velocity) / (2.0 * h);
            assert!(
                (vel_fd - b.velocity).norm() < 1e-9,
                "t {t}: {vel_fd} vs {}",
                b.velocity
            );
            assert!(
                (acc_fd - b.accel).norm() < 1e-6,
                "t {t}: {acc_fd} vs {}",
                b.accel
            );
        }
    }

    #[test]
    fn hole_frame_is_orthonormal_and_its_rates_are_derivatives() {
        let (di, da, v, acc) = (0.003, -0.002, 0.04, 0.01);
        let at = |t: f64| {
            let md = v * t + 0.5 * acc * t * t;
            HoleFrame::new(
                &trig(0.5 + di * md, 2.0 + da * md),
                di,
                da,
                v + acc * t,
                acc,
            )
        };
        let f = at(1.0);
        for j in 0..3 {
            assert!((f.axes[j][0].norm() - 1.0).abs() < 1e-15);
            for k in 0..j {
                assert!(f.axes[j][0].dot(&f.axes[k][0]).abs() < 1e-15);
            }
        }
        let h = 1e-5;
        let (a, c) = (at(1.0 - h), at(1.0 + h));
        for j in 0..3 {
            let d1 = (c.axes[j][0] - a.axes[j][0]) / (2.0 * h);
            let d2 = (c.axes[j][1] - a.axes[j][1]) / (2.0 * h);
            assert!((d1 - f.axes[j][1]).norm() < 1e-10, "axis {j}");
            assert!((d2 - f.axes[j][2]).norm() < 1e-10, "axis {j}");
        }
    }

    #[test]
    fn rms_velocity_follows_the_envelope() {
        let vib = Vibration::new(params());
        let frame = HoleFrame::new(&trig(0.5, 1.0), 0.0, 0.0, 0.0, 0.0);
        let n = 200_000;
        let mut sq = [0.0; 3];
        for k in 0..n {
            let t = k as f64 * 0.0137;
            let s = vib.at(t, [1.0, 0.0, 0.0], &frame);
            for (j, axis) in frame.axes.iter().enumerate() {
                sq[j] += s.velocity.dot(&axis[0]).powi(2);
            }
        }
        let rms: Vec<f64> = sq.iter().map(|x| (x / n as f64).sqrt()).collect();
        // 16 tones: the time RMS is within a few per cent of the nominal value (the tones'
        // cross terms average out over 2700 s).
        assert!((rms[0] / 5e-3 - 1.0).abs() < 0.05, "{rms:?}");
        assert!((rms[1] / 5e-3 - 1.0).abs() < 0.05, "{rms:?}");
        assert!(rms[2] < 1e-12, "{rms:?}");
    }

    #[test]
    fn the_tone_recurrence_stays_within_the_full_evaluations_rounding() {
        let vib = Vibration::new(params());
        let (dt, nodes) = (
            0.01,
            [0.112_701_665_379_258_31, 0.5, 0.887_298_334_620_741_7],
        );
        // The scale of each sum: Σ aᵢ ωᵢⁿ over an axis's tones (n = 0, 1, 2).
        let scale =
            |j: usize, n: i32| -> f64 { vib.axes[j].0.iter().map(|t| t.0 * t.1.powi(n)).sum() };
        let mut memo = TonePhasors::default();
        let mut worst = 0.0f64;
        let mut check = |got: &ToneSums, t: f64| {
            let exact = vib.sums_at(t);
            for j in 0..3 {
                let d = [
                    (got[j].0 - exact[j].0).abs() / scale(j, 0),
                    (got[j].1 - exact[j].1).abs() / scale(j, 1),
                    (got[j].2 - exact[j].2).abs() / scale(j, 2),
                ];
                worst = worst.max(d[0]).max(d[1]).max(d[2]);
            }
        };
        // 6000 s at 100 Hz: longer than the standard run.
        for k in 0..600_000 {
            let (at_nodes, end) = vib.interval_sums(&mut memo, k, dt, &nodes);
            for (x, got) in nodes.iter().zip(&at_nodes) {
                check(got, k as f64 * dt + x * dt);
            }
            check(&end, (k + 1) as f64 * dt);
        }
        // The full evaluation's own argument ω t + φ (up to 8e5 rad here) is rounded by up to
        // 6e-11 rad, its node instants k dt + x dt by 5e-13 s: the two agree to that rounding.
        assert!(worst < 3e-10, "{worst:e}");
        // A memo that lost its state (a restored cursor) gives what the running one gives.
        for k in [600_000, 600_001, 600_002, 600_003] {
            let a = vib.interval_sums(&mut memo, k, dt, &nodes);
            let b = vib.interval_sums(&mut TonePhasors::default(), k, dt, &nodes);
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
    }

    #[test]
    fn the_tones_displacement_is_the_expected_one_on_average_over_realisations() {
        // The time mean square of a sum of tones is Σ aᵢ²/2 (the cross terms average out); over
        // 100 realisations × 3 axes its mean is the expectation the filter takes, to the draws'
        // own spread (≈ 40 % per axis, 2.4 % over 300).
        let p = params();
        let want = p.displacement_rms_m(1.0).powi(2);
        let mut sum = 0.0;
        let mut n = 0;
        for seed in 1..=100 {
            let vib = Vibration::new(p.with_seed(seed));
            for tones in &vib.axes {
                sum += tones.0.iter().map(|t| 0.5 * t.0 * t.0).sum::<f64>();
                n += 1;
            }
        }
        let ratio = sum / n as f64 / want;
        assert!(
            (ratio - 1.0).abs() < 0.08,
            "realised / expected mean square {ratio}"
        );
    }

    #[test]
    fn bad_band_names_the_parameter() {
        let mut p = params();
        p.band_high_hz = 60.0;
        let e = p.validate(100.0).unwrap_err().to_string();
        assert!(e.contains("vibration.band_high_hz"), "{e}");
    }
}
