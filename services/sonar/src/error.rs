//! Error types shared by the codecs and the decoder.

use thiserror::Error;

/// Why a stretch of bytes could not be decoded. Offsets are relative to the
/// start of the candidate frame.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum FrameError {
    #[error("no frame header")]
    NoHeader,
    #[error("bad header byte {byte:#04x} at frame offset {at}")]
    BadHeader { at: usize, byte: u8 },
    #[error("hex length field is not 4 ASCII hex digits")]
    BadHexLength,
    #[error("hex length {hex} disagrees with binary length {bin}")]
    LengthMismatch { hex: u16, bin: u16 },
    #[error("length {len} is below the minimum {min}")]
    TooShort { len: usize, min: usize },
    #[error("length {len} exceeds the maximum {max}")]
    TooLong { len: usize, max: usize },
    #[error("expected terminator {expected:#04x} at frame offset {at}, found {found:#04x}")]
    BadTerminator { at: usize, expected: u8, found: u8 },
    #[error("7-bit field at frame offset {at} has its top bit set ({byte:#04x})")]
    BadPacking { at: usize, byte: u8 },
    #[error("mtHeadData says {dbytes} data bytes but the packet holds {available}")]
    HeadDataLength { dbytes: usize, available: usize },
    #[error("frame truncated after {have} bytes")]
    Truncated { have: usize },
    #[error("{len} trailing bytes after the frame")]
    Trailing { len: usize },
}

/// A value that cannot be put on the wire.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum EncodeError {
    #[error("{field} = {value} is out of range ({allowed})")]
    OutOfRange {
        field: &'static str,
        value: u64,
        allowed: &'static str,
    },
    #[error("{what} too long: {len}, maximum {max}")]
    TooLong {
        what: &'static str,
        len: usize,
        max: usize,
    },
}

/// A configuration value that cannot be used; `key` is the mission-file key.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("sonar config: {key}: {reason}")]
pub struct ConfigError {
    pub key: &'static str,
    pub reason: String,
}

impl ConfigError {
    pub(crate) fn new(key: &'static str, reason: impl Into<String>) -> Self {
        Self {
            key,
            reason: reason.into(),
        }
    }
}
