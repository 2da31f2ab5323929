//! CDR encoding with the RTPS encapsulation header, as ROS 2 puts messages on the wire and
//! rosbag2 stores them: 4 header bytes (representation id, options), then the XCDR1 body.

use byteorder::{BigEndian, LittleEndian};

use crate::RosMessage;

/// Encapsulation header of little-endian plain CDR (`CDR_LE`), what ROS 2 sends.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];
/// Encapsulation header of big-endian plain CDR (`CDR_BE`), accepted when decoding.
pub const CDR_BE_HEADER: [u8; 4] = [0x00, 0x00, 0x00, 0x00];

/// Middlewares may pad a payload to a multiple of 4 bytes; more trailing bytes are an error.
const MAX_TRAILING_PADDING: usize = 3;

/// Why a CDR payload could not be encoded or decoded.
#[derive(Debug, thiserror::Error)]
pub enum CdrError {
    /// Fewer than 4 bytes: no encapsulation header.
    #[error("{type_name}: CDR payload of {len} bytes has no 4-byte encapsulation header")]
    TooShort {
        /// Type being decoded.
        type_name: &'static str,
        /// Payload length.
        len: usize,
    },
    /// The representation identifier is not plain CDR.
    #[error(
        "{type_name}: unsupported CDR representation {0:02x} {1:02x} (expected 00 01 CDR_LE or 00 00 CDR_BE)",
        .id[0], .id[1]
    )]
    UnsupportedRepresentation {
        /// Type being decoded.
        type_name: &'static str,
        /// The first two header bytes.
        id: [u8; 2],
    },
    /// The body does not decode as this type (truncated, bad bool, bad UTF-8, ...).
    #[error("{type_name}: malformed CDR body: {source}")]
    Malformed {
        /// Type being decoded.
        type_name: &'static str,
        /// The decoder's error.
        source: cdr_encoding::Error,
    },
    /// The body decoded but more than alignment padding is left over.
    #[error("{type_name}: {extra} unexpected bytes after the {consumed}-byte CDR body")]
    TrailingBytes {
        /// Type being decoded.
        type_name: &'static str,
        /// Bytes the body used.
        consumed: usize,
        /// Bytes left over.
        extra: usize,
    },
    /// A decoded value could not be written as JSON.
    #[error("{type_name}: JSON encoding failed: {message}")]
    Json {
        /// Type being converted.
        type_name: &'static str,
        /// The JSON encoder's message.
        message: String,
    },
    /// Encoding failed (only possible for hand-written `Serialize` impls).
    #[error("{type_name}: CDR encoding failed: {source}")]
    Encode {
        /// Type being encoded.
        type_name: &'static str,
        /// The encoder's error.
        source: cdr_encoding::Error,
    },
}

/// Encodes `value` as `00 01 00 00` + little-endian XCDR1 body, or reports why it cannot.
pub fn try_to_cdr<T: RosMessage>(value: &T) -> Result<Vec<u8>, CdrError> {
    let mut out = Vec::with_capacity(64);
    out.extend_from_slice(&CDR_LE_HEADER);
    cdr_encoding::to_writer::<T, LittleEndian, _>(&mut out, value).map_err(|source| {
        CdrError::Encode {
            type_name: T::TYPE_NAME,
            source,
        }
    })?;
    Ok(out)
}

/// Encodes `value` as `00 01 00 00` + little-endian XCDR1 body.
///
/// The generated types serialise only primitives, strings, fixed arrays and sequences of
/// known length into a `Vec`, none of which can fail; so this cannot fail for them.
/// Sequences longer than `u32::MAX` elements are not representable in CDR (the length
/// wraps, as in rustdds).
pub fn to_cdr<T: RosMessage>(value: &T) -> Vec<u8> {
    match try_to_cdr(value) {
        Ok(bytes) => bytes,
        // Invariant: see above; a failure here is a bug in a Serialize impl.
        Err(e) => panic!("{e}"),
    }
}

/// Decodes a payload with encapsulation header (`CDR_LE` or `CDR_BE`); never panics on
/// malformed, truncated or hostile input.
pub fn from_cdr<T: RosMessage>(bytes: &[u8]) -> Result<T, CdrError> {
    let type_name = T::TYPE_NAME;
    let (header, body) = bytes.split_first_chunk::<4>().ok_or(CdrError::TooShort {
        type_name,
        len: bytes.len(),
    })?;
    let decoded = match [header[0], header[1]] {
        [0x00, 0x01] => cdr_encoding::from_bytes::<T, LittleEndian>(body),
        [0x00, 0x00] => cdr_encoding::from_bytes::<T, BigEndian>(body),
        id => return Err(CdrError::UnsupportedRepresentation { type_name, id }),
    };
    let (value, consumed) = decoded.map_err(|source| CdrError::Malformed { type_name, source })?;
    let extra = body.len().saturating_sub(consumed);
    if extra > MAX_TRAILING_PADDING {
        return Err(CdrError::TrailingBytes {
            type_name,
            consumed,
            extra,
        });
    }
    Ok(value)
}
