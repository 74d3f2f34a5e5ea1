//! The pid's request/reply with the VSI, as a state machine across the
//! app's hooks rather than a wait inside one: the control tick sends a
//! round of VSI_QUERY (HEADING, DEPTH) point to point; `on_mail` stores
//! each VSI_REPLY and, once the round is complete, the app steps; a round
//! still incomplete at a later control tick past `reply_timeout_ms` is
//! finished with what there is. So the loop never blocks: setpoints,
//! gains and the health report are handled while a reply is due. The
//! timeout is seen at the resolution of the control tick (50 ms at 20 Hz,
//! longer than the default 20 ms timeout), which only delays a step that
//! would stop the thrusters anyway.

use std::time::Duration;

use oberon_app::{AppError, Context};
use oberon_protocol::payloads::{VsiQuery, VsiReply, VSI_QUERY};
use tokio::time::Instant;

use crate::autopilot::{Reading, Sensed};
use crate::settings::Settings;

const VARS: [&str; 2] = ["HEADING", "DEPTH"];

#[derive(Debug)]
struct Round {
    asked: Instant,
    fresh: [bool; 2],
}

/// The latest VSI replies, kept across rounds: a reply that comes late
/// still serves while it is younger than the stale limit, so only data
/// that is really old stops the thrusters.
#[derive(Debug)]
pub(crate) struct VsiReader {
    vsi: String,
    stale_after: f64,
    timeout: Duration,
    /// Each reply with the mission time it came.
    latest: [Option<(VsiReply, f64)>; 2],
    round: Option<Round>,
    failure: Option<String>,
}

impl VsiReader {
    pub fn new(s: &Settings) -> VsiReader {
        VsiReader {
            vsi: s.vsi.clone(),
            stale_after: s.stale_after,
            timeout: oberon_protocol::units::period(s.reply_timeout_ms / 1000.0),
            latest: [None, None],
            round: None,
            failure: None,
        }
    }

    /// A round is out and its replies are still due.
    pub fn waiting(&self) -> bool {
        self.round
            .as_ref()
            .is_some_and(|r| r.asked.elapsed() < self.timeout)
    }

    /// A round is out (complete or not).
    pub fn asking(&self) -> bool {
        self.round.is_some()
    }

    /// Sends a round of queries.
    pub async fn ask(&mut self, ctx: &Context) -> Result<(), String> {
        self.round = Some(Round {
            asked: Instant::now(),
            fresh: [false; 2],
        });
        for v in VARS {
            let q = VsiQuery {
                variable: v.to_owned(),
            };
            let sent: Result<u64, AppError> = ctx.send_to(&self.vsi, &VSI_QUERY, &q).await;
            if let Err(e) = sent {
                return Err(format!("cannot ask {} for {v}: {e}", self.vsi));
            }
        }
        Ok(())
    }

    /// The round could not be sent: the next reading is this failure.
    pub fn failed(&mut self, why: String) {
        self.failure = Some(why);
    }

    /// Stores a reply that came at mission time `now`; true when it
    /// completes the round.
    pub fn on_reply(&mut self, reply: &VsiReply, now: f64) -> bool {
        let Some(i) = VARS.iter().position(|v| *v == reply.variable) else {
            return false;
        };
        self.latest[i] = Some((reply.clone(), now));
        match &mut self.round {
            Some(r) => {
                r.fresh[i] = true;
                r.fresh.iter().all(|f| *f)
            }
            None => false,
        }
    }

