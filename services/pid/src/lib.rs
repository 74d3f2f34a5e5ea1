//! oberon-pid: the vehicle's yaw and depth PID controller with a waypoint
//! helm. At its control rate (20 Hz) it asks the VSI for HEADING and DEPTH
//! by point-to-point VSI_QUERY, runs the yaw and depth loops (heading error
//! wrapped to (-pi, pi], anti-windup, output limits) and publishes
//! THRUSTER_CMD. Data older than a limit, or no answer, stops the thrusters
//! and PID_STATUS says why. The helm steps through the mission's waypoints
//! (move, then hold); PID_SETPOINT and PID_GAINS change set points, mode
//! and gains at run time.
//!
//! It must not read the sim's truth: heading and depth come from the VSI,
//! position from dead reckoning.

mod autopilot;
mod control;
mod helm;
mod settings;

pub use autopilot::{Autopilot, Reading, Sensed};
pub use control::{wrap_pi, LoopSettings, Pid};
pub use helm::{DeadReckoning, Demand, Helm, Phase};
pub use settings::{HelmSettings, ModelSettings, Settings, SettingsError};

use std::future::Future;
use std::time::Duration;

use oberon_client::{Comms, ConnectError, Options, PublishError, Subscription};
use oberon_protocol::payloads::{
    VsiQuery, VsiReply, PID_GAINS, PID_SETPOINT, PID_STATUS, THRUSTER_CMD, VSI_QUERY, VSI_REPLY,
};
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
    #[error("pid: bad settings: {0}")]
    Settings(#[from] SettingsError),
}

/// Runs the controller until `shutdown` completes.
pub async fn run(config: Config, shutdown: impl Future<Output = ()>) -> Result<(), Error> {
    config.settings.validate()?;
    let s = config.settings.clone();
    let scale = config.time_scale;
    let comms = Comms::connect(config.comms.clone()).await?;
    let mut replies = comms.subscribe(&VSI_REPLY);
    let mut setpoints = comms.subscribe(&PID_SETPOINT);
    let mut gains = comms.subscribe(&PID_GAINS);
    replies.ready().await;
    setpoints.ready().await;
    gains.ready().await;
    let mut pilot = Autopilot::new(&s);
    let mut vsi = VsiReader::default();
    let mut control_tick = interval(1.0 / s.rate, scale);
    let mut status_tick = interval(1.0 / s.status_rate, scale);
    let mut last_step = Instant::now();
    let mut last_stop: Option<String> = None;
    let reply_timeout = oberon_protocol::units::period(s.reply_timeout_ms / 1000.0);
    tracing::info!(mode = ?s.mode, waypoints = s.helm.waypoints.len(), "pid running");
    tokio::pin!(shutdown);
    loop {
        tokio::select! {
            _ = &mut shutdown => break,
            _ = control_tick.tick() => {
                let reading = vsi.read(&comms, &mut replies, &s, scale, reply_timeout).await;
                let now = Instant::now();
                let dt = (now - last_step).as_secs_f64() * scale;
                last_step = now;
                let before = pilot.helm.index;
                let cmd = pilot.step(reading, dt.min(1.0));
                comms.publish(&THRUSTER_CMD, &cmd).await?;
                let stop = pilot.stopped().map(str::to_owned);
                if stop != last_stop || pilot.helm.index != before {
                    // Say why at once, not only at the next status tick.
                    match &stop {
                        Some(why) => tracing::warn!("thrusters stopped: {why}"),
                        None if last_stop.is_some() => tracing::info!("control resumed"),
                        None => {}
                    }
                    last_stop = stop;
                    comms.publish(&PID_STATUS, &pilot.status()).await?;
                }
            }
            _ = status_tick.tick() => {
                comms.publish(&PID_STATUS, &pilot.status()).await?;
            }
            msg = setpoints.recv() => match msg {
                Some(Ok(m)) => {
                    tracing::info!(from = %m.header.source, "PID_SETPOINT {:?}", m.value);
                    pilot.apply_setpoint(&m.value);
                    comms.publish(&PID_STATUS, &pilot.status()).await?;
                }
                Some(Err(e)) => tracing::warn!("ignoring PID_SETPOINT: {e}"),
                None => break,
            },
            msg = gains.recv() => match msg {
                Some(Ok(m)) => match pilot.apply_gains(&m.value) {
                    Ok(()) => tracing::info!(from = %m.header.source, "PID_GAINS {:?}", m.value),
                    Err(why) => tracing::warn!(from = %m.header.source, "refusing PID_GAINS: {why}"),
                },
                Some(Err(e)) => tracing::warn!("ignoring PID_GAINS: {e}"),
                None => break,
            },
        }
    }
    // Leave the vehicle with its thrusters off.
    let _ = comms.publish(&THRUSTER_CMD, &Default::default()).await;
    comms.close().await;
    Ok(())
}

