//! oberon-sampler: the thesis's Analog to Digital Processor (section 5.6.3).
//! From the sim's truth it makes what Oberon's sensors would report: a fibre
//! optic gyro's rate with white noise and a bias, integrated to an indicated
//! heading whose error variance grows with time (section 5.5.3), and a
//! pressure sensor's depth with noise (section 5.5.4). It publishes
//! YAW_RATE and HEADING at 30 Hz and DEPTH at 10 Hz.
//!
//! It must not read the true heading after the initial alignment: the
//! heading it reports is the integral of the noisy gyro only.

mod sensors;

pub use sensors::{Gyro, PressureSensor, Settings, SettingsError};

use std::future::Future;

use oberon_client::{Comms, ConnectError, Options, PublishError};
use oberon_protocol::payloads::{SimTruth, DEPTH, HEADING, SIM_TRUTH, YAW_RATE};
use tokio::time::{Instant, MissedTickBehavior};

#[derive(Debug, Clone)]
pub struct Config {
    pub comms: Options,
    /// Mission seconds per wall-clock second.
    pub time_scale: f64,
    pub settings: Settings,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Connect(#[from] ConnectError),
    #[error(transparent)]
    Publish(#[from] PublishError),
    #[error("sampler: bad settings: {0}")]
    Settings(#[from] SettingsError),
}

/// Runs the sampler until `shutdown` completes.
pub async fn run(config: Config, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
    config.settings.validate()?;
    let s = config.settings.clone();
    let scale = config.time_scale;
    let comms = Comms::connect(config.comms.clone()).await?;
    let mut truths = comms.subscribe(&SIM_TRUTH).from(&s.sim);
    truths.ready().await;
    let mut gyro = Gyro::new(&s);
    let mut pressure = PressureSensor::new(&s);
    let mut latest: Option<SimTruth> = None;
    let mut heading_tick = interval(1.0 / s.heading_rate, scale);
    let mut depth_tick = interval(1.0 / s.depth_rate, scale);
    let mut last_heading = Instant::now();
    tracing::info!(sim = %s.sim, "sampler waiting for SIM_TRUTH");
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            msg = truths.recv() => match msg {
                Some(Ok(m)) => {
                    if latest.is_none() {
                        tracing::info!(psi = m.value.psi, "gyro aligned with the first SIM_TRUTH");
                    }
                    latest = Some(m.value);
                }
                Some(Err(e)) => tracing::warn!("ignoring SIM_TRUTH: {e}"),
                None => break,
            },
            _ = heading_tick.tick() => {
                let now = Instant::now();
                let dt = (now - last_heading).as_secs_f64() * scale;
                last_heading = now;
                if let Some(truth) = latest {
                    let (rate, heading) = gyro.sample(&truth, dt);
                    comms.publish(&YAW_RATE, &rate).await?;
                    comms.publish(&HEADING, &heading).await?;
                }
            }
            _ = depth_tick.tick() => {
                if let Some(truth) = latest {
                    comms.publish(&DEPTH, &pressure.sample(&truth)).await?;
                }
            }
        }
    }
    comms.close().await;
    Ok(())
}

/// A tick every `period` mission seconds. Missed ticks burst so that the
/// average rate holds when the machine is busy.
fn interval(period: f64, scale: f64) -> tokio::time::Interval {
    // Bounded: a validated rate at an extreme time scale never panics here.
    let mut i = tokio::time::interval(oberon_protocol::units::period(period / scale));
    i.set_missed_tick_behavior(MissedTickBehavior::Burst);
    i
}
