//! The router: every routing table and counter, behind one lock. A link's
//! reader routes the frames it read itself, under the lock (no hop to
//! another task on the latency path); joins, leaves, the bridge's frames
//! and the tick come through the event task (`run`). Nothing here waits
//! on a receiver, and the lock is never held across an await.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use bytes::BytesMut;
use oberon_protocol::control::{Control, Hello, RefuseReason};
use oberon_protocol::frame::{self, Frame};
use oberon_protocol::glob::is_valid_glob;
use oberon_protocol::names::HUB_SOURCE;
use oberon_protocol::payloads::{
    HubProcessJoined, HubProcessLeft, HubStatus, LinkIncident, ProcessStatus, SubscriptionInfo,
    HUB_PROCESS_JOINED, HUB_PROCESS_LEFT, HUB_STATUS,
};
use oberon_protocol::{now_ns, HeaderRef, Payload, Topic};
use tokio::sync::mpsc;

use crate::events::{BridgeCommand, BridgeEnd, Event, BRIDGE_LINK};
use crate::fasthash::FastMap;
use crate::queue::LinkQueue;
use crate::route_memo::{Decision, RouteMemo, Versions};
use crate::status::{Counters, RateWindow, StatusBudget};
use crate::table::{Filter, LinkId, RoutingTable};
use crate::{HubConfig, ReplayRule, MIN_PING_TIMEOUT};

#[derive(Debug)]
struct LinkState {
    name: String,
    address: String,
    version: String,
    since: u64,
    replay: bool,
    queue: Arc<LinkQueue>,
    counters: Counters,
    window: RateWindow,
    /// Subscriptions refused for the per-process limit.
    refused_subscriptions: u64,
    /// The link's ping timeout in ms, shared with its reader.
    ping_timeout: Arc<AtomicU64>,
    /// Drops of earlier links under this name (see `Lost`), so that the
    /// status's count survives a reconnect.
    earlier_drops: u64,
    /// What routing decided for this link's last header names.
    route_memo: RouteMemo,
}

/// What a closed link under a name lost, kept until that name joins again.
#[derive(Debug, Clone, Copy)]
struct Lost {
    /// Frames discarded at the close plus drops never announced.
    unannounced: u64,
    /// All the drops of that link, for the status.
    drops: u64,
    at: u64,
}

/// Names whose losses are kept for a reconnect, at most (oldest go first).
const LOST_KEPT: usize = 1024;

const INCIDENTS_KEPT: usize = 16;
/// How often the hub pings every link and publishes HUB_STATUS.
pub(crate) const TICK: Duration = Duration::from_secs(1);

/// The router as the link readers and the event task share it. Every
/// holder locks it for one batch and never across an await.
pub(crate) type Shared = Arc<Mutex<Router>>;

pub(crate) fn lock(router: &Shared) -> MutexGuard<'_, Router> {
    router.lock().unwrap_or_else(|p| p.into_inner())
}

/// Serves the events that are not a link's frames (joins, leaves, the
/// bridge) and the tick, until `shutdown` or every sender is gone.
pub(crate) async fn run(
    router: Shared,
    mut events: mpsc::Receiver<Event>,
    shutdown: impl std::future::Future<Output = ()>,
) {
    let mut tick = tokio::time::interval(TICK);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    let mut batch = Vec::with_capacity(64);
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            n = events.recv_many(&mut batch, 64) => {
                if n == 0 {
                    break;
                }
                let mut r = lock(&router);
                for event in batch.drain(..) {
                    r.handle(event);
                }
                r.flush_touched();
            }
            _ = tick.tick() => {
                let mut r = lock(&router);
                r.tick();
                r.flush_touched();
            }
            _ = &mut shutdown => break,
        }
    }
    for link in lock(&router).links.values() {
        link.queue.close("hub shutting down");
    }
}

#[derive(Debug)]
pub(crate) struct Router {
    links: FastMap<LinkId, LinkState>,
    by_name: FastMap<String, LinkId>,
    table: RoutingTable,
    next_link: LinkId,
    seq: u64,
    frames_routed: u64,
    incidents: VecDeque<LinkIncident>,
    started: u64,
    listen: String,
    scratch: BytesMut,
    /// Queues to flush at the end of the current batch.
    touched: Vec<Arc<LinkQueue>>,
    bridge: Option<mpsc::UnboundedSender<BridgeCommand>>,
    /// Processes on the zenoh side: name -> since.
    remote: FastMap<String, u64>,
    /// Counts changes of `by_name` and `remote`, which routing decisions read.
    processes_version: u64,
    /// Losses of closed links by process name, told on reconnect.
    lost: FastMap<String, Lost>,
    config: Arc<HubConfig>,
}

