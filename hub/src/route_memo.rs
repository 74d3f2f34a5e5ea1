//! What the router decided for a link's last header names, reused while a
//! link repeats those names (a flood, a ping-pong) and nothing the decision
//! read has changed: the routing table, the processes connected here and
//! those on the zenoh side. A repeat then costs one compare of the names
//! bytes: no header decode, no name checks, no table lookup.

use std::sync::Arc;

use oberon_protocol::codec::CodecError;
use oberon_protocol::frame::Frame;
use oberon_protocol::header_memo::HeaderMemo;
use oberon_protocol::HeaderRef;

use crate::table::LinkId;

/// Where a frame whose checks passed goes.
#[derive(Debug, Clone)]
pub(crate) enum Decision {
    /// To one link (a process here, or the bridge for one on the zenoh side).
    To(LinkId),
    /// Broadcast: every receiver but the sender, and the bridge if `bridged`.
    Receivers {
        receivers: Arc<[LinkId]>,
        bridged: bool,
    },
    /// Nowhere: a direct frame from zenoh for another hub's process.
    Nowhere,
}

/// The state a decision read, as version counters: a decision taken under
/// other versions is not reused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Versions {
    pub table: u64,
    pub processes: u64,
}

#[derive(Debug, Default)]
pub(crate) struct RouteMemo {
    header: HeaderMemo,
    decided: Option<(Versions, Decision)>,
}

impl RouteMemo {
    /// Decodes `frame`'s header; with it, the decision kept for its names
    /// when they repeat the last header's and `now` is the version it was
    /// taken under. A frame with new names drops the kept decision.
    pub(crate) fn header(
        &mut self,
        frame: &Frame,
        now: Versions,
    ) -> Result<(HeaderRef<'_>, Option<Decision>), CodecError> {
        let (header, same) = self.header.header(frame)?;
        if !same {
            self.decided = None;
        }
        let kept = match &self.decided {
            Some((at, decision)) if *at == now => Some(decision.clone()),
            _ => None,
        };
        Ok((header, kept))
    }

    /// Keeps `decision` for the current names, taken under `at`.
    pub(crate) fn keep(&mut self, at: Versions, decision: Decision) {
        self.decided = Some((at, decision));
    }

    /// The next frame is decoded and decided in full (its names failed a
    /// check: an equal header must fail it again).
    pub(crate) fn forget(&mut self) {
        self.header.forget();
        self.decided = None;
    }
}
