//! A link's byte stream, plain TCP or TLS over it, for the client and the
//! hub. Plain TCP keeps the direct write (`try_write` on a shared socket
//! half, no task hop); TLS cannot share its session state, so its writes
//! all go through the one writer task.

use std::io;
use std::pin::Pin;
use std::sync::Arc;
use std::task::{Context, Poll};

use tokio::io::{AsyncRead, AsyncWrite, AsyncWriteExt, ReadBuf, ReadHalf, WriteHalf};
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};
use tokio::net::TcpStream;

use crate::net::write_all_shared;

/// TLS over TCP, client or server side.
pub type TlsTcp = tokio_rustls::TlsStream<TcpStream>;

/// One connection, before it is split into a reader and a writer.
#[derive(Debug)]
pub enum Stream {
    Plain(TcpStream),
    Tls(Box<TlsTcp>),
}

impl Stream {
    pub fn into_split(self) -> (ReadSide, WriteSide) {
        match self {
            Stream::Plain(s) => {
                let (r, w) = s.into_split();
                (ReadSide::Plain(r), WriteSide::Plain(Arc::new(w)))
            }
            Stream::Tls(s) => {
                let (r, w) = tokio::io::split(*s);
                (ReadSide::Tls(r), WriteSide::Tls(w))
            }
        }
    }

    pub fn is_tls(&self) -> bool {
        matches!(self, Stream::Tls(_))
    }
}

impl AsyncRead for Stream {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        match self.get_mut() {
            Stream::Plain(s) => Pin::new(s).poll_read(cx, buf),
            Stream::Tls(s) => Pin::new(s.as_mut()).poll_read(cx, buf),
        }
    }
}

impl AsyncWrite for Stream {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        match self.get_mut() {
            Stream::Plain(s) => Pin::new(s).poll_write(cx, buf),
            Stream::Tls(s) => Pin::new(s.as_mut()).poll_write(cx, buf),
        }
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        match self.get_mut() {
            Stream::Plain(s) => Pin::new(s).poll_flush(cx),
            Stream::Tls(s) => Pin::new(s.as_mut()).poll_flush(cx),
        }
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        match self.get_mut() {
            Stream::Plain(s) => Pin::new(s).poll_shutdown(cx),
            Stream::Tls(s) => Pin::new(s.as_mut()).poll_shutdown(cx),
        }
    }
}

/// The reading half of a [`Stream`].
#[derive(Debug)]
pub enum ReadSide {
    Plain(OwnedReadHalf),
    Tls(ReadHalf<TlsTcp>),
}

impl AsyncRead for ReadSide {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        match self.get_mut() {
            ReadSide::Plain(s) => Pin::new(s).poll_read(cx, buf),
            ReadSide::Tls(s) => Pin::new(s).poll_read(cx, buf),
        }
    }
}

/// The writing half of a [`Stream`].
#[derive(Debug)]
pub enum WriteSide {
    /// Shared with whoever writes directly ([`WriteSide::direct`]).
    Plain(Arc<OwnedWriteHalf>),
    Tls(WriteHalf<TlsTcp>),
}

impl WriteSide {
    /// The socket half others may `try_write` to (plain TCP only).
    pub fn direct(&self) -> Option<Arc<OwnedWriteHalf>> {
        match self {
            WriteSide::Plain(w) => Some(w.clone()),
            WriteSide::Tls(_) => None,
        }
    }

    /// Writes all of `buf` and, over TLS, flushes the records out.
    pub async fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match self {
            WriteSide::Plain(w) => write_all_shared(w, buf).await,
            WriteSide::Tls(w) => {
                w.write_all(buf).await?;
                w.flush().await
            }
        }
    }

    /// Ends the writing direction (TLS: with a close_notify first).
    pub async fn shutdown(&mut self) {
        match self {
            WriteSide::Plain(w) => {
                if let Some(w) = Arc::get_mut(w) {
                    let _ = w.shutdown().await;
                }
            }
            WriteSide::Tls(w) => {
                let _ = w.shutdown().await;
            }
        }
    }
}
