//! The drilling speed profile: move one pipe length, stop, repeat.
//!
//! The tool starts moving at full speed at `t = 0`. Nominal stop `k` (k = 1, 2, …) begins at
//! `k·move + (k−1)·stop` and lasts `stop`; `move = pipe_length / speed`. Each speed change is a
//! quintic smoothstep `S(x) = 6x⁵ − 15x⁴ + 10x³` of duration `ramp`, **centred** on the nominal
//! switching instant, so acceleration is continuous and every stand is exactly one pipe length
//! (a centred symmetric ramp covers the same distance as the ideal step). The speed is exactly zero
//! from `ramp/2` after the nominal stop until `ramp/2` before the restart.

/// Piecewise-smooth measured depth `MD(t)` with its first two derivatives.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeedProfile {
    /// Cruise speed along the hole (m/s).
    pub speed: f64,
    /// Length of one pipe (stand) drilled between stops (m).
    pub pipe_length: f64,
    /// Duration of each stop, nominal (s).
    pub stop: f64,
    /// Duration of each speed change (s).
    pub ramp: f64,
}

/// The pieces of [`SpeedProfile::at`]: the cruise at constant speed, a speed change, the
/// zero-speed part of a stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Piece {
    Cruise,
    Ramp,
    Rest,
}

/// Measured depth and its rates at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DepthState {
    /// Measured depth drilled since `t = 0` (m).
    pub md: f64,
    /// Speed along the hole (m/s).
    pub speed: f64,
    /// Acceleration along the hole (m/s²).
    pub accel: f64,
    /// Its rate (m/s³); the vibration envelope's second derivative needs it.
    pub jerk: f64,
}

pub(crate) fn smoothstep(x: f64) -> f64 {
    x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
}

pub(crate) fn smoothstep_rate(x: f64) -> f64 {
    30.0 * x * x * (1.0 - x) * (1.0 - x)
}

fn smoothstep_second(x: f64) -> f64 {
    60.0 * x * (1.0 - x) * (1.0 - 2.0 * x)
}

/// `x.floor()` bit for bit, by the integer conversion where that is exact (`0 < x < 2⁵²`):
/// without SSE4.1 `floor` is a software routine, and the trajectory takes several per sample.
#[inline]
pub(crate) fn floor_fast(x: f64) -> f64 {
    if x > 0.0 && x < 4.5e15 {
        x as u64 as f64
    } else {
        x.floor()
    }
}

/// `∫₀ˣ S(u) du = x⁶ − 3x⁵ + 2.5x⁴`.
fn smoothstep_integral(x: f64) -> f64 {
    x * x * x * x * (2.5 + x * (-3.0 + x))
}

impl SpeedProfile {
    /// Time spent moving per stand at the nominal (step) profile (s).
    pub fn move_duration(&self) -> f64 {
        self.pipe_length / self.speed
    }

    /// One move-and-stop cycle (s).
    pub fn cycle(&self) -> f64 {
        self.move_duration() + self.stop
    }

    /// Measured depth, speed and acceleration at time `t ≥ 0`.
    pub fn at(&self, t: f64) -> DepthState {
        let v = self.speed;
        let r = self.ramp;
        let half = 0.5 * r;
        let mv = self.move_duration();
        let period = self.cycle();
        let cycle = floor_fast(t / period);
        let tau = t - cycle * period;
        let base = cycle * self.pipe_length;
        if tau < half && cycle >= 1.0 {
            // Ramp-up after the previous stop, second half.
            let x = (tau + half) / r;
            DepthState {
                md: base + v * r * smoothstep_integral(x),
                speed: v * smoothstep(x),
                accel: v * smoothstep_rate(x) / r,
                jerk: v * smoothstep_second(x) / (r * r),
            }
        } else if tau < mv - half {
            DepthState {
                md: base + v * tau,
                speed: v,
                accel: 0.0,
                jerk: 0.0,
            }
        } else if tau < mv + half {
            let x = (tau - (mv - half)) / r;
            DepthState {
                md: base + v * (mv - half) + v * r * (x - smoothstep_integral(x)),
                speed: v * (1.0 - smoothstep(x)),
                accel: -v * smoothstep_rate(x) / r,
                jerk: -v * smoothstep_second(x) / (r * r),
            }
        } else if tau < period - half {
            DepthState {
                md: base + self.pipe_length,
                speed: 0.0,
                accel: 0.0,
                jerk: 0.0,
            }
        } else {
            // Ramp-up before the next cycle, first half.
            let x = (tau - (period - half)) / r;
            DepthState {
                md: base + self.pipe_length + v * r * smoothstep_integral(x),
                speed: v * smoothstep(x),
                accel: v * smoothstep_rate(x) / r,
                jerk: v * smoothstep_second(x) / (r * r),
            }
        }
    }