/// The latest VSI replies, kept across control steps: a reply that comes
/// late still serves while it is younger than the stale limit, so only
/// data that is really old stops the thrusters.
#[derive(Debug, Default)]
struct VsiReader {
    latest: [Option<(VsiReply, Instant)>; 2],
}

const VARS: [&str; 2] = ["HEADING", "DEPTH"];

impl VsiReader {
    /// Asks the VSI for HEADING and DEPTH, waits up to `timeout` for the
    /// answers, and checks the age of what it has.
    async fn read(
        &mut self,
        comms: &Comms,
        replies: &mut Subscription<VsiReply>,
        s: &Settings,
        scale: f64,
        timeout: Duration,
    ) -> Reading {
        for v in VARS {
            let q = VsiQuery {
                variable: v.to_owned(),
            };
            if let Err(e) = comms.send_to(&s.vsi, &VSI_QUERY, &q).await {
                return Err(format!("cannot ask {} for {v}: {e}", s.vsi));
            }
        }
        let mut fresh = [false; 2];
        let deadline = Instant::now() + timeout;
        while fresh.iter().any(|f| !f) {
            match tokio::time::timeout_at(deadline, replies.recv()).await {
                Err(_) => break,
                Ok(None) => return Err("the connection to the hub is closed".into()),
                Ok(Some(Err(e))) => tracing::warn!("bad VSI_REPLY: {e}"),
                Ok(Some(Ok(m))) => {
                    // Point-to-point messages pass any source filter: check it.
                    if m.header.source != s.vsi {
                        continue;
                    }
                    if let Some(i) = VARS.iter().position(|v| *v == m.value.variable) {
                        self.latest[i] = Some((m.value, Instant::now()));
                        fresh[i] = true;
                    }
                }
            }
        }
        let mut values = [0.0; 2];
        for (i, v) in VARS.iter().enumerate() {
            let Some((reply, at)) = &self.latest[i] else {
                return Err(format!("no VSI_REPLY from {} for {v} yet", s.vsi));
            };
            if !reply.found {
                return Err(format!("{} has no {v} yet", s.vsi));
            }
            let since_reply = at.elapsed().as_secs_f64() * scale;
            let age = reply.age + since_reply;
            if age > s.stale_after {
                return Err(if fresh[i] {
                    format!("{v} is {age:.2} s old (limit {} s)", s.stale_after)
                } else {
                    format!(
                        "no VSI_REPLY from {} for {v} for {since_reply:.2} s (limit {} s)",
                        s.vsi, s.stale_after
                    )
                });
            }
            if !reply.value.is_finite() {
                return Err(format!("{v} from {} is not a number", s.vsi));
            }
            values[i] = reply.value;
        }
        Ok(Sensed {
            heading: values[0],
            depth: values[1],
        })
    }
}

fn interval(period: f64, scale: f64) -> tokio::time::Interval {
    // Bounded: a validated rate at an extreme time scale never panics here.
    let mut i = tokio::time::interval(oberon_protocol::units::period(period / scale));
    i.set_missed_tick_behavior(MissedTickBehavior::Delay);
    i
}
