//! Sonar payloads (thesis 6.2).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// One ping: echo intensity bins along the head's bearing.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SonarPing {
    /// Head bearing in the vehicle frame, anticlockwise from ahead.
    #[schemars(extend("unit" = "rad"))]
    pub bearing: f64,
    /// Range of the last bin.
    #[schemars(extend("unit" = "m"))]
    pub max_range: f64,
    /// Echo intensity per range bin, nearest first, evenly spaced to max_range.
    #[schemars(extend("unit" = "1"))]
    pub bins: Vec<u8>,
}

/// The strongest valid return of a ping (thesis 6.2.1).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PrincipalReturn {
    /// Head bearing in the vehicle frame.
    #[schemars(extend("unit" = "rad"))]
    pub bearing: f64,
    /// Range of the return.
    #[schemars(extend("unit" = "m"))]
    pub range: f64,
}

/// A point landmark observation (thesis 6.2.2), vehicle frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LandmarkObs {
    /// Range to the landmark.
    #[schemars(extend("unit" = "m"))]
    pub range: f64,
    /// Bearing in the vehicle frame, anticlockwise from ahead.
    #[schemars(extend("unit" = "rad"))]
    pub bearing: f64,
    /// Standard deviation of the range.
    #[schemars(extend("unit" = "m"))]
    pub sigma_range: f64,
    /// Standard deviation of the bearing.
    #[schemars(extend("unit" = "rad"))]
    pub sigma_bearing: f64,
    /// The vehicle's heading estimate when the landmark was seen.
    #[schemars(extend("unit" = "rad"))]
    pub heading: f64,
    /// Standard deviation of that heading.
    #[schemars(extend("unit" = "rad"))]
    pub sigma_heading: f64,
    /// Known identity, when the source has one (a sim or a labelled dataset).
    pub label: Option<u32>,
    /// When the landmark was seen, since the UNIX epoch (the sonar's
    /// mid-valley time), which can be earlier than the header stamp (the
    /// publish time); 0 when the source does not know, and then the header
    /// stamp stands for it. New in version 2.
    #[serde(default)]
    #[schemars(extend("unit" = "ns"))]
    pub stamp: u64,
}

/// `LandmarkObs` as version 1 laid it out (no `stamp`): never published
/// any more, known so that logs recorded before version 2 still decode.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LandmarkObsV1 {
    /// Range to the landmark.
    #[schemars(extend("unit" = "m"))]
    pub range: f64,
    /// Bearing in the vehicle frame, anticlockwise from ahead.
    #[schemars(extend("unit" = "rad"))]
    pub bearing: f64,
    /// Standard deviation of the range.
    #[schemars(extend("unit" = "m"))]
    pub sigma_range: f64,
    /// Standard deviation of the bearing.
    #[schemars(extend("unit" = "rad"))]
    pub sigma_bearing: f64,
    /// The vehicle's heading estimate when the landmark was seen.
    #[schemars(extend("unit" = "rad"))]
    pub heading: f64,
    /// Standard deviation of that heading.
    #[schemars(extend("unit" = "rad"))]
    pub sigma_heading: f64,
    /// Known identity, when the source has one.
    pub label: Option<u32>,
}

impl From<LandmarkObsV1> for LandmarkObs {
    /// A version-1 observation did not know its own time: the header
    /// stamp stands for it (`stamp` 0).
    fn from(v1: LandmarkObsV1) -> LandmarkObs {
        LandmarkObs {
            range: v1.range,
            bearing: v1.bearing,
            sigma_range: v1.sigma_range,
            sigma_bearing: v1.sigma_bearing,
            heading: v1.heading,
            sigma_heading: v1.sigma_heading,
            label: v1.label,
            stamp: 0,
        }
    }
}
