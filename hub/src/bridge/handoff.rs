//! Frames from zenoh's receive thread to the bridge's inbound task.
//!
//! The subscriber's callback (on zenoh's rx thread) appends each frame under
//! a lock; the inbound task takes everything queued in one swap and hands it
//! to the router as one batch. Compared with zenoh's FIFO handler (a flume
//! channel read one sample at a time) the task pays one lock per batch, not
//! per sample, and the rx thread is woken only when the queue was full.
//! A full queue blocks the callback, as the FIFO handler does: zenoh then
//! holds the sender back (Block congestion control), nothing is dropped.

use std::sync::{Condvar, Mutex, MutexGuard};

use oberon_protocol::frame::Frame;
use zenoh::key_expr::KeyExpr;

/// Frames queued at most before the callback waits.
pub(crate) const QUEUED: usize = 4096;

/// Bytes queued at most before the callback waits (one frame is always
/// taken, however large: the frame limit bounds it). Frames here are not
/// yet in any receiver's queue, so the hub's memory budget does not see
/// them: this bound does.
pub(crate) const QUEUED_BYTES: usize = 64 << 20;

#[derive(Default)]
struct State {
    frames: Vec<Frame>,
    /// Wire bytes of `frames`.
    bytes: usize,
    /// Keys seen for the first time, for the task to declare (declaring
    /// takes zenoh's routing tables, which the rx thread may be reading).
    new_keys: Vec<KeyExpr<'static>>,
    closed: bool,
}

/// The queue between the callback and the task.
#[derive(Default)]
pub(crate) struct Handoff {
    state: Mutex<State>,
    room: Condvar,
    ready: tokio::sync::Notify,
}

/// What the task took in one go.
#[derive(Default)]
pub(crate) struct Taken {
    pub frames: Vec<Frame>,
    pub new_keys: Vec<KeyExpr<'static>>,
}

impl Handoff {
    fn lock(&self) -> MutexGuard<'_, State> {
        // A panic elsewhere while holding the lock leaves plain data behind.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Queues a frame (and a key to declare), waiting while the queue is full.
    pub(crate) fn push(&self, frame: Option<Frame>, new_key: Option<KeyExpr<'static>>) {
        let mut state = self.lock();
        while (state.frames.len() >= QUEUED || state.bytes >= QUEUED_BYTES) && !state.closed {
            state = self.room.wait(state).unwrap_or_else(|e| e.into_inner());
        }
        if state.closed {
            return;
        }
        let was_empty = state.frames.is_empty() && state.new_keys.is_empty();
        state.bytes += frame.as_ref().map_or(0, Frame::wire_len);
        state.frames.extend(frame);
        state.new_keys.extend(new_key);
        drop(state);
        if was_empty {
            // Stores a permit when the task is not waiting yet: no lost wake-up.
            self.ready.notify_one();
        }
    }

    /// Waits for frames or keys and takes all of them.
    pub(crate) async fn take(&self) -> Taken {
        loop {
            {
                let mut state = self.lock();
                if !state.frames.is_empty() || !state.new_keys.is_empty() {
                    state.bytes = 0;
                    let taken = Taken {
                        frames: std::mem::replace(&mut state.frames, Vec::with_capacity(256)),
                        new_keys: std::mem::take(&mut state.new_keys),
                    };
                    drop(state);
                    self.room.notify_all();
                    return taken;
                }
            }
            self.ready.notified().await;
        }
    }

    /// Lets a waiting callback go and drops whatever arrives from now on.
    pub(crate) fn close(&self) {
        self.lock().closed = true;
        self.room.notify_all();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;
    use std::time::Duration;

    fn frame(i: u32) -> Frame {
        let mut bytes = Vec::new();
        // Length prefix 2, header length 0 (a control frame): only the
        // identity matters here.
        bytes.extend_from_slice(&6u32.to_le_bytes());
        bytes.extend_from_slice(&0u16.to_le_bytes());
        bytes.extend_from_slice(&i.to_le_bytes());
        Frame::from_wire(bytes.into(), usize::MAX).expect("a valid frame")
    }

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_full_queue_holds_the_callback_back_and_loses_nothing() {
        let handoff = Arc::new(Handoff::default());
        let total = (QUEUED * 3) as u32;
        let pusher = {
            let handoff = handoff.clone();
            std::thread::spawn(move || {
                for i in 0..total {
                    handoff.push(Some(frame(i)), None);
                }
            })
        };
        // Let the callback fill the queue and wait.
        tokio::time::sleep(Duration::from_millis(100)).await;
        let mut seen = Vec::new();
        while seen.len() < total as usize {
            let taken = handoff.take().await;
            assert!(taken.frames.len() <= QUEUED, "never more than the bound");
            seen.extend(taken.frames);
        }
        pusher.join().expect("pusher");
        let order: Vec<Frame> = (0..total).map(frame).collect();
        assert_eq!(seen, order, "every frame once, in order");
    }

    /// A frame of `len` wire bytes.
    fn big(len: usize) -> Frame {
        let mut bytes = Vec::with_capacity(len);
        bytes.extend_from_slice(&((len - 4) as u32).to_le_bytes());
        bytes.extend_from_slice(&0u16.to_le_bytes());
        bytes.resize(len, 0);
        Frame::from_wire(bytes.into(), usize::MAX).expect("a valid frame")
    }

    #[tokio::test]
    async fn queued_bytes_hold_the_callback_back_too() {
        let handoff = Arc::new(Handoff::default());
        let size = 8 << 20;
        for _ in 0..QUEUED_BYTES / size {
            handoff.push(Some(big(size)), None);
        }
        let pusher = {
            let handoff = handoff.clone();
            std::thread::spawn(move || handoff.push(Some(big(size)), None))
        };
        tokio::time::sleep(Duration::from_millis(50)).await;
        assert!(!pusher.is_finished(), "64 MiB queued hold the callback");
        assert_eq!(handoff.take().await.frames.len(), QUEUED_BYTES / size);
        pusher.join().expect("released by the take");
        assert_eq!(handoff.take().await.frames.len(), 1);
    }

    #[tokio::test]
    async fn close_releases_a_waiting_callback() {
        let handoff = Arc::new(Handoff::default());
        for i in 0..QUEUED as u32 {
            handoff.push(Some(frame(i)), None);
        }
        let pusher = {
            let handoff = handoff.clone();
            std::thread::spawn(move || handoff.push(Some(frame(0)), None))
        };
        tokio::time::sleep(Duration::from_millis(50)).await;
        assert!(!pusher.is_finished(), "a full queue holds the callback");
        handoff.close();
        pusher.join().expect("released by close");
        assert_eq!(handoff.take().await.frames.len(), QUEUED);
    }

    #[tokio::test]
    async fn a_key_alone_wakes_the_task() {
        let handoff = Handoff::default();
        let key = KeyExpr::new("oberon/d/msg/A/b").expect("key");
        handoff.push(None, Some(key.clone()));
        let taken = tokio::time::timeout(Duration::from_secs(1), handoff.take())
            .await
            .expect("woken");
        assert_eq!(taken.new_keys, vec![key]);
        assert!(taken.frames.is_empty());
    }
}
