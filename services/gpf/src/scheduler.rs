//! When to run the projection (thesis 4.9.2). The RMF fuses every observation in O(1);
//! the O(N_c^3) projection runs only when this policy says so, apart from the updates.

use serde::{Deserialize, Serialize};

/// The projection schedule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SchedulePolicy {
    /// After every `n` fused ACRM observations.
    EveryObservations {
        /// Observations between projections (at least 1).
        n: u64,
    },
    /// When at least `seconds` have passed since the last projection (and something new
    /// was fused).
    EverySeconds {
        /// Period [s].
        seconds: f64,
    },
    /// Only when [`Scheduler::request`] is called.
    OnRequest,
}

impl Default for SchedulePolicy {
    fn default() -> Self {
        Self::EveryObservations { n: 20 }
    }
}

/// Tracks fused observations and time against a [`SchedulePolicy`].
#[derive(Clone, Debug)]
pub struct Scheduler {
    policy: SchedulePolicy,
    since: u64,
    last_t: Option<f64>,
    requested: bool,
}

impl Scheduler {
    /// A scheduler for `policy`.
    pub fn new(policy: SchedulePolicy) -> Self {
        Self {
            policy,
            since: 0,
            last_t: None,
            requested: false,
        }
    }

    /// Counts one fused observation.
    pub fn observed(&mut self) {
        self.since += 1;
    }

    /// Asks for a projection at the next opportunity.
    pub fn request(&mut self) {
        self.requested = true;
    }

    /// Whether a projection is due at time `t`.
    pub fn due(&self, t: f64) -> bool {
        if self.requested {
            return true;
        }
        match self.policy {
            SchedulePolicy::EveryObservations { n } => self.since >= n.max(1),
            SchedulePolicy::EverySeconds { seconds } => {
                self.since > 0 && self.last_t.is_none_or(|l| t - l >= seconds)
            }
            SchedulePolicy::OnRequest => false,
        }
    }

    /// Records that a projection ran at time `t`.
    pub fn done(&mut self, t: f64) {
        self.since = 0;
        self.last_t = Some(t);
        self.requested = false;
    }
}
