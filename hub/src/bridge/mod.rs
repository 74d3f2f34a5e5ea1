//! The zenoh bridge: TCP to zenoh and back, through the router.
//!
//! To the router the bridge is one more link (with replay permission,
//! since it carries other processes' frames). The router hands it every
//! broadcast that a local process sent and every point-to-point frame for
//! a process that lives only on the zenoh side; the bridge puts them under
//! the keys of `oberon_protocol::zenoh_keys` with the frame bytes as payload. What it receives
//! from zenoh (remote origin only) it gives the router as frames from the
//! bridge link, which the router never hands back: no echo, no loops.
//! Liveliness tokens announce each local process; the bridge reports
//! remote tokens as joins and leaves.

pub use oberon_protocol::zenoh_keys as keys;

use std::collections::HashMap;
use std::sync::Arc;

use oberon_protocol::frame::Frame;
use tokio::sync::mpsc;
use zenoh::qos::CongestionControl;
use zenoh::sample::{Locality, SampleKind};

use crate::queue::{Batch, LinkQueue};
use crate::router::Event;
use crate::table::LinkId;

/// How the hub joins zenoh.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BridgeConfig {
    /// `peer`, `client` or `router`.
    pub mode: String,
    pub connect: Vec<String>,
    pub listen: Vec<String>,
    /// Key prefix chunk separating independent suites.
    pub domain: String,
    /// Multicast scouting (off by default: explicit endpoints are predictable).
    pub multicast: bool,
    /// zenoh link lease: how soon a silent peer counts as gone (zenoh's
    /// default is 10 s).
    pub lease_ms: Option<u64>,
}

impl Default for BridgeConfig {
    fn default() -> BridgeConfig {
        BridgeConfig {
            mode: "peer".into(),
            connect: Vec::new(),
            listen: Vec::new(),
            domain: "default".into(),
            multicast: false,
            lease_ms: None,
        }
    }
}

/// The router's link id for the bridge (real links start at 1).
pub(crate) const BRIDGE_LINK: LinkId = 0;

/// From the router: local processes to announce or withdraw.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum BridgeCommand {
    Declare(String),
    Undeclare(String),
}

fn zerr(context: &str, e: zenoh::Error) -> String {
    format!("zenoh bridge: {context}: {e}")
}

fn json_list(items: &[String]) -> String {
    let quoted: Vec<String> = items.iter().map(|s| format!("{s:?}")).collect();
    format!("[{}]", quoted.join(","))
}

/// Opens the zenoh session the bridge runs on.
pub(crate) async fn open(config: &BridgeConfig) -> Result<zenoh::Session, String> {
    if !keys::is_valid_domain(&config.domain) {
        return Err(format!(
            "zenoh bridge: bad domain {:?}: use [A-Za-z0-9_-]",
            config.domain
        ));
    }
    if !matches!(config.mode.as_str(), "peer" | "client" | "router") {
        return Err(format!(
            "zenoh bridge: bad mode {:?}: peer, client or router",
            config.mode
        ));
    }
    let mut z = zenoh::Config::default();
    let mut set = |key: &str, value: String| {
        z.insert_json5(key, &value)
            .map_err(|e| zerr(&format!("config {key} = {value}"), e))
    };
    set("mode", format!("{:?}", config.mode))?;
    set("scouting/multicast/enabled", config.multicast.to_string())?;
    set("listen/endpoints", json_list(&config.listen))?;
    set("connect/endpoints", json_list(&config.connect))?;
    if let Some(lease) = config.lease_ms {
        set("transport/link/tx/lease", lease.to_string())?;
    }
    zenoh::open(z)
        .await
        .map_err(|e| zerr("cannot open a session", e))
}

/// Runs the bridge until the session or the router goes away.
pub(crate) async fn run(
    session: zenoh::Session,
    config: BridgeConfig,
    max_frame: usize,
    queue: Arc<LinkQueue>,
    events: mpsc::Sender<Event>,
    commands: mpsc::UnboundedReceiver<BridgeCommand>,
) -> String {
    let domain = config.domain.clone();
    tokio::select! {
        r = outbound(&session, &domain, &queue) => r,
        r = inbound(&session, &domain, max_frame, &events) => r,
        r = liveliness(&session, &domain, &events, commands) => r,
    }
}

/// Declared publishers by key, so that a key is resolved once, not per frame.
const PUBLISHERS_KEPT: usize = 4096;

