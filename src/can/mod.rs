//! The tool's CAN interface (the paper's §2.3: "the CAN bus is used as the interface of the MWD
//! surveying system"). One definition of the message set, [`message_set`]; the DBC file
//! ([`dbc`]) is generated from it, and every message is encoded and decoded through it.
//!
//! Nodes: `FPGA` (the acquisition board, sending the raw sample frames), `NAV` (the navigation
//! computer: on the bench, `hil/bench.py` with `FogMwd.fmu`) and `MWD` (the MWD system, which
//! takes the survey at each connection and sends it uphole).
//!
//! Every signal is little-endian (DBC `@1`), unsigned unless marked signed (two's complement);
//! the physical value is `raw · scale + offset`. Bit `b` of a message is bit `b % 8` of byte
//! `b / 8` (the DBC's Intel numbering), so a signal's raw value is
//! `(u64::from_le_bytes(data) >> start) & mask` for the 8-byte messages.

pub mod raw;
pub mod survey;
pub mod telemetry;

use std::fmt;

pub use raw::{Reassembler, ReassemblyCounts, SEGMENTS, SEGMENT_PAYLOAD};
pub use survey::{angle_sigmas_deg, SurveyReport};
pub use telemetry::{BitBudget, UpholeSurvey};

/// Identifiers (11-bit, standard frames). Lower is higher priority: the raw frames win
/// arbitration over the surveys, the surveys over the status.
pub mod id {
    pub const RAW_SEGMENT: u32 = 0x110;
    pub const RAW_FD: u32 = 0x111;
    pub const SURVEY: u32 = 0x300;
    pub const SURVEY_SIGMA: u32 = 0x301;
    pub const TEMPERATURES: u32 = 0x302;
    pub const STATUS: u32 = 0x303;
    pub const COUNTERS: u32 = 0x304;
    pub const BUS_STATUS: u32 = 0x305;
    pub const UPHOLE_SURVEY: u32 = 0x310;
}

/// One signal of a message.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Signal {
    pub name: &'static str,
    /// First (least significant) bit, DBC Intel numbering.
    pub start_bit: u32,
    /// Length in bits, 1 to 64.
    pub length: u32,
    pub signed: bool,
    pub scale: f64,
    pub offset: f64,
    /// Physical range (DBC `[min|max]`).
    pub minimum: f64,
    pub maximum: f64,
    pub unit: &'static str,
    pub comment: &'static str,
}

impl Signal {
    /// The largest raw value (unsigned) or the raw range (signed), as i128 so 64-bit signals fit.
    fn raw_range(&self) -> (i128, i128) {
        if self.signed {
            let half = 1i128 << (self.length - 1);
            (-half, half - 1)
        } else {
            (0, (1i128 << self.length) - 1)
        }
    }

    /// The raw value of a physical one, rounded; `Err` when it is not finite, outside the
    /// physical range (by more than half a step) or its raw value does not fit the signal
    /// (naming the signal and its physical range).
    pub fn raw_of(&self, message: &str, value: f64) -> Result<i128, CanError> {
        let raw = ((value - self.offset) / self.scale).round();
        let (lo, hi) = self.raw_range();
        let half = 0.5 * self.scale.abs();
        if !raw.is_finite()
            || raw < lo as f64
            || raw > hi as f64
            || value < self.minimum - half
            || value > self.maximum + half
        {
            return Err(CanError::Value {
                signal: format!("{message}.{}", self.name),
                value,
                minimum: self.minimum,
                maximum: self.maximum,
            });
        }
        Ok(raw as i128)
    }

    /// [`Signal::raw_of`] with the value first limited to the physical range (for the 1σ and
    /// the counters, where "at least the maximum" is the honest reading of a full-scale value);
    /// a value that is not finite is still refused.
    pub fn raw_saturating(&self, message: &str, value: f64) -> Result<i128, CanError> {
        if value.is_nan() {
            return self.raw_of(message, value);
        }
        self.raw_of(message, value.clamp(self.minimum, self.maximum))
    }

