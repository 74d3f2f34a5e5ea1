//! The logger's receiving side: a task of its own that takes frames from
//! a raw `*` subscription in batches (one wake-up per batch, not per frame)
//! and hands them to the writing thread, turns link events into gap
//! commands, flushes and publishes LOGGER_STATUS on wall time.
//!
//! It is not the framework's inbox: the framework hands an app one frame
//! per call (a select over five sources, a header decode, two clock reads
//! and a span each), where this path wakes once per batch of up to 1024;
//! at the hub's full rate the logger has well under a microsecond per
//! frame for everything. (Not measured side by side yet.)

use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::{Duration, Instant};

use oberon_client::{Comms, CommsEvent, RawSubscription};
use oberon_protocol::payloads::LOGGER_STATUS;
use oberon_protocol::{now_ns, Frame};
use tokio::sync::broadcast::error::RecvError;
use tokio::sync::{mpsc, oneshot, Semaphore};

use crate::log_files::{Cmd, Shared};

/// Frames handed to the writing thread at once, at most.
pub const BATCH: usize = 1024;

/// Bytes of frames between receiving and writing, at most: the hub queues
/// the rest for us (up to its budget), and drops and counts beyond that.
pub const BUFFER_BYTES: u32 = 256 << 20;

/// Longest wait at shutdown for the hub to say what it had routed to us:
/// a full queue at the hub takes about a second to take in.
const DRAIN_WAIT: Duration = Duration::from_secs(10);

/// The receiving task's state.
pub struct Receiver {
    pub comms: Comms,
    pub sub: RawSubscription,
    pub tx: mpsc::Sender<Cmd>,
    pub shared: Arc<Shared>,
    /// How often the writer flushes when idle and LOGGER_STATUS goes out.
    pub flush_interval: Duration,
    pub status_interval: Duration,
}

/// Why the receiving side stopped before it was told to.
pub type Stopped = Result<(), String>;

impl Receiver {
    /// Receives until `stop` fires (then takes in what the hub had routed
    /// before it) or the writer or the link fails.
    pub async fn run(mut self, mut stop: oneshot::Receiver<()>) -> Stopped {
        let budget = Arc::new(Semaphore::new(BUFFER_BYTES as usize));
        let mut events = self.comms.events();
        let mut tick = tokio::time::interval(self.status_interval.min(self.flush_interval));
        let mut last_status = Instant::now();
        let mut disconnected = false;
        let mut batch = Vec::with_capacity(BATCH);
        loop {
            tokio::select! {
                biased;
                _ = &mut stop => return self.drain(&budget, &mut batch).await,
                n = self.sub.recv_many(&mut batch, BATCH) => match n {
                    Ok(0) => return Err("the subscription ended".into()),
                    Ok(_) => self.hand_over(&budget, &mut batch).await?,
                    Err(e) => tracing::warn!("{e}"),
                },
                // Biased: the subscription is empty when an event is taken, so
                // a gap begins after every frame the broken link brought.
                ev = events.recv() => {
                    let cmd = match ev {
                        Ok(CommsEvent::Disconnected { reason }) => {
                            disconnected = true;
                            Some(Cmd::GapBegin(now_ns(), reason))
                        }
                        Ok(CommsEvent::Connected) if disconnected => {
                            disconnected = false;
                            Some(Cmd::GapEnd(now_ns()))
                        }
                        Ok(CommsEvent::Discarded { count, .. }) => Some(Cmd::HubDiscarded(count)),
                        Ok(_) | Err(RecvError::Closed) => None,
                        Err(RecvError::Lagged(n)) => {
                            tracing::warn!("{n} link events missed: a gap may go unrecorded");
                            None
                        }
                    };
                    self.note_drops();
                    if let Some(cmd) = cmd {
                        self.send(cmd).await?;
                    }
                }
                _ = tick.tick() => {
                    self.note_drops();
                    if let Some(e) = self.shared.error() {
                        return Err(e);
                    }
                    self.send(Cmd::Flush).await?;
                    if last_status.elapsed() >= self.status_interval {
                        last_status = Instant::now();
                        let status = self.shared.status(String::new());
                        let _ = self.comms.publish(&LOGGER_STATUS, &status).await;
                    }
                }
            }
        }
    }

    /// Takes in everything ahead of the hub's answer to a ping: what it
    /// had routed to the logger before the stop.
    async fn drain(&mut self, budget: &Arc<Semaphore>, batch: &mut Vec<Frame>) -> Stopped {
        let comms = self.comms.clone();
        let barrier = comms.barrier(DRAIN_WAIT);
        tokio::pin!(barrier);
        loop {
            tokio::select! {
                biased;
                _ = &mut barrier => break,
                n = self.sub.recv_many(batch, BATCH) => match n {
                    Ok(0) => break,
                    Ok(_) => self.hand_over(budget, batch).await?,
                    Err(_) => break,
                },
            }
        }
        // Frames ahead of the answer are queued before it completes.
        while let Ok(Ok(n)) =
            tokio::time::timeout(Duration::ZERO, self.sub.recv_many(batch, BATCH)).await
        {
            if n == 0 {
                break;
            }
            self.hand_over(budget, batch).await?;
        }
        self.note_drops();
        Ok(())
    }

    /// Sends the batch to the writer, within the byte budget.
    async fn hand_over(&self, budget: &Arc<Semaphore>, batch: &mut Vec<Frame>) -> Stopped {
        let t = now_ns();
        let bytes: usize = batch.iter().map(Frame::wire_len).sum();
        let share = (bytes.min(BUFFER_BYTES as usize) as u32).max(1);
        let permit = budget
            .clone()
            .acquire_many_owned(share)
            .await
            .map_err(|_| "the byte budget closed".to_owned())?;
        let frames = std::mem::replace(batch, Vec::with_capacity(BATCH));
        self.send(Cmd::Frames(t, frames, permit)).await
    }

    async fn send(&self, cmd: Cmd) -> Stopped {
        self.tx
            .send(cmd)
            .await
            .map_err(|_| self.shared.error().unwrap_or("the writer stopped".into()))
    }

    fn note_drops(&self) {
        self.shared
            .drops
            .store(self.comms.dropped(), Ordering::Relaxed);
    }
}
