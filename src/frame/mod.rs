//! The FPGA-style sensor frame (paper §2.3, Fig. 3): one frame per 10 ms sample, carrying the
//! three FOG angle increments, the three multiplexed accelerometer A/D words with their
//! conversion offsets, six temperature words, status bits and a CRC. Defined once here; the
//! FMU and the HIL bench use this module (the same table in `docs/hil.md`; `describe()` gives it
//! as data to tools that patch frames).
//!
//! Layout, little-endian, [`FRAME_LEN`] = 58 bytes:
//!
//! | offset | size | field |
//! |---|---|---|
//! | 0 | 2 | sync word [`SYNC`] |
//! | 2 | 2 | frame counter (wraps at 65 536) |
//! | 4 | 8 | FPGA timestamp of the z conversion (µs) |
//! | 12 | 3 × 4 | FOG angle increments over the frame, i32, [`FrameScales::fog_lsb_rad`] |
//! | 24 | 3 × 4 | accelerometer A/D words x, y, z, i32 (24-bit two's complement) |
//! | 36 | 3 × 2 | multiplexer conversion offset of x, y, z before the timestamp (µs) |
//! | 42 | 6 × 2 | temperature words, i16, 1/256 °C |
//! | 54 | 2 | status bits ([`status`]) |
//! | 56 | 2 | CRC-16/CCITT-FALSE of bytes 0–55 |

pub mod decode;
pub mod stream;
pub mod timing;

use crate::sensor::params::{AcquisitionParams, STANDARD_GRAVITY_M_S2};
use crate::sensor::ImuSample;
use nalgebra::Vector3;
use std::fmt;

pub use decode::AccelHold;
pub use stream::{FrameEncoder, FrameSample, FrameStream};
pub use timing::{JitterStats, Rejection, TimingChecker, TimingCounts, TimingLimits, Verdict};

pub const SYNC: u16 = 0xA55A;
pub const FRAME_LEN: usize = 58;

/// Byte offsets of the fields (the layout table above; [`Frame::encode`]/[`Frame::decode`] and
/// [`describe`] use these, so the table has one owner).
pub mod offset {
    pub const SYNC: usize = 0;
    pub const COUNTER: usize = 2;
    pub const TIMESTAMP: usize = 4;
    pub const FOG: usize = 12;
    pub const ACCEL: usize = 24;
    pub const MUX_OFFSET: usize = 36;
    pub const TEMPERATURE: usize = 42;
    pub const STATUS: usize = 54;
    pub const CRC: usize = 56;
}

/// Status bits.
pub mod status {
    pub const ACCEL_SATURATED_X: u16 = 1 << 0;
    pub const ACCEL_SATURATED_Y: u16 = 1 << 1;
    pub const ACCEL_SATURATED_Z: u16 = 1 << 2;
    pub const ADC_FAULT: u16 = 1 << 3;
    /// The bits that make a frame's accelerometer words unusable as specific force (a clipped
    /// or faulted word is not a measurement; the FOG words come through their own chain).
    pub const ACCEL_UNUSABLE: u16 =
        ACCEL_SATURATED_X | ACCEL_SATURATED_Y | ACCEL_SATURATED_Z | ADC_FAULT;
}

/// Scale factors between frame words and physical values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameScales {
    /// One FOG count as an angle increment (rad).
    pub fog_lsb_rad: f64,
    /// One accelerometer A/D count as specific force (m/s²).
    pub accel_lsb_m_s2: f64,
    /// Largest A/D word magnitude (2²³ − 1 for 24 bits).
    pub adc_max_word: i32,
    /// One temperature count (°C).
    pub temperature_lsb_c: f64,
}

impl FrameScales {
    /// From the acquisition chain: A/D step `FS/2^(bits−1)` volts, through the amplifier gain and
    /// the sampling resistor to amperes, through the scale factor (mA/g) to specific force.
    /// FOG counts are 1e-4 arcsec, fine enough to add no noise of their own.
    pub fn from_chain(acq: &AcquisitionParams, scale_factor_ma_per_g: f64) -> Self {
        let volts_per_count = acq.adc_full_scale_v / f64::powi(2.0, acq.adc_bits as i32 - 1);
        let amps_per_count = volts_per_count / (acq.amplifier_gain * acq.sampling_resistor_ohm);
        let g_per_count = amps_per_count / (scale_factor_ma_per_g * 1e-3);
        FrameScales {
            fog_lsb_rad: crate::units::arcsec_to_rad(1e-4),
            accel_lsb_m_s2: g_per_count * STANDARD_GRAVITY_M_S2,
            adc_max_word: (1i64 << (acq.adc_bits - 1)) as i32 - 1,
            temperature_lsb_c: 1.0 / 256.0,
        }
    }

