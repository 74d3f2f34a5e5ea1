//! oberon-client: `Comms`, the thesis's CMessageCommSocket: join the hub in
//! a few lines, publish, send point to point, subscribe with filters,
//! reconnect by itself, over TCP or zenoh.
//!
//! It sits above the wire crate (`oberon-protocol`), which defines every
//! byte; this crate owns sockets, tasks and timing. It must not define wire
//! layouts of its own, nor route: routing belongs to `oberon-hub`.
//!
//! ```no_run
//! # async fn demo() -> Result<(), Box<dyn std::error::Error>> {
//! use oberon_client::{Comms, Options};
//! use oberon_protocol::payloads::{HEADING, Heading};
//! let comms = Comms::connect(Options::new("helm", "127.0.0.1:7500")).await?;
//! let mut headings = comms.subscribe(&HEADING).from("sampler");
//! comms.publish(&HEADING, &Heading { heading: 0.5, sigma: 0.01 }).await?;
//! while let Some(msg) = headings.recv().await {
//!     println!("{:?}", msg?.value);
//! }
//! # Ok(()) }
//! ```

mod error;
mod inbox;
mod link;
pub mod net;
mod options;
mod outbox;
mod peer_kind;
pub mod pem;
pub mod reader;
pub mod stream;
mod subscription;
pub mod tls;
mod zenoh_config;
mod zenoh_declared;
mod zenoh_link;
mod zenoh_publishers;

pub use error::{ConnectError, PublishError, RecvError};
pub use inbox::Inbox;
pub use options::{Options, ZenohOptions, DEFAULT_HUB};
pub use pem::TlsError;
pub use subscription::{decode_message, Message, RawMessage, RawSubscription, Subscription};
pub use tls::TlsOptions;
pub use zenoh_config::{
    check_users_file, describe_security, read_password, zenoh_config, ZenohAuth, ZenohConfigError,
    ZenohNet, ZenohTls,
};
pub use zenoh_declared::DeclaredKeys;
pub use zenoh_publishers::{PutError, ZenohPublishers};

use std::collections::HashMap;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use tokio::sync::{broadcast, mpsc, oneshot, watch};

use link::Route;
use oberon_protocol::control::{Control, RefuseReason};
use oberon_protocol::frame::{encode_message, encode_message_raw, Frame};
use oberon_protocol::header::{now_ns, HeaderRef};
use oberon_protocol::names::{is_message_name, is_process_name};
use oberon_protocol::topic::{Payload, Topic};
use outbox::Outbox;

/// Things that happen to the link, for processes that care.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CommsEvent {
    Connected,
    Disconnected {
        reason: String,
    },
    /// The hub dropped this many frames for us (our queue was full).
    Dropped {
        count: u64,
    },
    /// On reconnect: when our previous link closed (`at`, ns since the
    /// epoch) the hub discarded this many frames for us untold.
    Discarded {
        count: u64,
        at: u64,
    },
    /// A message we sent could not be delivered.
    DeliveryError {
        seq: u64,
        dest: String,
        reason: String,
    },
}

#[derive(Debug)]
struct SubEntry {
    id: u32,
    route: Route,
}

/// State shared by the handle and the background tasks.
#[derive(Debug)]
pub(crate) struct Inner {
    opts: Options,
    /// `opts.tls` loaded once, for every (re)connect.
    tls: Option<tls::Connector>,
    outbox: Outbox,
    subs: Mutex<Vec<SubEntry>>,
    subs_version: AtomicU64,
    next_sub_id: AtomicU32,
    next_nonce: AtomicU64,
    barriers: Mutex<HashMap<u64, oneshot::Sender<()>>>,
    dropped: AtomicU64,
    /// The link is gone for good: new subscriptions end at once.
    closed: std::sync::atomic::AtomicBool,
    events: broadcast::Sender<CommsEvent>,
    connected: watch::Sender<bool>,
    shutdown: watch::Sender<bool>,
}

