//! An app's own background tasks, stopped within a bound at shutdown.

use std::time::Duration;

use tokio::task::JoinHandle;

/// Waits up to `wait` for `task` to end after it was told to, then aborts
/// it: a server whose clients hang must not hold the process's stop.
pub async fn finish_or_abort<T>(task: &mut JoinHandle<T>, wait: Duration) {
    if tokio::time::timeout(wait, &mut *task).await.is_err() {
        task.abort();
    }
}
