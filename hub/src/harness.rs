//! Drives the real router synchronously, without sockets: for the criterion
//! bench and unit tests of the per-frame path.

use std::sync::Arc;

use oberon_protocol::control::{Control, Hello, Overflow};
use oberon_protocol::frame::{split_all, Frame};

use crate::queue::{Batch, LinkQueue};
use crate::router::Router;
use crate::table::LinkId;

#[derive(Debug)]
pub struct RouterHarness {
    router: Router,
    pub sender: LinkId,
    pub receivers: Vec<(LinkId, Arc<LinkQueue>)>,
}

impl RouterHarness {
    /// A sender named `source` and `n` receivers subscribed to `name_glob`.
    pub fn new(source: &str, n: usize, name_glob: &str) -> RouterHarness {
        let mut router = Router::new("bench".into(), None, Arc::new(crate::HubConfig::default()));
        let mut join = |name: &str| {
            let queue = Arc::new(LinkQueue::new(1 << 20, 1 << 30, Overflow::DropOldest));
            let hello = Hello {
                name: name.into(),
                version: "bench".into(),
                token: None,
                replay: false,
                queue_frames: 1 << 20,
                queue_bytes: 1 << 30,
                overflow: Overflow::DropOldest,
            };
            let id = router
                .join_for_harness(hello, "local".into(), queue.clone())
                .expect("unique names");
            (id, queue)
        };
        let (sender, _) = join(source);
        let receivers: Vec<_> = (0..n).map(|i| join(&format!("rx{i}"))).collect();
        let mut harness = RouterHarness {
            router,
            sender,
            receivers,
        };
        for (id, _) in harness.receivers.clone() {
            let mut buf = bytes::BytesMut::new();
            let sub = Control::Subscribe {
                id: 1,
                name: name_glob.into(),
                source: "*".into(),
            };
            sub.encode(&mut buf).expect("encode");
            for frame in split_all(&mut buf, usize::MAX).expect("valid") {
                harness.router.frames_for_harness(id, vec![frame]);
            }
        }
        harness.drain();
        harness
    }

    /// Routes frames as if `sender` had sent them.
    pub fn route(&mut self, frames: Vec<Frame>) {
        self.router.frames_for_harness(self.sender, frames);
    }

    /// Empties every receiver queue; returns the frames delivered.
    pub fn drain(&mut self) -> usize {
        let mut total = 0;
        let mut batch = Batch::default();
        for (_, q) in &self.receivers {
            while !q.is_empty() {
                if !matches!(poll_once(q.take(&mut batch)), Some(Ok(()))) {
                    break;
                }
                total += batch.frames.len();
                batch.frames.clear();
            }
        }
        total
    }
}

/// Polls a future once: a take on a non-empty queue is ready at once.
fn poll_once<F: std::future::Future>(f: F) -> Option<F::Output> {
    let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
    match std::pin::pin!(f).poll(&mut cx) {
        std::task::Poll::Ready(v) => Some(v),
        std::task::Poll::Pending => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use oberon_protocol::frame::message_frame;
    use oberon_protocol::HeaderRef;

    #[test]
    fn broadcast_goes_once_to_each_receiver() {
        let mut h = RouterHarness::new("flood", 3, "DATA*");
        let header = HeaderRef {
            name: "DATA",
            source: "flood",
            dest: None,
            seq: 0,
            stamp: 0,
            schema: 1,
        };
        let frame = message_frame(&header, &1u8).expect("encode");
        h.route(vec![frame.clone(), frame]);
        // JOINED events went out before the subscriptions; only data now.
        assert_eq!(h.drain(), 6);
    }
}
