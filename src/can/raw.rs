//! The FPGA frame on the bus: split into [`SEGMENTS`] classic CAN frames (`RAW_SEGMENT`) or
//! carried whole in one CAN FD frame (`RAW_FD`), and reassembled on the navigation computer's
//! side ([`Reassembler`]), which counts what the bus did to the segments.

use super::{id, CanError};
use crate::frame::FRAME_LEN;

/// Frame bytes per classic segment (the first data byte is the header).
pub const SEGMENT_PAYLOAD: usize = 7;
/// Segments per frame: `⌈58 / 7⌉`.
pub const SEGMENTS: usize = FRAME_LEN.div_ceil(SEGMENT_PAYLOAD);
/// Length of the CAN FD frame (the smallest CAN FD data length of at least 59 bytes).
pub const FD_LEN: usize = 64;

/// The header byte of segment `index` of the frame with bus sequence `sequence` (mod 16).
fn header(index: usize, sequence: u8) -> u8 {
    (index as u8) | ((sequence & 0x0F) << 4)
}

/// The classic CAN frames (`RAW_SEGMENT`, 8 bytes each) carrying one FPGA frame.
pub fn segments(frame: &[u8; FRAME_LEN], sequence: u8) -> [[u8; 8]; SEGMENTS] {
    std::array::from_fn(|i| {
        let mut d = [0u8; 8];
        d[0] = header(i, sequence);
        let from = SEGMENT_PAYLOAD * i;
        let to = (from + SEGMENT_PAYLOAD).min(FRAME_LEN);
        d[1..1 + to - from].copy_from_slice(&frame[from..to]);
        d
    })
}

/// The CAN FD frame (`RAW_FD`) carrying one FPGA frame.
pub fn fd_frame(frame: &[u8; FRAME_LEN], sequence: u8) -> [u8; FD_LEN] {
    let mut d = [0u8; FD_LEN];
    d[..FRAME_LEN].copy_from_slice(frame);
    d[FRAME_LEN] = sequence;
    d
}

/// What the reassembler saw.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct ReassemblyCounts {
    /// Raw CAN frames taken (segments or FD frames).
    pub can_frames: u64,
    /// FPGA frames handed on.
    pub frames: u64,
    /// FPGA frames abandoned with segments missing (the frame after the next began, or the
    /// stream ended).
    pub incomplete: u64,
    /// Segments that arrived after a later one (placed by their index; nothing lost).
    pub out_of_order: u64,
    /// Segments received twice (the second ignored).
    pub duplicate_segments: u64,
    /// CAN frames refused (wrong length, a segment index beyond 8).
    pub malformed: u64,
}

#[derive(Debug, Clone)]
struct Slot {
    sequence: u8,
    received: u16,
    bytes: [u8; SEGMENTS * SEGMENT_PAYLOAD],
}

/// Reassembles the FPGA frames from `RAW_SEGMENT` and `RAW_FD` CAN frames. Two frames may be
/// open at once, a frame and the one after it (so that a segment overtaken across a frame
/// boundary is still placed); a segment of any other frame abandons the older open ones. Frames are handed on as they complete.
#[derive(Debug, Clone, Default)]
pub struct Reassembler {
    open: Vec<Slot>,
    pub counts: ReassemblyCounts,
}

impl Reassembler {
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes one raw CAN frame; returns the FPGA frame it completes, if any. A CAN frame that
    /// is not a raw frame of the message set is refused (counted as malformed).
    pub fn push(&mut self, can_id: u32, data: &[u8]) -> Result<Option<[u8; FRAME_LEN]>, CanError> {
        let result = self.take(can_id, data);
        if result.is_err() {
            self.counts.malformed += 1;
        }
        result
    }

    fn take(&mut self, can_id: u32, data: &[u8]) -> Result<Option<[u8; FRAME_LEN]>, CanError> {
        match can_id {
            id::RAW_FD => {
                if data.len() != FD_LEN {
                    return Err(CanError::Length {
                        message: "RAW_FD",
                        got: data.len(),
                        expected: FD_LEN,
                    });
                }
                self.counts.can_frames += 1;
                self.counts.frames += 1;
                Ok(Some(data[..FRAME_LEN].try_into().expect("58 bytes")))
            }
            id::RAW_SEGMENT => {
                if data.len() != 8 {
                    return Err(CanError::Length {
                        message: "RAW_SEGMENT",
                        got: data.len(),
                        expected: 8,
                    });
                }
                let index = (data[0] & 0x0F) as usize;
                let sequence = data[0] >> 4;
                if index >= SEGMENTS {
                    return Err(CanError::Segment {
                        what: "RAW_SEGMENT.SegmentIndex",
                        got: index as u64,
                        accepted: format!("0 to {}", SEGMENTS - 1),
                    });
                }
                self.counts.can_frames += 1;
                Ok(self.place(index, sequence, &data[1..]))
            }
            other => Err(CanError::UnknownId { id: other }),
        }
    }

