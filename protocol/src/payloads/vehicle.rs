//! Payloads of the vehicle's own processes: sim, sampler, pid (SI units, radians).

use serde::{Deserialize, Serialize};

/// The sim's true vehicle state (only the sim knows it).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SimTruth {
    pub x: f64,
    pub y: f64,
    pub depth: f64,
    /// Heading, radians, anticlockwise from the x axis.
    pub psi: f64,
    pub surge: f64,
    pub yaw_rate: f64,
}

/// A point target in the world.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct WorldLandmark {
    pub id: u32,
    pub x: f64,
    pub y: f64,
}

/// The world the sim runs: pool size and targets.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SimWorld {
    /// Pool extent along x and y, metres; the pool spans [0, length] x [0, width].
    pub pool_length: f64,
    pub pool_width: f64,
    pub landmarks: Vec<WorldLandmark>,
}

/// Gyro rate, rad/s.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct YawRate {
    pub rate: f64,
}

/// Integrated heading and its standard deviation, radians.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Heading {
    pub heading: f64,
    pub sigma: f64,
}

/// Depth from the pressure sensor, metres, and its standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Depth {
    pub depth: f64,
    pub sigma: f64,
}

/// Who steers: the operator's set points, the waypoint helm, or nobody.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PidMode {
    #[default]
    Manual,
    Helm,
    Off,
}

/// New set points; absent fields keep their value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PidSetpoint {
    pub heading: Option<f64>,
    pub depth: Option<f64>,
    pub surge: Option<f64>,
    pub mode: Option<PidMode>,
}

/// Which loop a gain change is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PidAxis {
    Heading,
    Depth,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PidGains {
    pub axis: PidAxis,
    pub kp: f64,
    pub ki: f64,
    pub kd: f64,
}

/// Thruster demands, each in -1..1.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ThrusterCmd {
    pub port: f64,
    pub starboard: f64,
    pub vertical: f64,
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PidStatus {
    pub mode: PidMode,
    pub heading_setpoint: f64,
    pub depth_setpoint: f64,
    pub surge_setpoint: f64,
    pub heading_error: f64,
    pub depth_error: f64,
    pub output: ThrusterCmd,
    /// Index of the helm's current waypoint.
    pub waypoint: Option<u32>,
    /// Why the thrusters are stopped, when they are.
    pub stopped: Option<String>,
}