    /// The prototype's chain (`SensorErrorParams::prototype()`): 100 Ω, gain 2, ±5 V, 24 bits,
    /// 1.2 mA/g nominal.
    pub fn prototype() -> Self {
        let acq = crate::sensor::SensorErrorParams::prototype()
            .acquisition
            .expect("the prototype preset has an acquisition chain");
        Self::from_chain(&acq, 1.2)
    }
}

/// One decoded frame (words, not physical values).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    pub counter: u16,
    pub timestamp_us: u64,
    pub fog: [i32; 3],
    pub accel: [i32; 3],
    pub mux_offset_us: [u16; 3],
    pub temperature: [i16; 6],
    pub status: u16,
}

/// Why bytes are not a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameError {
    Length { got: usize },
    Sync { got: u16 },
    Crc { computed: u16, stored: u16 },
}

impl fmt::Display for FrameError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FrameError::Length { got } => {
                write!(
                    f,
                    "frame length {got} bytes (accepted: exactly {FRAME_LEN})"
                )
            }
            FrameError::Sync { got } => {
                write!(f, "sync word {got:#06x} (accepted: {SYNC:#06x})")
            }
            FrameError::Crc { computed, stored } => write!(
                f,
                "CRC mismatch: stored {stored:#06x}, computed {computed:#06x}"
            ),
        }
    }
}

impl std::error::Error for FrameError {}

/// CRC-16/CCITT-FALSE (polynomial 0x1021, initial 0xFFFF, no reflection, no final XOR;
/// check value 0x29B1 for "123456789", per the CRC RevEng catalogue).
pub fn crc16_ccitt(data: &[u8]) -> u16 {
    let mut crc: u16 = 0xFFFF;
    for &byte in data {
        crc ^= (byte as u16) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ 0x1021
            } else {
                crc << 1
            };
        }
    }
    crc
}

impl Frame {
    pub fn encode(&self) -> [u8; FRAME_LEN] {
        use offset as o;
        let mut b = [0u8; FRAME_LEN];
        b[o::SYNC..o::SYNC + 2].copy_from_slice(&SYNC.to_le_bytes());
        b[o::COUNTER..o::COUNTER + 2].copy_from_slice(&self.counter.to_le_bytes());
        b[o::TIMESTAMP..o::TIMESTAMP + 8].copy_from_slice(&self.timestamp_us.to_le_bytes());
        for k in 0..3 {
            b[o::FOG + 4 * k..o::FOG + 4 * k + 4].copy_from_slice(&self.fog[k].to_le_bytes());
            b[o::ACCEL + 4 * k..o::ACCEL + 4 * k + 4].copy_from_slice(&self.accel[k].to_le_bytes());
            b[o::MUX_OFFSET + 2 * k..o::MUX_OFFSET + 2 * k + 2]
                .copy_from_slice(&self.mux_offset_us[k].to_le_bytes());
        }
        for k in 0..6 {
            b[o::TEMPERATURE + 2 * k..o::TEMPERATURE + 2 * k + 2]
                .copy_from_slice(&self.temperature[k].to_le_bytes());
        }
        b[o::STATUS..o::STATUS + 2].copy_from_slice(&self.status.to_le_bytes());
        let crc = crc16_ccitt(&b[..o::CRC]);
        b[o::CRC..o::CRC + 2].copy_from_slice(&crc.to_le_bytes());
        b
    }

    pub fn decode(bytes: &[u8]) -> Result<Frame, FrameError> {
        use offset as o;
        if bytes.len() != FRAME_LEN {
            return Err(FrameError::Length { got: bytes.len() });
        }
        let u16_at = |i: usize| u16::from_le_bytes([bytes[i], bytes[i + 1]]);
        let i32_at = |i: usize| i32::from_le_bytes(bytes[i..i + 4].try_into().expect("4 bytes"));
        let sync = u16_at(o::SYNC);
        if sync != SYNC {
            return Err(FrameError::Sync { got: sync });
        }
        let stored = u16_at(o::CRC);
        let computed = crc16_ccitt(&bytes[..o::CRC]);
        if stored != computed {
            return Err(FrameError::Crc { computed, stored });
        }
        Ok(Frame {
            counter: u16_at(o::COUNTER),
            timestamp_us: u64::from_le_bytes(
                bytes[o::TIMESTAMP..o::TIMESTAMP + 8]
                    .try_into()
                    .expect("8 bytes"),
            ),
            fog: std::array::from_fn(|k| i32_at(o::FOG + 4 * k)),
            accel: std::array::from_fn(|k| i32_at(o::ACCEL + 4 * k)),
            mux_offset_us: std::array::from_fn(|k| u16_at(o::MUX_OFFSET + 2 * k)),
            temperature: std::array::from_fn(|k| u16_at(o::TEMPERATURE + 2 * k) as i16),
            status: u16_at(o::STATUS),
        })
    }

