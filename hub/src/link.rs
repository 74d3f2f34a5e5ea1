//! One client connection: handshake, then a reader that routes its frames
//! under the router's lock and a writer that drains the link's queue. The handshake is
//! read with a frame limit of a few KiB and bounded fields.

use std::future::Future;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::task::Poll;
use std::time::Duration;

use bytes::BytesMut;
use oberon_client::reader::{FrameReader, ReadError};
use oberon_client::stream::{ReadSide, WriteSide};
use oberon_protocol::control::{Control, Hello, HelloReply, RefuseReason, MAX_HELLO_FRAME};
use oberon_protocol::handshake::{self, HelloPolicy, Refusal as HelloRefusal};
use oberon_protocol::names::{printable, MAX_PROCESS_NAME};
use tokio::net::TcpStream;
use tokio::sync::{mpsc, oneshot};
use tokio::time::Instant;

use crate::events::Event;
use crate::gates::Pass;
use crate::queue::{Batch, Budget, LinkQueue};
use crate::table::LinkId;
use crate::tls::{Acceptor, Refusal};
use crate::{HubConfig, ReplayRule};

/// Frames of at least this size are written straight from their buffer.
const DIRECT_WRITE: usize = 16 * 1024;
/// Small frames are coalesced into writes of about this size.
const COALESCE: usize = 256 * 1024;
/// From the TCP accept to the hello read: the TLS handshake included.
const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(5);

/// What every link task shares.
pub(crate) struct Context {
    pub config: Arc<HubConfig>,
    pub events: mpsc::Sender<Event>,
    pub budget: Arc<Budget>,
    pub tls: Option<Arc<Acceptor>>,
    pub router: crate::router::Shared,
}

