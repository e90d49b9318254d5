//! The memory log read frame by frame through the timing checker and the accelerometer-hold
//! policy (`src/frame/decode.rs`, shared with the FMU's frames mode), for both passes.

use crate::frame::FRAME_LEN;
use crate::frame::{AccelHold, FrameScales, FrameStream, TimingCounts, TimingLimits, Verdict};
use crate::sensor::ImuSample;
use std::io::Read;
use std::path::Path;

/// Decodes a frame log, one frame at a time, through the timing checker and the accelerometer
/// policy; calls `visit` with each usable sample and counts the rest.
pub(super) fn decode(
    path: &Path,
    mut visit: impl FnMut(&ImuSample),
    times: Option<&mut FrameTimes>,
) -> Result<(TimingCounts, u64), String> {
    let file =
        std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let mut reader = std::io::BufReader::with_capacity(1 << 20, file);
    let mut stream = FrameStream::new(FrameScales::prototype(), TimingLimits::default());
    let mut hold = AccelHold::default();
    let mut buf = [0u8; FRAME_LEN];
    let mut last_t = 0.0;
    let mut times = times;
    loop {
        match read_full(&mut reader, &mut buf) {
            Ok(0) => break,
            Ok(n) if n < FRAME_LEN => {
                // A torn last frame is a malformed frame: the checker counts it.
                stream.push(&buf[..n]);
                break;
            }
            Ok(_) => {}
            Err(e) => return Err(format!("reading {}: {e}", path.display())),
        }
        let (verdict, sample) = stream.push(&buf);
        if let Some(q) = times.as_deref_mut() {
            match verdict {
                Verdict::Rejected(_) if q.rejected.len() < 1000 => q.rejected.push(last_t),
                Verdict::Repaired { .. } if q.repaired.len() < 1000 => q.repaired.push(last_t),
                _ => {}
            }
        }
        if let Some(fs) = sample {
            let reading = hold.apply(&fs);
            last_t = reading.time;
            visit(&reading);
        }
    }
    Ok((stream.checker.counts(), hold.flagged))
}

/// Tool times of the rejected frames and the repaired gaps (the first 1000 of each).
#[derive(Default)]
pub(super) struct FrameTimes {
    pub(super) rejected: Vec<f64>,
    pub(super) repaired: Vec<f64>,
}

fn read_full(r: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..])? {
            0 => break,
            k => n += k,
        }
    }
    Ok(n)
}