    fn place(&mut self, index: usize, sequence: u8, payload: &[u8]) -> Option<[u8; FRAME_LEN]> {
        let slot = match self.open.iter().position(|s| s.sequence == sequence) {
            Some(k) => k,
            None => {
                // A new frame: only the one just before it may still be open (its last segment
                // overtaken); anything older has lost a segment (and its sequence will recur).
                let before = self.open.len();
                self.open
                    .retain(|s| sequence.wrapping_sub(s.sequence) & 0x0F == 1);
                self.counts.incomplete += (before - self.open.len()) as u64;
                self.open.push(Slot {
                    sequence,
                    received: 0,
                    bytes: [0; SEGMENTS * SEGMENT_PAYLOAD],
                });
                self.open.len() - 1
            }
        };
        let open = self.open.len();
        let s = &mut self.open[slot];
        if s.received >> index & 1 == 1 {
            self.counts.duplicate_segments += 1;
            return None;
        }
        // Out of order: a later segment of this frame, or a segment of a newer frame, came first.
        if s.received >> index != 0 || slot + 1 < open {
            self.counts.out_of_order += 1;
        }
        s.received |= 1 << index;
        s.bytes[SEGMENT_PAYLOAD * index..SEGMENT_PAYLOAD * (index + 1)].copy_from_slice(payload);
        if s.received == (1 << SEGMENTS) - 1 {
            let done = self.open.remove(slot);
            self.counts.frames += 1;
            return Some(done.bytes[..FRAME_LEN].try_into().expect("58 bytes"));
        }
        None
    }

    /// The end of the stream: frames still open are incomplete.
    pub fn finish(&mut self) -> ReassemblyCounts {
        self.counts.incomplete += self.open.len() as u64;
        self.open.clear();
        self.counts
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(k: u8) -> [u8; FRAME_LEN] {
        std::array::from_fn(|i| (i as u8).wrapping_mul(31).wrapping_add(k))
    }

    #[test]
    fn nine_segments_carry_the_frame_and_reassemble_it() {
        assert_eq!(SEGMENTS, 9);
        let f = frame(3);
        let segs = segments(&f, 5);
        assert_eq!(segs[8][0], 0x58);
        assert_eq!(&segs[8][3..], &[0; 5]); // frame bytes 56, 57, then padding
        let mut r = Reassembler::new();
        for (i, s) in segs.iter().enumerate() {
            let out = r.push(id::RAW_SEGMENT, s).unwrap();
            assert_eq!(out.is_some(), i == 8);
            if let Some(g) = out {
                assert_eq!(g, f);
            }
        }
        assert_eq!(
            r.finish(),
            ReassemblyCounts {
                can_frames: 9,
                frames: 1,
                ..Default::default()
            }
        );
    }

    #[test]
    fn swapped_segments_are_placed_and_counted_and_a_lost_one_abandons_its_frame() {
        let (a, b, c) = (
            segments(&frame(1), 1),
            segments(&frame(2), 2),
            segments(&frame(3), 3),
        );
        let mut bus: Vec<[u8; 8]> = a.iter().chain(&b).chain(&c).copied().collect();
        bus.swap(3, 4); // inside frame 1
        bus.swap(8, 9); // across the boundary of frames 1 and 2
        bus.remove(20); // a segment of frame 3 lost
        let mut r = Reassembler::new();
        let out: Vec<_> = bus
            .iter()
            .filter_map(|s| r.push(id::RAW_SEGMENT, s).unwrap())
            .collect();
        assert_eq!(out, vec![frame(1), frame(2)]);
        let c = r.finish();
        assert_eq!(
            (c.frames, c.out_of_order, c.incomplete, c.can_frames),
            (2, 2, 1, 26)
        );
    }

    #[test]
    fn a_frame_that_is_not_a_raw_frame_is_refused_by_name() {
        let mut r = Reassembler::new();
        let e = r.push(id::RAW_SEGMENT, &[0; 7]).unwrap_err().to_string();
        assert!(
            e.contains("RAW_SEGMENT: data length 7 bytes (accepted: exactly 8)"),
            "{e}"
        );
        let e = r
            .push(id::RAW_SEGMENT, &[0x0C, 0, 0, 0, 0, 0, 0, 0])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("RAW_SEGMENT.SegmentIndex 12 (accepted: 0 to 8)"),
            "{e}"
        );
        assert!(r.push(0x123, &[0; 8]).is_err());
        assert!(r.push(id::RAW_FD, &[0; 8]).is_err());
        assert_eq!(r.counts.malformed, 4);
        let f = frame(9);
        assert_eq!(r.push(id::RAW_FD, &fd_frame(&f, 7)).unwrap(), Some(f));
    }
}
