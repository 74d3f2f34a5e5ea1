//! The `sim` back end: pings synthesised (`synth`) from SIM_WORLD and
//! SIM_TRUTH as the head turns, at the head's ping rate.

use std::future::Future;
use std::time::Duration;

use oberon_protocol::payloads::{self, SIM_TRUTH, SIM_WORLD};
use tokio::time::MissedTickBehavior;

use super::output::PingOutput;
use crate::scan::ScanHead;
use crate::setup::{Config, Error};
use crate::synth::{synth_ping, Pose, SplitMix64, Target, World};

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
pub(crate) fn label_of(world: &World, point: (f64, f64), radius: f64) -> Option<u32> {
    world
        .targets
        .iter()
        .map(|t| (t.id, (t.x - point.0).hypot(t.y - point.1)))
        .filter(|&(_, d)| d <= radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(id, _)| id)
}

/// Pings wait for the first SIM_WORLD and SIM_TRUTH. Without a HEADING the
/// observations carry the true heading (with sigma 0).
pub async fn run(
    config: &Config,
    seed: u64,
    label_radius_m: f64,
    out: &mut PingOutput,
    shutdown: impl Future<Output = ()>,
) -> Result<(), Error> {
    let scan = &config.sonar.scan;
    let mut head = ScanHead::new(scan)?;
    let mut worlds = out.comms().subscribe(&SIM_WORLD);
    let mut truths = out.comms().subscribe(&SIM_TRUTH);
    worlds.ready().await;
    truths.ready().await;
    let mut world: Option<World> = None;
    let mut pose: Option<Pose> = None;
    let mut rng = SplitMix64::new(seed);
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
            _ = ticks.tick() => {
                let (Some(world), Some(pose)) = (&world, pose) else { continue };
                let bearing = head.bearing();
                synth_ping(world, &pose, bearing, scan.max_range_m, &config.sonar.synth, &mut rng, &mut bins);
                let heading = out.heading().unwrap_or((pose.psi, 0.0));
                // The label comes from the truth (true pose and heading),
                // as only a simulation can give it.
                let label = |obs: &crate::landmarks::LandmarkObs| {
                    let a = pose.psi + obs.bearing;
                    let at_true = (pose.x + obs.range_m * a.cos(), pose.y + obs.range_m * a.sin());
                    (label_radius_m > 0.0).then(|| label_of(world, at_true, label_radius_m)).flatten()
                };
                out.ping(bearing, scan.max_range_m, &bins, heading, label).await?;
                head.advance();
            }
        }
    }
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
