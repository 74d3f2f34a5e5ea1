//! One TCP link to the hub: handshake, then a reader and a writer until it
//! breaks. The supervisor in `mod.rs` reconnects.

use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

use bytes::BytesMut;
use tokio::io::AsyncWriteExt;
use tokio::net::TcpStream;
use tokio::sync::oneshot;

use crate::error::ConnectError;
use crate::reader::{FrameReader, ReadError};
use crate::stream::{ReadSide, Stream, WriteSide};
use crate::{CommsEvent, Inner};
use oberon_protocol::control::{Control, Hello, HelloReply};
use oberon_protocol::frame::Frame;
use oberon_protocol::glob::glob_match;
use oberon_protocol::header_memo::HeaderMemo;

/// A connection to the hub after its handshake, with anything the hub sent
/// after its welcome already in the reader's buffer.
pub(crate) type HubStream = FrameReader<Stream>;

/// Opens a TCP connection (TLS from its first byte when configured) and
/// completes the handshake.
pub(crate) async fn establish(inner: &Inner) -> Result<HubStream, ConnectError> {
    let opts = &inner.opts;
    let io_err = |source| ConnectError::Io {
        name: opts.name.clone(),
        hub: opts.hub.clone(),
        source,
    };
    let timeout = opts.handshake_timeout;
    let attempt = async {
        let tcp = TcpStream::connect(&opts.hub).await.map_err(io_err)?;
        tcp.set_nodelay(true).map_err(io_err)?;
        let tls_err = |tls: &crate::tls::Connector, e: &std::io::Error| ConnectError::Tls {
            name: opts.name.clone(),
            hub: opts.hub.clone(),
            reason: tls.explain(e),
        };
        let mut stream = match &inner.tls {
            Some(tls) => Stream::Tls(Box::new(
                tls.connect(tcp).await.map_err(|e| tls_err(tls, &e))?,
            )),
            None => Stream::Plain(tcp),
        };
        let hello = Hello {
            name: opts.name.clone(),
            version: env!("CARGO_PKG_VERSION").to_owned(),
            token: opts.token.clone(),
            replay: opts.replay,
            queue_frames: opts.queue_frames,
            queue_bytes: opts.queue_bytes,
            overflow: opts.overflow,
        };
        let mut out = BytesMut::new();
        hello
            .encode(&mut out)
            .map_err(|e| ConnectError::Handshake {
                name: opts.name.clone(),
                hub: opts.hub.clone(),
                reason: e.to_string(),
            })?;
        let written = async {
            stream.write_all(&out).await?;
            stream.flush().await
        };
        match (written.await, &inner.tls) {
            (Ok(()), _) => {}
            (Err(e), Some(tls)) => return Err(tls_err(tls, &e)),
            (Err(e), None) => return Err(io_err(e)),
        }
        let mut reader = FrameReader::new(stream, opts.max_frame);
        // The whole handshake is bounded by `timeout` below.
        let not_a_hub = |bytes: &[u8]| {
            crate::peer_kind::not_a_hub(bytes, opts.max_frame).map(|what| ConnectError::NotAHub {
                name: opts.name.clone(),
                hub: opts.hub.clone(),
                what,
            })
        };
        let frame = match reader.read_frame(timeout).await {
            Ok(frame) => frame,
            // Over TLS a refused client certificate shows up here, as an
            // alert in place of the hub's answer.
            Err(ReadError::Io(e)) if inner.tls.is_some() => {
                return Err(tls_err(inner.tls.as_ref().expect("checked"), &e))
            }
            Err(e) => {
                return Err(not_a_hub(reader.buffered()).unwrap_or_else(|| {
                    ConnectError::Handshake {
                        name: opts.name.clone(),
                        hub: opts.hub.clone(),
                        reason: format!("during the handshake: {e}"),
                    }
                }))
            }
        };
        let reply = HelloReply::decode(&frame).map_err(|e| ConnectError::Handshake {
            name: opts.name.clone(),
            hub: opts.hub.clone(),
            reason: match e {
                oberon_protocol::control::HandshakeError::Version { peer, ours } if peer < ours => {
                    format!("the hub speaks protocol {peer}, this client {ours}: upgrade the hub")
                }
                oberon_protocol::control::HandshakeError::Version { peer, ours } => format!(
                    "the hub speaks protocol {peer}, this client {ours}: upgrade this client"
                ),
                other => other.to_string(),
            },
        })?;
        match reply {
            HelloReply::Welcome { .. } => Ok(reader),
            HelloReply::Refused { reason, message } => Err(ConnectError::Refused {
                name: opts.name.clone(),
                hub: opts.hub.clone(),
                reason,
                message,
            }),
        }
    };
    match tokio::time::timeout(timeout, attempt).await {
        Ok(result) => result,
        Err(_) => Err(ConnectError::Timeout {
            name: opts.name.clone(),
            hub: opts.hub.clone(),
            secs: timeout.as_secs(),
        }),
    }
}

