//! The `oberon sonar` process with its `sim` back end: pings synthesised
//! from SIM_WORLD and SIM_TRUTH as the head turns, processed as thesis
//! 6.2.1-6.2.2, published as SONAR_PING, PRINCIPAL_RETURN and LANDMARK_OBS.
//! This module is the crate's only link to the bus.

use std::future::Future;
use std::time::Duration;

use oberon_protocol::payloads::{
    self, HEADING, LANDMARK_OBS, PRINCIPAL_RETURN, SIM_TRUTH, SIM_WORLD, SONAR_PING,
};
use oberon_protocol::{now_ns, Comms, ConnectError, Options, PublishError};
use tokio::time::MissedTickBehavior;

use crate::config::SonarConfig;
use crate::error::ConfigError;
use crate::processor::{Ping, SonarProcessor};
use crate::scan::ScanHead;
use crate::synth::{synth_ping, Pose, SplitMix64, Target, World};

/// How the sonar process runs.
#[derive(Debug, Clone)]
pub struct Config {
    pub comms: Options,
    /// Mission seconds per wall-clock second.
    pub time_scale: f64,
    pub sonar: SonarConfig,
    /// Noise seed of the synthesised echoes.
    pub seed: u64,
    /// Label an observation with the true target it came from (within
    /// this distance), as a simulation can; 0 leaves labels out.
    pub label_radius_m: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Connect(#[from] ConnectError),
    #[error(transparent)]
    Publish(#[from] PublishError),
    #[error("sonar: bad setting sonar.{}: {}", .0.key, .0.reason)]
    Config(#[from] ConfigError),
}

fn world_of(w: &payloads::SimWorld) -> World {
    World {
        width: w.pool_length,
        height: w.pool_width,
        targets: w
            .landmarks
            .iter()
            .map(|l| Target {
                id: l.id,
                x: l.x,
                y: l.y,
            })
            .collect(),
    }
}

/// The nearest true target to an observed point, if close enough.
fn label_of(world: &World, point: (f64, f64), radius: f64) -> Option<u32> {
    world
        .targets
        .iter()
        .map(|t| (t.id, (t.x - point.0).hypot(t.y - point.1)))
        .filter(|&(_, d)| d <= radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(id, _)| id)
}

/// Runs until `shutdown` completes. Pings wait for the first SIM_WORLD and
/// SIM_TRUTH; the heading stamped on an observation is the sampler's
/// estimate (HEADING), as on the real vehicle, not the truth.
pub async fn run(config: Config, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
    config.sonar.validate()?;
    let scan = &config.sonar.scan;
    let mut head = ScanHead::new(scan)?;
    let mut processor = SonarProcessor::new(&config.sonar.processing)?;
    let comms = Comms::connect(config.comms.clone()).await?;
    let mut worlds = comms.subscribe(&SIM_WORLD);
    let mut truths = comms.subscribe(&SIM_TRUTH);
    let mut headings = comms.subscribe(&HEADING);
    worlds.ready().await;
    truths.ready().await;
    headings.ready().await;
    let mut world: Option<World> = None;
    let mut pose: Option<Pose> = None;
    let mut heading: Option<(f64, f64)> = None;
    let mut rng = SplitMix64::new(config.seed);
    let mut bins = vec![0u8; scan.bins];
    let period = head.ping_interval_s() / config.time_scale.max(1e-6);
    let mut ticks = tokio::time::interval(Duration::from_secs_f64(period));
    ticks.set_missed_tick_behavior(MissedTickBehavior::Skip);
    tracing::info!(
        bins = scan.bins,
        range = scan.max_range_m,
        period_s = scan.scan_period_s,
        "sonar (sim back end) running"
    );
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            m = worlds.recv() => match m {
                Some(Ok(m)) => world = Some(world_of(&m.value)),
                Some(Err(e)) => tracing::warn!("ignoring SIM_WORLD: {e}"),
                None => break,
            },
            m = truths.recv() => match m {
                Some(Ok(m)) => pose = Some(Pose { x: m.value.x, y: m.value.y, psi: m.value.psi }),
                Some(Err(e)) => tracing::warn!("ignoring SIM_TRUTH: {e}"),
                None => break,
            },
            m = headings.recv() => match m {
                Some(Ok(m)) => heading = Some((m.value.heading, m.value.sigma)),
                Some(Err(e)) => tracing::warn!("ignoring HEADING: {e}"),
                None => break,
            },
            _ = ticks.tick() => {
                let (Some(world), Some(pose)) = (&world, pose) else { continue };
                let bearing = head.bearing();
                synth_ping(world, &pose, bearing, scan.max_range_m, &config.sonar.synth, &mut rng, &mut bins);
                let (psi, sigma_psi) = heading.unwrap_or((pose.psi, 0.0));
                let stamp_ns = now_ns();
                comms
                    .publish(&SONAR_PING, &payloads::SonarPing { bearing, max_range: scan.max_range_m, bins: bins.clone() })
                    .await?;
                let ping = Ping { stamp_ns, bearing, max_range_m: scan.max_range_m, bins: &bins, heading: psi, heading_sigma: sigma_psi };
                let mut found = Vec::new();
                let principal = processor.process(&ping, |obs| found.push(obs));
                if let Some(p) = principal {
                    comms.publish(&PRINCIPAL_RETURN, &payloads::PrincipalReturn { bearing, range: p.range_m }).await?;
                }
                for obs in found {
                    // The label comes from the truth (true pose and heading),
                    // as only a simulation can give it.
                    let a = pose.psi + obs.bearing;
                    let at_true = (pose.x + obs.range_m * a.cos(), pose.y + obs.range_m * a.sin());
                    let label = (config.label_radius_m > 0.0)
                        .then(|| label_of(world, at_true, config.label_radius_m))
                        .flatten();
                    let message = payloads::LandmarkObs {
                        range: obs.range_m,
                        bearing: obs.bearing,
                        sigma_range: obs.sigma_range_m,
                        sigma_bearing: obs.sigma_bearing,
                        heading: obs.heading,
                        sigma_heading: obs.sigma_heading,
                        label,
                    };
                    comms.publish(&LANDMARK_OBS, &message).await?;
                }
                head.advance();
            }
        }
    }
    comms.close().await;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_name_the_nearest_target_within_the_radius() {
        let world = World {
            width: 50.0,
            height: 20.0,
            targets: vec![
                Target {
                    id: 1,
                    x: 20.0,
                    y: 10.0,
                },
                Target {
                    id: 2,
                    x: 22.5,
                    y: 15.0,
                },
            ],
        };
        assert_eq!(label_of(&world, (20.2, 10.1), 1.0), Some(1));
        assert_eq!(label_of(&world, (22.0, 14.0), 1.5), Some(2));
        assert_eq!(label_of(&world, (30.0, 3.0), 1.0), None);
    }
}
