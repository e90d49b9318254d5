//! The input guard: what the engine refuses (bad samples, a tally that does not advance, updates
//! the gate rejects), logged as events and counted, so nothing is silently lost and the solution
//! continues.

use crate::sensor::ImuSample;
use std::fmt;

/// Largest sample magnitudes accepted (rad/s, m/s²): beyond the prototype's FOG and ±15 g range.
const MAX_RATE_RAD_S: f64 = 20.0;
const MAX_SPECIFIC_FORCE: f64 = 20.0 * 9.80665;
/// Largest course between stations (m): a stand of three 30 m pipes at most.
pub const MAX_COURSE_M: f64 = 100.0;
/// Event log cap: counts keep growing past it, the log does not.
const EVENT_LOG_CAP: usize = 1000;

/// Something the engine refused or noticed; the solution continues.
#[derive(Debug, Clone, PartialEq)]
pub enum EngineEvent {
    SampleRejected {
        time: f64,
        reason: String,
    },
    ConnectionRejected {
        time: f64,
        md: f64,
        reason: String,
    },
    UpdateRejected {
        time: f64,
        kind: &'static str,
        nis: f64,
    },
    /// `rejected` updates in a row: the covariance's navigation block is scaled by `scale` at
    /// the next propagation ([`super::lockout`]).
    GateLockout {
        time: f64,
        rejected: u32,
        scale: f64,
    },
}

impl fmt::Display for EngineEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EngineEvent::SampleRejected { time, reason } => {
                write!(f, "t = {time} s: sample rejected: {reason}")
            }
            EngineEvent::ConnectionRejected { time, md, reason } => {
                write!(
                    f,
                    "t = {time} s: pipe connection at MD {md} m rejected: {reason}"
                )
            }
            EngineEvent::UpdateRejected { time, kind, nis } => {
                write!(
                    f,
                    "t = {time} s: {kind} update rejected by the innovation gate (NIS {nis:.1})"
                )
            }
            EngineEvent::GateLockout {
                time,
                rejected,
                scale,
            } => {
                write!(
                    f,
                    "t = {time} s: {rejected} updates in a row rejected by the innovation gate: \
                     the navigation covariance scaled by {scale:.1} to recover"
                )
            }
        }
    }
}

/// Counts of what was refused, so nothing is silently lost.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct EventCounts {
    pub samples_rejected: u64,
    pub connections_rejected: u64,
    pub updates_rejected: u64,
    pub updates_accepted: u64,
    /// Recoveries from a gate lockout ([`super::lockout`]).
    #[serde(default)]
    pub gate_lockouts: u64,
}

/// Whether a sample is good: [`sample_fault`] is `None` exactly when this is true. The check
/// alone, inlined at every sample; the reason is formed only for a refused one.
#[inline(always)]
pub fn sample_ok(sample: &ImuSample, now: f64) -> bool {
    // `|v| ≤ max` is false for NaN and ±∞; `&` rather than `&&`: no branch per component.
    let rates = sample
        .gyro
        .iter()
        .fold(true, |ok, v| ok & (v.abs() <= MAX_RATE_RAD_S));
    let forces = sample
        .accel
        .iter()
        .fold(true, |ok, v| ok & (v.abs() <= MAX_SPECIFIC_FORCE));
    timing_ok(sample, now) & rates & forces
}

/// [`sample_ok`] in four-lane comparisons: `|ω| ≤ max` and `|f| ≤ max` on each vector's
/// lanes (lane 3 zero), `|t| ≤ f64::MAX` (finite), `t > now`, `dt > 0` and `|dt| ≤ 1` on the
/// pair `[t, dt]`; each an ordered comparison, false for NaN as the scalar ones are (tested).
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx")]
pub unsafe fn sample_ok_avx(sample: &ImuSample, now: f64) -> bool {
    use crate::nav::lanes::{load3, splat};
    use std::arch::x86_64::*;
    let abs = |x: __m256d| _mm256_andnot_pd(splat(-0.0), x);
    let rates = _mm256_cmp_pd::<_CMP_LE_OQ>(abs(load3(&sample.gyro)), splat(MAX_RATE_RAD_S));
    let forces = _mm256_cmp_pd::<_CMP_LE_OQ>(abs(load3(&sample.accel)), splat(MAX_SPECIFIC_FORCE));
    let t = _mm_set_pd(sample.dt, sample.time);
    let bounded = _mm_cmp_pd::<_CMP_LE_OQ>(
        _mm_andnot_pd(_mm_set1_pd(-0.0), t),
        _mm_set_pd(1.0, f64::MAX),
    );
    let after = _mm_cmp_pd::<_CMP_GT_OQ>(t, _mm_set_pd(0.0, now));
    (_mm256_movemask_pd(_mm256_and_pd(rates, forces)) == 0b1111)
        & (_mm_movemask_pd(_mm_and_pd(bounded, after)) == 0b11)
}