/// Queues `frame` for link `to` and counts it (a free function so that the
/// broadcast loop can borrow the routing table and the links apart).
fn deliver(
    links: &mut FastMap<LinkId, LinkState>,
    touched: &mut Vec<Arc<LinkQueue>>,
    to: LinkId,
    frame: &Frame,
) {
    if let Some(link) = links.get_mut(&to) {
        if link.queue.push(frame.as_bytes().clone()).schedule_flush {
            touched.push(link.queue.clone());
        }
        link.counters.msgs_out += 1;
        link.counters.bytes_out += frame.wire_len() as u64;
    }
}

impl Router {
    pub(crate) fn new(listen: String, bridge: Option<BridgeEnd>, config: Arc<HubConfig>) -> Router {
        let mut router = Router {
            links: FastMap::default(),
            by_name: FastMap::default(),
            table: RoutingTable::new(),
            next_link: 1,
            seq: 0,
            frames_routed: 0,
            incidents: VecDeque::new(),
            started: now_ns(),
            listen,
            scratch: BytesMut::new(),
            touched: Vec::new(),
            bridge: None,
            remote: FastMap::default(),
            processes_version: 0,
            lost: FastMap::default(),
            config,
        };
        if let Some(end) = bridge {
            // The bridge is a link that may carry any source but is no process.
            router.links.insert(
                BRIDGE_LINK,
                LinkState {
                    name: "zenoh".into(),
                    address: "zenoh".into(),
                    version: String::new(),
                    since: now_ns(),
                    replay: true,
                    queue: end.queue,
                    counters: Counters::default(),
                    window: RateWindow::starting(Instant::now()),
                    refused_subscriptions: 0,
                    ping_timeout: Arc::new(AtomicU64::new(0)),
                    earlier_drops: 0,
                    route_memo: RouteMemo::default(),
                },
            );
            router.bridge = Some(end.commands);
        }
        router
    }

    fn tell_bridge(&self, command: BridgeCommand) {
        if let Some(bridge) = &self.bridge {
            let _ = bridge.send(command);
        }
    }

    fn remote_joined(&mut self, name: String) {
        if self.by_name.contains_key(&name) || self.remote.contains_key(&name) {
            return;
        }
        let since = now_ns();
        tracing::info!(process = %name, "joined on the zenoh side");
        self.remote.insert(name.clone(), since);
        self.processes_version += 1;
        let joined = HubProcessJoined {
            name,
            address: "zenoh".into(),
            version: String::new(),
            since,
            replay: false,
        };
        self.publish(&HUB_PROCESS_JOINED, None, &joined);
    }

    fn remote_left(&mut self, name: String) {
        if self.remote.remove(&name).is_some() {
            self.processes_version += 1;
            tracing::info!(process = %name, "left on the zenoh side");
            let left = HubProcessLeft {
                name,
                address: "zenoh".into(),
                reason: "liveliness token withdrawn".into(),
            };
            self.publish(&HUB_PROCESS_LEFT, None, &left);
        }
    }

    /// Routes what a link's reader cut out of its buffer; the reader calls
    /// this under the lock, then [`flush_touched`](Self::flush_touched)
    /// once it has nothing more to read at once, so a frame reaches its
    /// receivers' sockets in the task that read it.
    pub(crate) fn frames(&mut self, link: LinkId, frames: impl Iterator<Item = Frame>) {
        for frame in frames {
            if !self.frame(link, frame) {
                break;
            }
        }
    }

    /// One frame of `link`; false once the link is gone.
    fn frame(&mut self, link: LinkId, frame: Frame) -> bool {
        if !self.links.contains_key(&link) {
            return false;
        }
        if frame.is_control() {
            self.control(link, &frame);
        } else {
            self.route(link, frame);
        }
        true
    }

    #[cfg(any(test, feature = "bench-harness"))]
    pub(crate) fn join_for_harness(
        &mut self,
        hello: Hello,
        address: String,
        queue: Arc<LinkQueue>,
    ) -> Result<LinkId, (RefuseReason, String)> {
        self.join(hello, address, queue, Arc::new(AtomicU64::new(0)))
    }

