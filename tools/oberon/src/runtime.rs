//! Every `oberon` process runs on a single-threaded tokio runtime: on a
//! 2-core vehicle computer a dozen processes compete for cores, and one
//! thread per process avoids cross-thread wake-ups on the message path.

use std::future::Future;

pub fn block_on<F: Future>(future: F) -> anyhow::Result<F::Output> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| anyhow::anyhow!("cannot start the tokio runtime: {e}"))?;
    Ok(runtime.block_on(future))
}

/// As [`block_on`], with `future` as a spawned task rather than the
/// runtime's own future: a task woken by another (a subscriber by the
/// client's reader) then runs from the run queue, without the non-blocking
/// poll of the driver (an `epoll_wait`) that waking the `block_on` future
/// costs on a current-thread runtime; one syscall less per message.
pub fn block_on_task<F>(future: F) -> anyhow::Result<F::Output>
where
    F: Future + Send + 'static,
    F::Output: Send + 'static,
{
    block_on(async move { tokio::spawn(future).await })?
        .map_err(|e| anyhow::anyhow!("the task failed: {e}"))
}

pub use oberon_app::signal::shutdown_signal;

/// Completes at `deadline`, or never without one (`--duration` unset).
pub async fn until(deadline: Option<tokio::time::Instant>) {
    match deadline {
        Some(d) => tokio::time::sleep_until(d).await,
        None => std::future::pending().await,
    }
}
