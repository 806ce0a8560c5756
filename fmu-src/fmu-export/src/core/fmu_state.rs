//! Saved FMU states and their serialized form.
//!
//! Layout of a serialized state (all integers little-endian):
//! ```text
//! magic "QTFMUST\0" | format version u16 | identifier length u16 | modelIdentifier
//! | guid length u16 | guid | payload length u32 | payload (postcard) | CRC-32 of all before
//! ```
//! The identifier and GUID make bytes of another FMU, or of another version of this one,
//! fail loudly; the CRC catches truncation and bit flips.

use serde::{Deserialize, Serialize};

use super::machine::Phase;
use super::model::Model;
use super::words::Words;

pub const MAGIC: &[u8; 8] = b"QTFMUST\0";
pub const FORMAT_VERSION: u16 = 1;

/// Everything that an instance restores from a saved state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub phase: Phase,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub terminated: bool,
    pub values_dirty: bool,
    pub model: M,
}

/// Why serialized bytes were refused.
#[derive(Debug, PartialEq, Eq)]
pub struct DecodeError(pub String);

fn crc32(bytes: &[u8]) -> u32 {
    // CRC-32/ISO-HDLC, bitwise: it detects every single-bit flip and burst up to 32 bits.
    let mut crc = 0xFFFF_FFFFu32;
    for &byte in bytes {
        crc ^= u32::from(byte);
        for _ in 0..8 {
            let mask = (crc & 1).wrapping_neg();
            crc = (crc >> 1) ^ (0xEDB8_8320 & mask);
        }
    }
    !crc
}

fn push_text(out: &mut Vec<u8>, text: &str) {
    let length = u16::try_from(text.len()).expect("identifier and GUID are short");
    out.extend_from_slice(&length.to_le_bytes());
    out.extend_from_slice(text.as_bytes());
}

/// Serializes a snapshot with the FMU's identity.
pub fn encode<M: Model>(snapshot: &Snapshot<M>, guid: &str) -> Vec<u8> {
    let payload = postcard::to_stdvec(snapshot).expect("an in-memory snapshot always serializes");
    let mut out = Vec::with_capacity(payload.len() + 96);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    push_text(&mut out, M::INFO.model_identifier);
    push_text(&mut out, guid);
    let payload_length = u32::try_from(payload.len()).expect("a snapshot is far below 4 GiB");
    out.extend_from_slice(&payload_length.to_le_bytes());
    out.extend_from_slice(&payload);
    let crc = crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

struct Reader<'a> {
    bytes: &'a [u8],
    position: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], DecodeError> {
        let end = self
            .position
            .checked_add(n)
            .filter(|&end| end <= self.bytes.len())
            .ok_or_else(|| {
                DecodeError(format!(
                    "the serialized state is truncated: {} bytes in all, {what} needs bytes {}..{}",
                    self.bytes.len(),
                    self.position,
                    self.position.saturating_add(n)
                ))
            })?;
        let slice = &self.bytes[self.position..end];
        self.position = end;
        Ok(slice)
    }

    fn u16(&mut self, what: &str) -> Result<u16, DecodeError> {
        let b = self.take(2, what)?;
        Ok(u16::from_le_bytes([b[0], b[1]]))
    }

    fn text(&mut self, what: &str) -> Result<&'a str, DecodeError> {
        let length = self.u16(what)? as usize;
        let bytes = self.take(length, what)?;
        std::str::from_utf8(bytes)
            .map_err(|_| DecodeError(format!("the {what} in the serialized state is not UTF-8")))
    }
}

/// Reads a serialized snapshot, refusing bytes of another FMU, another format version, or
/// that are truncated or corrupted; the refusals name things in `words`.
pub fn decode<M: Model>(
    bytes: &[u8],
    guid: &str,
    words: &Words,
) -> Result<Snapshot<M>, DecodeError> {
    let serialize = words.serialize_fmu_state;
    let mut reader = Reader { bytes, position: 0 };
    let magic = reader.take(MAGIC.len(), "the magic number")?;
    if magic != MAGIC {
        return Err(DecodeError(format!(
            "these bytes are not a serialized FMU state of quadtool-fmu (wrong magic number); pass bytes written by {serialize}"
        )));
    }
    let version = reader.u16("the format version")?;
    if version != FORMAT_VERSION {
        return Err(DecodeError(format!(
            "the serialized state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        )));
    }
    let identifier = reader.text("the model identifier")?;
    if identifier != M::INFO.model_identifier {
        return Err(DecodeError(format!(
            "the serialized state belongs to the FMU {identifier:?}, not to {:?}",
            M::INFO.model_identifier
        )));
    }
    let state_guid = reader.text(&format!("the {}", words.identity))?;
    if state_guid != guid {
        return Err(DecodeError(format!(
            "the serialized state was written by {identifier} with {id} {state_guid}, this FMU has {id} {guid}: its interface differs",
            id = words.identity
        )));
    }
    let b = reader.take(4, "the payload length")?;
    let payload_length = u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize;
    let payload = reader.take(payload_length, "the payload")?;
    let body_end = reader.position;
    let b = reader.take(4, "the checksum")?;
    let stored_crc = u32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    if reader.position != bytes.len() {
        return Err(DecodeError(format!(
            "the serialized state has {} bytes after its checksum",
            bytes.len() - reader.position
        )));
    }
    let crc = crc32(&bytes[..body_end]);
    if crc != stored_crc {
        return Err(DecodeError(format!(
            "the serialized state is corrupted: checksum {crc:#010x} does not match the stored {stored_crc:#010x}"
        )));
    }
    postcard::from_bytes(payload).map_err(|error| {
        DecodeError(format!(
            "the serialized state's payload does not decode: {error}"
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::crc32;

    #[test]
    fn crc32_matches_the_standard_check_value() {
        // The catalogue check value of CRC-32/ISO-HDLC.
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }
}
