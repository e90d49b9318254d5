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
//! Decoding checks each in turn and names what failed, then [`validate`]s the decoded state as
//! a whole; nothing is applied on failure.

use crate::table::{Causality, Ty};
use crate::{Model, Saved, State};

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

/// The header and the payload of serialized state bytes (for tools that edit a payload, such
/// as the fuzz targets' CBOR-aware edits), or `None` if the bytes are too short for a header.
pub fn split_payload<M: Model>(bytes: &[u8]) -> Option<(&[u8], &[u8])> {
    let guid_at = M::STATE_MAGIC.len() + 4;
    let n = u32::from_le_bytes(bytes.get(guid_at..guid_at + 4)?.try_into().ok()?) as usize;
    let payload_at = (guid_at + 4).checked_add(n)?.checked_add(16)?;
    (payload_at <= bytes.len()).then(|| bytes.split_at(payload_at))
}

/// `header` (from [`split_payload`]) with another payload: its length and checksum recomputed,
/// so that only the checks after the checksum can refuse it.
pub fn reseal(header: &[u8], payload: &[u8]) -> Vec<u8> {
    let mut out = header[..header.len() - 16].to_vec();
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a_64(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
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
    let saved: Saved<M> =
        ciborium::from_reader(*b).map_err(|e| format!("decoding the state: {e}"))?;
    validate(&saved).map_err(|e| format!("invalid state: {e}"))?;
    Ok(saved)
}

/// Checks a decoded state as a whole, as if it had been reached through the FMI calls: one
/// value per variable of each type, every parameter and input inside the range `fmi2SetReal` and
/// `fmi2SetInteger` accept, a state the state table can be in, a model exactly in the states
/// that need one (and consistent with the rest: [`Model::check_restored`]), finite times. The
/// message names the first thing that fails.
pub fn validate<M: Model>(saved: &Saved<M>) -> Result<(), String> {
    let n = M::VARIABLES.len();
    let v = &saved.values;
    for (what, len) in [
        ("values.real", v.real.len()),
        ("values.integer", v.integer.len()),
        ("values.boolean", v.boolean.len()),
        ("values.string", v.string.len()),
    ] {
        if len != n {
            return Err(format!(
                "{what} has {len} entries (accepted: {n}, one per variable)"
            ));
        }
    }
    for var in M::VARIABLES {
        if var.causality == Causality::Output {
            continue;
        }
        let i = var.vr as usize;
        match var.ty {
            Ty::Real => M::check_real(var, v.real[i])?,
            Ty::Integer => M::check_integer(var, v.integer[i])?,
            Ty::Boolean | Ty::String => {}
        }
    }
    let (t0, t) = (saved.start_time, saved.time);
    if !(t0.is_finite() && t.is_finite() && t >= t0) {
        return Err(format!(
            "start_time = {t0:?}, time = {t:?} (accepted: finite, time at least start_time)"
        ));
    }
    let needs_model = match saved.state {
        State::Instantiated | State::InitializationMode => false,
        State::StepComplete | State::StepFailed | State::Terminated => true,
        State::Error | State::Fatal => {
            return Err(format!(
                "state {:?} (accepted: a state an FMU state can be saved in)",
                saved.state
            ))
        }
    };
    // "step failed" is reached by an ended step only, and only a reset clears `past_end`.
    let past_end_ok = match saved.state {
        State::StepFailed => saved.past_end,
        State::Terminated => true,
        _ => !saved.past_end,
    };
    if !past_end_ok {
        return Err(format!(
            "past_end = {} in state {:?}",
            saved.past_end, saved.state
        ));
    }
    match (&saved.model, needs_model) {
        (Some(m), true) => m.check_restored(v, t0, t),
        (None, false) => {
            if t != t0 {
                return Err(format!(
                    "time = {t:?} before initialization (accepted: start_time = {t0:?})"
                ));
            }
            Ok(())
        }
        (None, true) => Err(format!(
            "no model in state {:?} (a simulation exists from ExitInitializationMode on)",
            saved.state
        )),
        (Some(_), false) => Err(format!(
            "a model in state {:?} (none exists before ExitInitializationMode)",
            saved.state
        )),
    }
}