impl Inner {
    fn routes(&self) -> Vec<Route> {
        lock(&self.subs).iter().map(|e| e.route.clone()).collect()
    }

    fn push_control(&self, control: &Control) {
        let _ = self.outbox.push_now(|buf, _| control.encode(buf));
    }

    fn complete_barrier(&self, nonce: u64) {
        if let Some(tx) = lock(&self.barriers).remove(&nonce) {
            let _ = tx.send(());
        }
    }

    async fn shutdown_signal(&self) {
        let mut rx = self.shutdown.subscribe();
        let _ = rx.wait_for(|closed| *closed).await;
    }

    fn is_shut_down(&self) -> bool {
        *self.shutdown.borrow()
    }

    /// No more link: publishers get `Closed`, subscriptions end (`None`).
    fn close_for_good(&self) {
        self.outbox.close();
        self.closed.store(true, Ordering::Release);
        lock(&self.subs).clear();
        self.subs_version.fetch_add(1, Ordering::AcqRel);
    }

    /// The first frames of every link: the ping timeout we ask of the hub.
    fn link_requests(&self) {
        if let Some(t) = self.opts.hub_ping_timeout {
            let ms = t.as_millis().min(u128::from(u32::MAX)) as u32;
            self.push_control(&Control::PingTimeout { ms });
        }
    }

