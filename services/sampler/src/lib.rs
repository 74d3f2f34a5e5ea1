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

use oberon_app::{App, AppError, Context, Mail, Tick, TickId};
use oberon_protocol::payloads::{SimTruth, DEPTH, HEADING, SIM_TRUTH, YAW_RATE};

/// The sampler as an app: the latest truth, sampled on two ticks.
#[derive(Debug)]
pub struct Sampler {
    gyro: Gyro,
    pressure: PressureSensor,
    latest: Option<SimTruth>,
    heading_tick: TickId,
    depth_tick: TickId,
}

impl App for Sampler {
    type Settings = Settings;

    async fn start(s: Settings, ctx: &mut Context) -> Result<Self, AppError> {
        s.validate()
            .map_err(|e| ctx.fail(format!("bad settings: {e}")))?;
        ctx.subscribe(&SIM_TRUTH).from(&s.sim);
        tracing::info!(sim = %s.sim, "sampler waiting for SIM_TRUTH");
        Ok(Sampler {
            gyro: Gyro::new(&s),
            pressure: PressureSensor::new(&s),
            latest: None,
            heading_tick: ctx.every(1.0 / s.heading_rate),
            depth_tick: ctx.every(1.0 / s.depth_rate),
        })
    }

    async fn on_mail(&mut self, _ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        if let Some(truth) = mail.get(&SIM_TRUTH) {
            if self.latest.is_none() {
                tracing::info!(psi = truth.psi, "gyro aligned with the first SIM_TRUTH");
            }
            self.latest = Some(*truth);
        }
        Ok(())
    }

    async fn on_tick(&mut self, ctx: &mut Context, tick: Tick) -> Result<(), AppError> {
        let Some(truth) = &self.latest else {
            return Ok(());
        };
        if tick.id == self.heading_tick {
            let (rate, heading) = self.gyro.sample(truth, tick.dt);
            ctx.publish(&YAW_RATE, &rate).await?;
            ctx.publish(&HEADING, &heading).await?;
        } else if tick.id == self.depth_tick {
            ctx.publish(&DEPTH, &self.pressure.sample(truth)).await?;
        }
        Ok(())
    }
}