    pub fn physical(&self, raw: i128) -> f64 {
        raw as f64 * self.scale + self.offset
    }

    fn mask(&self) -> u128 {
        (1u128 << self.length) - 1
    }
}

/// One message.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Message {
    pub name: &'static str,
    pub id: u32,
    /// Data length in bytes (8 for classic CAN; 64 for the CAN FD frame).
    pub length: usize,
    pub fd: bool,
    pub sender: &'static str,
    pub receivers: &'static [&'static str],
    /// Nominal period (ms); 0 for the messages sent at each connection.
    pub cycle_ms: u32,
    pub comment: &'static str,
    pub signals: Vec<Signal>,
}

/// Why bytes or values are not a message.
#[derive(Debug, Clone, PartialEq)]
pub enum CanError {
    UnknownId {
        id: u32,
    },
    Length {
        message: &'static str,
        got: usize,
        expected: usize,
    },
    Value {
        signal: String,
        value: f64,
        minimum: f64,
        maximum: f64,
    },
    MissingSignal {
        message: &'static str,
        signal: String,
    },
    Segment {
        what: &'static str,
        got: u64,
        accepted: String,
    },
}

impl fmt::Display for CanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CanError::UnknownId { id } => {
                let known: Vec<String> = message_set()
                    .iter()
                    .map(|m| format!("{:#05x} {}", m.id, m.name))
                    .collect();
                write!(
                    f,
                    "CAN id {id:#05x} is not in the message set (accepted: {})",
                    known.join(", ")
                )
            }
            CanError::Length {
                message,
                got,
                expected,
            } => write!(
                f,
                "{message}: data length {got} bytes (accepted: exactly {expected})"
            ),
            CanError::Value {
                signal,
                value,
                minimum,
                maximum,
            } => write!(
                f,
                "{signal}: value {value} (accepted: finite, {minimum} to {maximum})"
            ),
            CanError::MissingSignal { message, signal } => {
                write!(f, "{message}: no signal `{signal}`")
            }
            CanError::Segment {
                what,
                got,
                accepted,
            } => {
                write!(f, "{what} {got} (accepted: {accepted})")
            }
        }
    }
}

impl std::error::Error for CanError {}

#[allow(clippy::too_many_arguments)] // one argument per DBC field: the table reads as the DBC does
fn sig(
    name: &'static str,
    start_bit: u32,
    length: u32,
    signed: bool,
    (scale, offset): (f64, f64),
    (minimum, maximum): (f64, f64),
    unit: &'static str,
    comment: &'static str,
) -> Signal {
    Signal {
        name,
        start_bit,
        length,
        signed,
        scale,
        offset,
        minimum,
        maximum,
        unit,
        comment,
    }
}

/// A plain counter or bit field of `length` bits at `start`.
fn count(name: &'static str, start: u32, length: u32, comment: &'static str) -> Signal {
    let max = ((1u128 << length) - 1) as f64;
    sig(
        name,
        start,
        length,
        false,
        (1.0, 0.0),
        (0.0, max),
        "",
        comment,
    )
}

/// The six temperature signals (the frame's six words).
pub const TEMPERATURE_NAMES: [&str; 6] = [
    "Temperature1",
    "Temperature2",
    "Temperature3",
    "Temperature4",
    "Temperature5",
    "Temperature6",
];

/// A message the navigation computer sends the MWD system at each station (8 bytes).
fn station(name: &'static str, id: u32, comment: &'static str, signals: Vec<Signal>) -> Message {
    Message {
        name,
        id,
        length: 8,
        fd: false,
        sender: "NAV",
        receivers: &["MWD"],
        cycle_ms: 0,
        comment,
        signals,
    }
}

