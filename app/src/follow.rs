//! A mission clock that follows a replay's PLAYBACK_CLOCK (`oberon play
//! --clock`), so that an app under replay runs on log time.
//!
//! The rules, each a choice a replayed app can rely on:
//! - **Before the first message** the clock waits: mission time stands at 0
//!   and no tick fires (mail is delivered as usual). Mission time 0 is the
//!   log time of the first message.
//! - **Between messages** log time runs on at the message's rate from the
//!   instant the message arrived, for at most [`HOLD_INTERVALS`] message
//!   intervals (at least [`MIN_HOLD`]): a replay that stopped sending does
//!   not leave the clock running on its own.
//! - **Paused** (`paused: true`): the clock stands still at the message's
//!   log time; a step moves it to the next message's.
//! - **`rate: 0`** (as fast as possible): nothing to interpolate; the clock
//!   steps to each message's log time, and the ticks due by then fire at
//!   once, in a burst. The count of ticks over the log holds, but they are
//!   not spread between the messages.
//! - **A jump** (a seek, or the log starting again with `--loop`) is a log
//!   time further from the expected one than [`JUMP_S`] plus half a second
//!   of replay: [`Clock::epoch`] counts it and ticks start again from the
//!   new time. Smaller differences are network jitter; mission time never
//!   runs backwards between jumps.
//!
//! Mission seconds are log seconds times the mission's `time_scale`, as the
//! recorded mission ran: a tick every mission second fires every
//! 1 / (rate x time_scale) wall seconds.

use std::sync::Mutex;
use std::time::Duration;

use oberon_protocol::payloads::PlaybackClock;
use tokio::time::Instant;

use crate::clock::Clock;

/// Log seconds of difference from the expected log time that count as a
/// jump (plus half a wall second at the replay's rate).
pub const JUMP_S: f64 = 1.0;
/// Message intervals the clock runs on after the last message.
pub const HOLD_INTERVALS: u32 = 3;
/// The least time the clock runs on after the last message.
pub const MIN_HOLD: Duration = Duration::from_secs(1);

/// The last PLAYBACK_CLOCK and when it arrived.
#[derive(Debug, Clone, Copy)]
struct Anchor {
    log_ns: u64,
    at: Instant,
    rate: f64,
    paused: bool,
}

impl Anchor {
    fn runs(&self) -> bool {
        !self.paused && self.rate > 0.0 && self.rate.is_finite()
    }

    /// As fast as possible: log time moves without a rate to follow.
    fn flat_out(&self) -> bool {
        !self.paused && self.rate == 0.0
    }
}

#[derive(Debug, Default)]
struct State {
    /// Log time (ns) of mission time 0: the first message's.
    origin: u64,
    anchor: Option<Anchor>,
    /// How long the clock runs on after `anchor`.
    hold: Duration,
    epoch: u64,
    /// The latest mission time handed out in this epoch.
    floor: f64,
}

impl State {
    /// Log time (ns, fractional) at `t`.
    fn log_at(&self, a: &Anchor, t: Instant) -> f64 {
        let run = if a.runs() {
            t.saturating_duration_since(a.at)
                .min(self.hold)
                .as_secs_f64()
                * 1e9
                * a.rate
        } else {
            0.0
        };
        a.log_ns as f64 + run
    }
}

/// Mission time from PLAYBACK_CLOCK messages; see the module's rules.
#[derive(Debug)]
pub struct FollowedClock {
    time_scale: f64,
    state: Mutex<State>,
}

impl FollowedClock {
    /// A clock for a mission at `time_scale`, waiting for its first message.
    pub fn new(time_scale: f64) -> FollowedClock {
        FollowedClock {
            time_scale,
            state: Mutex::new(State::default()),
        }
    }

    fn state(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Takes in one PLAYBACK_CLOCK that arrived at `at`.
    pub fn update(&self, msg: &PlaybackClock, at: Instant) {
        let mut s = self.state();
        let next = Anchor {
            log_ns: msg.log_time,
            at,
            rate: if msg.rate.is_finite() && msg.rate >= 0.0 {
                msg.rate
            } else {
                0.0
            },
            paused: msg.paused,
        };
        match s.anchor {
            None => s.origin = msg.log_time,
            Some(prev) => {
                let gap = at.saturating_duration_since(prev.at);
                s.hold = (gap * HOLD_INTERVALS).max(MIN_HOLD);
                let off_s = (msg.log_time as f64 - s.log_at(&prev, at)) * 1e-9;
                let tolerance = JUMP_S + 0.5 * prev.rate.max(next.rate);
                let back = off_s < -tolerance;
                let ahead = off_s > tolerance && !prev.flat_out() && !next.flat_out();
                if back || ahead {
                    s.epoch += 1;
                    s.floor = f64::NEG_INFINITY;
                }
            }
        }
        if s.hold.is_zero() {
            s.hold = MIN_HOLD;
        }
        s.anchor = Some(next);
    }

    fn mission_of(&self, s: &State, log_ns: f64) -> f64 {
        (log_ns - s.origin as f64) * 1e-9 * self.time_scale
    }
}

impl Clock for FollowedClock {
    fn now(&self) -> f64 {
        let mut s = self.state();
        let Some(a) = s.anchor else {
            return 0.0;
        };
        let t = self
            .mission_of(&s, s.log_at(&a, Instant::now()))
            .max(s.floor);
        s.floor = t;
        t
    }

