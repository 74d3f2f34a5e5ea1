//! The message header: routing information in front of every payload.

use serde::{Deserialize, Serialize};

use crate::names::{is_message_name, is_process_name};

/// A header borrowed from a received frame: decoding it allocates nothing.
/// Field order is the wire order and must match [`Header`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct HeaderRef<'a> {
    /// Message name, `[A-Z0-9_]{1,64}`.
    #[serde(borrow)]
    pub name: &'a str,
    /// Sending process, `[a-z0-9_-]{1,32}`.
    #[serde(borrow)]
    pub source: &'a str,
    /// `None` for a broadcast, else the one receiving process.
    #[serde(borrow)]
    pub dest: Option<&'a str>,
    /// Per-source sequence number.
    pub seq: u64,
    /// Nanoseconds since the UNIX epoch, on the source's clock.
    pub stamp: u64,
    /// Schema id of the payload type (see [`crate::schema_id`]).
    pub schema: u32,
}

impl HeaderRef<'static> {
    /// No header: what a frame whose header was checked on arrival reads as
    /// should it not decode after all.
    pub const NONE: HeaderRef<'static> = HeaderRef {
        name: "",
        source: "",
        dest: None,
        seq: 0,
        stamp: 0,
        schema: 0,
    };
}

/// An owned header, for messages handed to application code.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Header {
    pub name: String,
    pub source: String,
    pub dest: Option<String>,
    pub seq: u64,
    pub stamp: u64,
    pub schema: u32,
}

/// What is wrong with a header's fields.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum HeaderError {
    #[error("bad message name {0:?}: must be [A-Z0-9_]{{1,64}}")]
    Name(String),
    #[error("bad source name {0:?}: must be [a-z0-9_-]{{1,32}}")]
    Source(String),
    #[error("bad destination name {0:?}: must be [a-z0-9_-]{{1,32}}")]
    Dest(String),
}

impl<'a> HeaderRef<'a> {
    /// Checks every name field against its grammar.
    pub fn validate(&self) -> Result<(), HeaderError> {
        if !is_message_name(self.name) {
            return Err(HeaderError::Name(self.name.to_owned()));
        }
        if !is_process_name(self.source) {
            return Err(HeaderError::Source(self.source.to_owned()));
        }
        if let Some(dest) = self.dest {
            if !is_process_name(dest) {
                return Err(HeaderError::Dest(dest.to_owned()));
            }
        }
        Ok(())
    }

    pub fn to_owned_header(&self) -> Header {
        Header {
            name: self.name.to_owned(),
            source: self.source.to_owned(),
            dest: self.dest.map(str::to_owned),
            seq: self.seq,
            stamp: self.stamp,
            schema: self.schema,
        }
    }
}

impl Header {
    pub fn as_ref(&self) -> HeaderRef<'_> {
        HeaderRef {
            name: &self.name,
            source: &self.source,
            dest: self.dest.as_deref(),
            seq: self.seq,
            stamp: self.stamp,
            schema: self.schema,
        }
    }

    pub fn is_broadcast(&self) -> bool {
        self.dest.is_none()
    }
}

/// Nanoseconds since the UNIX epoch now, the stamp of a new message.
pub fn now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}
