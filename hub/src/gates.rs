//! How many connections the hub holds: open ones and, of them, those still
//! in the handshake. The accept loop asks for a [`Pass`]; a connection over
//! the limits is told so and closed without a task of its own.

use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;

use bytes::BytesMut;
use oberon_protocol::control::{HelloReply, RefuseReason};
use tokio::net::TcpStream;

use crate::HubConfig;

/// Counts of open connections and of those still in the handshake.
#[derive(Debug, Default)]
pub(crate) struct Gates {
    open: AtomicUsize,
    handshaking: AtomicUsize,
    turned_away: AtomicU64,
}

impl Gates {
    /// A pass for one more connection, if the limits allow it.
    pub(crate) fn admit(self: &Arc<Self>, config: &HubConfig) -> Option<Pass> {
        if self.open.load(Ordering::Acquire) >= config.max_connections
            || self.handshaking.load(Ordering::Acquire) >= config.max_handshakes
        {
            return None;
        }
        self.open.fetch_add(1, Ordering::AcqRel);
        self.handshaking.fetch_add(1, Ordering::AcqRel);
        Some(Pass {
            gates: self.clone(),
            handshaking: true,
        })
    }
}

/// One admitted connection; gives its places back when dropped.
pub(crate) struct Pass {
    gates: Arc<Gates>,
    handshaking: bool,
}

impl Pass {
    pub(crate) fn handshake_done(&mut self) {
        if std::mem::take(&mut self.handshaking) {
            self.gates.handshaking.fetch_sub(1, Ordering::AcqRel);
        }
    }
}

impl Drop for Pass {
    fn drop(&mut self) {
        self.handshake_done();
        self.gates.open.fetch_sub(1, Ordering::AcqRel);
    }
}

/// Closes a connection over the limits, telling it why if the socket takes
/// the refusal at once (never waiting on it).
pub(crate) fn turn_away(stream: TcpStream, peer: SocketAddr, gates: &Gates) {
    let n = gates.turned_away.fetch_add(1, Ordering::AcqRel) + 1;
    if n.is_power_of_two() {
        tracing::warn!(%peer, "turned away (connection #{n} over the limits): the hub is full");
    }
    let mut out = BytesMut::new();
    let refusal = HelloReply::Refused {
        reason: RefuseReason::BadHello,
        message: "the hub has too many connections (or handshakes) open; try later".into(),
    };
    if refusal.encode(&mut out).is_ok() {
        let _ = stream.try_write(&out);
    }
}