    /// Digitises a sample: FOG increments rounded to counts, accelerometer words rounded and
    /// clipped to the A/D range (setting the saturation bit of that axis), temperatures to
    /// 1/256 °C. A non-finite value sets [`status::ADC_FAULT`] and is sent as 0.
    pub fn from_sample(
        sample: &ImuSample,
        temperatures_c: &[f64; 6],
        counter: u16,
        timestamp_us: u64,
        mux_offset_us: [u16; 3],
        scales: &FrameScales,
    ) -> Frame {
        let mut status = 0u16;
        let d_theta = sample.delta_angle();
        let fog = std::array::from_fn(|k| {
            let c = (d_theta[k] / scales.fog_lsb_rad).round();
            if c.is_finite() && c.abs() <= i32::MAX as f64 {
                c as i32
            } else {
                status |= status::ADC_FAULT;
                0
            }
        });
        let accel = std::array::from_fn(|k| {
            let w = (sample.accel[k] / scales.accel_lsb_m_s2).round();
            let max = scales.adc_max_word as f64;
            if !w.is_finite() {
                status |= status::ADC_FAULT;
                0
            } else if w.abs() > max {
                status |= 1 << k;
                (w.signum() * max) as i32
            } else {
                w as i32
            }
        });
        let temperature = std::array::from_fn(|k| {
            let c = (temperatures_c[k] / scales.temperature_lsb_c).round();
            if c.is_finite() {
                c.clamp(i16::MIN as f64, i16::MAX as f64) as i16
            } else {
                status |= status::ADC_FAULT;
                0
            }
        });
        Frame {
            counter,
            timestamp_us,
            fog,
            accel,
            mux_offset_us,
            temperature,
            status,
        }
    }

    /// The sample the frame carries over an interval of `dt` seconds ending at `time`.
    pub fn to_sample(&self, time: f64, dt: f64, scales: &FrameScales) -> ImuSample {
        let v =
            |w: [i32; 3], s: f64| Vector3::new(w[0] as f64 * s, w[1] as f64 * s, w[2] as f64 * s);
        ImuSample {
            time,
            dt,
            gyro: v(self.fog, scales.fog_lsb_rad) / dt,
            accel: v(self.accel, scales.accel_lsb_m_s2),
        }
    }

    pub fn temperatures_c(&self, scales: &FrameScales) -> [f64; 6] {
        std::array::from_fn(|k| self.temperature[k] as f64 * scales.temperature_lsb_c)
    }
}

/// One field of the layout, for tools that read or patch frames (the HIL bench's fault
/// injection) without restating the layout.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FieldDescription {
    pub name: &'static str,
    /// Byte offset of the first element.
    pub offset: usize,
    /// Elements (3 for the per-axis words, 6 temperatures).
    pub count: usize,
    /// Little-endian type of one element: u16, i16, i32, u64.
    pub r#type: &'static str,
    /// Physical value of one count, in `unit` (1 for plain integers).
    pub scale: f64,
    pub unit: &'static str,
}

/// The frame layout and conversions, as data (`fogmwd frames --describe`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct FrameDescription {
    pub frame_len: usize,
    pub sync: u16,
    pub fields: Vec<FieldDescription>,
    /// Status bit values.
    pub status_bits: std::collections::BTreeMap<&'static str, u16>,
    /// CRC-16/CCITT-FALSE over bytes `[0, crc_offset)`, stored little-endian at `crc_offset`.
    pub crc: &'static str,
    pub crc_offset: usize,
    pub crc_init: u16,
    pub crc_poly: u16,
    pub scales: FrameScales,
    pub timing: TimingLimits,
}

