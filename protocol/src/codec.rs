//! The one place that names the encoding: bincode 2 in serde mode.
//!
//! Protocol 2 uses bincode's `legacy()` configuration, bincode 1's layout:
//! little-endian, fixed-width integers, u64 lengths, u32 enum variant
//! indices (docs/wire-protocol.md gives every byte). Generated runtimes in
//! other languages read it as they stand. Protocol 1 used the `standard()`
//! configuration (varint integers); it is kept only to read old logs
//! ([`Layout::Varint`]). Swap the encoding here and nowhere else; the
//! message header's layout is also written out by hand in header_codec.rs
//! (the per-message path), which a test checks against this encoding.

use bytes::{BufMut, BytesMut};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// Decoding never needs more than a frame can hold.
const LIMIT: usize = 1 << 30;

/// The byte layouts this build reads, by protocol version.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Protocol 1: varint integers (bincode 2 `standard()`); read only.
    Varint,
    /// Protocol 2: fixed-width little-endian integers (bincode 2 `legacy()`).
    Fixint,
}

impl Layout {
    /// The layout of a protocol version, if this build reads it.
    pub fn of_protocol(version: u16) -> Option<Layout> {
        match version {
            1 => Some(Layout::Varint),
            2 => Some(Layout::Fixint),
            _ => None,
        }
    }
}

fn config() -> impl bincode::config::Config {
    bincode::config::legacy().with_limit::<LIMIT>()
}

fn varint_config() -> impl bincode::config::Config {
    bincode::config::standard().with_limit::<LIMIT>()
}

/// Encodes `value` in `layout` (protocol 1 only for tests and tools that
/// must speak to old peers or write old logs).
pub fn encode_to_vec_in<T: Serialize + ?Sized>(
    layout: Layout,
    value: &T,
    what: &'static str,
) -> Result<Vec<u8>, CodecError> {
    let encoded = match layout {
        Layout::Fixint => bincode::serde::encode_to_vec(value, config()),
        Layout::Varint => bincode::serde::encode_to_vec(value, varint_config()),
    };
    encoded.map_err(|e| CodecError::Encode {
        what,
        reason: e.to_string(),
    })
}

/// Decodes exactly one value filling all of `bytes`, in `layout`.
pub fn decode_exact_in<T: DeserializeOwned>(
    layout: Layout,
    bytes: &[u8],
    what: &'static str,
) -> Result<T, CodecError> {
    match layout {
        Layout::Fixint => decode_exact(bytes, what),
        Layout::Varint => {
            let decoded = bincode::serde::decode_from_slice::<T, _>(bytes, varint_config());
            exact(decoded, what, bytes.len())
        }
    }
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