/// Runs reader and writer until either ends; returns why the link broke.
/// The writer is a task of its own, so that a wake-up of the reader (one
/// per message received) polls the reader alone, not the writer and the
/// shutdown signal besides.
pub(crate) async fn run(inner: Arc<Inner>, stream: HubStream) -> String {
    let (stream, read_ahead) = stream.into_parts();
    let (read_half, write_half) = stream.into_split();
    let mut reader = FrameReader::with_buffer(read_half, read_ahead, inner.opts.max_frame);
    inner.outbox.attach(write_half.direct());
    // Dropping `stop` (this future dropped) ends the writer too.
    let (stop, stopped) = oneshot::channel::<()>();
    let mut writer = tokio::spawn(write_task(inner.clone(), write_half, stopped));
    let mut finished = None;
    let read_reason = tokio::select! {
        reason = read_loop(&inner, &mut reader) => Some(reason),
        written = &mut writer => {
            finished = Some(written);
            None
        }
    };
    let written = match finished {
        Some(written) => written,
        None => {
            let _ = stop.send(());
            writer.await
        }
    };
    let written = match written {
        Ok(written) => Some(written),
        // Not cancelled while this future runs: only a panic ends it so.
        Err(e) => {
            tracing::error!(process = %inner.opts.name, "the link's writer task failed: {e}");
            None
        }
    };
    inner.outbox.detach();
    let Some((write_reason, mut write_half)) = written else {
        return read_reason.unwrap_or_else(|| "the link's writer task failed".into());
    };
    if inner.is_shut_down() {
        // TLS: a close_notify tells the hub this was a clean close.
        let _ = tokio::time::timeout(Duration::from_millis(200), write_half.shutdown()).await;
        // The hub lets go of this process's name before it closes its
        // side: once that end is read, the name is free again, so a
        // process may close() and connect under the same name at once.
        if read_reason.is_none() {
            let _ = tokio::time::timeout(HUB_LETS_GO, read_until_closed(&mut reader)).await;
        }
    }
    read_reason.unwrap_or(write_reason)
}

/// How long a clean close waits for the hub to close its side.
const HUB_LETS_GO: Duration = Duration::from_secs(1);

/// Reads and discards until the hub closes the connection (or it fails).
async fn read_until_closed(reader: &mut FrameReader<ReadSide>) {
    loop {
        match reader.next_buffered() {
            Ok(Some(_)) => continue,
            Ok(None) => {}
            Err(_) => return,
        }
        if reader.fill(HUB_LETS_GO).await.is_err() {
            return;
        }
    }
}

/// Writes until the outbox closes, a write fails, this process shuts down
/// or the reader ends (`stop`); returns why, and the half for a shutdown.
async fn write_task(
    inner: Arc<Inner>,
    mut half: WriteSide,
    stop: oneshot::Receiver<()>,
) -> (String, WriteSide) {
    let reason = tokio::select! {
        reason = write_loop(&inner, &mut half) => reason,
        _ = inner.shutdown_signal() => "closed by this process".into(),
        _ = stop => "the reader ended".into(),
    };
    (reason, half)
}

async fn write_loop(inner: &Inner, half: &mut WriteSide) -> String {
    let mut chunk = BytesMut::with_capacity(64 * 1024);
    loop {
        if inner.outbox.take(&mut chunk).await.is_err() {
            return "closed by this process".into();
        }
        if let Err(e) = half.write_all(&chunk).await {
            return format!("write to hub failed: {e}");
        }
        chunk.clear();
        inner.outbox.written();
    }
}

/// After a ping timeout, how long a last look at the socket waits: what a
/// live hub sent while this process was stopped is already there.
const LOOK_AGAIN: Duration = Duration::from_millis(50);

/// A local subscription as the reader sees it.
#[derive(Debug, Clone)]
pub(crate) struct Route {
    pub name: String,
    pub source: String,
    pub tx: tokio::sync::mpsc::Sender<Frame>,
    /// Routes of one inbox share a channel and a group: a frame that
    /// matches several of them is delivered once.
    pub group: u32,
}

/// The reader's copy of the subscription table, refreshed when it changes,
/// and the routes the last header's names matched: a run of frames with
/// one name and source (a flood, a ping-pong) is routed with one compare,
/// no header decode and no glob match.
#[derive(Debug, Default)]
pub(crate) struct RouteCache {
    routes: Vec<Route>,
    version: Option<u64>,
    memo: HeaderMemo,
    /// Indexes in `routes` of the last header's matches.
    matched: Vec<usize>,
}

