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
    /// The last frame's domain and header names (`Frame::header_names`) and
    /// its publisher: a run of frames on one key is put with one compare,
    /// no header decode, key build or hash (under callgrind the decode was
    /// ~500 and SipHash ~200 of the sending hub's ~5,900 instructions per
    /// frame).
    last: Option<Last>,
}

#[derive(Debug)]
struct Last {
    domain: String,
    route: Vec<u8>,
    at: usize,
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
        let at = match (&self.last, frame.header_names()) {
            (Some(last), Some(route)) if last.route == route && last.domain == domain => last.at,
            _ => {
                let h = frame
                    .header()
                    .map_err(|e| PutError::Header(e.to_string()))?;
                keys::write_message_key(&mut self.key, domain, h.name, h.source, h.dest);
                let at = self.find(session).await?;
                self.remember(domain, &frame, at);
                at
            }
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

    /// The publisher of `self.key`, declared if new.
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
        Ok(at)
    }

    /// Makes `frame`'s route the last one, reusing the buffers.
    fn remember(&mut self, domain: &str, frame: &Frame, at: usize) {
        let Some(route) = frame.header_names() else {
            self.last = None;
            return;
        };
        let last = self.last.get_or_insert_with(|| Last {
            domain: String::new(),
            route: Vec::new(),
            at,
        });
        last.domain.clear();
        last.domain.push_str(domain);
        last.route.clear();
        last.route.extend_from_slice(route);
        last.at = at;
    }
}
