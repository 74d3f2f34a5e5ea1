//! Which processes have joined the hub, for the launcher's warning about a
//! `command` that never does: a bus client of the launcher's own follows
//! HUB_PROCESS_JOINED and the hub's HUB_STATUS (every second, so a join
//! before its subscription is seen too) and reports every name it sees.

use oberon_client::{Comms, Options, TlsOptions};
use oberon_protocol::payloads::{HUB_PROCESS_JOINED, HUB_STATUS};
use tokio::sync::mpsc::{unbounded_channel, UnboundedReceiver, UnboundedSender};
use tokio::task::JoinHandle;

/// Names of processes seen on the hub; the watcher stops when dropped.
#[derive(Debug)]
pub struct Joins {
    rx: UnboundedReceiver<String>,
    task: JoinHandle<()>,
}

impl Joins {
    /// Starts watching the hub at `hub`.
    pub fn watch(hub: &str, token: Option<String>, tls: Option<TlsOptions>) -> Joins {
        let (tx, rx) = unbounded_channel();
        // Unique on the hub, beside the summary's `launch-PID`.
        let name = format!("launch-watch-{}", std::process::id());
        let opts = Options::new(&name, hub).token(token).tls(tls);
        let task = tokio::spawn(follow(opts, tx));
        Joins { rx, task }
    }

    /// The next name seen; pending forever once the watcher has ended.
    pub async fn next(&mut self) -> String {
        match self.rx.recv().await {
            Some(name) => name,
            None => std::future::pending().await,
        }
    }
}

impl Drop for Joins {
    fn drop(&mut self) {
        self.task.abort();
    }
}

async fn follow(opts: Options, tx: UnboundedSender<String>) {
    let comms = match Comms::connect(opts).await {
        Ok(c) => c,
        Err(e) => {
            tracing::warn!("launch: cannot watch the hub for joins: {e}");
            return;
        }
    };
    let mut joined = comms.subscribe(&HUB_PROCESS_JOINED).from("commhub");
    let mut statuses = comms.subscribe(&HUB_STATUS).from("commhub");
    loop {
        let names: Vec<String> = tokio::select! {
            m = joined.recv() => match m {
                Some(Ok(m)) => vec![m.value.name],
                Some(Err(_)) => continue,
                None => break,
            },
            m = statuses.recv() => match m {
                Some(Ok(m)) => m.value.processes.into_iter().map(|p| p.name).collect(),
                Some(Err(_)) => continue,
                None => break,
            },
        };
        if names.into_iter().any(|n| tx.send(n).is_err()) {
            break;
        }
    }
    comms.close().await;
}
