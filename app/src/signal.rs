//! SIGINT and SIGTERM, handled once for every process.

use std::future::Future;
use std::pin::Pin;
use std::task::{Context, Poll};

/// Completes on Ctrl-C or SIGTERM. The handlers are installed when the
/// future is first polled: see [`arm`].
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {}
        _ = term => {}
    }
}

/// A shutdown future that has been polled once.
pub enum Armed<F> {
    Waiting(Pin<Box<F>>),
    Fired,
}

/// Polls `shutdown` once now, so that a signal future installs its handlers
/// before the process connects: a SIGTERM that arrives before the first poll
/// would otherwise end the process with the default action, not cleanly.
pub async fn arm<F: Future<Output = ()>>(shutdown: F) -> Armed<F> {
    let mut shutdown = Box::pin(shutdown);
    let fired = std::future::poll_fn(|cx| Poll::Ready(shutdown.as_mut().poll(cx).is_ready())).await;
    if fired {
        Armed::Fired
    } else {
        Armed::Waiting(shutdown)
    }
}

impl<F> std::fmt::Debug for Armed<F> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Armed::Waiting(_) => "Armed::Waiting",
            Armed::Fired => "Armed::Fired",
        })
    }
}

impl<F: Future<Output = ()>> Future for Armed<F> {
    type Output = ();

    fn poll(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<()> {
        let this = self.get_mut();
        match this {
            Armed::Fired => Poll::Ready(()),
            Armed::Waiting(f) => {
                let ready = f.as_mut().poll(cx);
                if ready.is_ready() {
                    *this = Armed::Fired;
                }
                ready
            }
        }
    }
}
