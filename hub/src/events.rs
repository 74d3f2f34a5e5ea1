//! The router's vocabulary: what links and the zenoh bridge tell the router
//! ([`Event`]) and what the router tells the bridge ([`BridgeCommand`]).
//! Everything that talks to the router imports this module, never the
//! router itself, so no two files import each other.

use std::sync::atomic::AtomicU64;
use std::sync::Arc;

use oberon_protocol::control::{Hello, RefuseReason};
use tokio::sync::{mpsc, oneshot};

use crate::queue::LinkQueue;
use crate::table::LinkId;

/// What link tasks tell the router.
#[derive(Debug)]
pub(crate) enum Event {
    Join {
        hello: Hello,
        address: String,
        queue: Arc<LinkQueue>,
        /// The link's ping timeout in ms, which the router may change
        /// when the client asks (`Control::PingTimeout`).
        ping_timeout: Arc<AtomicU64>,
        reply: oneshot::Sender<Result<LinkId, (RefuseReason, String)>>,
    },
    Leave {
        link: LinkId,
        reason: String,
        /// A protocol error, kept in the status window's incidents.
        incident: bool,
    },
    /// The zenoh bridge saw a process appear or go on the zenoh side.
    RemoteJoined {
        name: String,
    },
    RemoteLeft {
        name: String,
    },
}

/// The router's end of the zenoh bridge.
#[derive(Debug)]
pub(crate) struct BridgeEnd {
    pub queue: Arc<LinkQueue>,
    pub commands: mpsc::UnboundedSender<BridgeCommand>,
}

/// The router's link id for the bridge (real links start at 1).
pub(crate) const BRIDGE_LINK: LinkId = 0;

/// From the router: local processes to announce or withdraw.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum BridgeCommand {
    Declare(String),
    Undeclare(String),
}
