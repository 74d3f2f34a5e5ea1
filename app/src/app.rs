//! The App trait: what a process is, in four hooks.

use std::any::Any;

use oberon_client::Options;

use crate::context::Context;
use crate::error::AppError;
use crate::mail::Mail;
use crate::ticks::Tick;

/// A process on the bus. The framework calls the hooks one at a time, in
/// one loop: `start` once; then `on_mail` for every subscribed message in
/// the hub's order, `on_tick` for every tick and `on_event` for what the
/// app's own tasks send; `on_stop` once the inbox has drained at shutdown.
/// A hook that returns an error ends the app with that error. At shutdown
/// the inbox drains first: everything the hub routed to the app before the
/// signal is handled (a ping to the hub marks the end), then `on_stop`.
#[allow(async_fn_in_trait)] // apps run on one thread: no Send bound wanted
pub trait App: Sized {
    /// The app's mission section, already parsed and checked.
    type Settings;

    /// Adjusts the connection before it is made (a larger queue at the hub
    /// for an app that must not lose a burst, say), from its settings.
    fn options(_settings: &Self::Settings, options: Options) -> Options {
        options
    }

    /// Sets up subscriptions (`ctx.subscribe`) and ticks (`ctx.every`).
    async fn start(settings: Self::Settings, ctx: &mut Context) -> Result<Self, AppError>;

    async fn on_mail(&mut self, _ctx: &mut Context, _mail: &Mail) -> Result<(), AppError> {
        Ok(())
    }

    async fn on_tick(&mut self, _ctx: &mut Context, _tick: Tick) -> Result<(), AppError> {
        Ok(())
    }

    async fn on_event(
        &mut self,
        _ctx: &mut Context,
        _event: Box<dyn Any + Send>,
    ) -> Result<(), AppError> {
        Ok(())
    }

    /// After the inbox drained, before the link closes.
    async fn on_stop(&mut self, _ctx: &mut Context) -> Result<(), AppError> {
        Ok(())
    }
}
