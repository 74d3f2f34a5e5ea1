//! Sonar payloads (thesis 6.2).

use serde::{Deserialize, Serialize};

/// One ping: echo intensity bins along the head's bearing.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SonarPing {
    /// Head bearing in the vehicle frame, radians.
    pub bearing: f64,
    pub max_range: f64,
    pub bins: Vec<u8>,
}

/// The strongest valid return of a ping (thesis 6.2.1).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PrincipalReturn {
    pub bearing: f64,
    pub range: f64,
}

/// A point landmark observation (thesis 6.2.2), vehicle frame.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LandmarkObs {
    pub range: f64,
    pub bearing: f64,
    pub sigma_range: f64,
    pub sigma_bearing: f64,
    /// The vehicle's heading estimate when the landmark was seen.
    pub heading: f64,
    pub sigma_heading: f64,
    /// Known identity, when the source has one (a sim or a labelled dataset).
    pub label: Option<u32>,
    /// When the landmark was seen [ns since the UNIX epoch] (the sonar's mid-valley
    /// time), which can be earlier than the header stamp (the publish time); 0 when
    /// the source does not know, and then the header stamp stands for it.
    #[serde(default)]
    pub stamp: u64,
}
