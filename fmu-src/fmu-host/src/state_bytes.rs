//! The serialized FMU state of fmu-export (`fmu-export/src/state.rs`), read and mangled from
//! the outside: to corrupt it on purpose (truncation, bit flips, another format version) and
//! to forge well-formed states (a valid checksum over a changed payload) that put an
//! instance into states an importer cannot otherwise reach (StepFailed without an escape,
//! Error without a panic).
//!
//! ```text
//! magic "QTFMUST\0" | format version u16 | identifier length u16 | modelIdentifier
//! | guid length u16 | guid | payload length u32 | payload (postcard) | CRC-32 of all before
//! ```
//! The payload starts with the export layer's `Snapshot` header: phase (a one-byte enum
//! index), time f64, start time f64, stop time `Option<f64>`, terminated bool,
//! values_dirty bool, then the model.

pub const MAGIC: &[u8; 8] = b"QTFMUST\0";

/// CRC-32/ISO-HDLC, as the export layer computes it (here from `crc32fast`: a checker with
/// its own implementation).
pub fn crc32(bytes: &[u8]) -> u32 {
    crc32fast::hash(bytes)
}

/// Where the parts of a serialized state are.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    pub version: u16,
    pub model_identifier: String,
    pub guid: String,
    /// Byte offset of the payload.
    pub payload: usize,
    pub payload_len: usize,
}

fn u16_at(bytes: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(bytes.get(at..at + 2)?.try_into().ok()?))
}

/// Parses the envelope of well-formed bytes (checksum not checked).
pub fn layout(bytes: &[u8]) -> Option<Layout> {
    if bytes.get(..8)? != MAGIC {
        return None;
    }
    let version = u16_at(bytes, 8)?;
    let id_len = usize::from(u16_at(bytes, 10)?);
    let id = std::str::from_utf8(bytes.get(12..12 + id_len)?).ok()?;
    let guid_at = 12 + id_len;
    let guid_len = usize::from(u16_at(bytes, guid_at)?);
    let guid = std::str::from_utf8(bytes.get(guid_at + 2..guid_at + 2 + guid_len)?).ok()?;
    let len_at = guid_at + 2 + guid_len;
    let payload_len = u32::from_le_bytes(bytes.get(len_at..len_at + 4)?.try_into().ok()?) as usize;
    let payload = len_at + 4;
    if payload + payload_len + 4 != bytes.len() {
        return None;
    }
    Some(Layout {
        version,
        model_identifier: id.to_owned(),
        guid: guid.to_owned(),
        payload,
        payload_len,
    })
}

/// Whether the stored checksum matches.
pub fn checksum_ok(bytes: &[u8]) -> bool {
    bytes.len() >= 4 && {
        let (body, crc) = bytes.split_at(bytes.len() - 4);
        crc32(body).to_le_bytes() == crc
    }
}

/// Rewrites the trailing checksum to match the bytes before it.
pub fn fix_checksum(bytes: &mut [u8]) {
    let n = bytes.len();
    if n >= 4 {
        let crc = crc32(&bytes[..n - 4]);
        bytes[n - 4..].copy_from_slice(&crc.to_le_bytes());
    }
}

/// The same state claiming another format version, with a valid checksum.
pub fn with_version(bytes: &[u8], version: u16) -> Vec<u8> {
    let mut out = bytes.to_vec();
    out[8..10].copy_from_slice(&version.to_le_bytes());
    fix_checksum(&mut out);
    out
}

/// The export layer's FMI states, by their index in the payload.
pub const PHASES: [&str; 6] = [
    "Instantiated",
    "InitializationMode",
    "StepComplete",
    "StepFailed",
    "Terminated",
    "Error",
];

/// The instance-level part of a snapshot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SnapshotHeader {
    pub phase: u8,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub terminated: bool,
}

/// Reads the snapshot header of well-formed bytes.
pub fn snapshot_header(bytes: &[u8]) -> Option<SnapshotHeader> {
    let l = layout(bytes)?;
    let p = bytes.get(l.payload..l.payload + l.payload_len)?;
    let phase = *p.first()?;
    if usize::from(phase) >= PHASES.len() {
        return None;
    }
    let f = |at: usize| -> Option<f64> {
        Some(f64::from_le_bytes(p.get(at..at + 8)?.try_into().ok()?))
    };
    let time = f(1)?;
    let start_time = f(9)?;
    let (stop_time, next) = match *p.get(17)? {
        0 => (None, 18),
        1 => (Some(f(18)?), 26),
        _ => return None,
    };
    let terminated = match *p.get(next)? {
        0 => false,
        1 => true,
        _ => return None,
    };
    Some(SnapshotHeader {
        phase,
        time,
        start_time,
        stop_time,
        terminated,
    })
}

/// The same state with another FMI state (index into [`PHASES`]) and a valid checksum.
pub fn with_phase(bytes: &[u8], phase: u8) -> Vec<u8> {
    let l = layout(bytes).expect("well-formed serialized state");
    let mut out = bytes.to_vec();
    out[l.payload] = phase;
    fix_checksum(&mut out);
    out
}

/// The same state with the `terminated` flag set or cleared, and a valid checksum.
pub fn with_terminated(bytes: &[u8], terminated: bool) -> Vec<u8> {
    let l = layout(bytes).expect("well-formed serialized state");
    let h = snapshot_header(bytes).expect("well-formed snapshot header");
    let at = l.payload + if h.stop_time.is_some() { 26 } else { 18 };
    let mut out = bytes.to_vec();
    out[at] = u8::from(terminated);
    fix_checksum(&mut out);
    out
}

/// The same state with one bit flipped (no checksum repair).
pub fn with_bit_flipped(bytes: &[u8], bit: usize) -> Vec<u8> {
    let mut out = bytes.to_vec();
    out[bit / 8] ^= 1 << (bit % 8);
    out
}

#[cfg(test)]
mod tests {
    use super::crc32;

    #[test]
    fn crc32_is_the_standard_one() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }
}
