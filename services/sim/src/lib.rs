//! oberon-sim: the world and the vehicle, the only process that knows the
//! truth. The default world is the thesis's pool trial (section 6.3.1): a
//! 50 m x 20 m pool with six point targets in a ring and the vehicle starting
//! at (5, 3). 2.5-D dynamics (surge, yaw, heave) are driven by THRUSTER_CMD;
//! the sim publishes SIM_TRUTH (50 Hz), SIM_WORLD (1 Hz) and ODOMETRY (10 Hz,
//! what the vehicle's odometer measures: noisy speed and rate of turn). Its state
//! survives a restart: it checkpoints SIM_TRUTH to the VSI point to point
//! and, at start, asks for it back (see `resume`).
//!
//! It must not estimate, filter or control anything: sensors (sampler,
//! sonar) and the controller (pid) are separate processes that see the world
//! only through the messages they receive.

mod dynamics;
mod odometer;
mod resume;
mod settings;

pub use dynamics::{Thrust, Vehicle, VehicleParams};
pub use settings::{Settings, SettingsError};

use oberon_app::{App, AppError, Context, Mail, Tick, TickId};
use oberon_protocol::payloads::{
    SimWorld, ODOMETRY, SIM_TRUTH, SIM_WORLD, THRUSTER_CMD, VSI_REPLY,
};

use odometer::Odometer;
use resume::Resume;

/// The sim as an app: the vehicle stepped on the truth tick.
#[derive(Debug)]
pub struct Sim {
    s: Settings,
    world: SimWorld,
    vehicle: Vehicle,
    resume: Resume,
    /// Mission time and thrust of the last command: without one for
    /// `command_timeout` the thrusters stop, as a real vehicle's watchdog
    /// would.
    last_command: Option<(f64, Thrust)>,
    truth_tick: TickId,
    world_tick: TickId,
    checkpoint_tick: TickId,
    /// The odometer and its tick, when `odometry_rate` > 0.
    odometer: Option<(Odometer, TickId)>,
}

impl App for Sim {
    type Settings = Settings;

    async fn start(s: Settings, ctx: &mut Context) -> Result<Self, AppError> {
        s.validate()
            .map_err(|e| ctx.fail(format!("bad settings: {e}")))?;
        ctx.subscribe(&THRUSTER_CMD);
        if !s.resume_from.is_empty() {
            ctx.subscribe(&VSI_REPLY).from(&s.resume_from);
        }
        let world = s.world();
        tracing::info!(
            x = s.start[0],
            y = s.start[1],
            targets = world.landmarks.len(),
            "sim running"
        );
        Ok(Sim {
            vehicle: Vehicle::new(s.vehicle, s.start_state(), s.pool),
            resume: Resume::new(&s),
            world,
            last_command: None,
            truth_tick: ctx.every(1.0 / s.truth_rate),
            world_tick: ctx.every(1.0 / s.world_rate),
            checkpoint_tick: ctx.every(1.0 / s.checkpoint_rate),
            odometer: odometer(&s, ctx),
            s,
        })
    }

    async fn on_mail(&mut self, ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        if let Some(cmd) = mail.get(&THRUSTER_CMD) {
            self.last_command = Some((ctx.now(), Thrust::from_cmd(cmd)));
        } else if let Some(reply) = mail.get(&VSI_REPLY) {
            // Point-to-point mail passes any source filter: check it.
            if mail.source() != self.s.resume_from {
                return Ok(());
            }
            if let Some(v) = self.resume.on_reply(ctx, reply, &self.s) {
                self.vehicle = v;
            }
        }
        Ok(())
    }

    async fn on_event(
        &mut self,
        _ctx: &mut Context,
        event: Box<dyn std::any::Any + Send>,
    ) -> Result<(), AppError> {
        if event.is::<resume::Unreachable>() {
            self.resume.unreachable(&self.s);
        }
        Ok(())
    }

    async fn on_tick(&mut self, ctx: &mut Context, tick: Tick) -> Result<(), AppError> {
        // Nothing moves or is published before the start state is known.
        if !self.resume.ready(ctx, &self.s).await? {
            return Ok(());
        }
        if tick.id == self.truth_tick {
            let thrust = match self.last_command {
                Some((at, t)) if ctx.now() - at <= self.s.command_timeout => t,
                _ => Thrust::default(),
            };
            // tick.dt is the mission time that really passed, so a late tick
            // does not slow the vehicle down.
            self.vehicle.advance(thrust, tick.dt.min(1.0));
            ctx.publish(&SIM_TRUTH, &self.vehicle.truth()).await?;
        } else if tick.id == self.world_tick {
            ctx.publish(&SIM_WORLD, &self.world).await?;
        } else if let Some((o, _)) = self.odometer.as_mut().filter(|(_, id)| *id == tick.id) {
            let m = o.measure(&self.vehicle.truth(), oberon_protocol::header::now_ns());
            ctx.publish(&ODOMETRY, &m).await?;
        } else if tick.id == self.checkpoint_tick {
            self.resume
                .checkpoint(ctx, &self.s, &self.vehicle.truth())
                .await;
        }
        Ok(())
    }
}

/// The odometer of `[sim]`, ticking at its rate; none at rate 0.
fn odometer(s: &Settings, ctx: &mut Context) -> Option<(Odometer, TickId)> {
    if s.odometry_rate <= 0.0 {
        return None;
    }
    let [sigma_v, sigma_w] = s.odometry_noise;
    let o = Odometer::new(sigma_v, sigma_w, s.odometry_seed)?;
    Some((o, ctx.every(1.0 / s.odometry_rate)))
}
