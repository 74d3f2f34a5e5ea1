//! Mapper payloads (thesis chapters 4 and 6).

use serde::{Deserialize, Serialize};

/// One relative state x_j - x_i with its 2x2 covariance (row major).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RelativeState {
    pub i: u32,
    pub j: u32,
    pub estimate: [f64; 2],
    pub cov: [f64; 4],
}

#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct MapRelative {
    pub unconstrained: Vec<RelativeState>,
    pub constrained: Vec<RelativeState>,
    pub loops_used: u32,
}

/// Which filter produced an absolute estimate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MapFilter {
    Gpf,
    Amf,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AbsoluteLandmark {
    pub id: u32,
    pub x: f64,
    pub y: f64,
    pub cov: [f64; 4],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapAbsolute {
    pub filter: MapFilter,
    pub landmarks: Vec<AbsoluteLandmark>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehiclePose {
    pub filter: MapFilter,
    pub x: f64,
    pub y: f64,
    pub cov: [f64; 4],
}
