//! The outgoing byte buffer shared by publishers and the writer task.
//!
//! Publishers encode straight into it under a short lock; the writer swaps
//! it out whole and writes it in one syscall, so a flood is batched. When it
//! holds more than its limit, publishers wait: backpressure, not loss.

use std::sync::Mutex;

use bytes::BytesMut;
use tokio::sync::Notify;

#[derive(Debug)]
struct State {
    buf: BytesMut,
    next_seq: u64,
    closed: bool,
}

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
        loop {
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
            self.data.notify_one();
        }
        Ok(seq)
    }

    /// Waits for data and swaps it into `spare` (which must be empty).
    pub(crate) async fn take(&self, spare: &mut BytesMut) -> Result<(), Closed> {
        loop {
            {
                let mut state = self.lock();
                if !state.buf.is_empty() {
                    std::mem::swap(&mut state.buf, spare);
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

    /// Refuses further pushes and wakes everyone waiting.
    pub(crate) fn close(&self) {
        self.lock().closed = true;
        self.space.notify_waiters();
        self.data.notify_one();
    }
}