/// Why a sample is refused, or `None` for a good one (`now`: the engine's time).
pub fn sample_fault(sample: &ImuSample, now: f64) -> Option<String> {
    if !timing_ok(sample, now) {
        if !(sample.dt.is_finite() && sample.dt > 0.0 && sample.dt <= 1.0) {
            return Some(format!("dt = {} s outside (0, 1] s", sample.dt));
        }
        return Some(format!(
            "time {} s does not advance past {now} s",
            sample.time
        ));
    }
    // `|v| ≤ max` is false for NaN and ±∞: finite and in range in one comparison.
    if !sample.gyro.iter().all(|v| v.abs() <= MAX_RATE_RAD_S) {
        return Some(format!(
            "gyro {:?} rad/s not finite or beyond ±{MAX_RATE_RAD_S} rad/s",
            sample.gyro.as_slice()
        ));
    }
    if !sample.accel.iter().all(|v| v.abs() <= MAX_SPECIFIC_FORCE) {
        return Some(format!(
            "accelerometer {:?} m/s² not finite or beyond ±{MAX_SPECIFIC_FORCE:.1} m/s²",
            sample.accel.as_slice()
        ));
    }
    None
}

/// The sample's interval is usable: `dt` in (0, 1] s and its time after `now`.
#[inline(always)]
pub fn timing_ok(sample: &ImuSample, now: f64) -> bool {
    // `0 < dt ≤ 1` is false for NaN and ±∞.
    (sample.dt > 0.0) & (sample.dt <= 1.0) & sample.time.is_finite() & (sample.time > now)
}

/// Why a connection at tally depth `md` is refused, `course` metres after the last station at
/// `last_md`, or `None`.
/// `sign`: +1 drilling in (MD must increase), −1 tripping out (MD must decrease).
pub fn connection_fault(md: f64, last_md: f64, sign: f64) -> Option<String> {
    let course = (md - last_md) * sign;
    if !md.is_finite() {
        Some("measured depth is not finite".to_string())
    } else if course <= 0.0 {
        Some(format!(
            "the pipe tally goes backwards or stands still (last station at MD {last_md} m{})",
            if sign < 0.0 { ", tripping out" } else { "" }
        ))
    } else if course > MAX_COURSE_M {
        Some(format!(
            "course of {course} m since the last station exceeds {MAX_COURSE_M} m"
        ))
    } else {
        None
    }
}

/// The event log (capped) and the counts (not).
#[derive(Debug, Clone, Default)]
pub struct EventLog {
    events: Vec<EngineEvent>,
}

impl EventLog {
    pub fn push(&mut self, e: EngineEvent) {
        if self.events.len() < EVENT_LOG_CAP {
            self.events.push(e);
        }
    }

