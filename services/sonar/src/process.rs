//! The sonar as an app: one back end (`sim`, `serial` or `file`, see
//! `backend`) feeding the shared publishing and processing path,
//! published as SONAR_PING, PRINCIPAL_RETURN and LANDMARK_OBS. The sim
//! back end pings on a tick; the serial and file back ends read in their
//! own task and hand each ping to `on_event`.

use std::any::Any;

use oberon_app::{App, AppError, Context, Mail, Tick};
use oberon_protocol::payloads::HEADING;
use tokio::task::JoinHandle;

use crate::backend::{self, DeviceEvent, Events, PingOutput, SimHead};
pub use crate::setup::{Backend, Error, FilePlayback, Settings};

/// Where this sonar's pings come from.
#[derive(Debug)]
enum Source {
    Sim(Box<SimHead>),
    Device {
        task: JoinHandle<()>,
        /// Flush what is held at a stop (a live head; a file flushes at its end).
        flush_at_stop: bool,
    },
}

/// The `oberon sonar` process.
#[derive(Debug)]
pub struct Sonar {
    out: PingOutput,
    source: Source,
}

impl App for Sonar {
    type Settings = Settings;

    async fn start(s: Settings, ctx: &mut Context) -> Result<Self, AppError> {
        let fail = |ctx: &Context, e: Error| ctx.fail(e);
        s.sonar.validate().map_err(|e| fail(ctx, e.into()))?;
        let out = PingOutput::new(&s.sonar.processing).map_err(|e| fail(ctx, e))?;
        // The sampler's estimate, stamped on each observation.
        ctx.subscribe(&HEADING);
        let events = Events(ctx.events());
        let source = match s.backend {
            Backend::Sim {
                seed,
                label_radius_m,
            } => {
                let head = SimHead::start(ctx, &s.sonar.scan, &s.sonar.synth, seed, label_radius_m)
                    .map_err(|e| fail(ctx, e))?;
                ctx.every(head.ping_interval_s());
                Source::Sim(Box::new(head))
            }
            Backend::Serial { device, baud } => Source::Device {
                task: backend::serial::spawn(&s.sonar, &device, baud, events)
                    .map_err(|e| fail(ctx, e))?,
                flush_at_stop: true,
            },
            Backend::File { path, playback } => Source::Device {
                task: backend::file::spawn(
                    &s.sonar.scan,
                    ctx.clock().clone(),
                    path,
                    playback,
                    events,
                )
                .map_err(|e| fail(ctx, e))?,
                flush_at_stop: false,
            },
        };
        Ok(Sonar { out, source })
    }

    async fn on_mail(&mut self, _ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        if let Some(h) = mail.get(&HEADING) {
            self.out.set_heading(h.heading, h.sigma);
        } else if let Source::Sim(head) = &mut self.source {
            head.mail(mail);
        }
        Ok(())
    }

    async fn on_tick(&mut self, ctx: &mut Context, _tick: Tick) -> Result<(), AppError> {
        match &mut self.source {
            Source::Sim(head) => head.ping(ctx, &mut self.out).await,
            Source::Device { .. } => Ok(()),
        }
    }

    async fn on_event(
        &mut self,
        ctx: &mut Context,
        event: Box<dyn Any + Send>,
    ) -> Result<(), AppError> {
        let Ok(event) = event.downcast::<DeviceEvent>() else {
            return Ok(());
        };
        match *event {
            DeviceEvent::Ping {
                bearing,
                max_range_m,
                bins,
            } => {
                let heading = self.out.heading_or_unknown();
                self.out
                    .ping(ctx, bearing, max_range_m, &bins, heading, |_| None)
                    .await
            }
            DeviceEvent::Flush => self.out.flush(ctx, |_| None).await,
            DeviceEvent::End => {
                ctx.stop();
                Ok(())
            }
            DeviceEvent::Failed(e) => Err(ctx.fail(e)),
        }
    }

    async fn on_stop(&mut self, ctx: &mut Context) -> Result<(), AppError> {
        if let Source::Device {
            task,
            flush_at_stop,
        } = &self.source
        {
            task.abort();
            if *flush_at_stop {
                self.out.flush(ctx, |_| None).await?;
            }
        }
        Ok(())
    }
}

impl Drop for Sonar {
    fn drop(&mut self) {
        // A hook failed: the reader must not outlive the app.
        if let Source::Device { task, .. } = &self.source {
            task.abort();
        }
    }
}
