//! The Comms side: everything on the bus (`*` from `*`), each frame handed
//! to the router at once. It never waits on a client (the router only
//! try-sends), and a periodic line says what was forwarded and dropped.

use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::{Duration, Instant};

use oberon_client::Comms;
use tokio_util::sync::CancellationToken;

use crate::router::Shared;
use crate::scene::Scene;

const REPORT_EVERY: Duration = Duration::from_secs(10);

pub async fn run(comms: Comms, shared: Arc<Shared>, stop: CancellationToken) {
    let mut sub = comms.subscribe_raw("*");
    sub.ready().await;
    let mut scene = Scene::new();
    let mut report = tokio::time::interval(REPORT_EVERY);
    let (mut last, mut last_at) = (0u64, Instant::now());
    loop {
        tokio::select! {
            _ = stop.cancelled() => return,
            msg = sub.recv() => match msg {
                Some(Ok(msg)) => shared.on_frame(&mut scene, &msg),
                Some(Err(e)) => tracing::warn!("foxglove: bad frame from the hub: {e}"),
                None => {
                    tracing::warn!("foxglove: the hub link is gone for good");
                    return;
                }
            },
            _ = report.tick() => {
                let n = shared.stats.forwarded.load(Ordering::Relaxed);
                let rate = (n - last) as f64 / last_at.elapsed().as_secs_f64().max(1e-3);
                (last, last_at) = (n, Instant::now());
                tracing::info!(
                    "foxglove: {} client(s), {n} messages forwarded ({rate:.0}/s), {} client(s) dropped",
                    shared.clients(),
                    shared.stats.dropped.load(Ordering::Relaxed)
                );
            }
        }
    }
}