    /// Sends a Subscribe for every live subscription (after a reconnect).
    fn resubscribe(&self) {
        let subs = lock(&self.subs);
        for entry in subs.iter() {
            self.push_control(&Control::Subscribe {
                id: entry.id,
                name: entry.route.name.clone(),
                source: entry.route.source.clone(),
            });
        }
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Ends the background tasks when the last handle goes.
#[derive(Debug)]
struct Handle {
    inner: Arc<Inner>,
}

impl Drop for Handle {
    fn drop(&mut self) {
        self.inner.outbox.close();
        let _ = self.inner.shutdown.send(true);
    }
}

/// A process's connection to the CommHub. Cheap to clone.
#[derive(Debug, Clone)]
pub struct Comms {
    handle: Arc<Handle>,
}

impl Comms {
    /// Connects and completes the handshake; a refusal is an error naming
    /// the reason. The link then reconnects by itself if `opts.reconnect`.
    pub async fn connect(opts: Options) -> Result<Comms, ConnectError> {
        if !is_process_name(&opts.name) {
            return Err(ConnectError::BadName(opts.name));
        }
        let tls = match (&opts.tls, &opts.zenoh) {
            (Some(t), None) => Some(tls::Connector::new(t, &opts.hub).map_err(|source| {
                ConnectError::TlsSetup {
                    name: opts.name.clone(),
                    hub: opts.hub.clone(),
                    source,
                }
            })?),
            _ => None,
        };
        let (events, _) = broadcast::channel(256);
        let inner = Arc::new(Inner {
            tls,
            outbox: Outbox::new(opts.outbox_bytes),
            opts,
            subs: Mutex::new(Vec::new()),
            subs_version: AtomicU64::new(0),
            next_sub_id: AtomicU32::new(1),
            next_nonce: AtomicU64::new(1),
            barriers: Mutex::new(HashMap::new()),
            dropped: AtomicU64::new(0),
            closed: std::sync::atomic::AtomicBool::new(false),
            events,
            connected: watch::Sender::new(true),
            shutdown: watch::Sender::new(false),
        });
        match inner.opts.zenoh.clone() {
            Some(z) => {
                let session = zenoh_link::establish(&inner, &z).await?;
                let runner = inner.clone();
                tokio::spawn(async move {
                    let reason = zenoh_link::run(runner.clone(), session, z).await;
                    if !runner.is_shut_down() {
                        tracing::warn!(process = %runner.opts.name, "zenoh link ended: {reason}");
                    }
                    runner.connected.send_replace(false);
                    runner.close_for_good();
                });
            }
            None => {
                let stream = link::establish(&inner).await?;
                inner.link_requests();
                tokio::spawn(supervise(inner.clone(), stream));
            }
        }
        Ok(Comms {
            handle: Arc::new(Handle { inner }),
        })
    }

    fn inner(&self) -> &Arc<Inner> {
        &self.handle.inner
    }

    /// This process's name on the bus.
    pub fn name(&self) -> &str {
        &self.inner().opts.name
    }

    /// Broadcasts `value` to every process whose filters match. Returns its seq.
    pub async fn publish<T: Payload>(
        &self,
        topic: &Topic<T>,
        value: &T,
    ) -> Result<u64, PublishError> {
        self.send(topic, None, value).await
    }

    /// Sends `value` to one process, whatever its filters.
    pub async fn send_to<T: Payload>(
        &self,
        dest: &str,
        topic: &Topic<T>,
        value: &T,
    ) -> Result<u64, PublishError> {
        if !is_process_name(dest) {
            return Err(PublishError::BadDest {
                process: self.name().to_owned(),
                name: topic.name().to_owned(),
                dest: dest.to_owned(),
            });
        }
        self.send(topic, Some(dest), value).await
    }

    async fn send<T: Payload>(
        &self,
        topic: &Topic<T>,
        dest: Option<&str>,
        value: &T,
    ) -> Result<u64, PublishError> {
        self.send_encoded(topic.name(), dest, T::SCHEMA, |buf, header| {
            encode_message(buf, header, value)
        })
        .await
    }

    /// Sends an already-encoded payload under `name` with schema `schema`.
    pub async fn publish_raw(
        &self,
        name: &str,
        dest: Option<&str>,
        schema: u32,
        payload: &[u8],
    ) -> Result<u64, PublishError> {
        if !is_message_name(name) {
            return Err(PublishError::BadName {
                process: self.name().to_owned(),
                name: name.to_owned(),
            });
        }
        self.send_encoded(name, dest, schema, |buf, header| {
            encode_message_raw(buf, header, payload)
        })
        .await
    }

    /// Frames a message with this process's next seq and the time now.
    async fn send_encoded(
        &self,
        name: &str,
        dest: Option<&str>,
        schema: u32,
        encode: impl Fn(
            &mut bytes::BytesMut,
            &HeaderRef<'_>,
        ) -> Result<(), oberon_protocol::codec::CodecError>,
    ) -> Result<u64, PublishError> {
        let inner = self.inner();
        let source = inner.opts.name.as_str();
        let result = inner
            .outbox
            .push(|buf, seq| {
                let header = HeaderRef {
                    name,
                    source,
                    dest,
                    seq,
                    stamp: now_ns(),
                    schema,
                };
                encode(buf, &header)
            })
            .await;
        self.finish(name, result)
    }

    /// Sends frames with the headers they have (playback: original source,
    /// seq and payload), in order and in one go; with `stamp`, the headers
    /// are re-stamped `stamp`, `stamp + 1` ns, ... in order, so stamps stay
    /// strictly increasing within one clock read. Needs a replay connection
    /// for foreign sources.
    pub async fn send_frames(
        &self,
        frames: &[Frame],
        stamp: Option<u64>,
    ) -> Result<(), PublishError> {
        let result = self
            .inner()
            .outbox
            .push(|buf, _| {
                let start = buf.len();
                // Room for the batch at once: grown frame by frame, the
                // buffer is copied at every doubling.
                buf.reserve(frames.iter().map(Frame::wire_len).sum());
                for (i, frame) in frames.iter().enumerate() {
                    let written = match stamp {
                        Some(stamp) => frame.restamp_into(buf, stamp + i as u64),
                        None => {
                            buf.extend_from_slice(frame.as_bytes());
                            Ok(())
                        }
                    };
                    if let Err(e) = written {
                        // None of the batch, rather than part of it.
                        buf.truncate(start);
                        return Err(e);
                    }
                }
                Ok(())
            })
            .await;
        self.finish("frame", result).map(|_| ())
    }

    /// Sends a frame rebuilt with `header` and the payload bytes.
    pub async fn send_with_header(
        &self,
        header: &HeaderRef<'_>,
        payload: &[u8],
    ) -> Result<(), PublishError> {
        let result = self
            .inner()
            .outbox
            .push(|buf, _| encode_message_raw(buf, header, payload))
            .await;
        self.finish(header.name, result).map(|_| ())
    }

    fn finish(
        &self,
        name: &str,
        result: Result<Result<u64, oberon_protocol::codec::CodecError>, outbox::Closed>,
    ) -> Result<u64, PublishError> {
        match result {
            Ok(Ok(seq)) => Ok(seq),
            Ok(Err(source)) => Err(PublishError::Encode {
                process: self.name().to_owned(),
                name: name.to_owned(),
                source,
            }),
            Err(outbox::Closed) => Err(PublishError::Closed {
                process: self.name().to_owned(),
                name: name.to_owned(),
            }),
        }
    }

    /// A typed subscription to `topic`, from any source until `.from(glob)`.
    pub fn subscribe<T: Payload>(&self, topic: &Topic<T>) -> Subscription<T> {
        Subscription::new(self.clone(), topic.name().to_owned())
    }

    /// One inbox for several filters, delivering in the hub's order
    /// (`Inbox::add`).
    pub fn inbox(&self) -> Inbox {
        Inbox::new(self.clone())
    }

    /// An untyped subscription by name glob (spy, logger).
    pub fn subscribe_raw(&self, name_glob: &str) -> RawSubscription {
        RawSubscription::new(self.clone(), name_glob.to_owned())
    }

    fn register(&self, name: &str, source: &str) -> (u32, tokio::sync::mpsc::Receiver<Frame>) {
        let (tx, rx) = self.channel();
        let id = self.register_route(name, source, tx, None);
        (id, rx)
    }

    /// A channel of the configured subscription capacity.
    fn channel(&self) -> (mpsc::Sender<Frame>, mpsc::Receiver<Frame>) {
        mpsc::channel(self.inner().opts.subscription_capacity)
    }

    /// Registers one (name, source) filter feeding `tx`; routes with the same
    /// `group` get a frame once. Returns the subscription id.
    fn register_route(
        &self,
        name: &str,
        source: &str,
        tx: mpsc::Sender<Frame>,
        group: Option<u32>,
    ) -> u32 {
        let inner = self.inner();
        let id = inner.next_sub_id.fetch_add(1, Ordering::Relaxed);
        if inner.closed.load(Ordering::Acquire) {
            return id; // tx dropped: the stream ends at once
        }
        lock(&inner.subs).push(SubEntry {
            id,
            route: Route {
                name: name.to_owned(),
                source: source.to_owned(),
                tx,
                group: group.unwrap_or(id),
            },
        });
        inner.subs_version.fetch_add(1, Ordering::AcqRel);
        inner.push_control(&Control::Subscribe {
            id,
            name: name.to_owned(),
            source: source.to_owned(),
        });
        id
    }

    fn unregister(&self, id: u32) {
        let inner = self.inner();
        lock(&inner.subs).retain(|e| e.id != id);
        inner.subs_version.fetch_add(1, Ordering::AcqRel);
        inner.push_control(&Control::Unsubscribe { id });
    }

    /// Waits until the hub has handled everything sent before this call
    /// (subscriptions included): a Ping answered by a Pong.
    pub async fn barrier(&self, timeout: Duration) -> bool {
        let inner = self.inner();
        let nonce = inner.next_nonce.fetch_add(1, Ordering::Relaxed);
        let (tx, rx) = oneshot::channel();
        lock(&inner.barriers).insert(nonce, tx);
        inner.push_control(&Control::Ping { nonce });
        let answered = matches!(tokio::time::timeout(timeout, rx).await, Ok(Ok(())));
        lock(&inner.barriers).remove(&nonce);
        answered
    }

    /// Asks the hub for a HUB_STATUS addressed to us.
    pub fn request_status(&self) {
        self.inner().push_control(&Control::StatusRequest);
    }

    /// Link events: reconnects, drops, delivery errors.
    pub fn events(&self) -> broadcast::Receiver<CommsEvent> {
        self.inner().events.subscribe()
    }

    /// Frames the hub dropped for us so far.
    pub fn dropped(&self) -> u64 {
        self.inner().dropped.load(Ordering::Relaxed)
    }

    pub fn is_connected(&self) -> bool {
        *self.inner().connected.borrow()
    }

    /// Waits until connected (after a reconnect) or the timeout passes.
    pub async fn wait_connected(&self, timeout: Duration) -> bool {
        let mut rx = self.inner().connected.subscribe();
        let connected = tokio::time::timeout(timeout, rx.wait_for(|c| *c)).await;
        matches!(connected, Ok(Ok(_)))
    }

    /// Flushes what was sent (a barrier) and closes the link. Over TCP it
    /// returns once the hub has let go of this process's name, so the name
    /// may connect again at once (waiting at most about 4 s in all).
    pub async fn close(self) {
        self.barrier(Duration::from_secs(2)).await;
        self.inner().outbox.close();
        let _ = self.inner().shutdown.send(true);
        // Wait for the link to end. Over zenoh the barrier means "in
        // zenoh's queues", not "on the wire", and the session's close
        // flushes them, so a process exiting right after close() loses
        // nothing. Over TCP the link ends once the hub has closed its side,
        // which it does after letting go of this process's name: the name
        // is free again when close() returns.
        let mut up = self.inner().connected.subscribe();
        let _ = tokio::time::timeout(Duration::from_secs(2), up.wait_for(|up| !*up)).await;
    }
}

/// Keeps the link up: runs it, and on a break reconnects with backoff and
/// re-subscribes.
async fn supervise(inner: Arc<Inner>, first: link::HubStream) {
    let mut stream = Some(first);
    loop {
        if let Some(s) = stream.take() {
            inner.connected.send_replace(true);
            let _ = inner.events.send(CommsEvent::Connected);
            let reason = link::run(inner.clone(), s).await;
            inner.connected.send_replace(false);
            if inner.is_shut_down() {
                return;
            }
            tracing::warn!(process = %inner.opts.name, hub = %inner.opts.hub, "link to hub lost: {reason}");
            let _ = inner.events.send(CommsEvent::Disconnected { reason });
            if !inner.opts.reconnect {
                inner.close_for_good();
                return;
            }
        }
        let mut delay = inner.opts.backoff_min;
        loop {
            tokio::select! {
                _ = tokio::time::sleep(delay) => {}
                _ = inner.shutdown_signal() => return,
            }
            match link::establish(&inner).await {
                Ok(s) => {
                    tracing::info!(process = %inner.opts.name, hub = %inner.opts.hub, "reconnected to hub");
                    inner.link_requests();
                    inner.resubscribe();
                    stream = Some(s);
                    break;
                }
                Err(ConnectError::Refused {
                    reason, message, ..
                }) if !matches!(reason, RefuseReason::NameInUse) => {
                    tracing::error!(process = %inner.opts.name, "hub refused reconnect: {message}");
                    inner.close_for_good();
                    return;
                }
                Err(e) => {
                    let cause = std::error::Error::source(&e)
                        .map(|c| format!(": {c}"))
                        .unwrap_or_default();
                    tracing::debug!(process = %inner.opts.name, "reconnect failed: {e}{cause}");
                    delay = link::next_backoff(delay, inner.opts.backoff_max);
                }
            }
        }
    }
}
