//! The message set's definition: every message and signal of the tool's CAN interface, the one
//! table the DBC and the codecs of [`super`] are made from.

use super::{id, BitBudget, Message, Signal, SEGMENTS};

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
pub(super) fn count(name: &'static str, start: u32, length: u32, comment: &'static str) -> Signal {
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
