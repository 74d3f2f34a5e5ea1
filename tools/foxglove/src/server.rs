//! The WebSocket upgrade at `/`: the token (`?token=` or an
//! `Authorization: Bearer` header, checked as the PSD checks it), the
//! subprotocol, the client limit and the message size limit, then one
//! session per client.

use std::collections::HashMap;
use std::sync::Arc;

use axum::extract::ws::rejection::WebSocketUpgradeRejection;
use axum::extract::ws::WebSocketUpgrade;
use axum::extract::{ConnectInfo, Query, State};
use axum::http::{header, HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use oberon_client::Comms;
use oberon_psd::{Auth, Peer};
use tokio_util::sync::CancellationToken;

use crate::router::Shared;
use crate::session::{self, Conn};
use crate::wire::Subprotocol;

#[derive(Debug, Clone)]
pub struct App {
    pub shared: Arc<Shared>,
    pub auth: Auth,
    pub comms: Comms,
    pub stop: CancellationToken,
}

pub fn router(app: App) -> Router {
    Router::new()
        .route("/", get(upgrade))
        .fallback(|| async { (StatusCode::NOT_FOUND, "foxglove: connect to / \n") })
        .with_state(app)
}

fn refuse(code: StatusCode, peer: std::net::SocketAddr, why: &str) -> Response {
    tracing::warn!("foxglove: refused a client from {peer}: {why}");
    (code, format!("foxglove: {why}\n")).into_response()
}

/// `?token=` wins over the header.
fn token(q: &HashMap<String, String>, headers: &HeaderMap) -> Option<String> {
    if let Some(t) = q.get("token") {
        return Some(t.clone());
    }
    let v = headers.get(header::AUTHORIZATION)?.to_str().ok()?;
    v.strip_prefix("Bearer ").map(|t| t.trim().to_owned())
}

async fn upgrade(
    State(app): State<App>,
    ConnectInfo(Peer(peer)): ConnectInfo<Peer>,
    Query(q): Query<HashMap<String, String>>,
    headers: HeaderMap,
    ws: Result<WebSocketUpgrade, WebSocketUpgradeRejection>,
) -> Response {
    let Ok(ws) = ws else {
        return (
            StatusCode::UPGRADE_REQUIRED,
            "foxglove: this is a Foxglove WebSocket server: in Foxglove, Open connection -> Foxglove WebSocket, with the ws:// URL `oberon foxglove` printed\n",
        )
            .into_response();
    };
    let token = token(&q, &headers);
    let has_token = app.auth.check(token.as_deref());
    if app.auth.view_needs_token() && !has_token {
        return refuse(
            StatusCode::UNAUTHORIZED,
            peer,
            "this server needs its token: use the URL `oberon foxglove` printed (?token=...)",
        );
    }
    let offered: Vec<&str> = ws
        .requested_protocols()
        .filter_map(|v| v.to_str().ok())
        .collect();
    let Some(proto) = Subprotocol::choose(offered.iter().copied()) else {
        return refuse(
            StatusCode::BAD_REQUEST,
            peer,
            &format!(
                "no subprotocol this server speaks was offered ({offered:?}); offer foxglove.sdk.v1 or foxglove.websocket.v1"
            ),
        );
    };
    let limits = app.shared.limits;
    let Some(joined) = app.shared.join(peer) else {
        return refuse(
            StatusCode::SERVICE_UNAVAILABLE,
            peer,
            &format!(
                "{} clients are connected already (the limit)",
                limits.max_clients
            ),
        );
    };
    let conn = Conn {
        peer,
        proto,
        has_token,
        server_name: format!("oberon-foxglove {}", env!("CARGO_PKG_VERSION")),
    };
    let shared = app.shared.clone();
    let leave = (app.shared.clone(), joined.id);
    ws.protocols([proto.name()])
        .max_message_size(limits.max_message)
        .max_frame_size(limits.max_message)
        .max_write_buffer_size(limits.queue_bytes.max(1 << 20))
        .on_failed_upgrade(move |e| {
            tracing::warn!("foxglove: upgrade from {peer} failed: {e}");
            leave.0.leave(leave.1);
        })
        .on_upgrade(move |socket| session::run(socket, shared, app.comms, conn, joined, app.stop))
}
