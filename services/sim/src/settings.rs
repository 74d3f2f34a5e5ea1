//! The mission's `[sim]` section: the pool, its targets, the vehicle's start
//! and its physics, and the publication rates.

use oberon_protocol::payloads::{SimWorld, WorldLandmark};
use oberon_protocol::units::de as units;
use serde::{Deserialize, Serialize};

use crate::dynamics::VehicleParams;

/// `[sim]` in a mission file. Every field has the pool trial's default.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Pool length (x), width (y) and depth, metres.
    #[serde(deserialize_with = "units::metres")]
    pub pool: [f64; 3],
    /// Point targets as [x, y], metres; their ids are 1, 2, ... in order.
    #[serde(deserialize_with = "units::metres")]
    pub targets: Vec<[f64; 2]>,
    /// Vehicle start [x, y], metres.
    #[serde(deserialize_with = "units::metres")]
    pub start: [f64; 2],
    #[serde(deserialize_with = "units::metres")]
    pub start_depth: f64,
    /// Start heading, degrees anticlockwise from the pool's x axis.
    #[serde(deserialize_with = "units::degrees")]
    pub start_heading_deg: f64,
    /// SIM_TRUTH rate, Hz (mission time).
    #[serde(deserialize_with = "units::hertz")]
    pub truth_rate: f64,
    /// SIM_WORLD rate, Hz (mission time).
    #[serde(deserialize_with = "units::hertz")]
    pub world_rate: f64,
    /// Without a THRUSTER_CMD for this long (mission seconds) the thrusters stop.
    #[serde(deserialize_with = "units::seconds")]
    pub command_timeout: f64,
    /// The process that keeps the sim's state across a restart (the VSI
    /// stores what is sent to it): the sim sends it SIM_TRUTH point to
    /// point at `checkpoint_rate` and asks it back at start. Empty: a
    /// restarted sim starts from `start` again.
    pub resume_from: String,
    /// Checkpoints a second, Hz (mission time).
    #[serde(deserialize_with = "units::hertz")]
    pub checkpoint_rate: f64,
    /// How long a starting sim waits for the checkpoint, wall milliseconds.
    #[serde(deserialize_with = "units::milliseconds")]
    pub resume_wait_ms: f64,
    /// ODOMETRY rate, Hz (mission time); 0: the vehicle has no odometer.
    #[serde(deserialize_with = "units::hertz")]
    pub odometry_rate: f64,
    /// The odometer's white noise: [on the speed (m/s), on the rate of turn (rad/s)].
    pub odometry_noise: [f64; 2],
    /// Seed of the odometer's noise, for repeatable runs.
    pub odometry_seed: u64,
    pub vehicle: VehicleParams,
}

/// The six targets of the pool trial: a ring of radius about 5 m centred on
/// (25, 10), each at the crossing of a lane line (every 2.5 m across the
/// pool) and a distance mark (every 2.5 m along it), as the thesis's
/// targets were surveyed (section 6.3.1, figure 6.9).
pub const POOL_TRIAL_TARGETS: [[f64; 2]; 6] = [
    [20.0, 10.0],
    [22.5, 15.0],
    [27.5, 15.0],
    [30.0, 10.0],
    [27.5, 5.0],
    [22.5, 5.0],
];

impl Default for Settings {
    fn default() -> Self {
        Settings {
            pool: [50.0, 20.0, 2.0],
            targets: POOL_TRIAL_TARGETS.to_vec(),
            start: [5.0, 3.0],
            start_depth: 0.0,
            start_heading_deg: 0.0,
            truth_rate: 50.0,
            world_rate: 1.0,
            command_timeout: 1.0,
            resume_from: "vsi".into(),
            checkpoint_rate: 10.0,
            resume_wait_ms: 500.0,
            // A DVL of about 0.5 cm/s, and a rate of turn to 0.1 deg/s.
            odometry_rate: 10.0,
            odometry_noise: [0.005, 0.002],
            odometry_seed: 1,
            vehicle: VehicleParams::default(),
        }
    }
}

/// A bad value in `[sim]`: the key (relative to `[sim]`) and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct SettingsError {
    pub key: String,
    pub message: String,
}

fn bad(key: impl Into<String>, message: impl Into<String>) -> SettingsError {
    SettingsError {
        key: key.into(),
        message: message.into(),
    }
}

fn rate(key: &str, hz: f64) -> Result<(), SettingsError> {
    oberon_protocol::units::check_rate(hz)
        .map(|_| ())
        .map_err(|e| bad(key, format!("must be a rate in Hz: {e}")))
}

fn positive(key: &str, v: f64) -> Result<(), SettingsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(key, format!("must be a positive number, not {v}")))
    }
}

