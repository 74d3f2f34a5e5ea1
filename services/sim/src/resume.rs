//! Resuming after a restart. The hub replays nothing, so the last state
//! must live in another process: the sim sends its truth point to point to
//! the VSI (`resume_from`), whose blackboard keeps the latest of whatever
//! is sent to it, and a starting sim asks it for SIM_TRUTH with a
//! VSI_QUERY. A found checkpoint is where the vehicle is; "not found" (a
//! first start), the hub's delivery error (no VSI connected yet, as at a
//! launch's first start) or no answer within `resume_wait_ms` means the
//! mission start. A state machine across ticks and mail, not a wait inside
//! `start`: the reply comes through the app's one inbox, which opens only
//! once `start` has returned.

use oberon_app::{AppError, Context};
use oberon_client::CommsEvent;
use oberon_protocol::codec;
use oberon_protocol::payloads::{SimTruth, VsiQuery, VsiReply, SIM_TRUTH, VSI_QUERY};
use tokio::time::{Duration, Instant};

use crate::dynamics::Vehicle;
use crate::settings::Settings;

#[derive(Debug)]
pub(crate) enum Resume {
    /// The query goes out on the first tick (the inbox is open by then).
    NotAsked,
    Asked {
        deadline: Instant,
    },
    /// The start state is known: the vehicle runs.
    Running,
}

impl Resume {
    pub fn new(s: &Settings) -> Resume {
        if s.resume_from.is_empty() {
            Resume::Running
        } else {
            Resume::NotAsked
        }
    }

    /// Whether the vehicle may run; asks, or gives up waiting, on the way.
    pub async fn ready(&mut self, ctx: &mut Context, s: &Settings) -> Result<bool, AppError> {
        match self {
            Resume::Running => return Ok(true),
            Resume::NotAsked => {
                let q = VsiQuery {
                    variable: SIM_TRUTH.name().to_owned(),
                };
                let wait = Duration::from_secs_f64(s.resume_wait_ms / 1000.0);
                // Listen before sending, so the error cannot come first.
                let events = ctx.comms().events();
                let seq = ctx.send_to(&s.resume_from, &VSI_QUERY, &q).await?;
                tokio::spawn(watch_delivery(events, ctx.events(), seq, wait));
                *self = Resume::Asked {
                    deadline: Instant::now() + wait,
                };
            }
            Resume::Asked { deadline } if Instant::now() >= *deadline => {
                tracing::info!(
                    "no checkpoint from {} within {} ms: starting at the mission start",
                    s.resume_from,
                    s.resume_wait_ms
                );
                *self = Resume::Running;
                return Ok(true);
            }
            Resume::Asked { .. } => {}
        }
        Ok(false)
    }

    /// The hub could not deliver the query: nobody keeps a checkpoint.
    pub fn unreachable(&mut self, s: &Settings) {
        if matches!(self, Resume::Asked { .. }) {
            tracing::info!(
                "no {} connected: starting at the mission start",
                s.resume_from
            );
            *self = Resume::Running;
        }
    }

    /// The answer to the query: the vehicle to run, when it carries one.
    pub fn on_reply(
        &mut self,
        ctx: &mut Context,
        reply: &VsiReply,
        s: &Settings,
    ) -> Option<Vehicle> {
        if !matches!(self, Resume::Asked { .. }) || reply.variable != SIM_TRUTH.name() {
            return None;
        }
        *self = Resume::Running;
        if !reply.found {
            tracing::info!(
                "{} has no checkpoint: starting at the mission start",
                s.resume_from
            );
            return None;
        }
        let truth = (reply.schema == SIM_TRUTH.schema())
            .then(|| codec::decode_exact::<SimTruth>(&reply.payload, "SIM_TRUTH").ok())
            .flatten();
        match truth.and_then(|t| Vehicle::resumed(s.vehicle, &t, s.pool)) {
            Some(v) => {
                tracing::warn!(
                    x = v.x,
                    y = v.y,
                    depth = v.depth,
                    age = reply.age,
                    "restarted: resuming from {}'s checkpoint of SIM_TRUTH",
                    s.resume_from
                );
                Some(v)
            }
            None => {
                ctx.warn(format!(
                    "the checkpoint from {} is not a usable SIM_TRUTH: starting at the mission start",
                    s.resume_from
                ));
                None
            }
        }
    }

    /// Sends the truth to `resume_from` once the vehicle runs. A missing
    /// VSI is a warning, not a failure: the sim runs without it.
    pub async fn checkpoint(&self, ctx: &mut Context, s: &Settings, truth: &SimTruth) {
        if !matches!(self, Resume::Running) || s.resume_from.is_empty() {
            return;
        }
        if let Err(e) = ctx.send_to(&s.resume_from, &SIM_TRUTH, truth).await {
            ctx.warn(format!("checkpoint to {} not sent: {e}", s.resume_from));
        }
    }
}

/// What the delivery watcher sends into the app's loop.
#[derive(Debug)]
pub(crate) struct Unreachable;

/// Waits up to `wait` for the hub's delivery error for message `seq`.
async fn watch_delivery(
    mut events: tokio::sync::broadcast::Receiver<CommsEvent>,
    app: oberon_app::EventSender,
    seq: u64,
    wait: Duration,
) {
    let failed = async {
        loop {
            match events.recv().await {
                Ok(CommsEvent::DeliveryError { seq: s, .. }) if s == seq => return true,
                Ok(_) | Err(tokio::sync::broadcast::error::RecvError::Lagged(_)) => {}
                Err(tokio::sync::broadcast::error::RecvError::Closed) => return false,
            }
        }
    };
    if let Ok(true) = tokio::time::timeout(wait, failed).await {
        let _ = app.send(Box::new(Unreachable)).await;
    }
}
