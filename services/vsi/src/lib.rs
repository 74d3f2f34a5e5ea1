//! oberon-vsi: the Virtual Sensor Interface of the thesis (section 5.6.3),
//! the vehicle's blackboard. As soon as a variable arrives it is stored with
//! its reception time; at any time any process may ask for the latest value
//! with a point-to-point VSI_QUERY and gets a VSI_REPLY back (found = false
//! for a variable it has never seen). Queries never wait for data, which is
//! what removes the risk of deadlock between synchronous processes.
//!
//! It stores every message whose name matches one of its `variables` globs
//! (HEADING, YAW_RATE and DEPTH by default) and every message sent to it
//! point to point (the sim's SIM_TRUTH checkpoint, which a restarted sim
//! asks back, among them). It must not interpret values beyond picking the
//! principal scalar for the reply.

mod board;

pub use board::{Blackboard, Settings, SettingsError};

use oberon_app::{App, AppError, Context, Mail};
use oberon_protocol::payloads::{VSI_QUERY, VSI_REPLY};
use tokio::time::Instant;

/// The VSI as an app: every stored variable and every query in one inbox,
/// so a query is answered with what arrived before it.
#[derive(Debug)]
pub struct Vsi {
    board: Blackboard,
}

impl App for Vsi {
    type Settings = Settings;

    async fn start(s: Settings, ctx: &mut Context) -> Result<Self, AppError> {
        s.validate()
            .map_err(|e| ctx.fail(format!("bad settings: {e}")))?;
        // Queries only point to point: the source filter keeps out a
        // broadcast VSI_QUERY (point-to-point mail passes any filter).
        let me = ctx.name().to_owned();
        ctx.subscribe(&VSI_QUERY).from(&me);
        for glob in &s.variables {
            ctx.subscribe_raw(glob);
        }
        // Broadcasts never come back to their sender, so this one sees
        // exactly what is sent to us (fed variables, checkpoints).
        ctx.subscribe_raw("*").from(&me);
        tracing::info!(variables = ?s.variables, "vsi ready");
        Ok(Vsi {
            // Ages are reported in mission time.
            board: Blackboard::new(ctx.clock().scale()),
        })
    }

    async fn on_mail(&mut self, ctx: &mut Context, mail: &Mail) -> Result<(), AppError> {
        if let Some(q) = mail.get(&VSI_QUERY) {
            let reply = self.board.reply(&q.variable, Instant::now());
            let asker = mail.source().to_owned();
            if let Err(e) = ctx.send_to(&asker, &VSI_REPLY, &reply).await {
                ctx.warn(format!("cannot answer {asker}: {e}"));
            }
        } else if !mail.is(&VSI_REPLY) && !mail.is(&VSI_QUERY) {
            self.board
                .store(&mail.header(), mail.frame().payload(), Instant::now());
        }
        Ok(())
    }
}