    #[cfg(any(test, feature = "bench-harness"))]
    pub(crate) fn frames_for_harness(&mut self, link: LinkId, frames: Vec<Frame>) {
        self.frames(link, frames.into_iter());
    }

    pub(crate) fn handle(&mut self, event: Event) {
        match event {
            Event::Join {
                hello,
                address,
                queue,
                ping_timeout,
                reply,
            } => {
                let _ = reply.send(self.join(hello, address, queue, ping_timeout));
            }
            Event::Leave {
                link,
                reason,
                incident,
            } => self.close_link(link, &reason, incident),
            Event::RemoteJoined { name } => self.remote_joined(name),
            Event::RemoteLeft { name } => self.remote_left(name),
        }
    }

    fn join(
        &mut self,
        hello: Hello,
        address: String,
        queue: Arc<LinkQueue>,
        ping_timeout: Arc<AtomicU64>,
    ) -> Result<LinkId, (RefuseReason, String)> {
        if let Some(existing) = self
            .by_name
            .get(&hello.name)
            .and_then(|id| self.links.get(id))
        {
            return Err((
                RefuseReason::NameInUse,
                format!(
                    "a process named {:?} is already connected from {}",
                    hello.name, existing.address
                ),
            ));
        }
        let id = self.next_link;
        self.next_link += 1;
        let since = now_ns();
        let joined = HubProcessJoined {
            name: hello.name.clone(),
            address: address.clone(),
            version: hello.version.clone(),
            since,
            replay: hello.replay,
        };
        tracing::info!(process = %hello.name, %address, replay = hello.replay, "joined");
        let lost = self.lost.remove(&hello.name);
        self.by_name.insert(hello.name.clone(), id);
        self.processes_version += 1;
        self.tell_bridge(BridgeCommand::Declare(hello.name.clone()));
        self.links.insert(
            id,
            LinkState {
                name: hello.name,
                address,
                version: hello.version,
                since,
                replay: hello.replay,
                queue,
                counters: Counters::default(),
                window: RateWindow::starting(Instant::now()),
                refused_subscriptions: 0,
                ping_timeout,
                earlier_drops: lost.map_or(0, |l| l.drops),
                route_memo: RouteMemo::default(),
            },
        );
        // First on the new link: what the last one lost untold.
        if let Some(lost) = lost.filter(|l| l.unannounced > 0) {
            let notice = Control::Discarded {
                count: lost.unannounced,
                at: lost.at,
            };
            self.push_control(id, &notice);
        }
        self.publish(&HUB_PROCESS_JOINED, None, &joined);
        Ok(id)
    }

    fn close_link(&mut self, link: LinkId, reason: &str, incident: bool) {
        let Some(state) = self.links.remove(&link) else {
            return;
        };
        self.by_name.remove(&state.name);
        self.processes_version += 1;
        self.tell_bridge(BridgeCommand::Undeclare(state.name.clone()));
        self.table.remove_link(link);
        state.queue.close(reason);
        let (discarded, unannounced) = (state.queue.discarded(), state.queue.unannounced());
        let drops = state.earlier_drops + state.queue.dropped_total() + discarded;
        let reason = if discarded + unannounced > 0 {
            self.remember_lost(&state.name, discarded + unannounced, drops);
            format!(
                "{reason}; {discarded} queued frames discarded, {unannounced} drops unannounced"
            )
        } else {
            reason.to_owned()
        };
        if incident || discarded + unannounced > 0 {
            tracing::warn!(process = %state.name, address = %state.address, "link closed: {reason}");
            self.incident(&state.name, &state.address, &reason);
        } else {
            tracing::info!(process = %state.name, address = %state.address, "left: {reason}");
        }
        let left = HubProcessLeft {
            name: state.name,
            address: state.address,
            reason,
        };
        self.publish(&HUB_PROCESS_LEFT, None, &left);
    }

    /// Keeps a closed link's losses for its name's next join.
    fn remember_lost(&mut self, name: &str, unannounced: u64, drops: u64) {
        if self.lost.len() >= LOST_KEPT && !self.lost.contains_key(name) {
            let oldest = self
                .lost
                .iter()
                .min_by_key(|(_, l)| l.at)
                .map(|(n, _)| n.clone());
            if let Some(oldest) = oldest {
                self.lost.remove(&oldest);
            }
        }
        let entry = self.lost.entry(name.to_owned()).or_insert(Lost {
            unannounced: 0,
            drops: 0,
            at: 0,
        });
        entry.unannounced += unannounced;
        entry.drops = drops;
        entry.at = now_ns();
    }

