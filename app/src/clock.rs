//! The mission clock: mission time = wall time x `[mission] time_scale`.
//! Processes read time from here and never multiply instants by the scale
//! themselves. It is a trait so that replay can drive it from a clock
//! message.

use std::time::Duration;

use tokio::time::Instant;

/// Mission time as a process sees it.
pub trait Clock: Send + Sync + std::fmt::Debug {
    /// Mission seconds since the process started.
    fn now(&self) -> f64;
    /// Mission seconds per wall-clock second.
    fn scale(&self) -> f64;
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
    }
}
