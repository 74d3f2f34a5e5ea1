//! Ticks on the mission clock: each asked-for period becomes a wall-clock
//! interval of period / time_scale, and each tick says how many mission
//! seconds passed since the last one of its kind.

use std::future::poll_fn;
use std::task::Poll;

use tokio::time::{Instant, Interval, MissedTickBehavior};

use crate::clock::Clock;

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
    interval: Interval,
    last: Instant,
}

#[derive(Debug, Default)]
pub(crate) struct Timers {
    timers: Vec<Timer>,
}

impl Timers {
    /// Starts timers for the periods not started yet.
    pub fn sync(&mut self, periods: &[f64], clock: &dyn Clock) {
        for &period in &periods[self.timers.len()..] {
            let mut interval = tokio::time::interval(clock.wall(period));
            interval.set_missed_tick_behavior(MissedTickBehavior::Burst);
            self.timers.push(Timer {
                interval,
                last: Instant::now(),
            });
        }
    }

    /// Ticks wanted per wall second.
    pub fn wanted_rate(&self) -> f64 {
        self.timers
            .iter()
            .map(|t| 1.0 / t.interval.period().as_secs_f64())
            .fold(0.0, |sum, rate| sum + rate) // not sum(): its empty sum is -0.0
    }

    /// The next tick of any timer (pending for ever with none).
    pub async fn next(&mut self, scale: f64) -> Tick {
        poll_fn(|cx| {
            for (i, t) in self.timers.iter_mut().enumerate() {
                if t.interval.poll_tick(cx).is_ready() {
                    let now = Instant::now();
                    let dt = (now - t.last).as_secs_f64() * scale;
                    t.last = now;
                    return Poll::Ready(Tick { id: TickId(i), dt });
                }
            }
            Poll::Pending
        })
        .await
    }
}