    fn incident(&mut self, process: &str, address: &str, reason: &str) {
        if self.incidents.len() == INCIDENTS_KEPT {
            self.incidents.pop_front();
        }
        self.incidents.push_back(LinkIncident {
            at: now_ns(),
            process: process.to_owned(),
            address: address.to_owned(),
            reason: reason.to_owned(),
        });
    }

    pub(crate) fn flush_touched(&mut self) {
        for queue in self.touched.drain(..) {
            queue.flush_now();
        }
    }

    fn push(&mut self, to: LinkId, bytes: bytes::Bytes) {
        if let Some(link) = self.links.get(&to) {
            if link.queue.push(bytes).schedule_flush {
                self.touched.push(link.queue.clone());
            }
        }
    }

    fn deliver(&mut self, to: LinkId, frame: &Frame) {
        deliver(&mut self.links, &mut self.touched, to, frame);
    }

    fn delivery_error(&mut self, to: LinkId, seq: u64, dest: &str, reason: String) {
        let control = Control::DeliveryError {
            seq,
            dest: dest.to_owned(),
            reason,
        };
        self.push_control(to, &control);
    }

    fn push_control(&mut self, to: LinkId, control: &Control) {
        self.scratch.clear();
        if control.encode(&mut self.scratch).is_ok() {
            let bytes = self.scratch.split().freeze();
            self.push(to, bytes);
        }
    }

    /// The per-frame path: decode the header in place, check it, fan out
    /// one shared buffer. The sender's memo keeps what was decided for its
    /// last header names, so a repeat skips the decode, checks and lookup.
    fn route(&mut self, from: LinkId, frame: Frame) {
        let Some(sender) = self.links.get_mut(&from) else {
            return;
        };
        let mut memo = std::mem::take(&mut sender.route_memo);
        self.route_with(from, &frame, &mut memo);
        if let Some(sender) = self.links.get_mut(&from) {
            sender.route_memo = memo;
        }
    }

    fn versions(&self) -> Versions {
        Versions {
            table: self.table.version(),
            processes: self.processes_version,
        }
    }

    fn route_with(&mut self, from: LinkId, frame: &Frame, memo: &mut RouteMemo) {
        let now = self.versions();
        let (header, kept) = match memo.header(frame, now) {
            Ok(h) => h,
            Err(e) => return self.close_link(from, &format!("malformed header: {e}"), true),
        };
        if kept.is_none() {
            if let Err(e) = header.validate() {
                return self.close_link(from, &format!("malformed header: {e}"), true);
            }
        }
        let Some(sender) = self.links.get_mut(&from) else {
            return;
        };
        sender.counters.msgs_in += 1;
        sender.counters.bytes_in += frame.wire_len() as u64;
        let decision = match kept {
            Some(decision) => decision,
            None => match self.decide(from, &header) {
                Ok(decision) => {
                    memo.keep(now, decision.clone());
                    decision
                }
                Err((dest, reason)) => {
                    let seq = header.seq;
                    memo.forget();
                    return self.delivery_error(from, seq, &dest, reason);
                }
            },
        };
        self.frames_routed += 1;
        match decision {
            Decision::To(to) => self.deliver(to, frame),
            Decision::Nowhere => {}
            Decision::Receivers { receivers, bridged } => {
                for &to in receivers.iter() {
                    if to != from {
                        deliver(&mut self.links, &mut self.touched, to, frame);
                    }
                }
                if bridged {
                    self.deliver(BRIDGE_LINK, frame);
                }
            }
        }
    }

