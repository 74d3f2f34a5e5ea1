//! An inbox: several (name, source) filters feeding one channel, so that a
//! process sees every message it subscribed to in the hub's order, each
//! frame once even when several filters match it.

use std::time::Duration;

use tokio::sync::mpsc;

use crate::error::RecvError;
use crate::Comms;
use oberon_protocol::frame::Frame;
use oberon_protocol::glob::is_valid_glob;

/// Frames for every filter added, in arrival order. Dropping it
/// unsubscribes all of them.
#[derive(Debug)]
pub struct Inbox {
    comms: Comms,
    tx: mpsc::Sender<Frame>,
    rx: mpsc::Receiver<Frame>,
    ids: Vec<u32>,
    group: Option<u32>,
}

impl Inbox {
    pub(crate) fn new(comms: Comms) -> Inbox {
        let (tx, rx) = comms.channel();
        Inbox {
            comms,
            tx,
            rx,
            ids: Vec::new(),
            group: None,
        }
    }

    /// Adds a filter: messages whose name matches `name_glob` and whose
    /// source matches `source_glob` (a direct message by name only).
    pub fn add(&mut self, name_glob: &str, source_glob: &str) -> Result<(), RecvError> {
        for glob in [name_glob, source_glob] {
            if !is_valid_glob(glob) {
                return Err(RecvError::BadFilter {
                    process: self.comms.name().to_owned(),
                    glob: glob.to_owned(),
                });
            }
        }
        let id = self
            .comms
            .register_route(name_glob, source_glob, self.tx.clone(), self.group);
        self.group.get_or_insert(id);
        self.ids.push(id);
        Ok(())
    }

    /// Waits until the hub has applied every filter added so far.
    pub async fn ready(&self) -> bool {
        self.comms.barrier(Duration::from_secs(5)).await
    }

    /// The next frame, or `None` when the link is closed for good.
    pub async fn recv(&mut self) -> Option<Frame> {
        self.rx.recv().await
    }

    /// Waits for a frame, then takes up to `limit` waiting ones; 0: closed.
    pub async fn recv_many(&mut self, frames: &mut Vec<Frame>, limit: usize) -> usize {
        self.rx.recv_many(frames, limit).await
    }

    /// A frame already waiting, without waiting.
    pub fn try_recv(&mut self) -> Option<Frame> {
        self.rx.try_recv().ok()
    }

    /// Frames waiting to be taken.
    pub fn len(&self) -> usize {
        self.rx.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rx.is_empty()
    }
}

impl Drop for Inbox {
    fn drop(&mut self) {
        for id in &self.ids {
            self.comms.unregister(*id);
        }
    }
}
