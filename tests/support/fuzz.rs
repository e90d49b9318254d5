//! The bodies of the core's fuzz targets: the frame decoder with the stream and timing checker,
//! the recorded-noise and PSINS readers, and the well-path computation. One copy serves both
//! `cargo fuzz` (fuzz/fuzz_targets/*.rs include this file) and `tests/fuzz_corpora.rs` (the
//! committed corpora and a short mutation run in every `cargo test`).
//!
//! Each asserts more than "no panic": what a reader accepts is a record every other reader and
//! writer of the project accepts, and what a computation returns is finite.
#![allow(dead_code)]

use fogmwd::frame::{crc16_ccitt, offset, FrameScales, FrameStream, TimingLimits, Verdict};
use fogmwd::frame::{FRAME_LEN, SYNC};
use fogmwd::sensor::RecordedNoise;
use fogmwd::wellpath::{survey_listing, Method, Station};

/// The CLI's PSINS reader (a foreign format, kept at the edge of the project).
#[allow(dead_code, unused_imports)]
#[path = "../../src/bin/fogmwd/psins.rs"]
mod psins;

/// Target `frames`: byte chunks into a [`FrameStream`]. The first byte chooses the chunk length
/// (58, or 57 to 59 for malformed frames) and whether each chunk gets a valid sync word and CRC,
/// so that mutations reach the timing checker and not only the CRC.
pub fn frames(data: &[u8]) {
    let Some((&mode, rest)) = data.split_first() else {
        return;
    };
    let len = if mode & 2 != 0 {
        FRAME_LEN - 1 + (mode as usize >> 2) % 3
    } else {
        FRAME_LEN
    };
    let mut stream = FrameStream::new(FrameScales::prototype(), TimingLimits::default());
    let mut n = 0u64;
    for chunk in rest.chunks(len) {
        let mut f = chunk.to_vec();
        if mode & 1 != 0 && f.len() == FRAME_LEN {
            f[offset::SYNC..offset::SYNC + 2].copy_from_slice(&SYNC.to_le_bytes());
            let crc = crc16_ccitt(&f[..offset::CRC]);
            f[offset::CRC..offset::CRC + 2].copy_from_slice(&crc.to_le_bytes());
        }
        let (verdict, sample) = stream.push(&f);
        n += 1;
        assert_eq!(sample.is_some(), !matches!(verdict, Verdict::Rejected(_)));
        if let Some(s) = sample {
            let x = &s.sample;
            assert!(x.dt.is_finite() && x.dt > 0.0, "dt = {}", x.dt);
            assert!(x.time.is_finite());
            assert!(x.gyro.iter().chain(x.accel.iter()).all(|v| v.is_finite()));
        }
    }
    let c = stream.checker.counts();
    assert_eq!(c.received, n);
    assert_eq!(c.accepted + c.repaired + c.rejected, n);
    let j = stream.checker.jitter();
    assert!(j.std_us.is_finite() && j.max_abs_us.is_finite());
}

/// What every accepted record must give: its own checks pass, and the recorded-noise writer
/// writes a file the reader reads back with the same rows and rate.
fn round_trips(noise: &RecordedNoise) {
    noise.validate().unwrap();
    let mut text = Vec::new();
    noise.write(&mut text).unwrap();
    let back = RecordedNoise::parse(std::str::from_utf8(&text).unwrap())
        .unwrap_or_else(|e| panic!("written, then refused by its own reader: {e}"));
    assert_eq!(back.len(), noise.len());
    assert_eq!(back.sample_rate_hz, noise.sample_rate_hz);
}

/// Target `recorded`: text into the recorded-noise reader.
pub fn recorded(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(noise) = RecordedNoise::parse(text) {
        round_trips(&noise);
    }
}

/// Target `psins`: text into the PSINS reader (`fogmwd convert-psins`, `allan --format psins`).
pub fn psins(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(noise) = psins::parse(text, "fuzz") {
        round_trips(&noise);
    }
}

/// Target `wellpath`: stations from the bytes (24 per station: MD, inclination and azimuth as
/// f64, degrees) through every method; an accepted survey gives finite positions everywhere.
pub fn wellpath(data: &[u8]) {
    let f = |b: &[u8]| f64::from_le_bytes(b.try_into().unwrap());
    let stations: Vec<Station> = data
        .chunks_exact(24)
        .map(|c| Station::from_degrees(f(&c[..8]), f(&c[8..16]), f(&c[16..])))
        .collect();
    for method in [
        Method::Aam,
        Method::Btm,
        Method::Caam,
        Method::Mcm,
        Method::Csm,
    ] {
        if let Ok(listing) = survey_listing(method, &stations) {
            for p in &listing {
                let all = [p.md, p.north, p.east, p.tvd, p.dls_deg_per_30m];
                assert!(all.iter().all(|x| x.is_finite()), "{method:?}: {all:?}");
            }
        }
    }
}
