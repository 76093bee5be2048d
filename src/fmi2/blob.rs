//! The serialized FMU state: a versioned, self-checking blob.
//!
//! Layout (all integers little-endian):
//! ```text
//! magic    8 bytes  b"GWFMUST\0"
//! version  u32      FORMAT_VERSION
//! guid_len u32      then guid_len bytes of the model GUID (UTF-8)
//! len      u64      then len bytes of payload (bincode)
//! sha256   32 bytes over everything before it
//! ```
//! Reference-FMUs check only the size; here a blob of another model, another format version, a
//! truncated or a corrupted one is refused with the reason.

use sha2::{Digest, Sha256};

/// First bytes of every blob.
pub const MAGIC: &[u8; 8] = b"GWFMUST\0";
/// Bump when the payload's layout changes.
pub const FORMAT_VERSION: u32 = 4;
const DIGEST_LEN: usize = 32;

/// Why a blob is refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BlobError {
    #[error("serialized state is {0} bytes, shorter than any valid state")]
    Truncated(usize),
    #[error(
        "serialized state does not start with guideway's magic bytes: not a guideway FMU state"
    )]
    BadMagic,
    #[error("serialized state has format version {found}, this runtime reads version {expected}")]
    Version { found: u32, expected: u32 },
    #[error("serialized state belongs to model {found}, this instance is model {expected}")]
    ForeignModel { found: String, expected: String },
    #[error("serialized state is corrupted: checksum mismatch")]
    Checksum,
    #[error("serialized state's lengths are inconsistent ({0})")]
    Length(String),
    #[error("serialized state's payload cannot be decoded: {0}")]
    Payload(String),
}

/// Wrap `payload` for the model `guid`.
pub fn encode(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(8 + 4 + 4 + guid.len() + 8 + payload.len() + DIGEST_LEN);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(payload);
    let d = Sha256::digest(&out);
    out.extend_from_slice(&d);
    out
}

/// Check a blob and return its payload. The checks run from the cheapest to the most
/// specific so that the reason names the first thing wrong.
pub fn decode<'a>(expected_guid: &str, blob: &'a [u8]) -> Result<&'a [u8], BlobError> {
    const FIXED: usize = 8 + 4 + 4 + 8 + DIGEST_LEN;
    if blob.len() < 8 + 4 {
        return Err(BlobError::Truncated(blob.len()));
    }
    if &blob[..8] != MAGIC {
        return Err(BlobError::BadMagic);
    }
    let version = u32::from_le_bytes(take4(blob, 8));
    if version != FORMAT_VERSION {
        return Err(BlobError::Version {
            found: version,
            expected: FORMAT_VERSION,
        });
    }
    if blob.len() < FIXED {
        return Err(BlobError::Truncated(blob.len()));
    }
    let (body, digest) = blob.split_at(blob.len() - DIGEST_LEN);
    if Sha256::digest(body).as_slice() != digest {
        // Checked before the lengths: a truncated blob fails here with the clearer reason.
        return Err(BlobError::Checksum);
    }
    let guid_len = u32::from_le_bytes(take4(body, 12)) as usize;
    let guid_end = 16usize
        .checked_add(guid_len)
        .filter(|&e| e + 8 <= body.len());
    let guid_end = guid_end.ok_or_else(|| BlobError::Length(format!("GUID length {guid_len}")))?;
    let guid = String::from_utf8_lossy(&body[16..guid_end]).into_owned();
    if guid != expected_guid {
        return Err(BlobError::ForeignModel {
            found: guid,
            expected: expected_guid.to_string(),
        });
    }
    let mut len8 = [0u8; 8];
    len8.copy_from_slice(&body[guid_end..guid_end + 8]);
    let len = u64::from_le_bytes(len8);
    let start = guid_end + 8;
    if (body.len() - start) as u64 != len {
        return Err(BlobError::Length(format!(
            "payload length {len}, {} bytes present",
            body.len() - start
        )));
    }
    Ok(&body[start..])
}

fn take4(b: &[u8], at: usize) -> [u8; 4] {
    let mut x = [0u8; 4];
    x.copy_from_slice(&b[at..at + 4]);
    x
}

/// Bincode of a state value.
pub fn to_payload<T: serde::Serialize>(value: &T) -> Result<Vec<u8>, BlobError> {
    bincode::serialize(value).map_err(|e| BlobError::Payload(e.to_string()))
}

/// A state value from bincode; trailing bytes are refused.
pub fn from_payload<T: serde::de::DeserializeOwned>(payload: &[u8]) -> Result<T, BlobError> {
    use bincode::Options;
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .reject_trailing_bytes()
        .deserialize(payload)
        .map_err(|e| BlobError::Payload(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: &str = "{01234567-89ab-cdef-0123-456789abcdef}";

    #[test]
    fn round_trip_is_exact() {
        let v: (f64, Vec<f64>) = (0.1 + 0.2, vec![f64::MIN_POSITIVE, -0.0, 1e300]);
        let blob = encode(G, &to_payload(&v).unwrap());
        let back: (f64, Vec<f64>) = from_payload(decode(G, &blob).unwrap()).unwrap();
        // Bitwise, not approximately: a restored state must continue bit-identically.
        assert_eq!(back.0.to_bits(), v.0.to_bits());
        assert!(back
            .1
            .iter()
            .zip(&v.1)
            .all(|(a, b)| a.to_bits() == b.to_bits()));
    }

    #[test]
    fn every_truncation_is_refused() {
        let blob = encode(G, &to_payload(&vec![1.0f64; 10]).unwrap());
        for n in 0..blob.len() {
            assert!(decode(G, &blob[..n]).is_err(), "truncated to {n} bytes");
        }
    }

    #[test]
    fn every_single_bit_flip_is_refused() {
        let blob = encode(G, &to_payload(&vec![1.0f64, 2.0]).unwrap());
        for i in 0..blob.len() {
            for bit in 0..8 {
                let mut b = blob.clone();
                b[i] ^= 1 << bit;
                assert!(decode(G, &b).is_err(), "byte {i} bit {bit}");
            }
        }
    }

    #[test]
    fn reasons_name_the_problem() {
        let blob = encode(G, b"payload");
        let other = "{ffffffff-89ab-cdef-0123-456789abcdef}";
        assert!(matches!(
            decode(other, &blob),
            Err(BlobError::ForeignModel { .. })
        ));
        let mut v2 = blob.clone();
        let other_version = FORMAT_VERSION + 1;
        v2[8..12].copy_from_slice(&other_version.to_le_bytes());
        assert_eq!(
            decode(G, &v2),
            Err(BlobError::Version {
                found: other_version,
                expected: FORMAT_VERSION
            })
        );
        assert_eq!(
            decode(G, b"not a state at all, just text"),
            Err(BlobError::BadMagic)
        );
        assert_eq!(decode(G, &blob[..5]), Err(BlobError::Truncated(5)));
        let mut bad = blob.clone();
        let last = bad.len() - 40;
        bad[last] ^= 0x55;
        assert_eq!(decode(G, &bad), Err(BlobError::Checksum));
    }

    #[test]
    fn trailing_payload_bytes_are_refused() {
        let mut p = to_payload(&1.5f64).unwrap();
        p.push(0);
        assert!(from_payload::<f64>(&p).is_err());
    }
}