/// The message set: the one definition the DBC, the encoders and the decoders share.
pub fn message_set() -> Vec<Message> {
    let scales = crate::frame::FrameScales::prototype();
    let fd = raw_fd_signals(&scales);
    let budget = BitBudget::default();
    const NAV: &[&str] = &["NAV"];
    vec![
        Message {
            name: "RAW_SEGMENT",
            id: id::RAW_SEGMENT,
            length: 8,
            fd: false,
            sender: "FPGA",
            receivers: NAV,
            cycle_ms: 10,
            comment: "Classic CAN: one 58-byte FPGA frame (src/frame) in 9 segments sent in index order, segment i carrying frame bytes 7i to 7i+6 (bytes past 58 zero)",
            signals: vec![
                sig("SegmentIndex", 0, 4, false, (1.0, 0.0), (0.0, (SEGMENTS - 1) as f64), "", "Segment of the frame, 0 to 8"),
                count("FrameSequence", 4, 4, "Sequence of the FPGA frame, modulo 16 (the same in its 9 segments)"),
                count("Payload", 8, 56, "Seven frame bytes, little-endian (frame byte 7i is the low byte)"),
            ],
        },
        Message {
            name: "RAW_FD",
            id: id::RAW_FD,
            length: 64,
            fd: true,
            sender: "FPGA",
            receivers: NAV,
            cycle_ms: 10,
            comment: "CAN FD: one 58-byte FPGA frame (src/frame) whole in bytes 0-57, a sequence counter in byte 58, bytes 59-63 zero",
            signals: fd,
        },
        station(
            "SURVEY",
            id::SURVEY,
            "The survey at a connection (a station): the estimated angles at full resolution",
            vec![
                sig("Inclination", 0, 18, false, (0.001, 0.0), (0.0, 180.0), "deg", "Inclination, 0 straight down"),
                sig("Azimuth", 18, 19, false, (0.001, 0.0), (0.0, 360.0), "deg", "Azimuth from true north, clockwise"),
                sig("Toolface", 37, 19, false, (0.001, -180.0), (-180.0, 180.0), "deg", "Toolface from the high side"),
                count("Station", 56, 8, "Station counter, modulo 256 (the same in every message of one station)"),
            ],
        ),
        station(
            "SURVEY_SIGMA",
            id::SURVEY_SIGMA,
            "The survey's 1 sigma (from the filter's misalignment covariance); a full-scale value means at least that",
            vec![
                sig("InclinationSigma", 0, 16, false, (0.0001, 0.0), (0.0, 6.5535), "deg", "1 sigma of the inclination"),
                sig("AzimuthSigma", 16, 16, false, (0.001, 0.0), (0.0, 65.535), "deg", "1 sigma of the azimuth"),
                sig("ToolfaceSigma", 32, 16, false, (0.001, 0.0), (0.0, 65.535), "deg", "1 sigma of the toolface"),
                count("Method", 48, 4, "Estimator: 0 INS, 1 M1, 2 M2, 3 M3, 4 M4"),
                count("Reserved", 52, 4, "Zero"),
                count("Station", 56, 8, "Station counter, modulo 256"),
            ],
        ),
        station(
            "TEMPERATURES",
            id::TEMPERATURES,
            "The six temperature words of the station's last frame, 0.25 degC steps over -50 to 205.75 degC",
            (0..6)
                .map(|k| {
                    sig(
                        TEMPERATURE_NAMES[k],
                        10 * k as u32,
                        10,
                        false,
                        (0.25, -50.0),
                        (-50.0, 205.75),
                        "degC",
                        "Temperature word of the frame (src/frame: six words, 1/256 degC)",
                    )
                })
                .chain([count("Station", 60, 4, "Station counter, modulo 16")])
                .collect(),
        ),
        station(
            "STATUS",
            id::STATUS,
            "Status at the station",
            vec![
                count("FrameStatus", 0, 16, "OR of the status bits of the frames since the last station (1, 2, 4: accelerometer x, y, z saturated; 8: A/D fault)"),
                count("Station", 16, 8, "Station counter, modulo 256"),
                count("SaturatedFrames", 24, 20, "Frames with a saturation or A/D fault bit since the start, saturating at 1048575"),
                count("SamplesRejected", 44, 20, "Samples the engine refused since the start, saturating at 1048575"),
            ],
        ),
        station(
            "COUNTERS",
            id::COUNTERS,
            "The navigation computer's frame counters since the start (src/frame/timing.rs), each saturating at 65535",
            vec![
                count("Received", 0, 16, "Frames received"),
                count("Repaired", 16, 16, "Frames after a gap, accepted with the gap bridged"),
                count("Rejected", 32, 16, "Frames rejected"),
                count("Missing", 48, 16, "Frames missing in the gaps"),
            ],
        ),
        station(
            "BUS_STATUS",
            id::BUS_STATUS,
            "The navigation computer's CAN receive counters since the start, each saturating",
            vec![
                count("ErrorFrames", 0, 16, "Error frames seen"),
                count("BusOffEvents", 16, 8, "Bus-off events reported"),
                count("IncompleteFrames", 24, 16, "FPGA frames abandoned with segments missing"),
                count("OutOfOrder", 40, 16, "Segments that arrived out of index order (reassembled)"),
                count("Station", 56, 8, "Station counter, modulo 256"),
            ],
        ),
        station(
            "UPHOLE_SURVEY",
            id::UPHOLE_SURVEY,
            "The survey as the MWD system sends it uphole (mud-pulse telemetry): I, A, T quantised to the telemetry budget (src/can/telemetry.rs)",
            budget.signals(),
        ),
    ]
}

