//! The identity of a serialized FogMwd FMU state (the encoding is the workspace's one, in
//! `fmi2::state`: magic, version, GUID, length, checksum, CBOR payload of [`crate::Saved`]).

/// The 16 bytes a serialized FogMwd state starts with.
pub const MAGIC: &[u8; 16] = b"FOGMWD-FMU-STATE";
/// Bump when `Saved` (or anything in it) changes shape.
pub const FORMAT_VERSION: u32 = 5;

pub fn encode(saved: &crate::Saved) -> Result<Vec<u8>, String> {
    fmi2::state::encode(saved)
}

pub fn decode(bytes: &[u8]) -> Result<crate::Saved, String> {
    fmi2::state::decode(bytes)
}