    pub fn take(&mut self) -> Vec<EngineEvent> {
        std::mem::take(&mut self.events)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn sample(time: f64, dt: f64, gyro_x: f64) -> ImuSample {
        ImuSample {
            time,
            dt,
            gyro: Vector3::new(gyro_x, 0.0, 0.0),
            accel: Vector3::new(0.0, 0.0, 9.8),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx_check_is_the_scalar_one() {
        use rand::{RngExt, SeedableRng};
        assert!(std::is_x86_feature_detected!("avx"), "not tested");
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        // Each field from values on and around every bound, and the non-finite ones.
        let special = [
            0.0,
            -0.0,
            1e-300,
            0.01,
            1.0,
            1.0 + f64::EPSILON,
            -1.0,
            MAX_RATE_RAD_S,
            MAX_RATE_RAD_S.next_up(),
            -MAX_RATE_RAD_S,
            -MAX_RATE_RAD_S.next_down(),
            MAX_SPECIFIC_FORCE,
            MAX_SPECIFIC_FORCE.next_up(),
            -MAX_SPECIFIC_FORCE.next_down(),
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
        ];
        let (mut good, mut bad) = (0, 0);
        for k in 0..200_000 {
            let mut v = [0.5, 0.01, 1.0, -2.0, 3.0, 0.1, -9.8, 50.0];
            for x in v.iter_mut() {
                if rng.random::<f64>() < 0.1 {
                    *x = special[rng.random_range(0..special.len())];
                }
            }
            let s = ImuSample {
                time: v[0],
                dt: v[1],
                gyro: Vector3::new(v[2], v[3], v[4]),
                accel: Vector3::new(v[5], v[6], v[7]),
            };
            let now = [0.4, 0.5, 0.5f64.next_down(), f64::NAN][k % 4];
            let ok = sample_ok(&s, now);
            // SAFETY: the CPU has AVX (asserted above).
            assert_eq!(unsafe { sample_ok_avx(&s, now) }, ok, "{s:?} at {now}");
            if ok {
                good += 1;
            } else {
                bad += 1;
            }
        }
        assert!(good > 10_000 && bad > 10_000, "{good} good, {bad} bad");
    }

    #[test]
    fn good_samples_pass_and_bad_ones_are_named() {
        assert_eq!(sample_fault(&sample(1.01, 0.01, 0.0), 1.0), None);
        assert!(sample_fault(&sample(1.01, 0.0, 0.0), 1.0)
            .unwrap()
            .contains("dt"));
        assert!(sample_fault(&sample(0.99, 0.01, 0.0), 1.0)
            .unwrap()
            .contains("does not advance"));
        assert!(sample_fault(&sample(1.01, 0.01, f64::NAN), 1.0)
            .unwrap()
            .contains("gyro"));
        assert!(sample_fault(&sample(1.01, 0.01, 25.0), 1.0)
            .unwrap()
            .contains("gyro"));
        // Non-finite values fail the range comparisons themselves.
        for bad in [f64::INFINITY, f64::NEG_INFINITY, -f64::NAN] {
            assert!(sample_fault(&sample(1.01, 0.01, bad), 1.0)
                .unwrap()
                .contains("gyro"));
            let mut s = sample(1.01, 0.01, 0.0);
            s.accel.z = bad;
            assert!(sample_fault(&s, 1.0).unwrap().contains("accelerometer"));
            assert!(sample_fault(&sample(1.01, bad, 0.0), 1.0)
                .unwrap()
                .contains("dt"));
            assert!(!timing_ok(&sample(bad, 0.01, 0.0), 1.0));
        }
    }

    /// The inlined check and the reasons agree on every sample, good or bad in each field.
    #[test]
    fn the_check_passes_exactly_the_samples_without_a_fault() {
        let values = [
            0.0,
            -0.0,
            0.01,
            1.0,
            19.9,
            -20.0,
            25.0,
            196.0,
            -197.0,
            1.01,
            f64::NAN,
        ];
        let values = values.iter().chain(&[f64::INFINITY, f64::NEG_INFINITY]);
        let (mut good, mut bad) = (0, 0);
        for (n, &v) in values.enumerate() {
            for field in 0..8 {
                let mut s = sample(1.01, 0.01, 0.0);
                match field {
                    0 => s.time = v,
                    1 => s.dt = v,
                    2..=4 => s.gyro[field - 2] = v,
                    _ => s.accel[field - 5] = v,
                }
                let now = if n % 2 == 0 { 1.0 } else { -1.0 };
                let ok = sample_ok(&s, now);
                assert_eq!(ok, sample_fault(&s, now).is_none(), "{field} {v}");
                if ok {
                    good += 1;
                } else {
                    bad += 1;
                }
            }
        }
        assert!(good > 20 && bad > 20, "{good} {bad}");
    }

    #[test]
    fn the_tally_must_advance_by_at_most_a_stand() {
        assert_eq!(connection_fault(10.0, 0.0, 1.0), None);
        assert!(connection_fault(10.0, 10.0, 1.0)
            .unwrap()
            .contains("backwards"));
        assert!(connection_fault(f64::NAN, 10.0, 1.0)
            .unwrap()
            .contains("finite"));
        assert!(connection_fault(200.0, 10.0, 1.0)
            .unwrap()
            .contains("exceeds"));
        // Tripping out, the tally goes up the hole.
        assert_eq!(connection_fault(0.0, 10.0, -1.0), None);
        assert!(connection_fault(20.0, 10.0, -1.0)
            .unwrap()
            .contains("backwards"));
        assert!(connection_fault(10.0, 200.0, -1.0)
            .unwrap()
            .contains("exceeds"));
    }

    #[test]
    fn the_log_is_capped_and_drained() {
        let mut log = EventLog::default();
        for k in 0..(EVENT_LOG_CAP + 5) {
            log.push(EngineEvent::SampleRejected {
                time: k as f64,
                reason: String::new(),
            });
        }
        assert_eq!(log.take().len(), EVENT_LOG_CAP);
        assert!(log.take().is_empty());
    }
}
