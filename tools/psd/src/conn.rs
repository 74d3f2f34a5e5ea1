//! Bounds on the web server's connections: at most `max_connections` open
//! (one more is closed at once), and each request, from its first byte to
//! the first byte of its answer, must arrive within `request_timeout`
//! (headers and body together; a client that drips bytes is cut off, the
//! clock does not restart on each read). Between requests a connection may
//! idle for `idle_timeout`. Done on the socket, under hyper, so every
//! request and an upgraded WebSocket share the same rules.

use std::future::Future;
use std::io;
use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::task::{Context, Poll};
use std::time::Duration;

use axum::extract::connect_info::Connected;
use axum::serve::{IncomingStream, Listener};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::time::{Instant, Sleep};

/// Default: open connections (a display has a few viewers; a shore station
/// tens).
pub const DEFAULT_MAX_CONNECTIONS: usize = 256;
/// Default: one request's headers and body, from its first byte.
pub const DEFAULT_REQUEST_TIMEOUT: Duration = Duration::from_secs(10);
/// A connection with no request in progress is closed after this.
pub const IDLE_TIMEOUT: Duration = Duration::from_secs(60);

#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub max_connections: usize,
    pub request_timeout: Duration,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_connections: DEFAULT_MAX_CONNECTIONS,
            request_timeout: DEFAULT_REQUEST_TIMEOUT,
        }
    }
}

/// The page's listener with the connection limit.
#[derive(Debug)]
pub struct BoundedListener {
    inner: TcpListener,
    open: Arc<AtomicUsize>,
    limits: Limits,
    refused: u64,
}

impl BoundedListener {
    pub fn new(inner: TcpListener, limits: Limits) -> Self {
        BoundedListener {
            inner,
            open: Arc::new(AtomicUsize::new(0)),
            limits,
            refused: 0,
        }
    }
}

impl Listener for BoundedListener {
    type Io = DeadlineIo;
    type Addr = Peer;

    async fn accept(&mut self) -> (Self::Io, Self::Addr) {
        loop {
            let (stream, peer) = Listener::accept(&mut self.inner).await;
            // Count first, so two accepts cannot both take the last place.
            if self.open.fetch_add(1, Ordering::AcqRel) >= self.limits.max_connections {
                self.open.fetch_sub(1, Ordering::AcqRel);
                self.refused += 1;
                // A flood must not become a flood of log lines.
                if self.refused.is_power_of_two() {
                    tracing::warn!(
                        "refused a connection from {peer}: {} already open (the limit); {} refused so far",
                        self.limits.max_connections,
                        self.refused
                    );
                }
                drop(stream);
                continue;
            }
            let io = DeadlineIo {
                inner: stream,
                _slot: Slot(self.open.clone()),
                deadline: Box::pin(tokio::time::sleep(self.limits.request_timeout)),
                // The first request's clock starts at the connection.
                in_request: true,
                request_timeout: self.limits.request_timeout,
                peer,
            };
            return (io, Peer(peer));
        }
    }

    fn local_addr(&self) -> io::Result<Self::Addr> {
        self.inner.local_addr().map(Peer)
    }
}

/// The browser's address, for `ConnectInfo`.
#[derive(Debug, Clone, Copy)]
pub struct Peer(pub SocketAddr);

impl Connected<IncomingStream<'_, BoundedListener>> for Peer {
    fn connect_info(stream: IncomingStream<'_, BoundedListener>) -> Self {
        *stream.remote_addr()
    }
}

/// One place under the limit, given back when the connection goes.
#[derive(Debug)]
struct Slot(Arc<AtomicUsize>);

impl Drop for Slot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::AcqRel);
    }
}

/// A socket whose reads fail once the current deadline passes: the request
/// deadline from the first byte of a request until the server answers,
/// the idle deadline after an answer.
#[derive(Debug)]
pub struct DeadlineIo {
    inner: TcpStream,
    _slot: Slot,
    deadline: Pin<Box<Sleep>>,
    in_request: bool,
    request_timeout: Duration,
    peer: SocketAddr,
}

impl AsyncRead for DeadlineIo {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        let before = buf.filled().len();
        match Pin::new(&mut this.inner).poll_read(cx, buf) {
            Poll::Ready(Ok(())) => {
                if buf.filled().len() > before && !this.in_request {
                    this.in_request = true;
                    let at = Instant::now() + this.request_timeout;
                    this.deadline.as_mut().reset(at);
                }
                Poll::Ready(Ok(()))
            }
            Poll::Ready(Err(e)) => Poll::Ready(Err(e)),
            Poll::Pending => match this.deadline.as_mut().poll(cx) {
                Poll::Ready(()) => {
                    let what = if this.in_request {
                        format!("a request not complete within {:?}", this.request_timeout)
                    } else {
                        format!("no request for {IDLE_TIMEOUT:?}")
                    };
                    tracing::warn!("closed the connection from {}: {what}", this.peer);
                    Poll::Ready(Err(io::Error::new(io::ErrorKind::TimedOut, what)))
                }
                Poll::Pending => Poll::Pending,
            },
        }
    }
}

impl AsyncWrite for DeadlineIo {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        let r = Pin::new(&mut this.inner).poll_write(cx, buf);
        if let Poll::Ready(Ok(n)) = &r {
            if *n > 0 {
                // The server answers: the request is complete (a WebSocket
                // stays open while the display writes to it).
                this.in_request = false;
                let at = Instant::now() + IDLE_TIMEOUT;
                this.deadline.as_mut().reset(at);
            }
        }
        r
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().inner).poll_flush(cx)
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().inner).poll_shutdown(cx)
    }
}
