//! `Comms` over zenoh, without a hub: the same outbox, the same
//! subscriptions, the documented key scheme (`oberon_protocol::zenoh_keys`) and the
//! frame bytes as payload, so a zenoh-only process and a process behind a
//! bridged hub see each other as they would through one hub.
//!
//! Control frames never leave the process: the writer turns Subscribe and
//! Unsubscribe into zenoh subscribers and answers a Ping (a barrier) once
//! everything before it has been put. zenoh needs a multi-thread runtime.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

use bytes::{Bytes, BytesMut};
use tokio::sync::mpsc;
use zenoh::sample::Locality;

use crate::error::ConnectError;
use crate::link::{dispatch, RouteCache};
use crate::options::ZenohOptions;
use crate::zenoh_config::{describe_security, zenoh_config, ZenohNet};
use crate::zenoh_declared::DeclaredKeys;
use crate::zenoh_publishers::{PutError, ZenohPublishers};
use crate::Inner;
use oberon_protocol::control::{Control, RefuseReason};
use oberon_protocol::frame::{split_frame, Frame};
use oberon_protocol::zenoh_keys as keys;

fn handshake_error(inner: &Inner, reason: String) -> ConnectError {
    ConnectError::Handshake {
        name: inner.opts.name.clone(),
        hub: "zenoh".into(),
        reason,
    }
}

