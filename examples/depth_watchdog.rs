//! A process of your own on the App framework: a depth watchdog. It reads
//! DEPTH and raises ALARM when the vehicle is deeper than its limit, or when
//! no depth has come for too long. Its settings are `[app.NAME]` of the
//! mission (NAME: its process name); the launcher gives it the hub, name,
//! token and mission through the environment.
//!
//!     cargo build --release --example depth_watchdog
//!     cargo run --release -- launch missions/example-own-app.toml

use std::process::ExitCode;

use oberon_app::{App, AppError, Context, Mail, Tick};
use oberon_protocol::payloads::{Alarm, AlarmLevel, ALARM, DEPTH};
use serde::Deserialize;

/// `[app.watchdog]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    /// Deeper than this (m) raises a critical alarm.
    max_depth: f64,
    /// No DEPTH for this long (mission s) raises a warning.
    #[serde(default = "default_silence")]
    max_silence: f64,
}

fn default_silence() -> f64 {
    2.0
}

struct Watchdog {
    settings: Settings,
    /// Mission time and value of the last DEPTH.
    last: Option<(f64, f64)>,
}

impl App for Watchdog {
    type Settings = Settings;

    async fn start(settings: Settings, ctx: &mut Context) -> Result<Self, AppError> {
        if !(settings.max_depth.is_finite() && settings.max_silence > 0.0) {
            return Err(ctx.fail("max_depth must be finite and max_silence positive"));
        }
        ctx.subscribe(&DEPTH);
        ctx.every(0.5);
        Ok(Watchdog {
            settings,
            last: None,
        })
    }

    async fn on_mail(&mut self, ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        if let Some(d) = mail.get(&DEPTH) {
            self.last = Some((ctx.now(), d.depth));
        }
        Ok(())
    }

    async fn on_tick(&mut self, ctx: &mut Context, _tick: Tick) -> Result<(), AppError> {
        let alarm = match self.last {
            None => alarm(AlarmLevel::Warning, "no DEPTH yet".into(), ctx.now()),
            Some((at, _)) if ctx.now() - at > self.settings.max_silence => {
                let silent = ctx.now() - at;
                alarm(
                    AlarmLevel::Warning,
                    format!("no DEPTH for {silent:.1} s"),
                    silent,
                )
            }
            Some((_, depth)) if depth > self.settings.max_depth => {
                let limit = self.settings.max_depth;
                alarm(
                    AlarmLevel::Critical,
                    format!("depth {depth:.2} m, limit {limit} m"),
                    depth,
                )
            }
            Some(_) => return Ok(()),
        };
        ctx.publish(&ALARM, &alarm).await?;
        Ok(())
    }
}

fn alarm(level: AlarmLevel, what: String, value: f64) -> Alarm {
    Alarm { level, what, value }
}

fn main() -> ExitCode {
    oberon_app::main::<Watchdog>("watchdog")
}
