//! The mission clock: mission time = wall time x `[mission] time_scale`.
//! Processes read time from here and never multiply instants by the scale
//! themselves. It is a trait so that replay can drive it from a clock
//! message ([`crate::FollowedClock`]).

use std::time::Duration;

use tokio::time::Instant;

/// Mission time as a process sees it.
pub trait Clock: Send + Sync + std::fmt::Debug {
    /// Mission seconds since the process started (a followed clock: since
    /// its first clock message).
    fn now(&self) -> f64;
    /// Mission seconds per wall-clock second while the clock runs.
    fn scale(&self) -> f64;
    /// The wall instant at which mission time reaches `mission_s`, as far
    /// as the clock knows now; None while it stands still (paused, or not
    /// started). Ticks sleep until it and ask again when the clock changes.
    fn instant_of(&self, mission_s: f64) -> Option<Instant>;
    /// Counts the jumps of mission time (a seek, a loop of the log): ticks
    /// start again from the new time instead of bursting or stalling.
    fn epoch(&self) -> u64 {
        0
    }
    /// Whether mission time runs at all yet (a followed clock waits for its
    /// first message; no tick fires before).
    fn started(&self) -> bool {
        true
    }
    /// The wall-clock time that `mission_s` mission seconds take.
    fn wall(&self, mission_s: f64) -> Duration {
        oberon_protocol::units::period(mission_s / self.scale())
    }
}

/// Wall time, scaled.
#[derive(Debug, Clone)]
pub struct ScaledClock {
    start: Instant,
    scale: f64,
}

impl ScaledClock {
    /// A clock at `scale` mission seconds per wall second, starting now.
    pub fn new(scale: f64) -> ScaledClock {
        ScaledClock {
            start: Instant::now(),
            scale,
        }
    }
}

impl Clock for ScaledClock {
    fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64() * self.scale
    }

    fn scale(&self) -> f64 {
        self.scale
    }

    fn instant_of(&self, mission_s: f64) -> Option<Instant> {
        let wall = (mission_s / self.scale).max(0.0);
        Some(self.start + oberon_protocol::units::period(wall))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test(start_paused = true)]
    async fn scaled_time_runs_faster() {
        let c = ScaledClock::new(4.0);
        tokio::time::advance(Duration::from_secs(2)).await;
        assert!((c.now() - 8.0).abs() < 1e-6);
        assert_eq!(c.wall(8.0), Duration::from_secs(2));
        let at = c.instant_of(12.0).expect("a running clock");
        assert_eq!(at - Instant::now(), Duration::from_secs(1));
    }
}