/// Opens the session and checks that no process of this name is alive.
pub(crate) async fn establish(
    inner: &Inner,
    z: &ZenohOptions,
) -> Result<zenoh::Session, ConnectError> {
    if !keys::is_valid_domain(&z.domain) {
        return Err(handshake_error(
            inner,
            format!("bad zenoh domain {:?}", z.domain),
        ));
    }
    let config = zenoh_config(ZenohNet {
        mode: &z.mode,
        listen: &z.listen,
        connect: &z.connect,
        multicast: z.multicast,
        lease_ms: z.lease_ms,
        tls: z.tls.as_ref(),
        auth: z.auth.as_ref(),
    })
    .map_err(|e| handshake_error(inner, e.to_string()))?;
    let session = zenoh::open(config)
        .await
        .map_err(|e| handshake_error(inner, format!("cannot open a zenoh session: {e}")))?;
    // A name check before the peers are reached would see nobody.
    if !z.connect.is_empty() {
        let deadline = tokio::time::Instant::now() + PEER_WAIT;
        while session.info().peers_zid().await.next().is_none()
            && session.info().routers_zid().await.next().is_none()
            && tokio::time::Instant::now() < deadline
        {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        if session.info().peers_zid().await.next().is_none()
            && session.info().routers_zid().await.next().is_none()
        {
            // zenoh keeps trying; a refused certificate or password it
            // reports at debug level only, so say it here.
            tracing::warn!(
                process = %inner.opts.name,
                "zenoh: no peer reached through {:?} within {} s ({}); still trying: a refused TLS certificate or user/password looks like this (RUST_LOG=zenoh=debug shows zenoh's reason)",
                z.connect,
                PEER_WAIT.as_secs(),
                describe_security(z.tls.as_ref(), z.auth.as_ref()),
            );
        }
    }
    let alive = keys::alive_key(&z.domain, &inner.opts.name);
    let replies = session
        .liveliness()
        .get(&alive)
        .timeout(z.name_check)
        .await
        .map_err(|e| handshake_error(inner, format!("liveliness query: {e}")))?;
    if let Ok(reply) = replies.recv_async().await {
        if reply.result().is_ok() {
            let _ = session.close().await;
            return Err(ConnectError::Refused {
                name: inner.opts.name.clone(),
                hub: "zenoh".into(),
                reason: RefuseReason::NameInUse,
                message: format!(
                    "a process named {:?} is already alive in zenoh domain {:?}",
                    inner.opts.name, z.domain
                ),
            });
        }
    }
    Ok(session)
}

/// Runs until the process closes the handle.
pub(crate) async fn run(inner: Arc<Inner>, session: zenoh::Session, z: ZenohOptions) -> String {
    let me = inner.opts.name.clone();
    let _token = match session
        .liveliness()
        .declare_token(keys::alive_key(&z.domain, &me))
        .await
    {
        Ok(t) => t,
        Err(e) => return format!("zenoh: cannot declare liveliness: {e}"),
    };
    let (frames_tx, mut frames_rx) = mpsc::channel::<Frame>(inner.opts.subscription_capacity);
    let direct = match subscribe(
        &session,
        keys::direct_key(&z.domain, &me),
        frames_tx.clone(),
        inner.opts.max_frame,
    )
    .await
    {
        Ok(s) => s,
        Err(e) => return e,
    };
    let reader = async {
        let mut cache = RouteCache::default();
        while let Some(frame) = frames_rx.recv().await {
            dispatch(&inner, &mut cache, frame).await;
        }
        "zenoh subscribers closed".to_owned()
    };
    let reason = tokio::select! {
        r = write_loop(&inner, &session, &z.domain, frames_tx) => r,
        r = reader => r,
        _ = inner.shutdown_signal() => "closed by this process".into(),
    };
    drop(direct);
    let _ = session.close().await;
    reason
}

type ForwardTask = tokio::task::JoinHandle<()>;

/// A zenoh subscriber whose samples become frames on `tx` (remote origin
/// only: a process never hears its own broadcasts).
async fn subscribe(
    session: &zenoh::Session,
    key: String,
    tx: mpsc::Sender<Frame>,
    max_frame: usize,
) -> Result<ForwardTask, String> {
    let subscriber = session
        .declare_subscriber(key.clone())
        .allowed_origin(Locality::Remote)
        .await
        .map_err(|e| format!("zenoh: cannot subscribe to {key}: {e}"))?;
    let session = session.clone();
    Ok(tokio::spawn(async move {
        let mut declared = DeclaredKeys::default();
        while let Ok(sample) = subscriber.recv_async().await {
            declared.declare(&session, sample.key_expr()).await;
            let bytes = Bytes::from(sample.payload().to_bytes().into_owned());
            match Frame::from_wire(bytes, max_frame) {
                Ok(frame) if !frame.is_control() => {
                    if tx.send(frame).await.is_err() {
                        return;
                    }
                }
                Ok(_) => {}
                Err(e) => {
                    tracing::warn!(key = %sample.key_expr(), "bad frame from zenoh skipped: {e}")
                }
            }
        }
    }))
}

/// Drains the outbox: messages are put under their keys; control frames are
/// carried out here.
async fn write_loop(
    inner: &Inner,
    session: &zenoh::Session,
    domain: &str,
    frames_tx: mpsc::Sender<Frame>,
) -> String {
    let mut chunk = BytesMut::with_capacity(64 * 1024);
    let mut subscriptions: HashMap<u32, ForwardTask> = HashMap::new();
    let mut publishers = ZenohPublishers::default();
    loop {
        if inner.outbox.take(&mut chunk).await.is_err() {
            return "closed by this process".into();
        }
        loop {
            let frame = match split_frame(&mut chunk, usize::MAX) {
                Ok(Some(frame)) => frame,
                Ok(None) => break,
                Err(e) => return format!("zenoh: own outbox held a bad frame: {e}"),
            };
            if frame.is_control() {
                match Control::decode(&frame) {
                    Ok(Control::Subscribe { id, name, source }) => {
                        let key = keys::subscription_key(domain, &name, &source);
                        match subscribe(session, key, frames_tx.clone(), inner.opts.max_frame).await
                        {
                            Ok(task) => {
                                if let Some(old) = subscriptions.insert(id, task) {
                                    old.abort();
                                }
                            }
                            Err(e) => tracing::warn!(process = %inner.opts.name, "{e}"),
                        }
                    }
                    Ok(Control::Unsubscribe { id }) => {
                        if let Some(task) = subscriptions.remove(&id) {
                            task.abort();
                        }
                    }
                    // Everything before it has been put: the barrier holds.
                    Ok(Control::Ping { nonce }) => inner.complete_barrier(nonce),
                    Ok(_) => {}
                    Err(e) => tracing::warn!(process = %inner.opts.name, "bad control frame: {e}"),
                }
                continue;
            }
            match publishers.put(session, domain, frame).await {
                Ok(()) | Err(PutError::Header(_)) => {}
                Err(e) => return format!("zenoh: {e}"),
            }
        }
        chunk.clear();
        inner.outbox.written();
    }
}

/// How long a new process waits to reach its first zenoh peer or router.
const PEER_WAIT: Duration = Duration::from_secs(3);
