//! The mission's `[pid]` section (with `[pid.heading]`, `[pid.depth]`,
//! `[pid.helm]` and `[pid.helm.model]`).

use oberon_protocol::payloads::PidMode;
use oberon_protocol::units as bounds;
use oberon_protocol::units::de as units;
use serde::{Deserialize, Serialize};

use crate::control::LoopSettings;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Control rate, Hz (mission time): THRUSTER_CMD goes out at this rate.
    #[serde(deserialize_with = "units::hertz")]
    pub rate: f64,
    /// PID_STATUS rate, Hz (mission time).
    #[serde(deserialize_with = "units::hertz")]
    pub status_rate: f64,
    /// The VSI process asked for HEADING and DEPTH.
    pub vsi: String,
    /// Data older than this (mission seconds) stops the thrusters.
    #[serde(deserialize_with = "units::seconds")]
    pub stale_after: f64,
    /// How long to wait for the VSI's replies, wall-clock milliseconds.
    #[serde(deserialize_with = "units::milliseconds")]
    pub reply_timeout_ms: f64,
    /// Mode at start: "manual", "helm" or "off".
    pub mode: PidMode,
    /// Manual set points at start: heading (degrees), depth (m), surge (-1..1).
    #[serde(deserialize_with = "units::degrees")]
    pub heading_deg: f64,
    #[serde(deserialize_with = "units::metres")]
    pub depth: f64,
    pub surge: f64,
    /// Limit of the surge demand.
    pub surge_limit: f64,
    pub heading_loop: LoopSettings,
    pub depth_loop: LoopSettings,
    /// Time constant of the low pass on the depth loop's derivative,
    /// seconds (0: none): depth comes at 10 Hz with noise, and the raw
    /// derivative flipped the vertical thruster at almost every step. 0.8 s
    /// keeps the depth step test's 2 cm envelope from 30 s; 1 s does not.
    #[serde(deserialize_with = "units::seconds")]
    pub depth_derivative_filter: f64,
    pub helm: HelmSettings,
}

/// `[pid.helm]`: the waypoint circuit, as in the thesis's move-then-stop
/// trial (section 6.3.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HelmSettings {
    /// Where the vehicle starts [x, y]: the dead-reckoning origin.
    #[serde(deserialize_with = "units::metres")]
    pub start: [f64; 2],
    /// Heading at the start, degrees.
    #[serde(deserialize_with = "units::degrees")]
    pub start_heading_deg: f64,
    /// The waypoints [x, y], metres, visited in order.
    #[serde(deserialize_with = "units::metres")]
    pub waypoints: Vec<[f64; 2]>,
    /// Depth held throughout, metres.
    #[serde(deserialize_with = "units::metres")]
    pub depth: f64,
    /// Surge demand in transit (-1..1).
    pub surge: f64,
    /// A waypoint is reached inside this radius, metres.
    #[serde(deserialize_with = "units::metres")]
    pub radius: f64,
    /// Seconds to hold at each waypoint (the "stop" of move-then-stop).
    #[serde(deserialize_with = "units::seconds")]
    pub hold: f64,
    /// Surge starts once the heading is within this of the bearing, degrees.
    #[serde(deserialize_with = "units::degrees")]
    pub turn_threshold_deg: f64,
    /// Within this distance of the waypoint the surge demand tapers, metres.
    #[serde(deserialize_with = "units::metres")]
    pub slow_radius: f64,
    pub model: ModelSettings,
}

/// `[pid.helm.model]`: the helm's surge model for dead reckoning (thrust to
/// speed); the defaults are the sim's vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelSettings {
    pub mass: f64,
    pub thrust: f64,
    pub surge_drag: [f64; 2],
}

impl Default for ModelSettings {
    fn default() -> Self {
        ModelSettings {
            mass: 100.0,
            thrust: 20.0,
            surge_drag: [20.0, 100.0],
        }
    }
}

/// The pool trial's circuit (missions/pool-trial.toml): below the ring of
/// targets, round its right end, along the top, then in between targets 1
/// and 2, through the centre and out between targets 4 and 5.
pub const POOL_TRIAL_CIRCUIT: [[f64; 2]; 11] = [
    [10.0, 5.0],
    [17.0, 3.0],
    [25.0, 2.0],
    [33.0, 3.0],
    [36.0, 10.0],
    [33.0, 17.0],
    [25.0, 18.0],
    [17.0, 17.0],
    [16.0, 14.5],
    [25.0, 10.0],
    [32.0, 5.0],
];

impl Default for HelmSettings {
    fn default() -> Self {
        HelmSettings {
            start: [5.0, 3.0],
            start_heading_deg: 0.0,
            waypoints: POOL_TRIAL_CIRCUIT.to_vec(),
            depth: 1.0,
            surge: 0.8,
            radius: 0.75,
            hold: 3.0,
            turn_threshold_deg: 10.0,
            slow_radius: 2.0,
            model: ModelSettings::default(),
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            rate: 20.0,
            status_rate: 2.0,
            vsi: "vsi".into(),
            stale_after: 0.5,
            reply_timeout_ms: 20.0,
            mode: PidMode::Helm,
            heading_deg: 0.0,
            depth: 1.0,
            surge: 0.0,
            surge_limit: 0.8,
            // Tuned on the sim's vehicle: about 1 rad/s bandwidth, damped.
            // No steady yaw disturbance in the pool: PD, the integral
            // available at run time through PID_GAINS.
            heading_loop: LoopSettings {
                kp: 1.0,
                ki: 0.0,
                kd: 1.5,
                limit: 0.4,
                integral_limit: 0.1,
            },
            // The hull floats up: the integral holds the trim.
            depth_loop: LoopSettings {
                kp: 1.7,
                ki: 0.15,
                kd: 3.5,
                limit: 0.6,
                integral_limit: 0.3,
            },
            depth_derivative_filter: 0.8,
            helm: HelmSettings::default(),
        }
    }
}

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