    /// Where a valid header from `from` goes, or the delivery error's
    /// destination and reason: the sender may not use this source, or no
    /// process has the destination's name.
    fn decide(&mut self, from: LinkId, header: &HeaderRef) -> Result<Decision, (String, String)> {
        let dest_or_all = || header.dest.unwrap_or("*").to_owned();
        let Some(sender) = self.links.get(&from) else {
            return Ok(Decision::Nowhere);
        };
        if header.source != sender.name && (!sender.replay || header.source == HUB_SOURCE) {
            let reason = format!(
                "{} may not send {} as {:?}: only a replay connection sends under other names",
                sender.name, header.name, header.source
            );
            return Err((dest_or_all(), reason));
        }
        // The bridge carries the zenoh side's own processes: not a replay.
        if header.source != sender.name
            && from != BRIDGE_LINK
            && self.config.replay != ReplayRule::Live
            && (self.by_name.contains_key(header.source) || self.remote.contains_key(header.source))
        {
            let reason = format!(
                "{} may not replay {} as {:?}: {:?} is live on this hub (start the hub with --replay live to allow it)",
                sender.name, header.name, header.source, header.source
            );
            return Err((dest_or_all(), reason));
        }
        // Frames from zenoh are delivered here and never sent back to it.
        let from_zenoh = from == BRIDGE_LINK;
        let bridged = self.bridge.is_some() && !from_zenoh;
        Ok(match header.dest {
            Some(dest) => match self.by_name.get(dest) {
                Some(&to) => Decision::To(to),
                None if from_zenoh => Decision::Nowhere, // for another hub's process
                None if bridged && self.remote.contains_key(dest) => Decision::To(BRIDGE_LINK),
                None => {
                    let reason = format!("no process named {dest:?} is connected");
                    return Err((dest.to_owned(), reason));
                }
            },
            None => Decision::Receivers {
                receivers: self.table.receivers(header.name, header.source),
                bridged,
            },
        })
    }

    fn control(&mut self, from: LinkId, frame: &Frame) {
        let control = match Control::decode(frame) {
            Ok(c) => c,
            Err(e) => return self.close_link(from, &format!("malformed control frame: {e}"), true),
        };
        match control {
            Control::Subscribe { id, name, source } => {
                if !is_valid_glob(&name) || !is_valid_glob(&source) {
                    let reason = format!("bad filter {name:?} from {source:?}");
                    return self.delivery_error(from, 0, HUB_SOURCE, reason);
                }
                let held = self.table.filters(from);
                let limit = self.config.max_subscriptions;
                if held.len() >= limit && !held.iter().any(|f| f.id == id) {
                    return self.refuse_subscription(from, &name, &source);
                }
                self.table.subscribe(from, Filter { id, name, source });
            }
            Control::Unsubscribe { id } => self.table.unsubscribe(from, id),
            Control::StatusRequest => {
                if let Some(name) = self.links.get(&from).map(|l| l.name.clone()) {
                    let status = self.status();
                    self.publish(&HUB_STATUS, Some(&name), &status);
                }
            }
            Control::Ping { nonce } => self.push_control(from, &Control::Pong { nonce }),
            Control::Pong { .. } => {}
            Control::PingTimeout { ms } => {
                let max = self.config.max_ping_timeout.max(self.config.ping_timeout);
                let granted = Duration::from_millis(u64::from(ms)).clamp(MIN_PING_TIMEOUT, max);
                let granted_ms = granted.as_millis().min(u128::from(u32::MAX)) as u32;
                if let Some(link) = self.links.get(&from) {
                    link.ping_timeout
                        .store(u64::from(granted_ms), Ordering::Relaxed);
                    tracing::info!(process = %link.name, "ping timeout {granted_ms} ms (asked {ms})");
                }
                self.push_control(from, &Control::PingTimeout { ms: granted_ms });
            }
            other => {
                let reason = format!("unexpected control frame from a client: {other:?}");
                self.close_link(from, &reason, true);
            }
        }
    }

    /// Refuses a filter over the per-process limit: a delivery error each
    /// time, a count in the status, an incident the first time.
    fn refuse_subscription(&mut self, from: LinkId, name: &str, source: &str) {
        let limit = self.config.max_subscriptions;
        let Some(link) = self.links.get_mut(&from) else {
            return;
        };
        link.refused_subscriptions += 1;
        let first = link.refused_subscriptions == 1;
        let (process, address) = (link.name.clone(), link.address.clone());
        let reason = format!(
            "subscription {name}@{source} refused: {process} already holds the limit of {limit} filters"
        );
        if first {
            tracing::warn!(%process, %address, "{reason}");
            self.incident(&process, &address, &reason);
        }
        self.delivery_error(from, 0, HUB_SOURCE, reason);
    }