pub(crate) async fn serve(stream: TcpStream, context: Context, mut pass: Pass) {
    let Context {
        config,
        events,
        budget,
        tls,
        router,
    } = context;
    let deadline = Instant::now() + HANDSHAKE_TIMEOUT;
    let address = stream
        .peer_addr()
        .map(|a| a.to_string())
        .unwrap_or_else(|_| "?".into());
    if let Err(e) = stream.set_nodelay(true) {
        tracing::warn!(%address, "cannot set TCP_NODELAY: {e}");
    }
    let stream =
        match tokio::time::timeout_at(deadline, crate::tls::open(stream, tls.as_deref())).await {
            Ok(Ok(stream)) => stream,
            Ok(Err(Refusal::Tell { stream, message })) => {
                tracing::warn!(%address, "refused: {message}");
                let (_, mut write_half) = stream.into_split();
                return refuse(&mut write_half, RefuseReason::BadHello, message).await;
            }
            Ok(Err(Refusal::Close(message))) => {
                tracing::warn!(%address, "refused: {message}");
                return;
            }
            Err(_) => {
                let what = if tls.is_some() {
                    "TLS handshake"
                } else {
                    "hello"
                };
                tracing::warn!(%address, "no {what} within {} s", HANDSHAKE_TIMEOUT.as_secs());
                return;
            }
        };
    let (read_half, mut write_half) = stream.into_split();
    // The hello is read under its own small limit, so that the buffer
    // never grows past a few KiB before the peer is known.
    let mut reader = FrameReader::with_buffer(
        read_half,
        BytesMut::with_capacity(MAX_HELLO_FRAME),
        MAX_HELLO_FRAME,
    )
    .with_frame_deadline(config.frame_deadline);
    let hello = match tokio::time::timeout_at(deadline, read_hello(&mut reader)).await {
        Ok(Ok(hello)) => hello,
        Ok(Err((reason, message))) => {
            tracing::warn!(%address, "refused: {message}");
            return refuse(&mut write_half, reason, message).await;
        }
        Err(_) => {
            tracing::warn!(%address, "no hello within {} s", HANDSHAKE_TIMEOUT.as_secs());
            return;
        }
    };
    if let Err((reason, message)) = check_hello(&hello, &config) {
        let process = printable(&hello.name, MAX_PROCESS_NAME);
        tracing::warn!(%address, %process, "refused: {message}");
        return refuse(&mut write_half, reason, message).await;
    }
    let name = hello.name.clone();
    let queue_bytes = hello
        .queue_bytes
        .min(config.max_queue_bytes)
        .min(config.queue_budget as u64);
    let queue = Arc::new(LinkQueue::with_budget(
        hello.queue_frames.min(config.max_queue_frames) as usize,
        queue_bytes as usize,
        hello.overflow,
        budget,
    ));
    let (reply_tx, reply_rx) = oneshot::channel();
    let ping_timeout = Arc::new(AtomicU64::new(config.ping_timeout.as_millis() as u64));
    let join = Event::Join {
        hello,
        address: address.clone(),
        queue: queue.clone(),
        ping_timeout: ping_timeout.clone(),
        reply: reply_tx,
    };
    if events.send(join).await.is_err() {
        return;
    }
    let link = match reply_rx.await {
        Ok(Ok(link)) => link,
        Ok(Err((reason, message))) => {
            tracing::warn!(%address, process = %name, "refused: {message}");
            return refuse(&mut write_half, reason, message).await;
        }
        Err(_) => return,
    };
    pass.handshake_done();
    reader.set_max_frame(config.max_frame);
    let welcome = HelloReply::Welcome {
        hub_version: env!("CARGO_PKG_VERSION").to_owned(),
        max_frame: config.max_frame as u32,
        ping_interval_ms: crate::router::TICK.as_millis() as u32,
    };
    let mut out = BytesMut::new();
    let written = match welcome.encode(&mut out) {
        Ok(()) => write_half.write_all(&out).await.map_err(|e| e.to_string()),
        Err(e) => Err(e.to_string()),
    };
    let (mut writer, mut writer_done) = (None, false);
    let (reason, incident) = match written {
        Err(e) => (format!("cannot send welcome: {e}"), false),
        Ok(()) => {
            // Over TLS every write goes through the writer task.
            if let Some(direct) = write_half.direct() {
                queue.attach(direct);
            }
            // The writer is a task of its own, so that a wake-up of the
            // reader (every frame received) polls the reader alone.
            let writer_queue = queue.clone();
            writer = Some(tokio::spawn(async move {
                write_loop(&writer_queue, &mut write_half).await
            }));
            let running = writer.as_mut().expect("set above");
            tokio::select! {
                r = read_loop(link, reader, &ping_timeout, &router) => r,
                r = running => {
                    writer_done = true;
                    (r.unwrap_or_else(|e| format!("writer task failed: {e}")), false)
                }
            }
        }
    };
    queue.close(&reason);
    if let Some(writer) = writer.filter(|_| !writer_done) {
        // A writer blocked on a stalled receiver's socket ends here, as
        // it did when it was a branch of the select above.
        writer.abort();
        let _ = writer.await;
    }
    let _ = events
        .send(Event::Leave {
            link,
            reason,
            incident,
        })
        .await;
}

async fn refuse(write_half: &mut WriteSide, reason: RefuseReason, message: String) {
    let mut out = BytesMut::new();
    if (HelloReply::Refused { reason, message })
        .encode(&mut out)
        .is_ok()
    {
        let _ = write_half.write_all(&out).await;
    }
    write_half.shutdown().await;
}

async fn read_hello(reader: &mut FrameReader<ReadSide>) -> Result<Hello, HelloRefusal> {
    // The caller bounds the whole handshake by its deadline.
    let frame = match reader.read_frame(HANDSHAKE_TIMEOUT).await {
        Ok(frame) => frame,
        Err(ReadError::Closed) => {
            return Err((RefuseReason::BadHello, "closed before hello".into()))
        }
        Err(e @ ReadError::Frame(_)) => {
            return Err((RefuseReason::BadHello, format!("bad hello frame: {e}")))
        }
        Err(e) => return Err((RefuseReason::BadHello, format!("before hello: {e}"))),
    };
    handshake::decode_hello(&frame)
}

/// The hub's policy applied to a hello (`oberon_protocol::handshake`, the
/// code the `handshake` fuzz target runs).
fn check_hello(hello: &Hello, config: &HubConfig) -> Result<(), HelloRefusal> {
    let policy = HelloPolicy {
        token: config.token.as_deref(),
        replay_granted: config.replay != ReplayRule::Off,
    };
    handshake::check_hello(hello, &policy)
}

