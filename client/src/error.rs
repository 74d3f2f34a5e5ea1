//! Errors of the Comms client. Each names the process and the message.

use oberon_protocol::codec::CodecError;
use oberon_protocol::control::RefuseReason;

/// Joining the hub failed.
#[derive(Debug, thiserror::Error)]
pub enum ConnectError {
    #[error("{name}: cannot reach the hub at {hub}")]
    Io {
        name: String,
        hub: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{name}: the hub at {hub} refused us: {message}")]
    Refused {
        name: String,
        hub: String,
        reason: RefuseReason,
        message: String,
    },
    #[error("{name}: handshake with the hub at {hub} failed: {reason}")]
    Handshake {
        name: String,
        hub: String,
        reason: String,
    },
    /// The peer answered with bytes no hub sends: `what` says what it
    /// looks like (an HTTP server, TLS, SSH, text or binary garbage).
    #[error("{name}: {hub} is not an OberonSuite hub: it answered like {what}")]
    NotAHub {
        name: String,
        hub: String,
        what: String,
    },
    #[error("{name}: no handshake answer from the hub at {hub} within {secs} s")]
    Timeout {
        name: String,
        hub: String,
        secs: u64,
    },
    /// TLS with the hub failed; `reason` says why in plain words.
    #[error("{name}: TLS with the hub at {hub} failed: {reason}")]
    Tls {
        name: String,
        hub: String,
        reason: String,
    },
    /// The TLS files or settings cannot be used.
    #[error("{name}: TLS settings for the hub at {hub}")]
    TlsSetup {
        name: String,
        hub: String,
        #[source]
        source: crate::pem::TlsError,
    },
    #[error("bad process name {0:?}: must be [a-z0-9_-]{{1,32}}")]
    BadName(String),
}

/// Sending a message failed.
#[derive(Debug, thiserror::Error)]
pub enum PublishError {
    #[error("{process}: cannot send {name}: the connection is closed")]
    Closed { process: String, name: String },
    #[error("{process}: cannot encode {name}")]
    Encode {
        process: String,
        name: String,
        #[source]
        source: CodecError,
    },
    #[error("{process}: bad destination {dest:?} for {name}")]
    BadDest {
        process: String,
        name: String,
        dest: String,
    },
    #[error("{process}: bad message name {name:?}")]
    BadName { process: String, name: String },
}

/// A received frame could not be turned into the subscribed type.
#[derive(Debug, thiserror::Error, Clone, PartialEq, Eq)]
pub enum RecvError {
    #[error("{process}: {name} from {source_name} has schema {got:#010x}, expected {expected:#010x} ({type_name})")]
    SchemaMismatch {
        process: String,
        name: String,
        source_name: String,
        expected: u32,
        got: u32,
        type_name: &'static str,
    },
    #[error("{process}: cannot decode {name} from {source_name}: {reason}")]
    Decode {
        process: String,
        name: String,
        source_name: String,
        reason: String,
    },
    #[error("{process}: bad filter {glob:?}: globs are 1-64 of [A-Za-z0-9_-*?]")]
    BadFilter { process: String, glob: String },
}