    /// Ends the round at mission time `now`: fresh heading and depth, or
    /// why there are none.
    pub fn finish(&mut self, now: f64) -> Reading {
        let fresh = self.round.take().map(|r| r.fresh).unwrap_or_default();
        if let Some(why) = self.failure.take() {
            return Err(why);
        }
        let mut values = [0.0; 2];
        for (i, v) in VARS.iter().enumerate() {
            let Some((reply, at)) = &self.latest[i] else {
                return Err(format!("no VSI_REPLY from {} for {v} yet", self.vsi));
            };
            if !reply.found {
                return Err(format!("{} has no {v} yet", self.vsi));
            }
            let since_reply = now - at;
            let age = reply.age + since_reply;
            if age > self.stale_after {
                return Err(if fresh[i] {
                    format!("{v} is {age:.2} s old (limit {} s)", self.stale_after)
                } else {
                    format!(
                        "no VSI_REPLY from {} for {v} for {since_reply:.2} s (limit {} s)",
                        self.vsi, self.stale_after
                    )
                });
            }
            if !reply.value.is_finite() {
                return Err(format!("{v} from {} is not a number", self.vsi));
            }
            values[i] = reply.value;
        }
        Ok(Sensed {
            heading: values[0],
            depth: values[1],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reply(variable: &str, value: f64, age: f64) -> VsiReply {
        VsiReply {
            variable: variable.into(),
            found: true,
            value,
            age,
            ..VsiReply::default()
        }
    }

    fn asked(r: &mut VsiReader) {
        r.round = Some(Round {
            asked: Instant::now(),
            fresh: [false; 2],
        });
    }

    #[test]
    fn a_round_completes_with_both_replies_and_times_out_without() {
        let mut r = VsiReader::new(&Settings::default());
        assert_eq!(
            r.finish(0.0),
            Err("no VSI_REPLY from vsi for HEADING yet".into())
        );
        asked(&mut r);
        assert!(r.waiting());
        assert!(!r.on_reply(&reply("HEADING", 0.5, 0.01), 0.0));
        assert!(
            !r.on_reply(&reply("YAW_RATE", 0.1, 0.01), 0.0),
            "not asked for"
        );
        assert!(r.on_reply(&reply("DEPTH", 1.2, 0.01), 0.0));
        let got = r.finish(0.0).expect("fresh");
        assert_eq!((got.heading, got.depth), (0.5, 1.2));
        assert!(!r.asking());

        // A late reply outside a round is kept but completes nothing.
        assert!(!r.on_reply(&reply("DEPTH", 1.3, 0.01), 0.0));
        asked(&mut r);
        std::thread::sleep(Duration::from_millis(30));
        assert!(!r.waiting(), "the default reply timeout is 20 ms");
        // What there is still serves while it is young.
        assert_eq!(r.finish(0.0).expect("young enough").depth, 1.3);
    }

    #[test]
    fn a_reply_ages_in_mission_time_until_the_next() {
        let mut r = VsiReader::new(&Settings::default());
        asked(&mut r);
        r.on_reply(&reply("HEADING", 0.5, 0.1), 10.0);
        r.on_reply(&reply("DEPTH", 1.2, 0.1), 10.0);
        assert!(r.finish(10.3).is_ok(), "0.4 s old");
        assert_eq!(
            r.finish(10.6),
            Err("no VSI_REPLY from vsi for HEADING for 0.60 s (limit 0.5 s)".into())
        );
    }

    #[test]
    fn old_or_missing_data_says_why() {
        let mut r = VsiReader::new(&Settings::default());
        asked(&mut r);
        r.on_reply(&reply("HEADING", 0.5, 0.9), 0.0);
        r.on_reply(&reply("DEPTH", 1.2, 0.0), 0.0);
        assert_eq!(
            r.finish(0.0),
            Err("HEADING is 0.90 s old (limit 0.5 s)".into())
        );
        r.failed("cannot ask vsi for HEADING: closed".into());
        assert_eq!(
            r.finish(0.0),
            Err("cannot ask vsi for HEADING: closed".into())
        );
        let mut r = VsiReader::new(&Settings::default());
        asked(&mut r);
        r.on_reply(
            &VsiReply {
                found: false,
                ..reply("HEADING", f64::NAN, 0.0)
            },
            0.0,
        );
        r.on_reply(&reply("DEPTH", 1.2, 0.0), 0.0);
        assert_eq!(r.finish(0.0), Err("vsi has no HEADING yet".into()));
    }
}
