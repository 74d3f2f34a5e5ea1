//! Mapper payloads (thesis chapters 4 and 6).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One relative state x_j - x_i with its 2x2 covariance (row major).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RelativeState {
    /// The landmark the vector starts at.
    pub i: u32,
    /// The landmark the vector ends at.
    pub j: u32,
    /// x_j - x_i: [dx, dy].
    #[schemars(extend("unit" = "m"))]
    pub estimate: [f64; 2],
    /// Its covariance, row major [xx, xy, yx, yy].
    #[schemars(extend("unit" = "m^2"))]
    pub cov: [f64; 4],
}

/// The relative map (thesis 4.3): every relative state, before and after
/// the constrained projection.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MapRelative {
    /// The RMF's estimates, each filtered on its own (eq. 6.2-6.5).
    pub unconstrained: Vec<RelativeState>,
    /// After projection onto the loop constraints (eq. 4.34-4.36).
    pub constrained: Vec<RelativeState>,
    /// Loops of the map network the projection used.
    pub loops_used: u32,
}

/// Which filter produced an absolute estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum MapFilter {
    /// The geometric projection filter (thesis chapter 4).
    Gpf,
    /// The absolute map filter, EKF-SLAM (thesis chapter 3).
    Amf,
}

/// One landmark of an absolute map.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AbsoluteLandmark {
    /// The landmark's number in the map.
    pub id: u32,
    /// Position along the pool.
    #[schemars(extend("unit" = "m"))]
    pub x: f64,
    /// Position across the pool.
    #[schemars(extend("unit" = "m"))]
    pub y: f64,
    /// Position covariance, row major [xx, xy, yx, yy].
    #[schemars(extend("unit" = "m^2"))]
    pub cov: [f64; 4],
}

/// An absolute map from one filter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct MapAbsolute {
    /// The filter that made it.
    pub filter: MapFilter,
    /// Every mapped landmark.
    pub landmarks: Vec<AbsoluteLandmark>,
}

/// The vehicle's position from one filter.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct VehiclePose {
    /// The filter that made it.
    pub filter: MapFilter,
    /// Position along the pool.
    #[schemars(extend("unit" = "m"))]
    pub x: f64,
    /// Position across the pool.
    #[schemars(extend("unit" = "m"))]
    pub y: f64,
    /// Position covariance, row major [xx, xy, yx, yy].
    #[schemars(extend("unit" = "m^2"))]
    pub cov: [f64; 4],
}
