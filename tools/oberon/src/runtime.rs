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

pub use oberon_app::signal::shutdown_signal;

/// Completes at `deadline`, or never without one (`--duration` unset).
pub async fn until(deadline: Option<tokio::time::Instant>) {
    match deadline {
        Some(d) => tokio::time::sleep_until(d).await,
        None => std::future::pending().await,
    }
}