/// Describes the layout of [`Frame`] with the prototype's scales and the default timing limits.
pub fn describe() -> FrameDescription {
    let s = FrameScales::prototype();
    let f = |name, offset, count, ty, scale, unit| FieldDescription {
        name,
        offset,
        count,
        r#type: ty,
        scale,
        unit,
    };
    use offset as o;
    FrameDescription {
        frame_len: FRAME_LEN,
        sync: SYNC,
        fields: vec![
            f("sync", o::SYNC, 1, "u16", 1.0, ""),
            f("counter", o::COUNTER, 1, "u16", 1.0, ""),
            f("timestamp", o::TIMESTAMP, 1, "u64", 1e-6, "s"),
            f("fog", o::FOG, 3, "i32", s.fog_lsb_rad, "rad"),
            f("accel", o::ACCEL, 3, "i32", s.accel_lsb_m_s2, "m/s^2"),
            f("mux_offset", o::MUX_OFFSET, 3, "u16", 1e-6, "s"),
            f(
                "temperature",
                o::TEMPERATURE,
                6,
                "i16",
                s.temperature_lsb_c,
                "degC",
            ),
            f("status", o::STATUS, 1, "u16", 1.0, ""),
            f("crc", o::CRC, 1, "u16", 1.0, ""),
        ],
        status_bits: [
            ("accel_saturated_x", status::ACCEL_SATURATED_X),
            ("accel_saturated_y", status::ACCEL_SATURATED_Y),
            ("accel_saturated_z", status::ACCEL_SATURATED_Z),
            ("adc_fault", status::ADC_FAULT),
        ]
        .into_iter()
        .collect(),
        crc: "CRC-16/CCITT-FALSE",
        crc_offset: o::CRC,
        crc_init: 0xFFFF,
        crc_poly: 0x1021,
        scales: s,
        timing: TimingLimits::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_description_covers_every_byte_once() {
        let d = describe();
        let size = |t: &str| match t {
            "u16" | "i16" => 2,
            "i32" => 4,
            "u64" => 8,
            _ => panic!("{t}"),
        };
        let mut covered = [0u8; FRAME_LEN];
        for fd in &d.fields {
            for b in &mut covered[fd.offset..fd.offset + fd.count * size(fd.r#type)] {
                *b += 1;
            }
        }
        assert!(covered.iter().all(|&c| c == 1), "{covered:?}");
    }

    fn sample() -> ImuSample {
        ImuSample {
            time: 1.0,
            dt: 0.01,
            gyro: Vector3::new(1.2e-4, -3.4e-5, 7.0e-5),
            accel: Vector3::new(0.12, -3.35, -9.21),
        }
    }

    #[test]
    fn crc_matches_the_catalogue_check_value() {
        assert_eq!(crc16_ccitt(b"123456789"), 0x29B1);
    }

    #[test]
    fn a_frame_round_trips_through_its_bytes_and_corruption_is_named() {
        let s = FrameScales::prototype();
        let f = Frame::from_sample(
            &sample(),
            &[25.5; 6],
            65535,
            123_456_789_012,
            [6667, 3333, 0],
            &s,
        );
        let bytes = f.encode();
        assert_eq!(Frame::decode(&bytes), Ok(f));
        let mut bad = bytes;
        bad[30] ^= 0x10;
        assert!(matches!(Frame::decode(&bad), Err(FrameError::Crc { .. })));
        let mut bad = bytes;
        bad[0] = 0;
        assert!(matches!(Frame::decode(&bad), Err(FrameError::Sync { .. })));
        assert_eq!(
            Frame::decode(&bytes[..57]),
            Err(FrameError::Length { got: 57 })
        );
        assert!(Frame::decode(&bad)
            .unwrap_err()
            .to_string()
            .contains("sync"));
    }

    #[test]
    fn words_carry_the_sample_to_within_one_count() {
        let s = FrameScales::prototype();
        let f = Frame::from_sample(&sample(), &[25.0; 6], 1, 10_000, [0; 3], &s);
        let back = f.to_sample(1.0, 0.01, &s);
        let x = sample();
        for k in 0..3 {
            assert!((back.gyro[k] - x.gyro[k]).abs() <= 0.5 * s.fog_lsb_rad / 0.01 + 1e-18);
            assert!((back.accel[k] - x.accel[k]).abs() <= 0.5 * s.accel_lsb_m_s2 + 1e-15);
        }
        assert_eq!(f.temperatures_c(&s), [25.0; 6]);
        assert_eq!(f.status, 0);
        // The prototype chain: about 2.5 µg per count, ±5 V spanning ±20.8 g at 1.2 mA/g.
        assert!(
            (s.accel_lsb_m_s2 / 9.80665 - 2.48e-6).abs() < 0.01e-6,
            "{}",
            s.accel_lsb_m_s2
        );
    }

    #[test]
    fn beyond_the_adc_range_the_word_clips_and_the_axis_is_flagged() {
        let s = FrameScales::prototype();
        let mut x = sample();
        x.accel.y = 30.0 * 9.80665;
        x.gyro.z = f64::NAN;
        let f = Frame::from_sample(&x, &[25.0; 6], 1, 10_000, [0; 3], &s);
        assert_eq!(f.accel[1], s.adc_max_word);
        assert_eq!(
            f.status & status::ACCEL_SATURATED_Y,
            status::ACCEL_SATURATED_Y
        );
        assert_eq!(
            f.status & (status::ACCEL_SATURATED_X | status::ACCEL_SATURATED_Z),
            0
        );
        assert_eq!(f.status & status::ADC_FAULT, status::ADC_FAULT);
    }
}
