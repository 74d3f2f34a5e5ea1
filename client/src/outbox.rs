//! The outgoing byte buffer shared by publishers and the writer task.
//!
//! Publishers encode straight into it under a short lock. Sporadic traffic
//! (nothing buffered, the writer idle, no push into an empty buffer in the
//! last `DIRECT_GAP`) is written to the socket by the publisher itself with a
//! non-blocking `try_write`: no task hop on the latency path. A burst is
//! left to the writer task, which swaps the buffer out whole and writes it
//! in one go, so a flood costs one syscall per batch, not per message.
//! When the buffer holds more than its limit, publishers wait:
//! backpressure, not loss.

use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use bytes::{Buf, BytesMut};
use tokio::net::tcp::OwnedWriteHalf;
use tokio::sync::Notify;

#[derive(Debug)]
struct State {
    buf: BytesMut,
    next_seq: u64,
    closed: bool,
    /// The live link's socket, for the direct write.
    socket: Option<Arc<OwnedWriteHalf>>,
    /// The writer holds a swapped-out chunk not yet fully written.
    writing: bool,
    /// When a frame was last appended to an empty buffer: a short gap
    /// means a burst.
    last_push: Option<Instant>,
}

/// Messages closer together than this are a burst and go to the writer.
const DIRECT_GAP: Duration = Duration::from_micros(10);

#[derive(Debug)]
pub(crate) struct Outbox {
    state: Mutex<State>,
    data: Notify,
    space: Notify,
    limit: usize,
}

/// The outbox was closed for good.
#[derive(Debug)]
pub(crate) struct Closed;

impl Outbox {
    pub(crate) fn new(limit: usize) -> Outbox {
        Outbox {
            state: Mutex::new(State {
                buf: BytesMut::with_capacity(64 * 1024),
                next_seq: 0,
                closed: false,
                socket: None,
                writing: false,
                last_push: None,
            }),
            data: Notify::new(),
            space: Notify::new(),
            limit,
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        // A panic while holding this lock cannot leave the buffer torn
        // (encoders truncate on error), so a poisoned lock is still usable.
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Appends with `write(buf, seq)`, waiting while the buffer is over its limit.
    pub(crate) async fn push<E>(
        &self,
        mut write: impl FnMut(&mut BytesMut, u64) -> Result<(), E>,
    ) -> Result<Result<u64, E>, Closed> {
        // The common case, room in the buffer, takes the lock once and
        // never touches the Notify: that is a good part of a publish.
        {
            let mut state = self.lock();
            if state.closed {
                return Err(Closed);
            }
            if state.buf.len() < self.limit {
                return Ok(self.append(&mut state, &mut write, true));
            }
        }
        loop {
            // Register for `space` before looking again, so that a writer
            // draining the buffer in between cannot be missed.
            let notified = self.space.notified();
            tokio::pin!(notified);
            notified.as_mut().enable();
            {
                let mut state = self.lock();
                if state.closed {
                    return Err(Closed);
                }
                if state.buf.len() < self.limit {
                    return Ok(self.append(&mut state, &mut write, true));
                }
            }
            notified.await;
        }
    }

    /// Appends ignoring the limit: control frames must never wait. They
    /// take no sequence number.
    pub(crate) fn push_now<E>(
        &self,
        mut write: impl FnMut(&mut BytesMut, u64) -> Result<(), E>,
    ) -> Result<Result<u64, E>, Closed> {
        let mut state = self.lock();
        if state.closed {
            return Err(Closed);
        }
        Ok(self.append(&mut state, &mut write, false))
    }

    fn append<E>(
        &self,
        state: &mut State,
        write: &mut impl FnMut(&mut BytesMut, u64) -> Result<(), E>,
        message: bool,
    ) -> Result<u64, E> {
        let was_empty = state.buf.is_empty();
        let seq = state.next_seq;
        write(&mut state.buf, seq)?;
        if message {
            state.next_seq += 1;
        }
        if was_empty {
            // Only a push into an empty buffer may write directly, so only
            // it reads the clock: in a flood the buffer is rarely empty.
            let now = Instant::now();
            let sporadic = state.last_push.is_none_or(|t| now - t >= DIRECT_GAP);
            state.last_push = Some(now);
            if let (false, true, Some(socket)) = (state.writing, sporadic, &state.socket) {
                // Nothing is ahead of this frame: write it now. A short or
                // refused write leaves the rest for the writer task, which
                // also meets and reports any socket error.
                if let Ok(n) = socket.try_write(&state.buf) {
                    state.buf.advance(n);
                }
            }
            if !state.buf.is_empty() {
                self.data.notify_one();
            }
        }
        Ok(seq)
    }

    /// A new link: its socket for the direct write (None over TLS, whose
    /// writes all go through the writer task).
    pub(crate) fn attach(&self, socket: Option<Arc<OwnedWriteHalf>>) {
        let mut state = self.lock();
        state.socket = socket;
        state.writing = false;
    }

    /// Forgets the socket of a link that ended.
    pub(crate) fn detach(&self) {
        let mut state = self.lock();
        state.socket = None;
        state.writing = false;
    }

    /// Waits for data and swaps it into `spare` (which must be empty); the
    /// caller must call `written` once it is on the wire.
    pub(crate) async fn take(&self, spare: &mut BytesMut) -> Result<(), Closed> {
        loop {
            {
                let mut state = self.lock();
                if !state.buf.is_empty() {
                    std::mem::swap(&mut state.buf, spare);
                    state.writing = true;
                    drop(state);
                    self.space.notify_waiters();
                    return Ok(());
                }
                if state.closed {
                    return Err(Closed);
                }
            }
            self.data.notified().await;
        }
    }

    /// The writer finished its chunk: publishers may write directly again.
    pub(crate) fn written(&self) {
        self.lock().writing = false;
    }

    /// Refuses further pushes and wakes everyone waiting.
    pub(crate) fn close(&self) {
        self.lock().closed = true;
        self.space.notify_waiters();
        self.data.notify_one();
    }
}
