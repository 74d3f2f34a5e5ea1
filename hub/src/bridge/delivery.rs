//! Frames from zenoh routed on zenoh's receive thread.
//!
//! The subscriber's callback routes each frame itself, under the router's
//! lock, as a link's reader does: no hop to a hub task, so the hub's worker
//! is not woken for a frame from zenoh (the latency path loses a cross-CPU
//! wake-up). zenoh hands samples over one at a time and never says where
//! its batch ends, so the writes to receivers are deferred: a flusher task
//! on the runtime the callback runs on (zenoh's rx, one worker in a bridged
//! hub: waking it costs no thread wake-up) writes what was routed once
//! zenoh's reader yields, and the callback itself writes every
//! [`FLUSH_EVERY`] frames, so a burst never waits long in the queues.
//! Receivers' queues and the hub's budget bound what waits; a frame they
//! cannot hold is dropped and counted there, as for a local publisher's.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use oberon_protocol::frame::Frame;
use tokio::sync::Notify;

use crate::events::BRIDGE_LINK;
use crate::router::{self, Shared};

/// Frames routed at most before the callback writes them itself.
pub(crate) const FLUSH_EVERY: usize = 256;

/// What the callback and the flusher share.
pub(crate) struct Delivery {
    router: Shared,
    /// A flush is due: set and cleared under the router's lock, so a frame
    /// routed before the flusher takes the lock is written by it, and one
    /// routed after finds the flag clear and wakes it again.
    scheduled: AtomicBool,
    wake: Notify,
    closed: AtomicBool,
    flusher: std::sync::OnceLock<()>,
}

/// The callback's side: counts what it routed since it last wrote.
pub(crate) struct Deliverer {
    delivery: Arc<Delivery>,
    since_flush: usize,
}

impl Delivery {
    pub(crate) fn new(router: Shared) -> Arc<Delivery> {
        Arc::new(Delivery {
            router,
            scheduled: AtomicBool::new(false),
            wake: Notify::new(),
            closed: AtomicBool::new(false),
            flusher: std::sync::OnceLock::new(),
        })
    }

    pub(crate) fn deliverer(self: &Arc<Delivery>) -> Deliverer {
        Deliverer {
            delivery: self.clone(),
            since_flush: 0,
        }
    }

    /// Ends the flusher (the subscriber is gone).
    pub(crate) fn close(&self) {
        self.closed.store(true, Ordering::Release);
        self.wake.notify_one();
    }

    async fn flush_when_woken(self: Arc<Delivery>) {
        loop {
            self.wake.notified().await;
            if self.closed.load(Ordering::Acquire) {
                return;
            }
            let mut r = router::lock(&self.router);
            self.scheduled.store(false, Ordering::Relaxed);
            r.flush_touched();
        }
    }

    /// Starts the flusher on the runtime of the calling thread; false when
    /// the thread has none (the caller then writes at once).
    fn start_flusher(self: &Arc<Delivery>) -> bool {
        if self.flusher.get().is_some() {
            return true;
        }
        let Ok(runtime) = tokio::runtime::Handle::try_current() else {
            return false;
        };
        self.flusher.get_or_init(|| {
            runtime.spawn(self.clone().flush_when_woken());
        });
        true
    }
}