    /// Publishes a hub event as source `commhub`.
    fn publish<T: Payload>(&mut self, topic: &Topic<T>, dest: Option<&str>, value: &T) {
        let header = HeaderRef {
            name: topic.name(),
            source: HUB_SOURCE,
            dest,
            seq: self.seq,
            stamp: now_ns(),
            schema: T::SCHEMA,
        };
        self.seq += 1;
        let frame = match frame::message_frame(&header, value) {
            Ok(f) => f,
            Err(e) => return tracing::error!("cannot encode {}: {e}", topic.name()),
        };
        match dest {
            Some(dest) => {
                if let Some(&to) = self.by_name.get(dest) {
                    self.deliver(to, &frame);
                }
            }
            None => {
                let receivers = self.table.receivers(topic.name(), HUB_SOURCE);
                for &to in receivers.iter() {
                    self.deliver(to, &frame);
                }
            }
        }
    }

    pub(crate) fn tick(&mut self) {
        let now = Instant::now();
        let ids: Vec<LinkId> = self.links.keys().copied().collect();
        for id in ids {
            if let Some(link) = self.links.get_mut(&id) {
                link.window.sample(now, link.counters);
            }
            if id != BRIDGE_LINK {
                self.push_control(id, &Control::Ping { nonce: 0 });
            }
        }
        let status = self.status();
        self.publish(&HUB_STATUS, None, &status);
    }

    /// The status, sized to fit in one frame whatever the processes hold:
    /// long subscription lists and, past the budget, whole rows are cut,
    /// and a marker entry says how many were left out.
    fn status(&self) -> HubStatus {
        let mut status = HubStatus {
            hub_version: env!("CARGO_PKG_VERSION").to_owned(),
            listen: self.listen.clone(),
            started: self.started,
            now: now_ns(),
            processes: Vec::new(),
            frames_routed: self.frames_routed,
            recent_incidents: self.incidents.iter().cloned().collect(),
        };
        let mut budget = StatusBudget::new(self.config.max_frame, &status);
        let mut ids: Vec<(&str, LinkId)> = self
            .links
            .iter()
            .filter(|(&id, _)| id != BRIDGE_LINK)
            .map(|(&id, link)| (link.name.as_str(), id))
            .collect();
        ids.sort_unstable();
        let mut omitted = 0usize;
        for (_, id) in ids {
            let link = &self.links[&id];
            let r1 = link.window.rates(1);
            let r10 = link.window.rates(10);
            let mut row = ProcessStatus {
                name: link.name.clone(),
                address: link.address.clone(),
                version: link.version.clone(),
                since: link.since,
                replay: link.replay,
                msgs_in_per_s: r1.msgs_in,
                msgs_out_per_s: r1.msgs_out,
                bytes_in_per_s: r1.bytes_in,
                bytes_out_per_s: r1.bytes_out,
                msgs_in_per_s_10s: r10.msgs_in,
                msgs_out_per_s_10s: r10.msgs_out,
                bytes_in_per_s_10s: r10.bytes_in,
                bytes_out_per_s_10s: r10.bytes_out,
                msgs_in: link.counters.msgs_in,
                msgs_out: link.counters.msgs_out,
                drops: link.earlier_drops + link.queue.dropped_total(),
                queued_frames: link.queue.len() as u64,
                subscriptions: Vec::new(),
            };
            if !budget.take_row(&row) {
                omitted += 1;
                continue;
            }
            let filters = self.table.filters(id);
            for f in filters {
                let info = SubscriptionInfo {
                    id: f.id,
                    name: f.name.clone(),
                    source: f.source.clone(),
                };
                if row.subscriptions.len() == StatusBudget::SUBSCRIPTIONS_SHOWN
                    || !budget.take_subscription(&info)
                {
                    break;
                }
                row.subscriptions.push(info);
            }
            // Room for these markers was taken with the row.
            let left_out = filters.len() - row.subscriptions.len();
            if left_out > 0 {
                row.subscriptions
                    .push(StatusBudget::more_subscriptions(left_out));
            }
            if link.refused_subscriptions > 0 {
                row.subscriptions.push(StatusBudget::refused_subscriptions(
                    link.refused_subscriptions,
                ));
            }
            status.processes.push(row);
        }
        for (name, &since) in &self.remote {
            let row = ProcessStatus {
                name: name.clone(),
                address: "zenoh".into(),
                since,
                ..ProcessStatus::default()
            };
            if budget.take_row(&row) {
                status.processes.push(row);
            } else {
                omitted += 1;
            }
        }
        status.processes.sort_by(|a, b| a.name.cmp(&b.name));
        if omitted > 0 {
            status.processes.push(StatusBudget::more_processes(omitted));
        }
        status
    }
}
