//! oberon-app: the framework OberonSuite processes are written with, the
//! suite's own and a user's alike (the thesis's CMessageCommSocket users,
//! MOOS's CMOOSApp, ROS 2's Node).
//!
//! An [`App`] has four hooks. The framework gives it one inbox that
//! delivers every subscribed message in the hub's order, decoded once (a
//! frame of the wrong schema is a counted warning, never garbage); ticks
//! on the mission clock (mission time = wall time x `time_scale`, through
//! the [`Clock`] trait, or a replay's log time with `--clock playback`,
//! [`FollowedClock`]); its mission section parsed strictly, with
//! file:line:key errors; the standard flags and the launcher's
//! environment; SIGINT/SIGTERM handled once (the inbox drains, the link
//! closes); one error type naming the process; tracing spans per app and
//! per message; and APP_STATUS, its health, once a second.
//!
//! It must not route, define wire layouts, or know any particular process.
//!
//! ```no_run
//! use oberon_app::{App, AppError, Context, Mail, Tick, TickId};
//! use oberon_protocol::payloads::DEPTH;
//!
//! struct Watch { limit: f64, deepest: f64, report: TickId }
//!
//! impl App for Watch {
//!     type Settings = f64;
//!     async fn start(limit: f64, ctx: &mut Context) -> Result<Self, AppError> {
//!         ctx.subscribe(&DEPTH).from("sampler");
//!         let report = ctx.every(1.0);
//!         Ok(Watch { limit, deepest: 0.0, report })
//!     }
//!     async fn on_mail(&mut self, _ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
//!         if let Some(d) = mail.get(&DEPTH) {
//!             self.deepest = self.deepest.max(d.depth);
//!         }
//!         Ok(())
//!     }
//!     async fn on_tick(&mut self, ctx: &mut Context, tick: Tick) -> Result<(), AppError> {
//!         if tick.id == self.report && self.deepest > self.limit {
//!             ctx.warn(format!("deeper than {} m", self.limit));
//!         }
//!         Ok(())
//!     }
//! }
//! ```

mod app;
pub mod args;
pub mod clock;
mod context;
mod error;
mod follow;
mod health;
pub mod logging;
mod mail;
pub mod mission;
mod runner;
pub mod signal;
mod ticks;

pub use app::App;
pub use clock::{Clock, ScaledClock};
pub use context::{Context, EventSender};
pub use error::AppError;
pub use follow::FollowedClock;
pub use mail::{Interest, Mail};
pub use runner::{main, run, Setup};
pub use ticks::{Tick, TickId};
