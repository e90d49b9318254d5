//! The frames-mode decoding policy: what a usable frame gives the estimator when its status flags
//! the accelerometer words as unusable. One owner for the FMU's frames mode and `fogmwd process`.

use super::{status, FrameSample};
use crate::sensor::ImuSample;
use nalgebra::Vector3;

/// Holds the last good accelerometer reading over frames whose status flags a saturated
/// accelerometer or an A/D fault (the FOG words come through their own chain and are kept).
/// Before the first good reading a flagged frame passes unchanged: there is nothing to hold.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct AccelHold {
    /// Usable frames whose status flagged the accelerometer.
    #[serde(default)]
    pub flagged: u64,
    #[serde(default, rename = "last_good_accel")]
    last_good: Option<Vector3<f64>>,
}

impl AccelHold {
    /// The reading to integrate for a decoded frame.
    pub fn apply(&mut self, frame: &FrameSample) -> ImuSample {
        let mut reading = frame.sample;
        if frame.status & status::ACCEL_UNUSABLE != 0 {
            self.flagged += 1;
            if let Some(a) = self.last_good {
                reading.accel = a;
            }
        } else {
            self.last_good = Some(reading.accel);
        }
        reading
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(accel: f64, status: u16) -> FrameSample {
        FrameSample {
            sample: ImuSample {
                time: 0.01,
                dt: 0.01,
                gyro: Vector3::new(1e-5, 0.0, 0.0),
                accel: Vector3::repeat(accel),
            },
            temperatures_c: [25.0; 6],
            status,
        }
    }

    #[test]
    fn a_flagged_frame_carries_the_last_good_accelerometer_reading_and_its_own_rates() {
        let mut hold = AccelHold::default();
        // Nothing to hold yet: the flagged frame passes as it is, and is counted.
        assert_eq!(hold.apply(&frame(7.0, status::ADC_FAULT)).accel.x, 7.0);
        assert_eq!(hold.apply(&frame(1.0, 0)).accel.x, 1.0);
        let r = hold.apply(&frame(99.0, status::ACCEL_SATURATED_Y));
        assert_eq!((r.accel.x, r.gyro.x), (1.0, 1e-5));
        assert_eq!(hold.apply(&frame(2.0, 0)).accel.x, 2.0);
        assert_eq!(hold.flagged, 2);
    }
}
