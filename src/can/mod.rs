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

mod messages;
pub mod raw;
pub mod survey;
pub mod telemetry;

use std::fmt;

pub use messages::{message_set, TEMPERATURE_NAMES};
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
mod tests;
