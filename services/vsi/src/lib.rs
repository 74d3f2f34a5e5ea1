//! oberon-vsi: the Virtual Sensor Interface of the thesis (section 5.6.3),
//! the vehicle's blackboard. As soon as a variable arrives it is stored with
//! its reception time; at any time any process may ask for the latest value
//! with a point-to-point VSI_QUERY and gets a VSI_REPLY back (found = false
//! for a variable it has never seen). Queries never wait for data, which is
//! what removes the risk of deadlock between synchronous processes.
//!
//! It stores every message whose name matches one of its `variables` globs
//! (HEADING, YAW_RATE and DEPTH by default) and every message sent to it
//! point to point. It must not interpret values beyond picking the
//! principal scalar for the reply.

mod board;

pub use board::{Blackboard, Settings, SettingsError};

use std::future::Future;

use oberon_client::{Comms, ConnectError, Options, PublishError, RawMessage};
use oberon_protocol::codec;
use oberon_protocol::payloads::{VsiQuery, VSI_QUERY, VSI_REPLY};
use tokio::sync::mpsc;
use tokio::time::Instant;

#[derive(Debug, Clone)]
pub struct Config {
    pub comms: Options,
    /// Mission seconds per wall-clock second: ages are reported in mission time.
    pub time_scale: f64,
    pub settings: Settings,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Connect(#[from] ConnectError),
    #[error(transparent)]
    Publish(#[from] PublishError),
    #[error("vsi: bad settings: {0}")]
    Settings(#[from] SettingsError),
}

/// Runs the VSI until `shutdown` completes.
pub async fn run(config: Config, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
    config.settings.validate()?;
    let comms = Comms::connect(config.comms.clone()).await?;
    let (tx, mut rx) = mpsc::channel::<RawMessage>(1024);
    let mut feeds = Vec::new();
    for glob in &config.settings.variables {
        feeds.push(comms.subscribe_raw(glob));
    }
    // Point-to-point messages reach a subscription whatever its source
    // filter, and broadcasts never come back to their sender: so this one
    // sees exactly what is sent to us (queries and fed variables).
    feeds.push(comms.subscribe_raw("*").from(comms.name()));
    let mut forwarders = Vec::new();
    for mut feed in feeds {
        feed.ready().await;
        let tx = tx.clone();
        forwarders.push(tokio::spawn(async move {
            while let Some(item) = feed.recv().await {
                match item {
                    Ok(m) => {
                        if tx.send(m).await.is_err() {
                            return;
                        }
                    }
                    Err(e) => tracing::warn!("vsi: {e}"),
                }
            }
        }));
    }
    drop(tx);
    let mut board = Blackboard::new(config.time_scale);
    tracing::info!(variables = ?config.settings.variables, "vsi ready");
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            msg = rx.recv() => {
                let Some(msg) = msg else { break };
                let h = msg.header();
                if h.name == VSI_QUERY.name() {
                    match codec::decode_exact::<VsiQuery>(msg.payload(), "VSI_QUERY") {
                        Ok(q) => {
                            let reply = board.reply(&q.variable, Instant::now());
                            let asker = h.source.to_owned();
                            if let Err(e) = comms.send_to(&asker, &VSI_REPLY, &reply).await {
                                tracing::warn!("cannot answer {asker}: {e}");
                            }
                        }
                        Err(e) => tracing::warn!("bad VSI_QUERY from {}: {e}", h.source),
                    }
                } else if h.name != VSI_REPLY.name() {
                    board.store(&h, msg.payload(), Instant::now());
                }
            }
        }
    }
    for f in forwarders {
        f.abort();
    }
    comms.close().await;
    Ok(())
}
