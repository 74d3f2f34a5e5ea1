//! A receiver's bounded queue. The router pushes without ever waiting;
//! on overflow the oldest frames go (or the newest, if the receiver asked),
//! are counted, and the writer sends the receiver a `Dropped` notice.

use std::collections::VecDeque;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use bytes::Bytes;
use oberon_protocol::Overflow;
use tokio::sync::Notify;

#[derive(Debug, Default)]
struct State {
    frames: VecDeque<Bytes>,
    bytes: usize,
    dropped_unreported: u64,
    closed: Option<String>,
}

#[derive(Debug)]
pub struct LinkQueue {
    state: Mutex<State>,
    ready: Notify,
    max_frames: usize,
    max_bytes: usize,
    overflow: Overflow,
    dropped_total: AtomicU64,
}

/// What the writer takes in one go.
#[derive(Debug, Default)]
pub struct Batch {
    pub frames: VecDeque<Bytes>,
    pub dropped: u64,
}

impl LinkQueue {
    pub fn new(max_frames: usize, max_bytes: usize, overflow: Overflow) -> LinkQueue {
        LinkQueue {
            state: Mutex::new(State::default()),
            ready: Notify::new(),
            max_frames: max_frames.max(1),
            max_bytes: max_bytes.max(1),
            overflow,
            dropped_total: AtomicU64::new(0),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Queues a frame; returns how many frames were dropped to make room.
    pub fn push(&self, frame: Bytes) -> u64 {
        let mut state = self.lock();
        if state.closed.is_some() {
            return 0;
        }
        let mut dropped = 0;
        let len = frame.len();
        match self.overflow {
            Overflow::DropOldest => {
                while !state.frames.is_empty()
                    && (state.frames.len() >= self.max_frames || state.bytes + len > self.max_bytes)
                {
                    if let Some(old) = state.frames.pop_front() {
                        state.bytes -= old.len();
                        dropped += 1;
                    }
                }
            }
            Overflow::DropNewest => {
                if state.frames.len() >= self.max_frames || state.bytes + len > self.max_bytes {
                    dropped = 1;
                }
            }
        }
        if dropped == 0 || self.overflow == Overflow::DropOldest {
            state.bytes += len;
            state.frames.push_back(frame);
        }
        state.dropped_unreported += dropped;
        let wake = state.frames.len() == 1 || dropped > 0;
        drop(state);
        if dropped > 0 {
            self.dropped_total.fetch_add(dropped, Ordering::Relaxed);
        }
        if wake {
            self.ready.notify_one();
        }
        dropped
    }

    /// Waits for frames; swaps them out. `Err(reason)` once closed and empty.
    pub async fn take(&self, batch: &mut Batch) -> Result<(), String> {
        loop {
            {
                let mut state = self.lock();
                if !state.frames.is_empty() || state.dropped_unreported > 0 {
                    std::mem::swap(&mut state.frames, &mut batch.frames);
                    state.bytes = 0;
                    batch.dropped = std::mem::take(&mut state.dropped_unreported);
                    return Ok(());
                }
                if let Some(reason) = &state.closed {
                    return Err(reason.clone());
                }
            }
            self.ready.notified().await;
        }
    }

    /// Closes the queue; the writer drains what is queued, then ends.
    pub fn close(&self, reason: &str) {
        let mut state = self.lock();
        if state.closed.is_none() {
            state.closed = Some(reason.to_owned());
        }
        drop(state);
        self.ready.notify_one();
    }

    pub fn is_closed(&self) -> bool {
        self.lock().closed.is_some()
    }

    pub fn dropped_total(&self) -> u64 {
        self.dropped_total.load(Ordering::Relaxed)
    }

    pub fn len(&self) -> usize {
        self.lock().frames.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drop_oldest_keeps_the_newest() {
        let q = LinkQueue::new(3, 1 << 20, Overflow::DropOldest);
        for i in 0..5u8 {
            q.push(Bytes::from(vec![i]));
        }
        assert_eq!(q.dropped_total(), 2);
        let mut batch = Batch::default();
        futures_lite_block_on(q.take(&mut batch)).expect("open");
        assert_eq!(batch.dropped, 2);
        let kept: Vec<u8> = batch.frames.iter().map(|b| b[0]).collect();
        assert_eq!(kept, vec![2, 3, 4]);
    }

    #[test]
    fn byte_limit_and_drop_newest() {
        let q = LinkQueue::new(100, 10, Overflow::DropNewest);
        assert_eq!(q.push(Bytes::from(vec![0; 6])), 0);
        assert_eq!(q.push(Bytes::from(vec![1; 6])), 1);
        assert_eq!(q.len(), 1);
    }

    fn futures_lite_block_on<F: std::future::Future>(f: F) -> F::Output {
        tokio::runtime::Builder::new_current_thread()
            .build()
            .expect("runtime")
            .block_on(f)
    }
}
