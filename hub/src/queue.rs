//! A receiver's bounded queue. The router pushes without ever waiting;
//! on overflow the oldest frames go (or the newest, if the receiver asked),
//! are counted, and the writer sends the receiver a `Dropped` notice.
//!
//! When the writer is idle, the router writes a batch's frames straight to
//! the socket at the end of the batch (`flush_now`), saving the hop to the
//! writer task on the latency path. Whatever the socket does not take is
//! the writer's; a frame cut short waits in `partial`, which is never
//! dropped: it is the tail of a frame already begun on the wire.
//!
//! Every queue draws on one [`Budget`] shared by all receivers: a frame
//! that the budget cannot hold is an overflow like a full queue's.
//!
//! Closing throws the queue away and counts what it held, frames the
//! writer took but had not written included, so that a link's close never
//! loses frames without a count.

use std::collections::VecDeque;
use std::io::IoSlice;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

use bytes::Bytes;
use oberon_protocol::Overflow;
use tokio::net::tcp::OwnedWriteHalf;
use tokio::sync::Notify;

#[derive(Debug, Default)]
struct State {
    frames: VecDeque<Bytes>,
    bytes: usize,
    dropped_unreported: u64,
    closed: Option<String>,
    socket: Option<Arc<OwnedWriteHalf>>,
    writing: bool,
    partial: Option<Bytes>,
    flush_pending: bool,
    /// Bytes the writer took and has not yet reported written.
    in_flight: usize,
    /// Frames the writer took and has not yet put on the wire.
    in_flight_frames: u64,
    /// Frames thrown away undelivered when the queue closed: queued, or
    /// taken by the writer but not yet written.
    discarded: u64,
    /// Overflow drops the receiver had not been told of when it closed.
    unannounced: u64,
}

/// Bytes queued across all receivers, against one limit.
#[derive(Debug)]
pub struct Budget {
    limit: usize,
    used: AtomicUsize,
}

impl Budget {
    pub fn new(limit: usize) -> Budget {
        Budget {
            limit,
            used: AtomicUsize::new(0),
        }
    }

    pub fn unlimited() -> Budget {
        Budget::new(usize::MAX)
    }

    /// Takes `n` bytes if they fit: one atomic add on the delivery path,
    /// undone when it overshoots.
    fn try_take(&self, n: usize) -> bool {
        let before = self.used.fetch_add(n, Ordering::Relaxed);
        if before.saturating_add(n) <= self.limit {
            return true;
        }
        self.used.fetch_sub(n, Ordering::Relaxed);
        false
    }

    fn release(&self, n: usize) {
        if n > 0 {
            self.used.fetch_sub(n, Ordering::Relaxed);
        }
    }

    /// Bytes held now.
    pub fn used(&self) -> usize {
        self.used.load(Ordering::Relaxed)
    }

    pub fn limit(&self) -> usize {
        self.limit
    }
}

#[derive(Debug)]
pub struct LinkQueue {
    state: Mutex<State>,
    ready: Notify,
    max_frames: usize,
    max_bytes: usize,
    overflow: Overflow,
    dropped_total: AtomicU64,
    budget: Arc<Budget>,
}

/// What the writer takes in one go.
/// What a push did.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Pushed {
    /// Frames dropped to make room.
    pub dropped: u64,
    /// The router must call `flush_now` on this queue after its batch.
    pub schedule_flush: bool,
}

#[derive(Debug, Default)]
pub struct Batch {
    /// The unwritten tail of a frame begun by a direct write: goes first.
    pub partial: Option<Bytes>,
    pub frames: VecDeque<Bytes>,
    pub dropped: u64,
}

impl LinkQueue {
    pub fn new(max_frames: usize, max_bytes: usize, overflow: Overflow) -> LinkQueue {
        LinkQueue::with_budget(
            max_frames,
            max_bytes,
            overflow,
            Arc::new(Budget::unlimited()),
        )
    }

