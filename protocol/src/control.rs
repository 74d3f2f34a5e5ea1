//! Control frames and the handshake (docs/wire-protocol.md).

use bytes::BytesMut;
use serde::{Deserialize, Serialize};

use crate::codec::{self, CodecError};
use crate::frame::{self, Frame};

/// First bytes of every handshake record.
pub const MAGIC: [u8; 4] = *b"OBRN";
/// The protocol this build speaks: 2 since the fixed-int layout
/// (`codec`); a peer of another version is refused at the handshake.
pub const PROTOCOL_VERSION: u16 = 2;
/// Largest handshake frame the hub reads: far below the data frame limit,
/// so a peer that has not yet authenticated cannot make it hold memory.
pub const MAX_HELLO_FRAME: usize = 4096;
/// Longest software version string in a `Hello`.
pub const MAX_VERSION_LEN: usize = 64;
/// Longest token in a `Hello`.
pub const MAX_TOKEN_LEN: usize = 256;

/// What the hub does when a receiver's queue is full.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Overflow {
    /// Drop the oldest queued frames (the default: fresh data wins).
    #[default]
    DropOldest,
    /// Drop the frame that does not fit.
    DropNewest,
}

/// The client's opening record. On the wire: `MAGIC`, u16 LE protocol, then
/// this body, so that any hub can check magic and version before decoding.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Hello {
    pub name: String,
    /// Software version of the client, for the hub's status.
    pub version: String,
    pub token: Option<String>,
    /// May send under other processes' names (playback).
    pub replay: bool,
    /// Receive queue the client asks for: frames and bytes.
    pub queue_frames: u32,
    pub queue_bytes: u64,
    pub overflow: Overflow,
}

/// Why the hub refused a client.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum RefuseReason {
    NameInUse,
    BadName,
    /// The client speaks `client`, the hub `hub`.
    ProtocolMismatch {
        client: u16,
        hub: u16,
    },
    AuthFailed,
    BadHello,
}

/// The hub's answer to a `Hello`, framed the same way (magic, version, body).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum HelloReply {
    Welcome {
        hub_version: String,
        max_frame: u32,
        ping_interval_ms: u32,
    },
    Refused {
        reason: RefuseReason,
        message: String,
    },
}

/// Control frames exchanged after the handshake.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub enum Control {
    Subscribe {
        id: u32,
        name: String,
        source: String,
    },
    Unsubscribe {
        id: u32,
    },
    /// Asks the hub for a HUB_STATUS sent to the requester.
    StatusRequest,
    Ping {
        nonce: u64,
    },
    Pong {
        nonce: u64,
    },
    /// From the hub: a message the sender sent could not be delivered.
    DeliveryError {
        seq: u64,
        dest: String,
        reason: String,
    },
    /// From the hub: this many frames for you were dropped since the last notice.
    Dropped {
        count: u64,
    },
    /// From a client: how long the hub may hear nothing from it before it
    /// closes the link (a short stall then costs no queue). From the hub:
    /// the timeout granted, the request clamped to the hub's bounds.
    PingTimeout {
        ms: u32,
    },
    /// From the hub, right after the welcome: when this process's previous
    /// link closed (`at`, ns since the epoch), `count` frames queued for it
    /// were discarded undelivered (and never announced by `Dropped`).
    Discarded {
        count: u64,
        at: u64,
    },
}

/// Why a handshake record was not accepted.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum HandshakeError {
    #[error("expected a handshake control frame, got a message")]
    NotControl,
    #[error("bad magic {0:02x?}: the peer does not speak the OberonSuite protocol")]
    BadMagic(Vec<u8>),
    #[error("peer speaks protocol {peer}, this side {ours}")]
    Version { peer: u16, ours: u16 },
    #[error(transparent)]
    Codec(#[from] CodecError),
}

impl Control {
    pub fn encode(&self, out: &mut BytesMut) -> Result<(), CodecError> {
        frame::encode_control_with(out, &[], self)
    }

    pub fn decode(frame: &Frame) -> Result<Control, CodecError> {
        codec::decode_exact(frame.payload(), "control frame")
    }
}

fn handshake_prefix() -> [u8; 6] {
    let v = PROTOCOL_VERSION.to_le_bytes();
    [MAGIC[0], MAGIC[1], MAGIC[2], MAGIC[3], v[0], v[1]]
}

/// Checks magic and version of a handshake frame; returns the body bytes.
/// The version in the error lets each side say who must upgrade.
fn handshake_body(frame: &Frame) -> Result<&[u8], HandshakeError> {
    if !frame.is_control() {
        return Err(HandshakeError::NotControl);
    }
    let payload = frame.payload();
    if payload.len() < 6 || payload[..4] != MAGIC {
        return Err(HandshakeError::BadMagic(
            payload.iter().take(4).copied().collect(),
        ));
    }
    let peer = u16::from_le_bytes([payload[4], payload[5]]);
    if peer != PROTOCOL_VERSION {
        return Err(HandshakeError::Version {
            peer,
            ours: PROTOCOL_VERSION,
        });
    }
    Ok(&payload[6..])
}

impl Hello {
    pub fn encode(&self, out: &mut BytesMut) -> Result<(), CodecError> {
        frame::encode_control_with(out, &handshake_prefix(), self)
    }

    pub fn decode(frame: &Frame) -> Result<Hello, HandshakeError> {
        Ok(codec::decode_exact(handshake_body(frame)?, "hello")?)
    }
}

impl HelloReply {
    pub fn encode(&self, out: &mut BytesMut) -> Result<(), CodecError> {
        frame::encode_control_with(out, &handshake_prefix(), self)
    }

    pub fn decode(frame: &Frame) -> Result<HelloReply, HandshakeError> {
        Ok(codec::decode_exact(handshake_body(frame)?, "hello reply")?)
    }
}

/// Encodes a handshake frame with an arbitrary version, to test mismatches.
#[doc(hidden)]
pub fn encode_hello_with_version(
    out: &mut BytesMut,
    hello: &Hello,
    version: u16,
) -> Result<(), CodecError> {
    let v = version.to_le_bytes();
    frame::encode_control_with(
        out,
        &[MAGIC[0], MAGIC[1], MAGIC[2], MAGIC[3], v[0], v[1]],
        hello,
    )
}
