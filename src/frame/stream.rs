//! Samples to frames and back: the FPGA side ([`FrameEncoder`]) and the navigation computer's
//! side ([`FrameStream`]: decode, timing check, sample over the true interval).

use super::timing::{TimingChecker, TimingLimits, Verdict};
use super::{Frame, FrameScales, FRAME_LEN};
use crate::sensor::ImuSample;

/// Turns samples into frames as the prototype's FPGA would: counter, µs timestamp of the sample's
/// end, the multiplexer's conversion offsets.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameEncoder {
    pub scales: FrameScales,
    pub mux_offset_us: [u16; 3],
    counter: u16,
}

impl FrameEncoder {
    pub fn new(scales: FrameScales, limits: &TimingLimits) -> Self {
        FrameEncoder {
            scales,
            mux_offset_us: [2 * limits.mux_offset_us, limits.mux_offset_us, 0],
            counter: 0,
        }
    }

    /// The next frame's bytes for a sample (timestamp = the sample's end time in µs).
    pub fn encode(&mut self, sample: &ImuSample, temperatures_c: &[f64; 6]) -> [u8; FRAME_LEN] {
        let f = Frame::from_sample(
            sample,
            temperatures_c,
            self.counter,
            (sample.time * 1e6).round().max(0.0) as u64,
            self.mux_offset_us,
            &self.scales,
        );
        self.counter = self.counter.wrapping_add(1);
        f.encode()
    }
}

/// What a usable frame gives the estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameSample {
    pub sample: ImuSample,
    pub temperatures_c: [f64; 6],
    pub status: u16,
}

/// Decodes and checks a frame stream; accepted and repaired frames become samples over the
/// interval since the last good frame (the nominal period for the first).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameStream {
    pub checker: TimingChecker,
    scales: FrameScales,
    nominal_dt: f64,
}

impl FrameStream {
    pub fn new(scales: FrameScales, limits: TimingLimits) -> Self {
        FrameStream {
            checker: TimingChecker::new(limits),
            scales,
            nominal_dt: limits.nominal_period_us as f64 * 1e-6,
        }
    }

    pub fn push(&mut self, bytes: &[u8]) -> (Verdict, Option<FrameSample>) {
        let (verdict, frame) = self.checker.check_bytes(bytes);
        // `dt` is the interval the sample stands for; `own` the period the frame's FOG
        // increments cover. They differ after a gap: the increments are those of one FPGA period,
        // so the rate is `increment / own` and it is held over the whole gap (dividing by the
        // gap would drop the missing frames' angle).
        let (dt, own) = match verdict {
            Verdict::Accepted { interval_us: None } => (self.nominal_dt, self.nominal_dt),
            Verdict::Accepted {
                interval_us: Some(us),
            } => (us as f64 * 1e-6, us as f64 * 1e-6),
            Verdict::Repaired {
                interval_us: us,
                missing,
            } => (us as f64 * 1e-6, us as f64 * 1e-6 / (missing as f64 + 1.0)),
            Verdict::Rejected(_) => return (verdict, None),
        };
        let f = frame.expect("a frame that was not rejected was decoded");
        let mut sample = f.to_sample(f.timestamp_us as f64 * 1e-6, own, &self.scales);
        sample.dt = dt;
        (
            verdict,
            Some(FrameSample {
                sample,
                temperatures_c: f.temperatures_c(&self.scales),
                status: f.status,
            }),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn a_gap_holds_the_rate_of_the_frame_after_it_over_the_whole_interval() {
        let limits = TimingLimits::default();
        let mut enc = FrameEncoder::new(FrameScales::prototype(), &limits);
        let rate = Vector3::new(0.1, -0.2, 0.3);
        let bytes: Vec<_> = (1..=5)
            .map(|k| {
                let s = ImuSample {
                    time: k as f64 * 0.01,
                    dt: 0.01,
                    gyro: rate,
                    accel: Vector3::new(0.0, -9.8, 0.0),
                };
                enc.encode(&s, &[25.0; 6])
            })
            .collect();
        let mut stream = FrameStream::new(FrameScales::prototype(), limits);
        stream.push(&bytes[0]);
        stream.push(&bytes[1]);
        // Frames 3 and 4 lost: frame 5 bridges 30 ms at its own rate.
        let (v, s) = stream.push(&bytes[4]);
        assert!(matches!(v, Verdict::Repaired { missing: 2, .. }), "{v:?}");
        let s = s.unwrap().sample;
        assert!((s.dt - 0.03).abs() < 1e-12);
        // Within the FOG count's rounding (half a count per 10 ms), not a third of the rate.
        let half_count = 0.5 * FrameScales::prototype().fog_lsb_rad / 0.01;
        for k in 0..3 {
            assert!((s.gyro[k] - rate[k]).abs() <= half_count, "{:?}", s.gyro);
        }
    }
}
