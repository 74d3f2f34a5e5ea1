//! zenoh publishers by key, declared on a key's first frame and kept, so
//! that the per-frame path of the hub's bridge and of `Comms` over zenoh
//! resolves a key once rather than on every put.

use std::collections::HashMap;

use oberon_protocol::frame::Frame;
use oberon_protocol::zenoh_keys as keys;
use zenoh::bytes::ZBytes;
use zenoh::qos::CongestionControl;

/// Publishers kept at most; past this the cache starts again (names and
/// sources are few in practice; this bounds a pathological sender).
const KEPT: usize = 4096;

/// Puts whole wire frames under their keys (`oberon_protocol::zenoh_keys`).
#[derive(Debug, Default)]
pub struct ZenohPublishers {
    /// Index into `publishers` by key.
    by_key: HashMap<String, usize>,
    publishers: Vec<zenoh::pubsub::Publisher<'static>>,
    /// The key of the frame being put, rebuilt in place: a known key costs
    /// no allocation (a `format!` per frame was 11 % of the bridge's
    /// sending thread).
    key: String,
    /// The key put last and its publisher: a run of frames on one key is
    /// found with a compare instead of a hash (SipHash of the key was 4 %
    /// of the bridge's sending thread under callgrind).
    last: Option<(String, usize)>,
}

/// A frame that could not be put, naming its key.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PutError {
    #[error("no publisher for {key}: {reason}")]
    Declare { key: String, reason: String },
    #[error("put on {key} failed: {reason}")]
    Put { key: String, reason: String },
    #[error("frame without a readable header: {0}")]
    Header(String),
}

impl ZenohPublishers {
    /// Puts `frame` (a message frame, length prefix included) with Block
    /// congestion control: zenoh holds the sender back rather than drop.
    pub async fn put(
        &mut self,
        session: &zenoh::Session,
        domain: &str,
        frame: Frame,
    ) -> Result<(), PutError> {
        {
            let h = frame
                .header()
                .map_err(|e| PutError::Header(e.to_string()))?;
            keys::write_message_key(&mut self.key, domain, h.name, h.source, h.dest);
        }
        let at = match &self.last {
            Some((key, at)) if *key == self.key => *at,
            _ => self.find(session).await?,
        };
        let publisher = &self.publishers[at];
        publisher
            .put(ZBytes::from(frame.into_bytes()))
            .await
            .map_err(|e| PutError::Put {
                key: publisher.key_expr().to_string(),
                reason: e.to_string(),
            })
    }

    /// The publisher of `self.key`, declared if new; it becomes the last.
    async fn find(&mut self, session: &zenoh::Session) -> Result<usize, PutError> {
        if self.by_key.len() >= KEPT && !self.by_key.contains_key(&self.key) {
            self.by_key.clear();
            self.publishers.clear();
            self.last = None;
        }
        let at = match self.by_key.get(&self.key) {
            Some(&at) => at,
            None => {
                let p = session
                    .declare_publisher(self.key.clone())
                    .congestion_control(CongestionControl::Block)
                    .await
                    .map_err(|e| PutError::Declare {
                        key: self.key.clone(),
                        reason: e.to_string(),
                    })?;
                self.publishers.push(p);
                self.by_key
                    .insert(self.key.clone(), self.publishers.len() - 1);
                self.publishers.len() - 1
            }
        };
        match &mut self.last {
            Some((key, last)) => {
                key.clone_from(&self.key);
                *last = at;
            }
            None => self.last = Some((self.key.clone(), at)),
        }
        Ok(at)
    }
}