    /// The replay's rate times the mission's scale; the mission's scale
    /// while paused, flat out or not started (then nothing runs on it).
    fn scale(&self) -> f64 {
        match self.state().anchor {
            Some(a) if a.runs() => a.rate * self.time_scale,
            _ => self.time_scale,
        }
    }

    fn instant_of(&self, mission_s: f64) -> Option<Instant> {
        let s = self.state();
        let a = s.anchor.filter(Anchor::runs)?;
        let log_ns = s.origin as f64 + mission_s / self.time_scale * 1e9;
        let wall_s = ((log_ns - a.log_ns as f64) * 1e-9 / a.rate).max(0.0);
        let wall = Duration::try_from_secs_f64(wall_s).ok()?;
        // Beyond the hold the clock stands still until the next message.
        (wall <= s.hold).then(|| a.at + wall)
    }

    fn epoch(&self) -> u64 {
        self.state().epoch
    }

    fn started(&self) -> bool {
        self.state().anchor.is_some()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: u64 = 1_000_000_000;
    /// A log that starts at this epoch time.
    const T0: u64 = 1_700_000_000 * S;

    fn msg(log_s: f64, rate: f64, paused: bool) -> PlaybackClock {
        PlaybackClock {
            log_time: T0 + (log_s * 1e9) as u64,
            rate,
            paused,
        }
    }

    async fn wait(s: f64) {
        tokio::time::advance(Duration::from_secs_f64(s)).await;
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-6
    }

    #[tokio::test(start_paused = true)]
    async fn waits_for_the_first_message() {
        let c = FollowedClock::new(2.0);
        wait(5.0).await;
        assert_eq!(c.now(), 0.0);
        assert!(c.instant_of(1.0).is_none());
        assert!(!c.started());
        c.update(&msg(10.0, 1.0, false), Instant::now());
        assert!(c.started());
        assert_eq!(c.now(), 0.0, "mission 0 is the first message's log time");
    }

    #[tokio::test(start_paused = true)]
    async fn interpolates_at_the_rate_times_the_mission_scale() {
        let c = FollowedClock::new(2.0);
        c.update(&msg(0.0, 4.0, false), Instant::now());
        wait(0.1).await;
        // 0.1 s wall at 4x = 0.4 log s = 0.8 mission s
        assert!(close(c.now(), 0.8), "{}", c.now());
        assert!(close(c.scale(), 8.0));
        let at = c.instant_of(1.6).expect("running");
        assert!(close((at - Instant::now()).as_secs_f64(), 0.1));
        c.update(&msg(0.4, 4.0, false), Instant::now());
        assert!(close(c.now(), 0.8));
        assert_eq!(c.epoch(), 0);
    }

    #[tokio::test(start_paused = true)]
    async fn stands_still_while_paused_and_steps_when_stepped() {
        let c = FollowedClock::new(1.0);
        c.update(&msg(0.0, 1.0, false), Instant::now());
        wait(0.5).await;
        c.update(&msg(0.5, 1.0, true), Instant::now());
        wait(3.0).await;
        assert!(close(c.now(), 0.5));
        assert!(c.instant_of(0.6).is_none());
        c.update(&msg(0.55, 1.0, true), Instant::now());
        assert!(close(c.now(), 0.55));
        assert_eq!(c.epoch(), 0, "a step is no jump");
        c.update(&msg(0.55, 1.0, false), Instant::now());
        wait(0.25).await;
        assert!(close(c.now(), 0.8));
    }

    #[tokio::test(start_paused = true)]
    async fn stops_running_on_when_messages_stop() {
        let c = FollowedClock::new(1.0);
        c.update(&msg(0.0, 1.0, false), Instant::now());
        wait(0.1).await;
        c.update(&msg(0.1, 1.0, false), Instant::now());
        wait(30.0).await;
        // three 0.1 s intervals, but at least a second
        assert!(close(c.now(), 1.1), "{}", c.now());
        assert!(c.instant_of(1.2).is_none());
    }

    #[tokio::test(start_paused = true)]
    async fn flat_out_steps_to_each_message() {
        let c = FollowedClock::new(1.0);
        c.update(&msg(0.0, 0.0, false), Instant::now());
        wait(0.1).await;
        assert_eq!(c.now(), 0.0);
        assert!(c.instant_of(0.5).is_none());
        c.update(&msg(40.0, 0.0, false), Instant::now());
        assert!(close(c.now(), 40.0));
        assert_eq!(c.epoch(), 0, "running flat out is no jump");
    }

    #[tokio::test(start_paused = true)]
    async fn a_seek_or_a_loop_is_a_jump_and_jitter_is_not() {
        let c = FollowedClock::new(1.0);
        c.update(&msg(0.0, 1.0, false), Instant::now());
        wait(0.1).await;
        // 50 ms late: jitter, and mission time does not run back
        let before = c.now();
        c.update(&msg(0.05, 1.0, false), Instant::now());
        assert!(c.now() >= before);
        assert_eq!(c.epoch(), 0);
        wait(0.1).await;
        c.update(&msg(10.15, 1.0, false), Instant::now());
        assert_eq!(c.epoch(), 1, "a seek ahead");
        assert!(close(c.now(), 10.15));
        wait(0.1).await;
        c.update(&msg(0.0, 1.0, false), Instant::now());
        assert_eq!(c.epoch(), 2, "the log starting again");
        assert!(close(c.now(), 0.0));
    }
}