/// Frame words of one kind: names, first byte, bits, signed, scale, physical range, unit, comment.
type WordRow = (
    &'static [&'static str],
    usize,
    u32,
    bool,
    f64,
    (f64, f64),
    &'static str,
    &'static str,
);

/// The CAN FD frame's signals: the FPGA frame's fields at their offsets (src/frame/mod.rs), then
/// the sequence counter.
fn raw_fd_signals(s: &crate::frame::FrameScales) -> Vec<Signal> {
    use crate::frame::offset as o;
    let b = |byte: usize| 8 * byte as u32;
    let mut v = vec![
        count("Sync", b(o::SYNC), 16, "Sync word 0xA55A"),
        count(
            "Counter",
            b(o::COUNTER),
            16,
            "FPGA frame counter (wraps at 65536)",
        ),
        sig(
            "Timestamp",
            b(o::TIMESTAMP),
            64,
            false,
            (1e-6, 0.0),
            (0.0, u64::MAX as f64 * 1e-6),
            "s",
            "FPGA timestamp of the z conversion, 1 us",
        ),
    ];
    let fog_max = i32::MAX as f64 * s.fog_lsb_rad;
    let acc_max = s.adc_max_word as f64 * s.accel_lsb_m_s2;
    let t = s.temperature_lsb_c;
    // The per-axis and per-sensor words: names, first byte, bits, signed, scale, range, unit.
    let words: [WordRow; 4] = [
        (
            &["FogX", "FogY", "FogZ"],
            o::FOG,
            32,
            true,
            s.fog_lsb_rad,
            (-fog_max, fog_max),
            "rad",
            "FOG angle increment over the frame",
        ),
        (
            &["AccelX", "AccelY", "AccelZ"],
            o::ACCEL,
            32,
            true,
            s.accel_lsb_m_s2,
            (-acc_max, acc_max),
            "m/s^2",
            "Accelerometer A/D word (24-bit two's complement in 32 bits)",
        ),
        (
            &["MuxOffsetX", "MuxOffsetY", "MuxOffsetZ"],
            o::MUX_OFFSET,
            16,
            false,
            1e-6,
            (0.0, 0.065535),
            "s",
            "Multiplexer conversion offset before the timestamp, 1 us",
        ),
        (
            &TEMPERATURE_NAMES,
            o::TEMPERATURE,
            16,
            true,
            t,
            (-32768.0 * t, 32767.0 * t),
            "degC",
            "Temperature word",
        ),
    ];
    for (names, first, bits, signed, scale, range, unit, comment) in words {
        for (k, &name) in names.iter().enumerate() {
            let at = b(first + k * bits as usize / 8);
            v.push(sig(
                name,
                at,
                bits,
                signed,
                (scale, 0.0),
                range,
                unit,
                comment,
            ));
        }
    }
    v.push(count(
        "Status",
        b(o::STATUS),
        16,
        "Status bits (1, 2, 4: accelerometer x, y, z saturated; 8: A/D fault)",
    ));
    v.push(count(
        "Crc",
        b(o::CRC),
        16,
        "CRC-16/CCITT-FALSE of frame bytes 0-55",
    ));
    v.push(count(
        "FrameSequence",
        b(crate::frame::FRAME_LEN),
        8,
        "Sequence of the FPGA frame on the bus, modulo 256",
    ));
    v
}

