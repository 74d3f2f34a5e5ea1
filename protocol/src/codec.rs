//! The one place that names the encoding (bincode 2, serde mode, standard
//! config: little-endian, varint integers). Swap the encoding here and
//! nowhere else.

use bytes::{BufMut, BytesMut};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// Decoding never needs more than a frame can hold.
const LIMIT: usize = 1 << 30;

fn config() -> impl bincode::config::Config {
    bincode::config::standard().with_limit::<LIMIT>()
}

/// Why a value could not be encoded or decoded.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum CodecError {
    #[error("cannot encode {what}: {reason}")]
    Encode { what: &'static str, reason: String },
    #[error("cannot decode {what}: {reason}")]
    Decode { what: &'static str, reason: String },
    #[error("{what} has {trailing} trailing bytes after {used} decoded")]
    Trailing {
        what: &'static str,
        used: usize,
        trailing: usize,
    },
}

/// Appends the encoding of `value` to `out`; returns the bytes written.
pub fn encode_into<T: Serialize + ?Sized>(
    value: &T,
    out: &mut BytesMut,
    what: &'static str,
) -> Result<usize, CodecError> {
    let mut writer = out.writer();
    bincode::serde::encode_into_std_write(value, &mut writer, config()).map_err(|e| {
        CodecError::Encode {
            what,
            reason: e.to_string(),
        }
    })
}

/// Encodes `value` to a fresh vector.
pub fn encode_to_vec<T: Serialize + ?Sized>(
    value: &T,
    what: &'static str,
) -> Result<Vec<u8>, CodecError> {
    bincode::serde::encode_to_vec(value, config()).map_err(|e| CodecError::Encode {
        what,
        reason: e.to_string(),
    })
}

/// Decodes exactly one value filling all of `bytes`.
pub fn decode_exact<T: DeserializeOwned>(
    bytes: &[u8],
    what: &'static str,
) -> Result<T, CodecError> {
    let decoded = bincode::serde::decode_from_slice::<T, _>(bytes, config());
    exact(decoded, what, bytes.len())
}

/// Decodes exactly one value borrowing from `bytes` (no allocation for `&str`).
pub fn borrow_decode_exact<'de, T: Deserialize<'de>>(
    bytes: &'de [u8],
    what: &'static str,
) -> Result<T, CodecError> {
    let decoded = bincode::serde::borrow_decode_from_slice::<T, _>(bytes, config());
    exact(decoded, what, bytes.len())
}

/// Names a decode failure and rejects trailing bytes.
fn exact<T>(
    decoded: Result<(T, usize), bincode::error::DecodeError>,
    what: &'static str,
    len: usize,
) -> Result<T, CodecError> {
    let (value, used) = decoded.map_err(|e| CodecError::Decode {
        what,
        reason: e.to_string(),
    })?;
    check_trailing(what, used, len)?;
    Ok(value)
}

fn check_trailing(what: &'static str, used: usize, len: usize) -> Result<(), CodecError> {
    if used == len {
        Ok(())
    } else {
        Err(CodecError::Trailing {
            what,
            used,
            trailing: len - used,
        })
    }
}
