//! Payloads of the vehicle's own processes: sim, sampler, pid (SI units,
//! radians; the frame is x along the pool, y across it, headings
//! anticlockwise from +x, depth positive down).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The sim's true vehicle state (only the sim knows it).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimTruth {
    /// True position along the pool.
    #[schemars(extend("unit" = "m"))]
    pub x: f64,
    /// True position across the pool.
    #[schemars(extend("unit" = "m"))]
    pub y: f64,
    /// True depth, positive down.
    #[schemars(extend("unit" = "m"))]
    pub depth: f64,
    /// True heading, anticlockwise from the x axis.
    #[schemars(extend("unit" = "rad"))]
    pub psi: f64,
    /// Forward speed through the water.
    #[schemars(extend("unit" = "m/s"))]
    pub surge: f64,
    /// Rate of turn, anticlockwise positive.
    #[schemars(extend("unit" = "rad/s"))]
    pub yaw_rate: f64,
}

/// A point target in the world.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct WorldLandmark {
    /// The target's number, the label a simulated observation carries.
    pub id: u32,
    /// Position along the pool.
    #[schemars(extend("unit" = "m"))]
    pub x: f64,
    /// Position across the pool.
    #[schemars(extend("unit" = "m"))]
    pub y: f64,
}

/// The world the sim runs: pool size and targets.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SimWorld {
    /// Pool extent along x; the pool spans [0, length] x [0, width].
    #[schemars(extend("unit" = "m"))]
    pub pool_length: f64,
    /// Pool extent along y.
    #[schemars(extend("unit" = "m"))]
    pub pool_width: f64,
    /// Every point target, with its true position.
    pub landmarks: Vec<WorldLandmark>,
}

/// The gyro's rate of turn.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct YawRate {
    /// Measured rate of turn (bias and noise included), anticlockwise positive.
    #[schemars(extend("unit" = "rad/s"))]
    pub rate: f64,
}

/// Integrated heading and its standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Heading {
    /// Heading integrated from the gyro, anticlockwise from the x axis.
    #[schemars(extend("unit" = "rad"))]
    pub heading: f64,
    /// Its standard deviation, growing with time.
    #[schemars(extend("unit" = "rad"))]
    pub sigma: f64,
}

/// What the vehicle's odometer (a DVL, or wheel encoders) measures: speed
/// and rate of turn, noise included, and when it measured them.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Odometry {
    /// Forward speed over the ground.
    #[schemars(extend("unit" = "m/s"))]
    pub v: f64,
    /// Rate of turn, anticlockwise positive.
    #[schemars(extend("unit" = "rad/s"))]
    pub w: f64,
    /// When they were measured, since the UNIX epoch; 0 when the source
    /// does not know, and then the header stamp stands for it.
    #[schemars(extend("unit" = "ns"))]
    pub stamp: u64,
}

/// Depth from the pressure sensor and its standard deviation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Depth {
    /// Depth below the surface, positive down.
    #[schemars(extend("unit" = "m"))]
    pub depth: f64,
    /// Its standard deviation.
    #[schemars(extend("unit" = "m"))]
    pub sigma: f64,
}

/// Who steers: the operator's set points, the waypoint helm, or nobody.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum PidMode {
    /// The operator's set points.
    #[default]
    Manual,
    /// The mission's waypoints, one after the other.
    Helm,
    /// Thrusters stopped.
    Off,
}

/// New set points; absent (null) fields keep their value.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PidSetpoint {
    /// Heading to hold, anticlockwise from the x axis.
    #[schemars(extend("unit" = "rad"))]
    pub heading: Option<f64>,
    /// Depth to hold, positive down.
    #[schemars(extend("unit" = "m"))]
    pub depth: Option<f64>,
    /// Forward thrust demand.
    #[schemars(extend("unit" = "1"))]
    pub surge: Option<f64>,
    /// Who steers from now on.
    pub mode: Option<PidMode>,
}

/// Which loop a gain change is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum PidAxis {
    /// The yaw loop (error in radians).
    Heading,
    /// The depth loop (error in metres).
    Depth,
}

/// New gains for one loop.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PidGains {
    /// The loop the gains are for.
    pub axis: PidAxis,
    /// Proportional gain: output per unit of error.
    pub kp: f64,
    /// Integral gain: output per unit of error and second.
    pub ki: f64,
    /// Derivative gain: output per unit of error rate.
    pub kd: f64,
}

/// Thruster demands.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ThrusterCmd {
    /// Port thruster demand, -1 (full astern) to 1 (full ahead).
    #[schemars(extend("unit" = "1"))]
    pub port: f64,
    /// Starboard thruster demand, -1 to 1.
    #[schemars(extend("unit" = "1"))]
    pub starboard: f64,
    /// Vertical thruster demand, -1 (up) to 1 (down).
    #[schemars(extend("unit" = "1"))]
    pub vertical: f64,
}

/// The controller's state.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PidStatus {
    /// Who steers.
    pub mode: PidMode,
    /// Heading being held.
    #[schemars(extend("unit" = "rad"))]
    pub heading_setpoint: f64,
    /// Depth being held.
    #[schemars(extend("unit" = "m"))]
    pub depth_setpoint: f64,
    /// Forward thrust demand.
    #[schemars(extend("unit" = "1"))]
    pub surge_setpoint: f64,
    /// Set point minus estimate, wrapped to (-pi, pi].
    #[schemars(extend("unit" = "rad"))]
    pub heading_error: f64,
    /// Set point minus estimate.
    #[schemars(extend("unit" = "m"))]
    pub depth_error: f64,
    /// The thruster demands last sent.
    pub output: ThrusterCmd,
    /// Index of the helm's current waypoint.
    pub waypoint: Option<u32>,
    /// Why the thrusters are stopped, when they are.
    pub stopped: Option<String>,
}
