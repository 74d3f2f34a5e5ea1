//! The `oberon sonar` process: one back end (`sim`, `serial` or `file`,
//! see `backend`) feeding the shared publishing and processing path,
//! published as SONAR_PING, PRINCIPAL_RETURN and LANDMARK_OBS.

use std::future::Future;

use crate::backend::{self, PingOutput};
pub use crate::setup::{Backend, Config, Error, FilePlayback};

/// Runs until `shutdown` completes (or, for a file, until its end).
pub async fn run(config: Config, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
    config.sonar.validate()?;
    let mut out = PingOutput::connect(config.comms.clone(), &config.sonar.processing).await?;
    let result = match &config.backend {
        Backend::Sim {
            seed,
            label_radius_m,
        } => backend::sim::run(&config, *seed, *label_radius_m, &mut out, shutdown).await,
        Backend::Serial { device, baud } => {
            backend::serial::run(&config, device, *baud, &mut out, shutdown).await
        }
        Backend::File { path, playback } => {
            backend::file::run(&config, path, playback, &mut out, shutdown).await
        }
    };
    // What was published reaches the hub even when the back end failed.
    out.close().await;
    result
}