/// The message with this identifier.
pub fn message(id: u32) -> Result<Message, CanError> {
    message_set()
        .into_iter()
        .find(|m| m.id == id)
        .ok_or(CanError::UnknownId { id })
}

/// Raw signal values, in the message's signal order (i128: a 64-bit unsigned signal fits).
pub type RawValues = Vec<(&'static str, i128)>;

impl Message {
    pub fn signal(&self, name: &str) -> Result<&Signal, CanError> {
        self.signals
            .iter()
            .find(|s| s.name == name)
            .ok_or_else(|| CanError::MissingSignal {
                message: self.name,
                signal: name.to_string(),
            })
    }

    /// Packs raw values (every signal must be given; a value beyond its bits is refused).
    pub fn encode_raw(&self, values: &[(&str, i128)]) -> Result<Vec<u8>, CanError> {
        let mut data = vec![0u8; self.length];
        for s in &self.signals {
            let raw = values
                .iter()
                .find(|(n, _)| *n == s.name)
                .map(|&(_, v)| v)
                .ok_or_else(|| CanError::MissingSignal {
                    message: self.name,
                    signal: s.name.to_string(),
                })?;
            let (lo, hi) = s.raw_range();
            if raw < lo || raw > hi {
                return Err(CanError::Value {
                    signal: format!("{}.{}", self.name, s.name),
                    value: s.physical(raw),
                    minimum: s.minimum,
                    maximum: s.maximum,
                });
            }
            let bits = (raw as u128) & s.mask();
            for i in 0..s.length {
                if bits >> i & 1 == 1 {
                    let b = s.start_bit + i;
                    data[(b / 8) as usize] |= 1 << (b % 8);
                }
            }
        }
        for (n, _) in values {
            self.signal(n)?;
        }
        Ok(data)
    }

    /// Unpacks every signal's raw value (signed ones sign-extended).
    pub fn decode_raw(&self, data: &[u8]) -> Result<RawValues, CanError> {
        if data.len() != self.length {
            return Err(CanError::Length {
                message: self.name,
                got: data.len(),
                expected: self.length,
            });
        }
        Ok(self
            .signals
            .iter()
            .map(|s| {
                let mut bits: u128 = 0;
                for i in 0..s.length {
                    let b = s.start_bit + i;
                    bits |= ((data[(b / 8) as usize] >> (b % 8) & 1) as u128) << i;
                }
                let v = if s.signed && bits >> (s.length - 1) & 1 == 1 {
                    bits as i128 - (1i128 << s.length)
                } else {
                    bits as i128
                };
                (s.name, v)
            })
            .collect())
    }

    /// Physical values from raw ones.
    pub fn physical(&self, raw: &RawValues) -> Vec<(&'static str, f64)> {
        raw.iter()
            .zip(&self.signals)
            .map(|(&(n, v), s)| (n, s.physical(v)))
            .collect()
    }
}

/// Decodes a CAN frame of the message set: the message and its raw signal values.
pub fn decode(id: u32, data: &[u8]) -> Result<(Message, RawValues), CanError> {
    let m = message(id)?;
    let raw = m.decode_raw(data)?;
    Ok((m, raw))
}

/// The value of one signal in decoded raw values.
pub fn raw_value(raw: &RawValues, name: &str) -> i128 {
    raw.iter()
        .find(|(n, _)| *n == name)
        .map(|&(_, v)| v)
        .unwrap_or_else(|| panic!("signal {name} is in the message set"))
}

/// The DBC text of the message set (Vector's DBC format as cantools reads it; CAN FD messages
/// marked with the `VFrameFormat` attribute, periods with `GenMsgCycleTime`).
pub fn dbc() -> String {
    use std::fmt::Write;
    let set = message_set();
    let mut o = String::new();
    o.push_str("VERSION \"\"\n\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tBA_DEF_DEF_\n\nBS_:\n\n");
    o.push_str("BU_: FPGA NAV MWD\n\n\n");
    for m in &set {
        writeln!(o, "BO_ {} {}: {} {}", m.id, m.name, m.length, m.sender).unwrap();
        for s in &m.signals {
            writeln!(
                o,
                " SG_ {} : {}|{}@1{} ({},{}) [{}|{}] \"{}\" {}",
                s.name,
                s.start_bit,
                s.length,
                if s.signed { '-' } else { '+' },
                s.scale,
                s.offset,
                s.minimum,
                dbc_maximum(s),
                s.unit,
                m.receivers.join(",")
            )
            .unwrap();
        }
        o.push('\n');
    }
    o.push('\n');
    o.push_str("CM_ \"FogMwd: the tool's CAN message set, generated by `fogmwd can --dbc` from src/can/mod.rs; do not edit\";\n");
    for m in &set {
        writeln!(o, "CM_ BO_ {} \"{}\";", m.id, m.comment).unwrap();
        for s in &m.signals {
            writeln!(o, "CM_ SG_ {} {} \"{}\";", m.id, s.name, s.comment).unwrap();
        }
    }
    o.push_str("BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 65535;\n");
    o.push_str("BA_DEF_ BO_ \"VFrameFormat\" ENUM \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"J1939PG\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n");
    o.push_str("BA_DEF_ \"BusType\" STRING;\n");
    o.push_str("BA_DEF_DEF_ \"GenMsgCycleTime\" 0;\n");
    o.push_str("BA_DEF_DEF_ \"VFrameFormat\" \"StandardCAN\";\n");
    o.push_str("BA_DEF_DEF_ \"BusType\" \"CAN FD\";\n");
    o.push_str("BA_ \"BusType\" \"CAN FD\";\n");
    for m in &set {
        if m.cycle_ms > 0 {
            writeln!(o, "BA_ \"GenMsgCycleTime\" BO_ {} {};", m.id, m.cycle_ms).unwrap();
        }
        if m.fd {
            writeln!(o, "BA_ \"VFrameFormat\" BO_ {} 14;", m.id).unwrap();
        }
    }
    o
}

/// A plain counter's maximum as the exact integer `2^length − 1` (an f64 cannot hold it beyond
/// 53 bits); any other maximum as the shortest decimal that reads back as the same f64.
fn dbc_maximum(s: &Signal) -> String {
    let full = (1u128 << s.length) - 1;
    if !s.signed && s.scale == 1.0 && s.offset == 0.0 && s.maximum == full as f64 {
        full.to_string()
    } else {
        s.maximum.to_string()
    }
}

/// Worst-case bits on the wire of a classic CAN data frame with a standard identifier and `n`
/// data bytes, stuff bits included: `47 + 8n + ⌊(34 + 8n − 1)/4⌋` (Davis et al., "Controller
/// Area Network (CAN) schedulability analysis", Real-Time Systems 35, 2007, Eq. 3), plus the
/// 3-bit interframe space.
pub fn classic_frame_bits(n: usize) -> usize {
    47 + 8 * n + (34 + 8 * n - 1) / 4 + 3
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn signals_fit_their_message_and_do_not_overlap() {
        for m in message_set() {
            let mut used = vec![false; 8 * m.length];
            for s in &m.signals {
                assert!((1..=64).contains(&s.length), "{}.{}", m.name, s.name);
                for b in s.start_bit..s.start_bit + s.length {
                    assert!(
                        !used[b as usize],
                        "{}.{} overlaps at bit {b}",
                        m.name, s.name
                    );
                    used[b as usize] = true;
                }
                // The physical range is reachable with the signal's bits.
                let (lo, hi) = s.raw_range();
                let (pa, pb) = (s.physical(lo), s.physical(hi));
                let (pmin, pmax) = (pa.min(pb), pa.max(pb));
                let slack = s.scale.abs() * 0.5 + 1e-9 * s.maximum.abs().max(1.0);
                assert!(
                    s.minimum >= pmin - slack && s.maximum <= pmax + slack,
                    "{}.{}",
                    m.name,
                    s.name
                );
            }
            assert!(m.fd || m.length == 8, "{}", m.name);
        }
        let ids: std::collections::BTreeSet<_> = message_set().iter().map(|m| m.id).collect();
        assert_eq!(ids.len(), message_set().len());
    }

    #[test]
    fn encode_and_decode_are_inverse_and_signed_values_sign_extend() {
        let m = message(id::RAW_FD).unwrap();
        let values: Vec<(&str, i128)> = m
            .signals
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let (lo, hi) = s.raw_range();
                let v = if s.signed {
                    lo + k as i128
                } else {
                    hi - k as i128
                };
                (s.name, v)
            })
            .collect();
        let data = m.encode_raw(&values).unwrap();
        let back = m.decode_raw(&data).unwrap();
        for ((n, v), (n2, v2)) in values.iter().zip(&back) {
            assert_eq!((n, v), (n2, v2));
        }
    }

    #[test]
    fn bad_input_is_named_with_the_accepted_range() {
        let m = message(id::SURVEY).unwrap();
        let e = m.decode_raw(&[0; 7]).unwrap_err().to_string();
        assert!(
            e.contains("SURVEY: data length 7 bytes (accepted: exactly 8)"),
            "{e}"
        );
        let e = decode(0x7FF, &[0; 8]).unwrap_err().to_string();
        assert!(
            e.contains("0x7ff is not in the message set") && e.contains("0x300 SURVEY"),
            "{e}"
        );
        let s = m.signal("Inclination").unwrap();
        let e = s.raw_of("SURVEY", 181.0).unwrap_err().to_string();
        assert!(
            e.contains("SURVEY.Inclination: value 181 (accepted: finite, 0 to 180)"),
            "{e}"
        );
        assert!(s.raw_of("SURVEY", f64::NAN).is_err());
        let e = m.encode_raw(&[("Inclination", 0)]).unwrap_err().to_string();
        assert!(
            e.contains("no signal `Azimuth`") || e.contains("Azimuth"),
            "{e}"
        );
        let e = m
            .encode_raw(&[
                ("Inclination", 1 << 18),
                ("Azimuth", 0),
                ("Toolface", 0),
                ("Station", 0),
            ])
            .unwrap_err()
            .to_string();
        assert!(e.contains("SURVEY.Inclination"), "{e}");
    }

    #[test]
    fn the_dbc_names_every_message_and_signal_once() {
        let text = dbc();
        for m in message_set() {
            assert_eq!(
                text.matches(&format!("BO_ {} {}:", m.id, m.name)).count(),
                1
            );
            for s in &m.signals {
                assert!(text.contains(&format!(" SG_ {} : {}|{}@1", s.name, s.start_bit, s.length)));
            }
        }
        assert!(text.contains("BA_ \"VFrameFormat\" BO_ 273 14;"));
    }

    #[test]
    fn a_classic_8_byte_frame_is_at_most_138_bits_with_the_interframe_space() {
        assert_eq!(classic_frame_bits(8), 138);
    }
}
