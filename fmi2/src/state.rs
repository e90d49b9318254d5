//! The serialized FMU state (FMI 2.0 §2.1.8, `fmi2SerializeFMUstate`): a versioned,
//! self-describing encoding that refuses bytes from elsewhere, not a memory image.
//!
//! ```text
//! magic                16 bytes, Model::STATE_MAGIC (e.g. "FOGMWD-FMU-STATE")
//! version              u32 little-endian (Model::STATE_VERSION)
//! guid length, guid    u32 LE + UTF-8: the variable table the state belongs to
//! payload length       u64 LE
//! checksum             u64 LE, FNV-1a 64 of the payload
//! payload              CBOR (RFC 8949) of `Saved`: exact f64 bits, field names included
//! ```
//!
//! Decoding checks each in turn and names what failed; nothing is applied on failure.

use crate::{Model, Saved};

fn fnv1a_64(bytes: &[u8]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

pub fn encode<M: Model>(saved: &Saved<M>) -> Result<Vec<u8>, String> {
    let mut payload = Vec::new();
    ciborium::into_writer(saved, &mut payload).map_err(|e| format!("encoding the state: {e}"))?;
    let guid = M::guid();
    let mut out = Vec::with_capacity(payload.len() + 80);
    out.extend_from_slice(M::STATE_MAGIC);
    out.extend_from_slice(&M::STATE_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a_64(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// Reads `n` bytes at the cursor, or says what is missing.
fn take<'a>(bytes: &mut &'a [u8], n: usize, what: &str) -> Result<&'a [u8], String> {
    if bytes.len() < n {
        return Err(format!("serialized state truncated in the {what}"));
    }
    let (head, rest) = bytes.split_at(n);
    *bytes = rest;
    Ok(head)
}

pub fn decode<M: Model>(mut bytes: &[u8]) -> Result<Saved<M>, String> {
    let b = &mut bytes;
    if take(b, M::STATE_MAGIC.len(), "header")? != M::STATE_MAGIC {
        return Err(format!("not a {} FMU state (bad magic)", M::NAME));
    }
    let version = u32::from_le_bytes(take(b, 4, "version")?.try_into().expect("4 bytes"));
    if version != M::STATE_VERSION {
        return Err(format!(
            "state format version {version} (accepted: {})",
            M::STATE_VERSION
        ));
    }
    let n = u32::from_le_bytes(take(b, 4, "GUID length")?.try_into().expect("4 bytes")) as usize;
    let guid = take(b, n, "GUID")?;
    let ours = M::guid();
    if guid != ours.as_bytes() {
        return Err(format!(
            "state of another FMU or build (GUID {:?}, accepted: {ours})",
            String::from_utf8_lossy(guid)
        ));
    }
    let len = u64::from_le_bytes(take(b, 8, "payload length")?.try_into().expect("8 bytes"));
    let sum = u64::from_le_bytes(take(b, 8, "checksum")?.try_into().expect("8 bytes"));
    if b.len() as u64 != len {
        return Err(format!(
            "payload is {} bytes, the header says {len} (truncated or extended)",
            b.len()
        ));
    }
    if fnv1a_64(b) != sum {
        return Err("checksum mismatch: the serialized state is corrupted".into());
    }
    ciborium::from_reader(*b).map_err(|e| format!("decoding the state: {e}"))
}