fn check(key: &str, v: f64, ok: bool, what: &str) -> Result<(), SettingsError> {
    if v.is_finite() && ok {
        Ok(())
    } else {
        Err(bad(key, format!("must be {what}, not {v}")))
    }
}

fn check_loop(prefix: &str, l: &LoopSettings) -> Result<(), SettingsError> {
    for (k, v) in [("kp", l.kp), ("ki", l.ki), ("kd", l.kd)] {
        check(&format!("{prefix}.{k}"), v, v >= 0.0, "a gain >= 0")?;
    }
    check(
        &format!("{prefix}.limit"),
        l.limit,
        l.limit > 0.0 && l.limit <= 1.0,
        "a thruster demand in (0, 1]",
    )?;
    check(
        &format!("{prefix}.integral_limit"),
        l.integral_limit,
        l.integral_limit >= 0.0,
        ">= 0",
    )
}

impl Settings {
    pub fn validate(&self) -> Result<(), SettingsError> {
        let rate = |hz: f64| bounds::check_rate(hz).is_ok();
        let seconds = |s: f64| bounds::check_seconds(s, false).is_ok();
        check(
            "rate",
            self.rate,
            rate(self.rate),
            "a rate in [1e-3, 1e4] Hz",
        )?;
        check(
            "status_rate",
            self.status_rate,
            rate(self.status_rate),
            "a rate in [1e-3, 1e4] Hz",
        )?;
        check(
            "stale_after",
            self.stale_after,
            seconds(self.stale_after),
            "a time in (0, 1e7] s",
        )?;
        check(
            "reply_timeout_ms",
            self.reply_timeout_ms,
            seconds(self.reply_timeout_ms / 1000.0),
            "a time in (0, 1e10] ms",
        )?;
        if !oberon_protocol::names::is_process_name(&self.vsi) {
            return Err(bad("vsi", format!("{:?} is not a process name", self.vsi)));
        }
        check("heading_deg", self.heading_deg, true, "a number")?;
        check("depth", self.depth, self.depth >= 0.0, "a depth >= 0")?;
        check(
            "surge",
            self.surge,
            self.surge.abs() <= 1.0,
            "a demand in -1..1",
        )?;
        check(
            "surge_limit",
            self.surge_limit,
            self.surge_limit > 0.0 && self.surge_limit <= 1.0,
            "a demand in (0, 1]",
        )?;
        check_loop("heading_loop", &self.heading_loop)?;
        check_loop("depth_loop", &self.depth_loop)?;
        check(
            "depth_derivative_filter",
            self.depth_derivative_filter,
            self.depth_derivative_filter >= 0.0 && self.depth_derivative_filter <= 1e3,
            "a time in [0, 1000] s",
        )?;
        let h = &self.helm;
        for (i, w) in h.waypoints.iter().enumerate() {
            if !(w[0].is_finite() && w[1].is_finite()) {
                return Err(bad(format!("helm.waypoints[{i}]"), "must be two numbers"));
            }
        }
        if self.mode == PidMode::Helm && h.waypoints.is_empty() {
            return Err(bad(
                "helm.waypoints",
                "mode = \"helm\" needs at least one waypoint",
            ));
        }
        check(
            "helm.start_heading_deg",
            h.start_heading_deg,
            true,
            "a number",
        )?;
        check("helm.depth", h.depth, h.depth >= 0.0, "a depth >= 0")?;
        check(
            "helm.surge",
            h.surge,
            h.surge > 0.0 && h.surge <= 1.0,
            "a demand in (0, 1]",
        )?;
        check(
            "helm.radius",
            h.radius,
            h.radius > 0.0,
            "a positive distance",
        )?;
        check("helm.hold", h.hold, h.hold >= 0.0, "a time >= 0")?;
        check(
            "helm.turn_threshold_deg",
            h.turn_threshold_deg,
            h.turn_threshold_deg > 0.0 && h.turn_threshold_deg < 90.0,
            "an angle in (0, 90)",
        )?;
        check(
            "helm.slow_radius",
            h.slow_radius,
            h.slow_radius >= 0.0,
            "a distance >= 0",
        )?;
        let m = &h.model;
        check("helm.model.mass", m.mass, m.mass > 0.0, "positive")?;
        check("helm.model.thrust", m.thrust, m.thrust > 0.0, "positive")?;
        if m.surge_drag.iter().any(|d| !(d.is_finite() && *d >= 0.0))
            || m.surge_drag[0] + m.surge_drag[1] <= 0.0
        {
            return Err(bad(
                "helm.model.surge_drag",
                "must be two drag coefficients >= 0",
            ));
        }
        Ok(())
    }
}