/// Frames the router queued for zenoh, put under their keys.
async fn outbound(session: &zenoh::Session, domain: &str, queue: &LinkQueue) -> String {
    let mut batch = Batch::default();
    let mut publishers: HashMap<String, zenoh::pubsub::Publisher<'static>> = HashMap::new();
    loop {
        if let Err(reason) = queue.take(&mut batch).await {
            return reason;
        }
        for bytes in batch.frames.drain(..) {
            let Ok(frame) = Frame::from_wire(bytes.clone(), usize::MAX) else {
                continue;
            };
            let Ok(h) = frame.header() else { continue };
            let key = keys::message_key(domain, h.name, h.source, h.dest);
            if !publishers.contains_key(&key) {
                if publishers.len() >= PUBLISHERS_KEPT {
                    publishers.clear();
                }
                match session
                    .declare_publisher(key.clone())
                    .congestion_control(CongestionControl::Block)
                    .await
                {
                    Ok(p) => {
                        publishers.insert(key.clone(), p);
                    }
                    Err(e) => {
                        tracing::warn!("zenoh bridge: no publisher for {key}: {e}");
                        continue;
                    }
                }
            }
            if let Some(publisher) = publishers.get(&key) {
                if let Err(e) = publisher.put(zenoh::bytes::ZBytes::from(bytes)).await {
                    tracing::warn!("zenoh bridge: put on {key} failed: {e}");
                }
            }
        }
        queue.written();
    }
}

/// Frames from other zenoh participants, handed to the router in batches.
async fn inbound(
    session: &zenoh::Session,
    domain: &str,
    max_frame: usize,
    events: &mpsc::Sender<Event>,
) -> String {
    let subscriber = match session
        .declare_subscriber(keys::all_messages(domain))
        .allowed_origin(Locality::Remote)
        .await
    {
        Ok(s) => s,
        Err(e) => return zerr("cannot subscribe", e),
    };
    loop {
        let Ok(first) = subscriber.recv_async().await else {
            return "zenoh bridge: subscriber closed".into();
        };
        let mut frames = Vec::with_capacity(64);
        let mut next = Some(first);
        while let Some(sample) = next.take() {
            if sample.key_expr().as_str().contains("/alive/") {
                continue;
            }
            let bytes = bytes::Bytes::from(sample.payload().to_bytes().into_owned());
            match Frame::from_wire(bytes, max_frame) {
                Ok(frame) if !frame.is_control() => frames.push(frame),
                Ok(_) => {
                    tracing::warn!(key = %sample.key_expr(), "zenoh bridge: control frame on a message key, skipped")
                }
                Err(e) => {
                    tracing::warn!(key = %sample.key_expr(), "zenoh bridge: bad frame skipped: {e}")
                }
            }
            if frames.len() < 256 {
                next = subscriber.try_recv().ok().flatten();
            }
        }
        if !frames.is_empty()
            && events
                .send(Event::Frames {
                    link: BRIDGE_LINK,
                    frames,
                })
                .await
                .is_err()
        {
            return "hub shutting down".into();
        }
    }
}

/// Declares a token per local process; reports remote tokens to the router.
async fn liveliness(
    session: &zenoh::Session,
    domain: &str,
    events: &mpsc::Sender<Event>,
    mut commands: mpsc::UnboundedReceiver<BridgeCommand>,
) -> String {
    let watcher = match session
        .liveliness()
        .declare_subscriber(keys::all_alive(domain))
        .history(true)
        .await
    {
        Ok(s) => s,
        Err(e) => return zerr("cannot watch liveliness", e),
    };
    let mut tokens: HashMap<String, zenoh::liveliness::LivelinessToken> = HashMap::new();
    loop {
        tokio::select! {
            command = commands.recv() => match command {
                Some(BridgeCommand::Declare(name)) => {
                    match session.liveliness().declare_token(keys::alive_key(domain, &name)).await {
                        Ok(token) => {
                            tokens.insert(name, token);
                        }
                        Err(e) => tracing::warn!("zenoh bridge: no token for {name}: {e}"),
                    }
                }
                Some(BridgeCommand::Undeclare(name)) => {
                    tokens.remove(&name);
                }
                None => return "hub shutting down".into(),
            },
            sample = watcher.recv_async() => {
                let Ok(sample) = sample else {
                    return "zenoh bridge: liveliness subscriber closed".into();
                };
                let Some(name) = keys::alive_process(domain, sample.key_expr().as_str()) else {
                    continue;
                };
                // Our own tokens come back too: they are local processes.
                if tokens.contains_key(name) {
                    continue;
                }
                let event = match sample.kind() {
                    SampleKind::Put => Event::RemoteJoined { name: name.to_owned() },
                    SampleKind::Delete => Event::RemoteLeft { name: name.to_owned() },
                };
                if events.send(event).await.is_err() {
                    return "hub shutting down".into();
                }
            }
        }
    }
}
