//! Ticks on the mission clock: each timer fires when mission time reaches
//! its next deadline (the first at once), and each tick says how many
//! mission seconds passed since the last one of its kind. On a wall-scaled
//! clock a period becomes period / time_scale of wall time; on a followed
//! clock the ticks run, stop and speed up with the replay. Missed ticks
//! burst, so the count over mission time holds on a busy machine.

use std::future::{poll_fn, Future};
use std::pin::Pin;
use std::task::Poll;

use tokio::time::{Instant, Sleep};

use crate::clock::Clock;

/// Mission seconds a deadline may be early by (float rounding of the wall
/// instant it maps to).
const EARLY: f64 = 1e-6;

/// Which of the app's ticks fired (`Context::every` returned it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TickId(pub(crate) usize);

/// One tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    pub id: TickId,
    /// Mission seconds since this tick last fired (since it was set up, the
    /// first time).
    pub dt: f64,
}

#[derive(Debug)]
struct Timer {
    period: f64,
    /// Mission time of the next tick.
    next: f64,
    /// Mission time of the last tick (or of the set-up).
    last: f64,
}

#[derive(Debug)]
pub(crate) struct Timers {
    timers: Vec<Timer>,
    /// The clock's epoch the deadlines were set in.
    epoch: u64,
    sleep: Pin<Box<Sleep>>,
    /// The wall instant `sleep` is set for.
    armed: Option<Instant>,
}

impl Default for Timers {
    fn default() -> Timers {
        Timers {
            timers: Vec::new(),
            epoch: 0,
            sleep: Box::pin(tokio::time::sleep_until(Instant::now())),
            armed: None,
        }
    }
}

impl Timers {
    /// Starts timers for the periods not started yet.
    pub fn sync(&mut self, periods: &[f64], clock: &dyn Clock) {
        let now = clock.now();
        for &period in &periods[self.timers.len()..] {
            self.timers.push(Timer {
                period,
                next: now,
                last: now,
            });
        }
    }

    /// Ticks wanted per wall second.
    pub fn wanted_rate(&self, clock: &dyn Clock) -> f64 {
        let scale = clock.scale();
        self.timers
            .iter()
            .map(|t| scale / t.period)
            .fold(0.0, |sum, rate| sum + rate) // not sum(): its empty sum is -0.0
    }

    /// The next tick of any timer (pending while the clock stands still, for
    /// ever with no timer). Call again after the clock changed.
    pub async fn next(&mut self, clock: &dyn Clock) -> Tick {
        if clock.epoch() != self.epoch {
            // A jump: start again from the new mission time.
            self.epoch = clock.epoch();
            let now = clock.now();
            for t in &mut self.timers {
                t.next = now;
                t.last = now;
            }
        }
        poll_fn(|cx| loop {
            if !clock.started() {
                return Poll::Pending;
            }
            let Some((i, due)) = self
                .timers
                .iter()
                .enumerate()
                .map(|(i, t)| (i, t.next))
                .min_by(|a, b| a.1.total_cmp(&b.1))
            else {
                return Poll::Pending;
            };
            let now = clock.now();
            if now + EARLY >= due {
                let t = &mut self.timers[i];
                let dt = (now - t.last).max(0.0);
                t.last = now;
                t.next += t.period;
                return Poll::Ready(Tick { id: TickId(i), dt });
            }
            let Some(at) = clock.instant_of(due) else {
                return Poll::Pending;
            };
            if self.armed != Some(at) {
                self.sleep.as_mut().reset(at);
                self.armed = Some(at);
            }
            if self.sleep.as_mut().poll(cx).is_pending() {
                return Poll::Pending;
            }
            // Woken at the deadline: mission time reaches it now.
            if clock.now() + EARLY < due {
                // The clock's instant was early; wait a moment more.
                let later = Instant::now() + std::time::Duration::from_millis(1);
                self.sleep.as_mut().reset(later);
                self.armed = Some(later);
                if self.sleep.as_mut().poll(cx).is_pending() {
                    return Poll::Pending;
                }
            }
        })
        .await
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use oberon_protocol::payloads::PlaybackClock;

    use super::*;
    use crate::clock::ScaledClock;
    use crate::follow::FollowedClock;

    /// Ticks of `timers` that fire within `wall` seconds.
    async fn count(timers: &mut Timers, clock: &dyn Clock, wall: f64) -> Vec<Tick> {
        let mut ticks = Vec::new();
        let end = tokio::time::sleep(Duration::from_secs_f64(wall));
        tokio::pin!(end);
        loop {
            tokio::select! {
                biased;
                _ = &mut end => return ticks,
                t = timers.next(clock) => ticks.push(t),
            }
        }
    }

    fn log(log_s: f64, rate: f64, paused: bool) -> PlaybackClock {
        PlaybackClock {
            log_time: 1_700_000_000_000_000_000 + (log_s * 1e9) as u64,
            rate,
            paused,
        }
    }

    #[tokio::test(start_paused = true)]
    async fn a_scaled_clock_ticks_at_period_over_scale() {
        let clock = ScaledClock::new(4.0);
        let mut timers = Timers::default();
        timers.sync(&[1.0], &clock);
        // first at once, then every 0.25 s of wall time
        let ticks = count(&mut timers, &clock, 1.01).await;
        assert_eq!(ticks.len(), 5, "{ticks:?}");
        assert!(ticks[1..].iter().all(|t| (t.dt - 1.0).abs() < 1e-3));
        assert!((timers.wanted_rate(&clock) - 4.0).abs() < 1e-9);
    }

    #[tokio::test(start_paused = true)]
    async fn a_followed_clock_ticks_on_log_time_and_not_while_paused() {
        let clock = FollowedClock::new(1.0);
        let mut timers = Timers::default();
        timers.sync(&[0.5], &clock);
        assert!(count(&mut timers, &clock, 2.0).await.is_empty(), "waits");
        clock.update(&log(0.0, 4.0, false), Instant::now());
        // 4x: 0.5 mission s every 0.125 s; feed the clock as playback does
        let mut ticks = Vec::new();
        for k in 1..=10 {
            ticks.extend(count(&mut timers, &clock, 0.1).await);
            clock.update(&log(0.4 * f64::from(k), 4.0, false), Instant::now());
        }
        clock.update(&log(4.0, 4.0, true), Instant::now());
        ticks.extend(count(&mut timers, &clock, 5.0).await);
        // 4 log seconds in 1 s of wall time: ticks at 0, 0.5, ..., 4.0
        assert_eq!(ticks.len(), 9, "{ticks:?}");
        assert!(ticks[1..].iter().all(|t| (t.dt - 0.5).abs() < 1e-3));
        assert!(count(&mut timers, &clock, 5.0).await.is_empty(), "paused");
    }

    #[tokio::test(start_paused = true)]
    async fn flat_out_bursts_the_ticks_due_and_a_jump_starts_again() {
        let clock = FollowedClock::new(1.0);
        let mut timers = Timers::default();
        timers.sync(&[1.0], &clock);
        clock.update(&log(0.0, 0.0, false), Instant::now());
        assert_eq!(count(&mut timers, &clock, 0.1).await.len(), 1);
        clock.update(&log(10.0, 0.0, false), Instant::now());
        assert_eq!(count(&mut timers, &clock, 0.1).await.len(), 10);
        // back to the start (a loop): one tick now, not a stall of 10 s
        clock.update(&log(0.0, 1.0, false), Instant::now());
        let ticks = count(&mut timers, &clock, 0.5).await;
        assert_eq!(ticks.len(), 1, "{ticks:?}");
        assert_eq!(ticks[0].dt, 0.0);
    }
}