    /// A queue whose bytes also count against the shared `budget`.
    pub fn with_budget(
        max_frames: usize,
        max_bytes: usize,
        overflow: Overflow,
        budget: Arc<Budget>,
    ) -> LinkQueue {
        LinkQueue {
            state: Mutex::new(State::default()),
            ready: Notify::new(),
            max_frames: max_frames.max(1),
            max_bytes: max_bytes.max(1),
            overflow,
            dropped_total: AtomicU64::new(0),
            budget,
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Queues a frame. With a socket attached the router then calls
    /// [`flush_now`](Self::flush_now) once per batch when `schedule_flush`
    /// says so; without one the writer task is woken here.
    pub fn push(&self, frame: Bytes) -> Pushed {
        let mut state = self.lock();
        if state.closed.is_some() {
            return Pushed::default();
        }
        let mut dropped = 0;
        let len = frame.len();
        let mut reserved = self.budget.try_take(len);
        let full = |state: &State| {
            state.frames.len() >= self.max_frames || state.bytes + len > self.max_bytes
        };
        let keep = match self.overflow {
            Overflow::DropOldest => {
                while !state.frames.is_empty() && (!reserved || full(&state)) {
                    if let Some(old) = state.frames.pop_front() {
                        state.bytes -= old.len();
                        self.budget.release(old.len());
                        dropped += 1;
                    }
                    if !reserved {
                        reserved = self.budget.try_take(len);
                    }
                }
                reserved
            }
            Overflow::DropNewest => reserved && !full(&state),
        };
        if keep {
            state.bytes += len;
            state.frames.push_back(frame);
        } else {
            if reserved {
                self.budget.release(len);
            }
            dropped += 1;
        }
        state.dropped_unreported += dropped;
        let schedule_flush =
            state.socket.is_some() && !std::mem::replace(&mut state.flush_pending, true);
        let wake = state.socket.is_none() && (state.frames.len() == 1 || dropped > 0);
        drop(state);
        if dropped > 0 {
            self.dropped_total.fetch_add(dropped, Ordering::Relaxed);
        }
        if wake {
            self.ready.notify_one();
        }
        Pushed {
            dropped,
            schedule_flush,
        }
    }

    /// Called by the router at the end of a batch: when the writer is idle,
    /// writes what is queued straight to the socket (one vectored,
    /// non-blocking write per 64 frames), saving the hop to the writer task;
    /// whatever the socket does not take is left to the writer.
    pub fn flush_now(&self) {
        let mut state = self.lock();
        state.flush_pending = false;
        let idle = !state.writing
            && state.partial.is_none()
            && state.dropped_unreported == 0
            && state.closed.is_none();
        if let (true, Some(socket)) = (idle, state.socket.clone()) {
            while !state.frames.is_empty() && state.partial.is_none() {
                let slices: Vec<IoSlice<'_>> = state
                    .frames
                    .iter()
                    .take(64)
                    .map(|f| IoSlice::new(f))
                    .collect();
                let Ok(mut written) = socket.try_write_vectored(&slices) else {
                    break;
                };
                drop(slices);
                if written == 0 {
                    break;
                }
                let mut freed = 0;
                while written > 0 {
                    let Some(front) = state.frames.pop_front() else {
                        break;
                    };
                    state.bytes -= front.len();
                    freed += front.len();
                    if front.len() <= written {
                        written -= front.len();
                    } else {
                        state.partial = Some(front.slice(written..));
                        written = 0;
                    }
                }
                self.budget.release(freed);
            }
        }
        let leftovers =
            !state.frames.is_empty() || state.partial.is_some() || state.dropped_unreported > 0;
        drop(state);
        if leftovers {
            self.ready.notify_one();
        }
    }

    /// Waits for frames; swaps them out. `Err(reason)` once closed and empty.
    pub async fn take(&self, batch: &mut Batch) -> Result<(), String> {
        loop {
            {
                let mut state = self.lock();
                if !state.frames.is_empty()
                    || state.dropped_unreported > 0
                    || state.partial.is_some()
                {
                    std::mem::swap(&mut state.frames, &mut batch.frames);
                    state.in_flight += std::mem::take(&mut state.bytes);
                    batch.partial = state.partial.take();
                    state.in_flight_frames =
                        (batch.frames.len() + usize::from(batch.partial.is_some())) as u64;
                    batch.dropped = std::mem::take(&mut state.dropped_unreported);
                    state.writing = true;
                    return Ok(());
                }
                if let Some(reason) = &state.closed {
                    return Err(reason.clone());
                }
            }
            self.ready.notified().await;
        }
    }

    /// Lets pushes write directly to this socket.
    pub fn attach(&self, socket: Arc<OwnedWriteHalf>) {
        self.lock().socket = Some(socket);
    }

    /// The writer put `frames` more of its batch on the wire.
    pub fn sent(&self, frames: u64) {
        let mut state = self.lock();
        state.in_flight_frames = state.in_flight_frames.saturating_sub(frames);
    }

    /// The writer put its batch on the wire.
    pub fn written(&self) {
        let mut state = self.lock();
        state.writing = false;
        state.in_flight_frames = 0;
        self.budget.release(std::mem::take(&mut state.in_flight));
    }

    /// Closes the queue and throws away what it holds; the first close
    /// counts the frames so lost (see [`discarded`](Self::discarded)).
    pub fn close(&self, reason: &str) {
        let mut state = self.lock();
        if state.closed.is_none() {
            state.closed = Some(reason.to_owned());
            state.discarded = state.frames.len() as u64
                + state.in_flight_frames
                + u64::from(state.partial.is_some());
            state.unannounced = std::mem::take(&mut state.dropped_unreported);
            state.in_flight_frames = 0;
        }
        state.socket = None;
        // The memory goes back now, not when the last handle drops.
        self.budget
            .release(std::mem::take(&mut state.bytes) + std::mem::take(&mut state.in_flight));
        state.frames = VecDeque::new();
        state.partial = None;
        drop(state);
        self.ready.notify_one();
    }

    pub fn is_closed(&self) -> bool {
        self.lock().closed.is_some()
    }

    /// Frames lost when the queue closed: 0 while open.
    pub fn discarded(&self) -> u64 {
        self.lock().discarded
    }

    /// Overflow drops (counted in `dropped_total`) whose `Dropped` notice
    /// never went out because the queue closed first.
    pub fn unannounced(&self) -> u64 {
        self.lock().unannounced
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

impl Drop for LinkQueue {
    fn drop(&mut self) {
        let state = self.lock();
        self.budget.release(state.bytes + state.in_flight);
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
        assert_eq!(q.push(Bytes::from(vec![0; 6])).dropped, 0);
        assert_eq!(q.push(Bytes::from(vec![1; 6])).dropped, 1);
        assert_eq!(q.len(), 1);
    }

    #[test]
    fn the_shared_budget_bounds_all_queues_and_comes_back_on_close() {
        let budget = Arc::new(Budget::new(10));
        let a = LinkQueue::with_budget(100, 100, Overflow::DropOldest, budget.clone());
        let b = LinkQueue::with_budget(100, 100, Overflow::DropNewest, budget.clone());
        assert_eq!(a.push(Bytes::from(vec![0; 6])).dropped, 0);
        assert_eq!(b.push(Bytes::from(vec![1; 6])).dropped, 1, "over budget");
        assert_eq!(
            a.push(Bytes::from(vec![2; 6])).dropped,
            1,
            "oldest made room"
        );
        assert_eq!(budget.used(), 6);
        a.close("gone");
        assert_eq!(budget.used(), 0);
        assert_eq!(b.push(Bytes::from(vec![3; 6])).dropped, 0);
    }

    #[test]
    fn close_counts_queued_unwritten_and_unannounced_frames() {
        let q = LinkQueue::new(4, 1 << 20, Overflow::DropOldest);
        for i in 0..6u8 {
            q.push(Bytes::from(vec![i]));
        }
        let mut batch = Batch::default();
        futures_lite_block_on(q.take(&mut batch)).expect("open");
        q.sent(1); // one of the four taken reached the socket
        q.push(Bytes::from(vec![9]));
        q.push(Bytes::from(vec![10]));
        q.close("ping timeout");
        // 3 taken but unwritten + 2 queued; the 2 overflow drops went
        // out with the batch.
        assert_eq!(q.discarded(), 5);
        assert_eq!(q.unannounced(), 0);
        q.close("again");
        assert_eq!(q.discarded(), 5, "the first close counts");
        assert!(q.is_empty());
    }

    #[test]
    fn unannounced_overflow_drops_count_as_discarded() {
        let q = LinkQueue::new(2, 1 << 20, Overflow::DropOldest);
        for i in 0..5u8 {
            q.push(Bytes::from(vec![i]));
        }
        q.close("gone");
        assert_eq!(q.discarded(), 2);
        assert_eq!(q.unannounced(), 3);
        assert_eq!(q.dropped_total(), 3);
    }

    fn futures_lite_block_on<F: std::future::Future>(f: F) -> F::Output {
        tokio::runtime::Builder::new_current_thread()
            .build()
            .expect("runtime")
            .block_on(f)
    }
}