impl Deliverer {
    /// Routes a frame from zenoh; its writes follow soon (module comment).
    pub(crate) fn route(&mut self, frame: Frame) {
        let delivery = &self.delivery;
        let deferred = delivery.start_flusher();
        let mut r = router::lock(&delivery.router);
        r.frames(BRIDGE_LINK, std::iter::once(frame));
        self.since_flush += 1;
        if !deferred || self.since_flush >= FLUSH_EVERY {
            self.since_flush = 0;
            r.flush_touched();
            return;
        }
        let wake = !delivery.scheduled.swap(true, Ordering::Relaxed);
        drop(r);
        if wake {
            delivery.wake.notify_one();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;
    use std::time::Duration;

    use oberon_protocol::control::{Control, Hello, Overflow};
    use oberon_protocol::frame::{message_frame, split_all};
    use oberon_protocol::HeaderRef;
    use tokio::io::AsyncReadExt;
    use tokio::net::{TcpListener, TcpStream};

    use crate::events::BridgeEnd;
    use crate::queue::LinkQueue;
    use crate::router::Router;

    fn frame(seq: u64) -> Frame {
        let header = HeaderRef {
            name: "DEPTH",
            source: "remote",
            dest: None,
            seq,
            stamp: 0,
            schema: 0,
        };
        message_frame(&header, &seq).expect("a frame")
    }

    /// The hub's side of the receiver's socket, kept open meanwhile.
    type HubEnd = tokio::net::tcp::OwnedReadHalf;

    /// A bridged router with one local receiver subscribed to everything,
    /// its queue writing to a real socket; returns the router and the
    /// receiver's end of that socket.
    async fn bridged_router_with_receiver() -> (Shared, TcpStream, HubEnd) {
        let (commands, _) = tokio::sync::mpsc::unbounded_channel();
        let bridge = BridgeEnd {
            queue: Arc::new(LinkQueue::new(1024, 1 << 20, Overflow::DropOldest)),
            commands,
        };
        let mut router = Router::new(
            "test".into(),
            Some(bridge),
            Arc::new(crate::HubConfig::default()),
        );
        let queue = Arc::new(LinkQueue::new(1 << 16, 1 << 24, Overflow::DropOldest));
        let hello = Hello {
            name: "local".into(),
            version: "test".into(),
            token: None,
            replay: false,
            queue_frames: 1 << 16,
            queue_bytes: 1 << 24,
            overflow: Overflow::DropOldest,
        };
        let id = router
            .join_for_harness(hello, "local".into(), queue.clone())
            .expect("joined");
        let mut buf = bytes::BytesMut::new();
        let subscribe = Control::Subscribe {
            id: 1,
            name: "*".into(),
            source: "*".into(),
        };
        subscribe.encode(&mut buf).expect("encoded");
        let frames = split_all(&mut buf, usize::MAX).expect("valid");
        router.frames_for_harness(id, frames);
        router.flush_touched();
        let listener = TcpListener::bind("127.0.0.1:0").await.expect("bind");
        let client = TcpStream::connect(listener.local_addr().expect("addr"))
            .await
            .expect("connect");
        let (server, _) = listener.accept().await.expect("accept");
        let (read, write) = server.into_split();
        queue.attach(Arc::new(write));
        (Arc::new(Mutex::new(router)), client, read)
    }

    async fn read_frames(client: &mut TcpStream, n: usize) -> Vec<Frame> {
        let mut buf = bytes::BytesMut::new();
        let mut frames = Vec::new();
        while frames.len() < n {
            let read = tokio::time::timeout(Duration::from_secs(5), client.read_buf(&mut buf))
                .await
                .expect("frames within 5 s")
                .expect("read");
            assert!(read > 0, "socket closed");
            frames.extend(split_all(&mut buf, usize::MAX).expect("valid frames"));
        }
        frames
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 1)]
    async fn a_lone_frame_is_written_by_the_flusher_without_a_full_batch() {
        let (router, mut client, _hub) = bridged_router_with_receiver().await;
        let delivery = Delivery::new(router);
        let mut deliverer = delivery.deliverer();
        // As zenoh's callback would: on a runtime thread, one sample.
        tokio::spawn(async move { deliverer.route(frame(7)) })
            .await
            .expect("routed");
        let got = read_frames(&mut client, 1).await;
        assert_eq!(got, vec![frame(7)]);
        delivery.close();
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 1)]
    async fn a_burst_arrives_whole_and_in_order() {
        let (router, mut client, _hub) = bridged_router_with_receiver().await;
        let delivery = Delivery::new(router);
        let mut deliverer = delivery.deliverer();
        let total = FLUSH_EVERY as u64 * 3 + 5;
        tokio::spawn(async move {
            for seq in 0..total {
                deliverer.route(frame(seq));
            }
        })
        .await
        .expect("routed");
        let got = read_frames(&mut client, total as usize).await;
        assert_eq!(got, (0..total).map(frame).collect::<Vec<_>>());
        delivery.close();
    }

    #[test]
    fn off_a_runtime_each_frame_is_written_at_once() {
        let rt = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .expect("runtime");
        let (router, mut client, _hub) = rt.block_on(bridged_router_with_receiver());
        let delivery = Delivery::new(router);
        let mut deliverer = delivery.deliverer();
        // A plain thread: no runtime to run a flusher on.
        std::thread::spawn(move || deliverer.route(frame(3)))
            .join()
            .expect("routed");
        assert!(delivery.flusher.get().is_none(), "no flusher off a runtime");
        let got = rt.block_on(read_frames(&mut client, 1));
        assert_eq!(got, vec![frame(3)]);
    }
}
