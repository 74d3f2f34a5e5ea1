//! The zenoh bridge: TCP to zenoh and back, through the router.
//!
//! To the router the bridge is one more link (with replay permission,
//! since it carries other processes' frames). The router hands it every
//! broadcast that a local process sent and every point-to-point frame for
//! a process that lives only on the zenoh side; the bridge puts them under
//! the keys of `oberon_protocol::zenoh_keys` with the frame bytes as payload. What it receives
//! from zenoh (remote origin only) it routes as frames from the bridge
//! link, on zenoh's thread (`delivery`); the router never hands those back
//! to zenoh: no echo, no loops.
//! Liveliness tokens announce each local process; the bridge reports
//! remote tokens as joins and leaves.

pub use oberon_protocol::zenoh_keys as keys;

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

use oberon_client::{describe_security, zenoh_config, ZenohNet, ZenohPublishers};
pub use oberon_client::{ZenohAuth, ZenohTls};
use oberon_protocol::frame::Frame;
use tokio::sync::mpsc;
use zenoh::key_expr::KeyExpr;
use zenoh::sample::{Locality, SampleKind};

use crate::events::{BridgeCommand, Event};
use crate::queue::{Batch, LinkQueue};
use crate::router::Shared;
use delivery::Delivery;

mod delivery;
pub mod runtime;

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
    /// TLS on `tls/` endpoints (machines over a network).
    pub tls: Option<ZenohTls>,
    /// zenoh user/password authentication.
    pub auth: Option<ZenohAuth>,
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
            tls: None,
            auth: None,
        }
    }
}

fn zerr(context: &str, e: zenoh::Error) -> String {
    format!("zenoh bridge: {context}: {e}")
}

/// Opens the zenoh session the bridge runs on.
pub(crate) async fn open(config: &BridgeConfig) -> Result<zenoh::Session, String> {
    if !keys::is_valid_domain(&config.domain) {
        return Err(format!(
            "zenoh bridge: bad domain {:?}: use [A-Za-z0-9_-]",
            config.domain
        ));
    }
    let z = zenoh_config(ZenohNet {
        mode: &config.mode,
        listen: &config.listen,
        connect: &config.connect,
        multicast: config.multicast,
        lease_ms: config.lease_ms,
        tls: config.tls.as_ref(),
        auth: config.auth.as_ref(),
    })
    .map_err(|e| format!("zenoh bridge: {e}"))?;
    let session = zenoh::open(z)
        .await
        .map_err(|e| zerr("cannot open a session", e))?;
    tracing::info!(
        mode = %config.mode,
        listen = ?config.listen,
        connect = ?config.connect,
        "zenoh bridge open: {}",
        describe_security(config.tls.as_ref(), config.auth.as_ref())
    );
    Ok(session)
}

/// Runs the bridge until the session or the router goes away.
pub(crate) async fn run(
    session: zenoh::Session,
    config: BridgeConfig,
    max_frame: usize,
    queue: Arc<LinkQueue>,
    router: Shared,
    events: mpsc::Sender<Event>,
    commands: mpsc::UnboundedReceiver<BridgeCommand>,
) -> String {
    let domain = config.domain.clone();
    let reason = tokio::select! {
        r = outbound(&session, &domain, &queue) => r,
        r = inbound(&session, &domain, max_frame, &router) => r,
        r = liveliness(&session, &domain, &events, commands) => r,
        r = watch_peers(&session, &config) => r,
    };
    if reason == SHUTTING_DOWN {
        // Not an error: the runtime ends this task with the hub.
        std::future::pending::<()>().await;
    }
    reason
}

const SHUTTING_DOWN: &str = "hub shutting down";

/// How long the bridge waits for a configured peer before saying so.
const PEER_GRACE: Duration = Duration::from_secs(3);
const PEER_POLL: Duration = Duration::from_millis(250);

/// Logs when the bridge reaches zenoh peers and when it loses them, and
/// warns while configured endpoints stay unreachable: zenoh retries in the
/// background and reports a refused certificate or password at debug level
/// only, so without this a wrong password would be silent.
async fn watch_peers(session: &zenoh::Session, config: &BridgeConfig) -> String {
    let mut connected = 0usize;
    let mut alone_since = tokio::time::Instant::now();
    let mut warned_at: Option<tokio::time::Instant> = None;
    loop {
        tokio::time::sleep(PEER_POLL).await;
        let info = session.info();
        let now = info.peers_zid().await.count() + info.routers_zid().await.count();
        if now > 0 && connected == 0 {
            tracing::info!("zenoh bridge: connected to {now} zenoh peer(s)");
        } else if now == 0 && connected > 0 {
            tracing::warn!("zenoh bridge: lost every zenoh peer; zenoh keeps trying");
            alone_since = tokio::time::Instant::now();
            warned_at = None;
        }
        connected = now;
        let due = warned_at.map_or(alone_since.elapsed() >= PEER_GRACE, |t| {
            t.elapsed() >= PEER_GRACE * 10
        });
        if now == 0 && !config.connect.is_empty() && due {
            tracing::warn!(
                "zenoh bridge: no zenoh peer reached through {:?} for {} s ({}); still trying: a refused TLS certificate or user/password looks like this (RUST_LOG=zenoh=debug shows zenoh's reason)",
                config.connect,
                alone_since.elapsed().as_secs(),
                describe_security(config.tls.as_ref(), config.auth.as_ref()),
            );
            warned_at = Some(tokio::time::Instant::now());
        }
    }
}

