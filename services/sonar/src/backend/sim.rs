//! The `sim` back end: pings synthesised (`synth`) from SIM_WORLD and
//! SIM_TRUTH as the head turns, one per tick of the head's ping interval
//! (mission time).

use oberon_app::{AppError, Context, Mail};
use oberon_protocol::payloads::{self, SIM_TRUTH, SIM_WORLD};

use super::output::PingOutput;
use crate::config::{ScanConfig, SynthConfig};
use crate::scan::ScanHead;
use crate::setup::Error;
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

/// The simulated head: the latest world and pose, and where it points.
/// Pings wait for the first SIM_WORLD and SIM_TRUTH. Without a HEADING the
/// observations carry the true heading (with sigma 0).
#[derive(Debug)]
pub struct SimHead {
    head: ScanHead,
    scan: ScanConfig,
    synth: SynthConfig,
    label_radius_m: f64,
    world: Option<World>,
    pose: Option<Pose>,
    rng: SplitMix64,
    bins: Vec<u8>,
}

impl SimHead {
    /// Subscribes to the world and the truth.
    pub fn start(
        ctx: &mut Context,
        scan: &ScanConfig,
        synth: &SynthConfig,
        seed: u64,
        label_radius_m: f64,
    ) -> Result<Self, Error> {
        let head = ScanHead::new(scan)?;
        ctx.subscribe(&SIM_WORLD);
        ctx.subscribe(&SIM_TRUTH);
        tracing::info!(
            bins = scan.bins,
            range = scan.max_range_m,
            period_s = scan.scan_period_s,
            "sonar (sim back end) running"
        );
        Ok(Self {
            head,
            scan: scan.clone(),
            synth: synth.clone(),
            label_radius_m,
            world: None,
            pose: None,
            rng: SplitMix64::new(seed),
            bins: vec![0u8; scan.bins],
        })
    }

    /// Mission seconds between pings.
    pub fn ping_interval_s(&self) -> f64 {
        self.head.ping_interval_s()
    }

    pub fn mail(&mut self, mail: &Mail) {
        if let Some(w) = mail.get(&SIM_WORLD) {
            self.world = Some(world_of(w));
        } else if let Some(t) = mail.get(&SIM_TRUTH) {
            self.pose = Some(Pose {
                x: t.x,
                y: t.y,
                psi: t.psi,
            });
        }
    }

    /// One ping at the head's bearing, then the head steps on.
    pub async fn ping(&mut self, ctx: &Context, out: &mut PingOutput) -> Result<(), AppError> {
        let (Some(world), Some(pose)) = (&self.world, self.pose) else {
            return Ok(());
        };
        let bearing = self.head.bearing();
        let range = self.scan.max_range_m;
        synth_ping(
            world,
            &pose,
            bearing,
            range,
            &self.synth,
            &mut self.rng,
            &mut self.bins,
        );
        let heading = out.heading().unwrap_or((pose.psi, 0.0));
        let radius = self.label_radius_m;
        // The label comes from the truth (true pose and heading), as only
        // a simulation can give it.
        let label = |obs: &crate::landmarks::LandmarkObs| {
            let a = pose.psi + obs.bearing;
            let at_true = (
                pose.x + obs.range_m * a.cos(),
                pose.y + obs.range_m * a.sin(),
            );
            (radius > 0.0)
                .then(|| label_of(world, at_true, radius))
                .flatten()
        };
        out.ping(ctx, bearing, range, &self.bins, heading, label)
            .await?;
        self.head.advance();
        Ok(())
    }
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