/// Hands a received message frame to every local subscription it matches
/// (a direct message by name only: the hub delivers it whatever the filters).
pub(crate) async fn dispatch(inner: &Inner, cache: &mut RouteCache, frame: Frame) {
    let version = inner.subs_version.load(Ordering::Acquire);
    if cache.version != Some(version) {
        cache.routes = inner.routes();
        // Sorted by group: the routes of one inbox are neighbours.
        cache.routes.sort_by_key(|r| r.group);
        cache.version = Some(version);
        cache.memo.forget();
    }
    let Ok((header, same)) = cache.memo.header(&frame) else {
        tracing::warn!(process = %inner.opts.name, "undecodable header, frame skipped");
        return;
    };
    if !same {
        cache.matched.clear();
        let direct = header.dest.is_some();
        let mut delivered_to = None;
        for (i, route) in cache.routes.iter().enumerate() {
            if delivered_to == Some(route.group) {
                continue;
            }
            let wanted = glob_match(&route.name, header.name)
                && (direct || glob_match(&route.source, header.source));
            if wanted {
                delivered_to = Some(route.group);
                cache.matched.push(i);
            }
        }
    }
    for &i in &cache.matched {
        // A full subscription makes us wait: the hub then queues for us
        // and drops the oldest, which it counts.
        let _ = cache.routes[i].tx.send(frame.clone()).await;
    }
}

async fn read_loop(inner: &Inner, reader: &mut FrameReader<ReadSide>) -> String {
    let mut cache = RouteCache::default();
    loop {
        loop {
            let frame = match reader.next_buffered() {
                Ok(Some(frame)) => frame,
                Ok(None) => break,
                Err(e) => return format!("bad frame from hub: {e}"),
            };
            if frame.is_control() {
                handle_control(inner, &frame);
            } else {
                dispatch(inner, &mut cache, frame).await;
            }
        }
        match reader.fill(inner.opts.ping_timeout).await {
            Ok(()) => {}
            // The timer may have fired while this process was not running
            // (SIGSTOP, a swapped-out machine) with the hub talking all
            // along: look at the socket once more before calling it dead.
            Err(ReadError::Idle(_)) if reader.fill(LOOK_AGAIN).await.is_ok() => {
                tracing::debug!(process = %inner.opts.name, "ping timeout while not running: the hub was there");
            }
            Err(ReadError::Closed | ReadError::ClosedInFrame { .. }) => {
                return "hub closed the connection".into()
            }
            Err(ReadError::Idle(t)) => {
                return format!(
                    "no frame from the hub for {:.1} s (ping timeout)",
                    t.as_secs_f64()
                )
            }
            Err(e) => return format!("read from hub: {e}"),
        }
    }
}

fn handle_control(inner: &Inner, frame: &Frame) {
    let control = match Control::decode(frame) {
        Ok(c) => c,
        Err(e) => {
            tracing::warn!(process = %inner.opts.name, "bad control frame from hub: {e}");
            return;
        }
    };
    match control {
        Control::Ping { nonce } => inner.push_control(&Control::Pong { nonce }),
        Control::Pong { nonce } => inner.complete_barrier(nonce),
        Control::Dropped { count } => {
            inner.dropped.fetch_add(count, Ordering::Relaxed);
            let _ = inner.events.send(CommsEvent::Dropped { count });
        }
        Control::DeliveryError { seq, dest, reason } => {
            tracing::debug!(process = %inner.opts.name, seq, %dest, %reason, "delivery error");
            let _ = inner
                .events
                .send(CommsEvent::DeliveryError { seq, dest, reason });
        }
        Control::Discarded { count, at } => {
            tracing::warn!(process = %inner.opts.name, count, "the hub discarded frames for us when our last link closed");
            inner.dropped.fetch_add(count, Ordering::Relaxed);
            let _ = inner.events.send(CommsEvent::Discarded { count, at });
        }
        Control::PingTimeout { ms } => {
            tracing::debug!(process = %inner.opts.name, ms, "hub ping timeout granted");
        }
        Control::Subscribe { .. } | Control::Unsubscribe { .. } | Control::StatusRequest => {
            tracing::warn!(process = %inner.opts.name, "unexpected control frame from hub: {control:?}");
        }
    }
}

/// Next reconnect delay: doubling, capped.
pub(crate) fn next_backoff(current: Duration, max: Duration) -> Duration {
    (current * 2).min(max)
}
