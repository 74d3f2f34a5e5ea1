//! One Foxglove client: a writer task that drains the client's bounded
//! queue into its socket (cut off when the router drops the client or a
//! write makes no progress), and the reader here, which answers each text
//! or binary message. Malformed input gets an error status and the
//! connection stays; nothing a client sends can panic the server or touch
//! another client.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

use axum::extract::ws::{Message, WebSocket};
use futures_util::{SinkExt, StreamExt};
use oberon_client::Comms;
use oberon_protocol::payloads::MessageInfo;
use tokio_util::sync::CancellationToken;

use crate::publish;
use crate::router::{Joined, Shared};
use crate::wire::{self, ClientOp, Subprotocol, STATUS_ERROR, STATUS_INFO, STATUS_WARNING};

/// A write that makes no progress for this long ends the client.
const SEND_TIMEOUT: Duration = Duration::from_secs(10);
/// Channels a client may advertise for publishing.
pub const MAX_CLIENT_CHANNELS: usize = 16;

/// What a session knows of its connection.
#[derive(Debug)]
pub struct Conn {
    pub peer: SocketAddr,
    pub proto: Subprotocol,
    pub has_token: bool,
    pub server_name: String,
}

pub async fn run(
    socket: WebSocket,
    shared: Arc<Shared>,
    comms: Comms,
    conn: Conn,
    joined: Joined,
    stop: CancellationToken,
) {
    let Joined {
        id,
        rx,
        queued,
        kill,
    } = joined;
    tracing::info!(
        "foxglove: client {id} connected from {} ({}, {})",
        conn.peer,
        conn.proto.name(),
        if conn.has_token {
            "may publish"
        } else {
            "view only, no token"
        }
    );
    let (sink, mut stream) = socket.split();
    let writer = tokio::spawn(write(sink, rx, queued, kill.clone()));
    let session = format!("{}-{id}", std::process::id());
    shared.send_text(id, wire::server_info(&conn.server_name, &session));
    shared.send_text(id, wire::advertise(&shared.channels()));
    let mut published: HashMap<u32, &'static MessageInfo> = HashMap::new();
    let why = loop {
        let msg = tokio::select! {
            _ = kill.cancelled() => break "dropped or stopped".to_owned(),
            _ = stop.cancelled() => break "the server is stopping".to_owned(),
            m = stream.next() => m,
        };
        let replies = match msg {
            Some(Ok(Message::Text(text))) => {
                on_text(&shared, id, &conn, &mut published, text.as_str())
            }
            Some(Ok(Message::Binary(bytes))) => on_binary(&comms, &conn, &published, &bytes).await,
            Some(Ok(Message::Close(_))) | None => break "closed by the client".to_owned(),
            Some(Ok(_)) => Vec::new(), // ping and pong: the library answers
            Some(Err(e)) => break format!("socket error: {e}"),
        };
        for (level, text) in replies {
            if level > STATUS_INFO {
                tracing::warn!("foxglove: client {id} ({}): {text}", conn.peer);
            }
            shared.send_text(id, wire::status(level, &text));
        }
    };
    kill.cancel();
    shared.leave(id);
    let _ = writer.await;
    tracing::info!("foxglove: client {id} ({}) gone: {why}", conn.peer);
}

async fn write(
    mut sink: futures_util::stream::SplitSink<WebSocket, Message>,
    mut rx: tokio::sync::mpsc::Receiver<crate::router::Queued>,
    queued: Arc<std::sync::atomic::AtomicUsize>,
    kill: CancellationToken,
) {
    loop {
        let (msg, len) = tokio::select! {
            _ = kill.cancelled() => break,
            m = rx.recv() => match m {
                Some(m) => m,
                None => break,
            },
        };
        let sent = tokio::select! {
            _ = kill.cancelled() => break,
            r = tokio::time::timeout(SEND_TIMEOUT, sink.send(msg)) => r,
        };
        queued.fetch_sub(len, Ordering::AcqRel);
        if !matches!(sent, Ok(Ok(()))) {
            kill.cancel();
            break;
        }
    }
    let _ = tokio::time::timeout(Duration::from_secs(1), sink.close()).await;
}

type Replies = Vec<(u8, String)>;

fn on_text(
    shared: &Shared,
    id: u64,
    conn: &Conn,
    published: &mut HashMap<u32, &'static MessageInfo>,
    text: &str,
) -> Replies {
    let op = match wire::parse(text, conn.proto) {
        Ok(op) => op,
        Err(e) => return vec![(STATUS_ERROR, e)],
    };
    match op {
        ClientOp::Subscribe(subs) => {
            let results = shared.subscribe(id, &subs);
            let mut replies = Vec::new();
            let mut taken = Vec::new();
            for r in results {
                match r {
                    Ok(t) => taken.push(t),
                    Err(e) => replies.push((STATUS_ERROR, e)),
                }
            }
            if conn.proto == Subprotocol::SdkV1 {
                shared.send_text(id, wire::subscription_response(&taken));
            }
            replies
        }
        ClientOp::Unsubscribe(subs) => shared
            .unsubscribe(id, &subs)
            .into_iter()
            .map(|e| (STATUS_WARNING, e))
            .collect(),
        ClientOp::Advertise(channels) => {
            let mut replies = Vec::new();
            for c in channels {
                if published.len() >= MAX_CLIENT_CHANNELS && !published.contains_key(&c.id) {
                    replies.push((
                        STATUS_ERROR,
                        format!(
                            "advertise {:?}: at most {MAX_CLIENT_CHANNELS} client channels",
                            c.topic
                        ),
                    ));
                    continue;
                }
                match publish::check(&c, conn.has_token) {
                    Ok(info) => {
                        published.insert(c.id, info);
                    }
                    Err(e) => replies.push((STATUS_ERROR, e)),
                }
            }
            replies
        }
        ClientOp::Unadvertise(ids) => {
            for i in ids {
                published.remove(&i);
            }
            Vec::new()
        }
    }
}

async fn on_binary(
    comms: &Comms,
    conn: &Conn,
    published: &HashMap<u32, &'static MessageInfo>,
    bytes: &[u8],
) -> Replies {
    let (channel, data) = match wire::parse_binary(bytes) {
        Ok(x) => x,
        Err(e) => return vec![(STATUS_ERROR, e)],
    };
    let Some(info) = published.get(&channel) else {
        let why = if conn.has_token {
            format!("message data on client channel {channel}, which was not advertised (or was refused)")
        } else {
            format!(
                "message data on client channel {channel} refused: {}",
                publish::TOKEN_HELP
            )
        };
        return vec![(STATUS_ERROR, why)];
    };
    let payload = match publish::encode(info, data) {
        Ok(p) => p,
        Err(e) => return vec![(STATUS_ERROR, format!("not published: {e}"))],
    };
    match comms
        .publish_raw(info.name, None, info.codec.schema, &payload)
        .await
    {
        Ok(_) => {
            tracing::info!(
                "foxglove: {} published from {}: {}",
                info.name,
                conn.peer,
                String::from_utf8_lossy(data)
            );
            Vec::new()
        }
        Err(e) => vec![(STATUS_ERROR, format!("{} not sent: {e}", info.name))],
    }
}
