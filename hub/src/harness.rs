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
    /// The sender's queue: what the hub tells it (delivery errors).
    pub sender_queue: Arc<LinkQueue>,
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
        let (sender, sender_queue) = join(source);
        let receivers: Vec<_> = (0..n).map(|i| join(&format!("rx{i}"))).collect();
        let mut harness = RouterHarness {
            router,
            sender,
            sender_queue,
            receivers,
        };
        for (id, _) in harness.receivers.clone() {
            let sub = Control::Subscribe {
                id: 1,
                name: name_glob.into(),
                source: "*".into(),
            };
            harness.control(id, &sub);
        }
        harness.drain();
        harness
    }

    /// Routes a control frame as if `link` had sent it.
    pub fn control(&mut self, link: LinkId, control: &Control) {
        let mut buf = bytes::BytesMut::new();
        control.encode(&mut buf).expect("encode");
        let frames = split_all(&mut buf, usize::MAX).expect("valid");
        self.router.frames_for_harness(link, frames);
    }

    /// The receiver `link` leaves the hub.
    #[cfg(test)]
    pub(crate) fn leave(&mut self, link: LinkId) {
        self.router.handle(crate::events::Event::Leave {
            link,
            reason: "left".into(),
            incident: false,
        });
    }

    /// Routes frames as if `sender` had sent them.
    pub fn route(&mut self, frames: Vec<Frame>) {
        self.router.frames_for_harness(self.sender, frames);
    }

    /// Empties every receiver queue; returns the frames delivered.
    pub fn drain(&mut self) -> usize {
        self.receivers.iter().map(|(_, q)| take_all(q).len()).sum()
    }
}

/// Every frame in `queue`.
pub fn take_all(queue: &LinkQueue) -> Vec<bytes::Bytes> {
    let mut frames = Vec::new();
    let mut batch = Batch::default();
    while !queue.is_empty() {
        if !matches!(poll_once(queue.take(&mut batch)), Some(Ok(()))) {
            break;
        }
        frames.extend(batch.frames.drain(..));
    }
    frames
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
        let frame = data(None, 0);
        h.route(vec![frame.clone(), frame]);
        // JOINED events went out before the subscriptions; only data now.
        assert_eq!(h.drain(), 6);
    }

    fn data(dest: Option<&str>, seq: u64) -> Frame {
        data_from("flood", dest, seq)
    }

    fn data_from(source: &str, dest: Option<&str>, seq: u64) -> Frame {
        let header = HeaderRef {
            name: "DATA",
            source,
            dest,
            seq,
            stamp: 0,
            schema: 1,
        };
        message_frame(&header, &1u8).expect("encode")
    }

    fn frames_in(queue: &LinkQueue) -> usize {
        take_all(queue).len()
    }

    /// Control frames in `queue` that are delivery errors.
    fn delivery_errors(queue: &LinkQueue) -> usize {
        take_all(queue)
            .into_iter()
            .filter_map(|bytes| {
                let mut buf = bytes::BytesMut::from(&bytes[..]);
                split_all(&mut buf, usize::MAX).ok()?.pop()
            })
            .filter(|f| f.is_control())
            .filter(|f| matches!(Control::decode(f), Ok(Control::DeliveryError { .. })))
            .count()
    }

    #[test]
    fn a_repeated_name_follows_subscriptions_made_and_dropped_between_frames() {
        let mut h = RouterHarness::new("flood", 2, "NONE");
        let (rx0, q0) = h.receivers[0].clone();
        let (_, q1) = h.receivers[1].clone();
        h.route(vec![data(None, 0)]);
        assert_eq!(h.drain(), 0);
        let sub = Control::Subscribe {
            id: 2,
            name: "DA*".into(),
            source: "flo*".into(),
        };
        h.control(rx0, &sub);
        h.route(vec![data(None, 1), data(None, 2)]);
        assert_eq!((frames_in(&q0), frames_in(&q1)), (2, 0));
        h.control(rx0, &Control::Unsubscribe { id: 2 });
        h.route(vec![data(None, 3)]);
        assert_eq!(h.drain(), 0);
    }

    #[test]
    fn a_repeated_destination_that_left_gets_a_delivery_error() {
        let mut h = RouterHarness::new("flood", 2, "NONE");
        let (rx0, q0) = h.receivers[0].clone();
        h.route(vec![data(Some("rx0"), 0), data(Some("rx0"), 1)]);
        assert_eq!(frames_in(&q0), 2);
        take_all(&h.sender_queue);
        h.leave(rx0);
        h.route(vec![data(Some("rx0"), 2), data(Some("rx0"), 3)]);
        assert_eq!(delivery_errors(&h.sender_queue), 2);
        assert_eq!(h.drain(), 0);
    }

    #[test]
    fn a_refused_source_is_refused_on_every_repeat() {
        let mut h = RouterHarness::new("flood", 1, "*");
        let forged = data_from("someone-else", None, 0);
        take_all(&h.sender_queue);
        h.route(vec![forged.clone(), forged.clone(), forged]);
        assert_eq!(delivery_errors(&h.sender_queue), 3);
        assert_eq!(h.drain(), 0);
    }
}