impl Settings {
    pub fn validate(&self) -> Result<(), SettingsError> {
        for (i, v) in self.pool.iter().enumerate() {
            positive(&format!("pool[{i}]"), *v)?;
        }
        let [length, width, depth] = self.pool;
        let inside = |x: f64, y: f64| (0.0..=length).contains(&x) && (0.0..=width).contains(&y);
        for (i, [x, y]) in self.targets.iter().enumerate() {
            if !inside(*x, *y) {
                return Err(bad(
                    format!("targets[{i}]"),
                    format!("({x}, {y}) is outside the {length} m x {width} m pool"),
                ));
            }
        }
        if !inside(self.start[0], self.start[1]) {
            return Err(bad("start", "the start is outside the pool"));
        }
        if !(0.0..=depth).contains(&self.start_depth) {
            return Err(bad("start_depth", format!("must be within 0..{depth} m")));
        }
        if !self.start_heading_deg.is_finite() {
            return Err(bad("start_heading_deg", "must be a number"));
        }
        rate("truth_rate", self.truth_rate)?;
        rate("world_rate", self.world_rate)?;
        positive("command_timeout", self.command_timeout)?;
        rate("checkpoint_rate", self.checkpoint_rate)?;
        // A wait the process turns into a Duration: bounded like every time.
        oberon_protocol::units::check_seconds(self.resume_wait_ms / 1000.0, false)
            .map_err(|e| bad("resume_wait_ms", format!("must be a time: {e}")))?;
        if !(self.resume_from.is_empty()
            || oberon_protocol::names::is_process_name(&self.resume_from))
        {
            return Err(bad(
                "resume_from",
                format!("{:?} is not a process name", self.resume_from),
            ));
        }
        if self.odometry_rate != 0.0 {
            rate("odometry_rate", self.odometry_rate)?;
        }
        for (k, v) in self.odometry_noise.iter().enumerate() {
            if !(v.is_finite() && *v >= 0.0) {
                return Err(bad(
                    format!("odometry_noise[{k}]"),
                    format!("must be a standard deviation >= 0, not {v}"),
                ));
            }
        }
        self.vehicle
            .check()
            .map_err(|(key, message)| bad(format!("vehicle.{key}"), message))
    }

    /// [x, y, depth, psi] at the start.
    pub fn start_state(&self) -> [f64; 4] {
        [
            self.start[0],
            self.start[1],
            self.start_depth,
            oberon_protocol::units::wrap_pi(self.start_heading_deg.to_radians()),
        ]
    }

    pub fn world(&self) -> SimWorld {
        SimWorld {
            pool_length: self.pool[0],
            pool_width: self.pool[1],
            landmarks: self
                .targets
                .iter()
                .zip(1..)
                .map(|([x, y], id)| WorldLandmark { id, x: *x, y: *y })
                .collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_pool_trial() {
        let s = Settings::default();
        s.validate().expect("defaults are valid");
        let w = s.world();
        assert_eq!((w.pool_length, w.pool_width), (50.0, 20.0));
        assert_eq!(w.landmarks.len(), 6);
        assert_eq!(w.landmarks[0].id, 1);
        // A ring: every target 5 to 5.6 m from the centre (25, 10).
        for l in &w.landmarks {
            let r = ((l.x - 25.0).powi(2) + (l.y - 10.0).powi(2)).sqrt();
            assert!((5.0..5.6).contains(&r), "target {} at {r} m", l.id);
        }
    }

    #[test]
    fn a_resume_wait_too_long_for_a_duration_is_refused() {
        for ms in [1e300, f64::INFINITY, f64::NAN, 0.0, -1.0] {
            let s = Settings {
                resume_wait_ms: ms,
                ..Settings::default()
            };
            assert_eq!(s.validate().expect_err("invalid").key, "resume_wait_ms");
        }
    }

    #[test]
    fn bad_values_name_their_key() {
        let s = Settings {
            targets: vec![[1.0, 1.0], [60.0, 1.0]],
            ..Settings::default()
        };
        assert_eq!(s.validate().expect_err("invalid").key, "targets[1]");
        let mut s = Settings::default();
        s.vehicle.mass = -1.0;
        assert_eq!(s.validate().expect_err("invalid").key, "vehicle.mass");
        let s = Settings {
            odometry_noise: [0.01, -1.0],
            ..Settings::default()
        };
        assert_eq!(s.validate().expect_err("invalid").key, "odometry_noise[1]");
        let s = Settings {
            odometry_rate: 1e9,
            ..Settings::default()
        };
        assert_eq!(s.validate().expect_err("invalid").key, "odometry_rate");
        // 0: no odometer
        let s = Settings {
            odometry_rate: 0.0,
            ..Settings::default()
        };
        s.validate().expect("no odometer is valid");
    }
}
