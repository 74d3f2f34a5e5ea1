//! HTTP and WebSocket: the embedded page at `/`, its script and style, and
//! `/ws`, where each browser gets an update about ten times a second and
//! sends its requests. One task per browser; it reads the shared state
//! under a short lock and writes to its own socket, so a slow or stalled
//! browser only delays itself (its next update carries what it missed,
//! latest-state semantics) and is dropped if a write hangs.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{ConnectInfo, Query, State as AxumState};
use axum::http::{header, HeaderMap, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use axum::Router;
use oberon_client::Comms;
use oberon_protocol::payloads::{PID_GAINS, PID_SETPOINT};
use tokio::sync::watch;

use crate::auth::Auth;
use crate::bus::{lock, stopped};
use crate::conn::Peer;
use crate::control::{self, Request, MAX_REQUEST};
use crate::origin::Origins;
use crate::state::State;
use crate::view::{self, Cursors};

const INDEX_HTML: &str = include_str!("../assets/index.html");
const PSD_JS: &str = include_str!("../assets/psd.js");
const PSD_CSS: &str = include_str!("../assets/psd.css");

/// Updates per second to each browser.
const UPDATE_EVERY: Duration = Duration::from_millis(100);
/// A browser that takes longer than this to accept one update is dropped.
const SEND_TIMEOUT: Duration = Duration::from_secs(10);

#[derive(Debug, Clone)]
pub struct App {
    pub state: Arc<Mutex<State>>,
    pub auth: Auth,
    pub comms: Comms,
    pub origins: Origins,
    pub stop: watch::Receiver<bool>,
    pub next_browser: Arc<AtomicU64>,
}

pub fn router(app: App) -> Router {
    Router::new()
        .route("/", get(index))
        .route(
            "/psd.js",
            get(|| asset(PSD_JS, "text/javascript; charset=utf-8")),
        )
        .route(
            "/psd.css",
            get(|| asset(PSD_CSS, "text/css; charset=utf-8")),
        )
        .route("/ws", get(ws))
        .fallback(|| async { (StatusCode::NOT_FOUND, "psd: no such page\n") })
        .with_state(app)
}

async fn asset(body: &'static str, kind: &'static str) -> Response {
    (
        [
            (header::CONTENT_TYPE, kind),
            (header::CACHE_CONTROL, "no-cache"),
        ],
        body,
    )
        .into_response()
}

fn refused(why: &str) -> Response {
    tracing::warn!("refused a browser: {why}");
    (StatusCode::UNAUTHORIZED, format!("psd: {why}\n")).into_response()
}

const TOKEN_HELP: &str =
    "this display needs its token: open the URL `oberon psd` printed (with ?token=...)";

async fn index(
    AxumState(app): AxumState<App>,
    Query(q): Query<HashMap<String, String>>,
) -> Response {
    if app.auth.view_needs_token() && !app.auth.check(q.get("token").map(String::as_str)) {
        return refused(TOKEN_HELP);
    }
    asset(INDEX_HTML, "text/html; charset=utf-8").await
}

async fn ws(
    AxumState(app): AxumState<App>,
    ConnectInfo(Peer(peer)): ConnectInfo<Peer>,
    Query(q): Query<HashMap<String, String>>,
    headers: HeaderMap,
    upgrade: WebSocketUpgrade,
) -> Response {
    // A page from another site (also one reached by DNS rebinding) must
    // not talk to the display from the operator's browser.
    let origin = headers
        .get(header::ORIGIN)
        .map(|v| v.to_str().unwrap_or("?"));
    if !app.origins.allows(origin) {
        tracing::warn!(
            "psd: refused a WebSocket from {peer}: page origin {:?} is not this display's",
            origin.unwrap_or_default()
        );
        return (
            StatusCode::FORBIDDEN,
            "psd: a page from another origin may not connect\n",
        )
            .into_response();
    }
    let token = q.get("token").cloned();
    if app.auth.view_needs_token() && !app.auth.check(token.as_deref()) {
        return refused(&format!("{peer}: {TOKEN_HELP}"));
    }
    upgrade
        .max_message_size(MAX_REQUEST)
        .max_frame_size(MAX_REQUEST)
        .on_upgrade(move |socket| session(socket, app, peer, token))
}

async fn send(socket: &mut WebSocket, text: String) -> Result<(), String> {
    match tokio::time::timeout(SEND_TIMEOUT, socket.send(Message::Text(text.into()))).await {
        Ok(Ok(())) => Ok(()),
        Ok(Err(e)) => Err(e.to_string()),
        Err(_) => Err(format!("no progress writing for {SEND_TIMEOUT:?}")),
    }
}

/// One browser, until it goes or the display stops.
async fn session(mut socket: WebSocket, app: App, peer: SocketAddr, token: Option<String>) {
    let n = app.next_browser.fetch_add(1, Ordering::Relaxed) + 1;
    lock(&app.state).link.browsers += 1;
    tracing::info!("browser {n} connected from {peer}");
    let mut cursors = Cursors::default();
    let mut tick = tokio::time::interval(UPDATE_EVERY);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    let mut stop = app.stop.clone();
    let hello = serde_json::json!({
        "type": "hello",
        "version": env!("CARGO_PKG_VERSION"),
        "name": app.comms.name(),
        "can_control": app.auth.check(token.as_deref()),
    });
    let mut why = match send(&mut socket, hello.to_string()).await {
        Ok(()) => String::new(),
        Err(e) => e,
    };
    while why.is_empty() {
        tokio::select! {
            _ = tick.tick() => {
                let text = {
                    let mut state = lock(&app.state);
                    view::update(&mut state, &mut cursors, Instant::now())
                };
                if let Err(e) = send(&mut socket, text).await {
                    why = e;
                }
            }
            msg = socket.recv() => match msg {
                Some(Ok(Message::Text(text))) => {
                    let reply = handle(&app, &mut cursors, peer, token.as_deref(), text.as_str()).await;
                    if let Err(e) = send(&mut socket, reply).await {
                        why = e;
                    }
                }
                Some(Ok(Message::Binary(_))) => {
                    let reply = control::reply_err(&serde_json::Value::Null, "binary messages are not understood: send JSON text");
                    if let Err(e) = send(&mut socket, reply).await {
                        why = e;
                    }
                }
                Some(Ok(Message::Close(_))) | None => why = "closed by the browser".into(),
                Some(Ok(_)) => {} // ping and pong are answered by the library
                Some(Err(e)) => why = e.to_string(),
            },
            _ = stopped(&mut stop) => {
                let _ = socket.send(Message::Close(None)).await;
                why = "the display is stopping".into();
            }
        }
    }
    lock(&app.state).link.browsers -= 1;
    tracing::info!("browser {n} ({peer}) gone: {why}");
}

/// Answers one request; controls go to the bus only with the token.
async fn handle(
    app: &App,
    cursors: &mut Cursors,
    peer: SocketAddr,
    conn_token: Option<&str>,
    text: &str,
) -> String {
    let parsed = control::parse(text);
    let id = parsed.id;
    let req = match parsed.request {
        Ok(req) => req,
        Err(e) => {
            tracing::warn!("bad request from {peer}: {e}");
            return control::reply_err(&id, &format!("bad request: {e}"));
        }
    };
    if req.is_control() && !(app.auth.check(parsed.token.as_deref()) || app.auth.check(conn_token))
    {
        let what = control::describe(&req).replace(" sent", "");
        tracing::warn!("control refused from {peer} (wrong or missing token): {what}");
        return control::reply_err(
            &id,
            "control refused: wrong or missing token (open the URL with ?token=... that `oberon psd` printed)",
        );
    }
    let sent = match &req {
        Request::Setpoint(sp) => app.comms.publish(&PID_SETPOINT, sp).await.map(|_| ()),
        Request::Gains(g) => app.comms.publish(&PID_GAINS, g).await.map(|_| ()),
        Request::Spy { name, source } => {
            cursors.spy_name = name.clone();
            cursors.spy_source = source.clone();
            cursors.spy_now();
            Ok(())
        }
        Request::Ping => Ok(()),
    };
    let what = control::describe(&req);
    match sent {
        Ok(()) => {
            if req.is_control() {
                tracing::info!("{what} (from {peer})");
            }
            control::reply_ok(&id, &what)
        }
        Err(e) => {
            tracing::warn!("could not send {}: {e}", what.replace(" sent:", ""));
            control::reply_err(&id, &format!("not sent: {e}"))
        }
    }
}