/// Frames the router queued for zenoh, put under their keys.
async fn outbound(session: &zenoh::Session, domain: &str, queue: &LinkQueue) -> String {
    let mut batch = Batch::default();
    let mut publishers = ZenohPublishers::default();
    loop {
        if let Err(reason) = queue.take(&mut batch).await {
            return reason;
        }
        for bytes in batch.frames.drain(..) {
            let Ok(frame) = Frame::from_wire(bytes, usize::MAX) else {
                continue;
            };
            if let Err(e) = publishers.put(session, domain, frame).await {
                tracing::warn!("zenoh bridge: {e}");
            }
        }
        queue.written();
    }
}

/// Frames from other zenoh participants, routed on zenoh's rx thread by
/// the subscriber's callback (`delivery`). Keys seen for the first time go
/// to this task, which declares them: declaring takes zenoh's routing
/// tables, which the rx thread may be reading.
async fn inbound(
    session: &zenoh::Session,
    domain: &str,
    max_frame: usize,
    router: &Shared,
) -> String {
    let delivery = Delivery::new(router.clone());
    // The flusher lives on zenoh's runtime: end it with this task.
    struct CloseOnDrop(Arc<Delivery>);
    impl Drop for CloseOnDrop {
        fn drop(&mut self) {
            self.0.close();
        }
    }
    let _close = CloseOnDrop(delivery.clone());
    let (keys_tx, mut keys_rx) = mpsc::channel::<KeyExpr<'static>>(KEYS_QUEUED);
    // Every key here starts with this (the subscription's prefix): looking
    // only past it is cheaper than a search, and a message named `alive`
    // is not mistaken for a token.
    let alive = format!(
        "{}alive/",
        keys::all_messages(domain).trim_end_matches("**")
    );
    let subscriber = match session
        .declare_subscriber(keys::all_messages(domain))
        .allowed_origin(Locality::Remote)
        .callback_mut({
            let mut deliverer = delivery.deliverer();
            let mut seen = SeenKeys::default();
            move |sample| {
                let key = sample.key_expr();
                if key.as_str().starts_with(&alive) {
                    return;
                }
                // A full queue only costs that key its route cache: it is
                // offered again when next seen.
                if seen.first_time(key) && keys_tx.try_send(key.clone().into_owned()).is_err() {
                    seen.forget();
                }
                let bytes = bytes::Bytes::from(sample.payload().to_bytes().into_owned());
                match Frame::from_wire(bytes, max_frame) {
                    Ok(frame) if !frame.is_control() => deliverer.route(frame),
                    Ok(_) => {
                        tracing::warn!(key = %key, "zenoh bridge: control frame on a message key, skipped");
                    }
                    Err(e) => {
                        tracing::warn!(key = %key, "zenoh bridge: bad frame skipped: {e}");
                    }
                }
            }
        })
        .await
    {
        Ok(s) => s,
        Err(e) => return zerr("cannot subscribe", e),
    };
    let mut declared = oberon_client::DeclaredKeys::default();
    while let Some(key) = keys_rx.recv().await {
        declared.declare(session, &key).await;
    }
    // Unreachable while the subscriber (holding the sender) lives.
    drop(subscriber);
    "zenoh bridge: subscriber closed".into()
}

/// New keys waiting to be declared, at most.
const KEYS_QUEUED: usize = 1024;

/// Keys remembered at most (as `DeclaredKeys` keeps them).
const SEEN_KEPT: usize = 4096;

/// The keys the inbound callback has passed on for declaring: a run of
/// samples on one key costs a compare, not a hash.
#[derive(Default)]
struct SeenKeys {
    by_key: std::collections::HashSet<String>,
    last: String,
}

impl SeenKeys {
    /// Forgets the key seen last, so that it counts as new next time.
    fn forget(&mut self) {
        self.by_key.remove(&self.last);
        self.last.clear();
    }

    fn first_time(&mut self, key: &zenoh::key_expr::KeyExpr<'_>) -> bool {
        let key = key.as_str();
        if self.last == key {
            return false;
        }
        self.last.clear();
        self.last.push_str(key);
        if self.by_key.contains(key) {
            return false;
        }
        if self.by_key.len() >= SEEN_KEPT {
            self.by_key.clear();
        }
        self.by_key.insert(key.to_owned());
        true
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
                None => return SHUTTING_DOWN.into(),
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
                    return SHUTTING_DOWN.into();
                }
            }
        }
    }
}
