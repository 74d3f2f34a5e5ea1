//! What an app's hooks are handed: its name, the bus, the mission clock,
//! and the calls that add subscriptions and ticks, publish, warn and stop.

use std::any::Any;
use std::sync::Arc;

use oberon_client::Comms;
use oberon_protocol::topic::{Payload, Topic};
use tokio::sync::mpsc;

use crate::clock::Clock;
use crate::error::AppError;
use crate::mail::Interest;
use crate::ticks::TickId;

/// Events an app's own tasks send into its loop (`Context::events`).
pub type EventSender = mpsc::Sender<Box<dyn Any + Send>>;

/// The app's handle on the framework.
#[derive(Debug)]
pub struct Context {
    name: String,
    comms: Comms,
    clock: Arc<dyn Clock>,
    pub(crate) interests: Vec<Interest>,
    /// Interests already registered with the inbox.
    pub(crate) registered: usize,
    /// Tick periods in mission seconds, by id.
    pub(crate) tick_periods: Vec<f64>,
    pub(crate) warnings: Vec<String>,
    pub(crate) stop: bool,
    pub(crate) events: EventSender,
}

impl Context {
    pub(crate) fn new(
        name: String,
        comms: Comms,
        clock: Arc<dyn Clock>,
        events: EventSender,
    ) -> Context {
        Context {
            name,
            comms,
            clock,
            interests: Vec::new(),
            registered: 0,
            tick_periods: Vec::new(),
            warnings: Vec::new(),
            stop: false,
            events,
        }
    }

    /// This process's name on the bus.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The link to the hub, for what the context does not wrap.
    pub fn comms(&self) -> &Comms {
        &self.comms
    }

    /// Mission seconds since the app started.
    pub fn now(&self) -> f64 {
        self.clock.now()
    }

    pub fn clock(&self) -> &Arc<dyn Clock> {
        &self.clock
    }

    /// Receive `topic` in the inbox, decoded; refine with `.from(glob)`.
    pub fn subscribe<T: Payload + 'static>(&mut self, topic: &Topic<T>) -> &mut Interest {
        self.interests.push(Interest::typed(topic));
        self.interests.last_mut().expect("just pushed")
    }

    /// Receive every message whose name matches `name_glob`, undecoded.
    pub fn subscribe_raw(&mut self, name_glob: &str) -> &mut Interest {
        self.interests.push(Interest::raw(name_glob));
        self.interests.last_mut().expect("just pushed")
    }

    /// A tick every `period` mission seconds (`on_tick` gets its id).
    /// Missed ticks burst, so the average rate holds on a busy machine.
    pub fn every(&mut self, period: f64) -> TickId {
        self.tick_periods.push(period);
        TickId(self.tick_periods.len() - 1)
    }

    pub async fn publish<T: Payload>(&self, topic: &Topic<T>, value: &T) -> Result<u64, AppError> {
        Ok(self.comms.publish(topic, value).await?)
    }

    /// Sends `value` to process `dest` only.
    pub async fn send_to<T: Payload>(
        &self,
        dest: &str,
        topic: &Topic<T>,
        value: &T,
    ) -> Result<u64, AppError> {
        Ok(self.comms.send_to(dest, topic, value).await?)
    }

    /// Logs a warning and reports it in the next APP_STATUS. A repeat
    /// within the same second, or beyond the report's few, is not logged
    /// again: a flood of bad input cannot flood the log.
    pub fn warn(&mut self, message: impl std::fmt::Display) {
        let message = message.to_string();
        if self.warnings.len() < crate::health::MAX_WARNINGS && !self.warnings.contains(&message) {
            tracing::warn!("{message}");
            self.warnings.push(message);
        }
    }

    /// An error naming this process.
    pub fn fail(&self, message: impl std::fmt::Display) -> AppError {
        AppError::failed(&self.name, message)
    }

    /// Ends the app after this hook: the inbox drains, `on_stop` runs.
    pub fn stop(&mut self) {
        self.stop = true;
    }

    /// A sender for the app's own tasks (a device reader, a web server):
    /// what they send arrives in `on_event`, in the same loop as mail.
    pub fn events(&self) -> EventSender {
        self.events.clone()
    }
}