/// Reads frames and routes them here, under the router's lock (no hop to
/// another task on the latency path). The receivers' sockets are written
/// once the reader has nothing more to read at once: a read that filled
/// its buffer is followed by one more that does not wait, so a flood is
/// routed in batches (one write per receiver per batch) while a lone frame
/// is written as soon as it is routed. Returns why the link ended and
/// whether it was a protocol error.
async fn read_loop(
    link: LinkId,
    mut reader: FrameReader<ReadSide>,
    ping_timeout: &AtomicU64,
    router: &crate::router::Shared,
) -> (String, bool) {
    loop {
        let mut violation = None;
        let frames = std::iter::from_fn(|| match reader.next_buffered() {
            Ok(frame) => frame,
            Err(e) => {
                violation = Some(format!("malformed frame: {e}"));
                None
            }
        });
        crate::router::lock(router).frames(link, frames);
        if let Some(reason) = violation {
            crate::router::lock(router).flush_touched();
            return (reason, true);
        }
        let idle = Duration::from_millis(ping_timeout.load(Ordering::Relaxed));
        let read = if reader.last_read_filled() {
            // More is likely waiting: look without waiting before writing.
            let mut more = std::pin::pin!(reader.fill(idle));
            match std::future::poll_fn(|cx| Poll::Ready(more.as_mut().poll(cx))).await {
                Poll::Ready(read) => Some(read),
                Poll::Pending => None,
            }
        } else {
            None
        };
        let read = match read {
            Some(Ok(())) => Ok(()),
            other => {
                // Nothing more at once, or the end: what was routed goes out.
                crate::router::lock(router).flush_touched();
                match other {
                    Some(end) => end,
                    None => reader.fill(idle).await,
                }
            }
        };
        match read {
            Ok(()) => {}
            Err(ReadError::Closed) => return ("closed by peer".into(), false),
            Err(ReadError::Idle(t)) => {
                return (
                    format!("no frame for {:.1} s (ping timeout)", t.as_secs_f64()),
                    false,
                )
            }
            Err(e @ ReadError::FrameDeadline { .. }) => return (e.to_string(), true),
            Err(e) => return (e.to_string(), false),
        }
    }
}

/// Drains the queue to the socket, telling the queue how many frames are
/// out, so that a close counts only those that never left.
async fn write_loop(queue: &LinkQueue, write_half: &mut WriteSide) -> String {
    let mut batch = Batch::default();
    let mut out = BytesMut::with_capacity(COALESCE);
    // Frames coalesced in `out`, not yet written.
    let mut pending = 0u64;
    loop {
        if let Err(reason) = queue.take(&mut batch).await {
            return reason;
        }
        if let Some(tail) = batch.partial.take() {
            if let Err(e) = write_half.write_all(&tail).await {
                return format!("write failed: {e}");
            }
            queue.sent(1);
        }
        if batch.dropped > 0 {
            // The gap comes before the frames that survived it.
            let _ = (Control::Dropped {
                count: batch.dropped,
            })
            .encode(&mut out);
        }
        for frame in batch.frames.drain(..) {
            let result = if frame.len() >= DIRECT_WRITE {
                match flush(write_half, &mut out, queue, &mut pending).await {
                    Ok(()) => write_half.write_all(&frame).await.map(|()| queue.sent(1)),
                    Err(e) => Err(e),
                }
            } else {
                out.extend_from_slice(&frame);
                pending += 1;
                if out.len() >= COALESCE {
                    flush(write_half, &mut out, queue, &mut pending).await
                } else {
                    Ok(())
                }
            };
            if let Err(e) = result {
                return format!("write failed: {e}");
            }
        }
        if let Err(e) = flush(write_half, &mut out, queue, &mut pending).await {
            return format!("write failed: {e}");
        }
        queue.written();
    }
}

async fn flush(
    write_half: &mut WriteSide,
    out: &mut BytesMut,
    queue: &LinkQueue,
    pending: &mut u64,
) -> std::io::Result<()> {
    if !out.is_empty() {
        write_half.write_all(out).await?;
        out.clear();
        queue.sent(std::mem::take(pending));
    }
    Ok(())
}
