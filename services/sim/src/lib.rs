//! oberon-sim: the world and the vehicle, the only process that knows the
//! truth. The default world is the thesis's pool trial (section 6.3.1): a
//! 50 m x 20 m pool with six point targets in a ring and the vehicle starting
//! at (5, 3). 2.5-D dynamics (surge, yaw, heave) are driven by THRUSTER_CMD;
//! the sim publishes SIM_TRUTH (50 Hz), SIM_WORLD (1 Hz) and ODOMETRY (10 Hz,
//! what the vehicle's odometer measures: noisy speed and rate of turn).
//!
//! It must not estimate, filter or control anything: sensors (sampler,
//! sonar) and the controller (pid) are separate processes that see the world
//! only through the messages they receive.

mod dynamics;
mod odometer;
mod settings;

pub use dynamics::{Thrust, Vehicle, VehicleParams};
pub use odometer::Odometer;
pub use settings::{Settings, SettingsError};

use std::future::Future;

use oberon_client::{Comms, ConnectError, Options, PublishError};
use oberon_protocol::payloads::{ODOMETRY, SIM_TRUTH, SIM_WORLD, THRUSTER_CMD};
use tokio::time::{Instant, MissedTickBehavior};

/// How the sim process runs: where the hub is, how fast mission time runs,
/// and the mission's `[sim]` section.
#[derive(Debug, Clone)]
pub struct Config {
    pub comms: Options,
    /// Mission seconds per wall-clock second (1 = real time).
    pub time_scale: f64,
    pub settings: Settings,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Connect(#[from] ConnectError),
    #[error(transparent)]
    Publish(#[from] PublishError),
    #[error("sim: bad settings: {0}")]
    Settings(#[from] SettingsError),
}

/// Runs the sim until `shutdown` completes.
pub async fn run(config: Config, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
    config.settings.validate()?;
    let s = &config.settings;
    let scale = config.time_scale;
    let comms = Comms::connect(config.comms.clone()).await?;
    let mut commands = comms.subscribe(&THRUSTER_CMD);
    commands.ready().await;
    let world = s.world();
    let mut vehicle = Vehicle::new(s.vehicle, s.start_state(), s.pool);
    let mut truth_tick = interval(1.0 / s.truth_rate, scale);
    let mut world_tick = interval(1.0 / s.world_rate, scale);
    let [sigma_v, sigma_w] = s.odometry_noise;
    let mut odometer = (s.odometry_rate > 0.0)
        .then(|| Odometer::new(sigma_v, sigma_w, s.odometry_seed))
        .flatten();
    // without an odometer the tick never fires usefully: a long period
    let mut odometry_tick = interval(1.0 / s.odometry_rate.max(1e-3), scale);
    // Mission time of the last command: without one for `command_timeout`
    // the thrusters stop, as a real vehicle's watchdog would.
    let mut last_command: Option<(Instant, Thrust)> = None;
    let mut last_step = Instant::now();
    tracing::info!(
        x = s.start[0],
        y = s.start[1],
        targets = world.landmarks.len(),
        "sim running"
    );
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            msg = commands.recv() => match msg {
                Some(Ok(m)) => last_command = Some((Instant::now(), Thrust::from_cmd(&m.value))),
                Some(Err(e)) => tracing::warn!("ignoring THRUSTER_CMD: {e}"),
                None => break,
            },
            _ = truth_tick.tick() => {
                let now = Instant::now();
                // Integrate the mission time that really passed, so that a
                // late tick does not slow the vehicle down.
                let dt = (now - last_step).as_secs_f64() * scale;
                last_step = now;
                let thrust = match last_command {
                    Some((at, t)) if (now - at).as_secs_f64() * scale <= s.command_timeout => t,
                    _ => Thrust::default(),
                };
                vehicle.advance(thrust, dt.min(1.0));
                comms.publish(&SIM_TRUTH, &vehicle.truth()).await?;
            }
            _ = world_tick.tick() => {
                comms.publish(&SIM_WORLD, &world).await?;
            }
            _ = odometry_tick.tick(), if odometer.is_some() => {
                if let Some(o) = odometer.as_mut() {
                    let m = o.measure(&vehicle.truth(), oberon_protocol::header::now_ns());
                    comms.publish(&ODOMETRY, &m).await?;
                }
            }
        }
    }
    comms.close().await;
    Ok(())
}

/// A tick every `period` mission seconds. Missed ticks burst, so that the
/// average rate holds on a busy machine (each step integrates the time
/// that really passed, so a burst costs nothing in accuracy).
fn interval(period: f64, scale: f64) -> tokio::time::Interval {
    // Bounded: a validated rate at an extreme time scale never panics here.
    let mut i = tokio::time::interval(oberon_protocol::units::period(period / scale));
    i.set_missed_tick_behavior(MissedTickBehavior::Burst);
    i
}
