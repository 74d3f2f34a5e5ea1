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
mod query;
mod settings;

pub use autopilot::{Autopilot, Reading, Sensed};
pub use control::{LoopSettings, Pid};
pub use helm::{DeadReckoning, Demand, Helm, Phase};
pub use settings::{HelmSettings, ModelSettings, Settings, SettingsError};

use oberon_app::{App, AppError, Context, Mail, Tick, TickId};
use oberon_protocol::payloads::{PID_GAINS, PID_SETPOINT, PID_STATUS, THRUSTER_CMD, VSI_REPLY};

use query::VsiReader;

/// The controller as an app: a query round to the VSI on each control
/// tick, a control step when its replies are in (or it timed out).
#[derive(Debug)]
pub struct Controller {
    s: Settings,
    pilot: Autopilot,
    vsi: VsiReader,
    /// Mission time of the last control step.
    last_step: f64,
    last_stop: Option<String>,
    control_tick: TickId,
    status_tick: TickId,
}

impl App for Controller {
    type Settings = Settings;

    async fn start(s: Settings, ctx: &mut Context) -> Result<Self, AppError> {
        s.validate()
            .map_err(|e| ctx.fail(format!("bad settings: {e}")))?;
        ctx.subscribe(&VSI_REPLY).from(&s.vsi);
        ctx.subscribe(&PID_SETPOINT);
        ctx.subscribe(&PID_GAINS);
        tracing::info!(mode = ?s.mode, waypoints = s.helm.waypoints.len(), "pid running");
        Ok(Controller {
            pilot: Autopilot::new(&s),
            vsi: VsiReader::new(&s),
            last_step: ctx.now(),
            last_stop: None,
            control_tick: ctx.every(1.0 / s.rate),
            status_tick: ctx.every(1.0 / s.status_rate),
            s,
        })
    }

    async fn on_tick(&mut self, ctx: &mut Context, tick: Tick) -> Result<(), AppError> {
        if tick.id == self.status_tick {
            ctx.publish(&PID_STATUS, &self.pilot.status()).await?;
            return Ok(());
        }
        if tick.id != self.control_tick || self.vsi.waiting() {
            return Ok(());
        }
        if self.vsi.asking() {
            // The replies did not all come within reply_timeout: act on
            // what there is (stale data stops the thrusters).
            self.control(ctx).await?;
        }
        if let Err(why) = self.vsi.ask(ctx).await {
            self.vsi.failed(why);
            self.control(ctx).await?;
        }
        Ok(())
    }

    async fn on_mail(&mut self, ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        if let Some(reply) = mail.get(&VSI_REPLY) {
            // Point-to-point mail passes any source filter: check it.
            if mail.source() == self.s.vsi && self.vsi.on_reply(reply, ctx.now()) {
                self.control(ctx).await?;
            }
        } else if let Some(sp) = mail.get(&PID_SETPOINT) {
            tracing::info!(from = %mail.source(), "PID_SETPOINT {sp:?}");
            self.pilot.apply_setpoint(sp);
            ctx.publish(&PID_STATUS, &self.pilot.status()).await?;
        } else if let Some(g) = mail.get(&PID_GAINS) {
            match self.pilot.apply_gains(g) {
                Ok(()) => tracing::info!(from = %mail.source(), "PID_GAINS {g:?}"),
                Err(why) => ctx.warn(format!("refusing PID_GAINS from {}: {why}", mail.source())),
            }
        }
        Ok(())
    }

    /// Leaves the vehicle with its thrusters off.
    async fn on_stop(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        let _ = ctx.publish(&THRUSTER_CMD, &Default::default()).await;
        Ok(())
    }
}

impl Controller {
    /// One control step on the round's reading; ends the round.
    async fn control(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        let now = ctx.now();
        let reading = self.vsi.finish(now);
        let dt = now - self.last_step;
        self.last_step = now;
        let before = self.pilot.helm.index;
        let cmd = self.pilot.step(reading, dt.min(1.0));
        ctx.publish(&THRUSTER_CMD, &cmd).await?;
        let stop = self.pilot.stopped().map(str::to_owned);
        if stop != self.last_stop || self.pilot.helm.index != before {
            // Say why at once, not only at the next status tick.
            match &stop {
                Some(why) => tracing::warn!("thrusters stopped: {why}"),
                None if self.last_stop.is_some() => tracing::info!("control resumed"),
                None => {}
            }
            self.last_stop = stop;
            ctx.publish(&PID_STATUS, &self.pilot.status()).await?;
        }
        Ok(())
    }
}