    /// Which of the profile's pieces `t` falls in, with its cycle: the epoch cursor's fast
    /// paths take an interval whose two ends are in the same piece of the same cycle (a piece
    /// is an interval of time, so every instant between is in it too).
    pub(crate) fn piece(&self, t: f64) -> (Piece, f64) {
        let half = 0.5 * self.ramp;
        let mv = self.move_duration();
        let period = self.cycle();
        let cycle = floor_fast(t / period);
        let tau = t - cycle * period;
        let piece = if tau < half && cycle >= 1.0 {
            Piece::Ramp
        } else if tau < mv - half {
            Piece::Cruise
        } else if tau < mv + half {
            Piece::Ramp
        } else if tau < period - half {
            Piece::Rest
        } else {
            Piece::Ramp
        };
        (piece, cycle)
    }

    /// Start and end of the zero-speed part of stop `k` (k = 1, 2, …).
    pub fn stop_window(&self, k: usize) -> (f64, f64) {
        let nominal = k as f64 * self.move_duration() + (k - 1) as f64 * self.stop;
        (
            nominal + 0.5 * self.ramp,
            nominal + self.stop - 0.5 * self.ramp,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> SpeedProfile {
        SpeedProfile {
            speed: 2.0 / 60.0,
            pipe_length: 10.0,
            stop: 60.0,
            ramp: 2.0,
        }
    }

    #[test]
    fn every_stand_is_one_pipe_length_and_the_standard_run_drills_142_m() {
        let p = paper();
        for k in 1..=14 {
            let (start, end) = p.stop_window(k);
            for t in [start, 0.5 * (start + end), end - 1e-9] {
                let s = p.at(t);
                assert!(
                    (s.md - 10.0 * k as f64).abs() < 1e-12,
                    "k {k} t {t}: {}",
                    s.md
                );
                assert_eq!(s.speed, 0.0);
            }
        }
        assert!((p.at(5100.0).md - 142.0).abs() < 1e-9);
    }

    #[test]
    fn fast_floor_is_floor_bit_for_bit() {
        for x in [
            0.0,
            -0.0,
            0.5,
            1.0,
            1.0 - 1e-16,
            7.999_999_999,
            1e15 + 0.5,
            4.4e15,
            4.6e15,
            -0.5,
            -3.0,
            1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(floor_fast(x).to_bits(), x.floor().to_bits(), "{x}");
        }
        assert!(floor_fast(f64::NAN).is_nan());
        for k in 0..100_000 {
            let x = k as f64 * 0.013_7;
            assert_eq!(floor_fast(x).to_bits(), x.floor().to_bits(), "{x}");
        }
    }

    #[test]
    fn depth_is_continuous_and_its_derivatives_agree() {
        let p = paper();
        let h = 1e-5;
        let mut t = 0.0;
        while t < 1500.0 {
            let s = p.at(t);
            let up = p.at(t + h);
            let down = p.at((t - h).max(0.0));
            let span = t + h - (t - h).max(0.0);
            let speed_fd = (up.md - down.md) / span;
            let accel_fd = (up.speed - down.speed) / span;
            let jerk_fd = (up.accel - down.accel) / span;
            assert!(
                (jerk_fd - s.jerk).abs() < 1e-6,
                "t {t}: {jerk_fd} vs {}",
                s.jerk
            );
            assert!((speed_fd - s.speed).abs() < 1e-8, "t {t}");
            assert!(
                (accel_fd - s.accel).abs() < 1e-6,
                "t {t}: {accel_fd} vs {}",
                s.accel
            );
            t += 0.0371;
        }
    }
}
