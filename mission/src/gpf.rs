//! `[gpf]`: the mapper's mission section. `oberon gpf` reads and applies
//! it; the mission check parses it so that a bad key fails at launch.

use serde::Deserialize;

/// The `[gpf]` table of a mission file. Every key is optional.
#[derive(Debug, Default, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionGpf {
    /// "trust" or "ignore" (the command line wins when given explicitly).
    pub labels: Option<String>,
    /// "cycle_basis" or "triangles".
    pub loop_rule: Option<String>,
    /// Project after this many ACRM observations.
    pub project_every: Option<u64>,
    /// Or project every this many seconds.
    pub project_seconds: Option<f64>,
    /// The seed landmark with its known position and variance per axis [m^2].
    pub seed: Option<MissionSeed>,
    /// The vehicle's start `[x, y]` [m] (the AMF's initial estimate).
    pub start: Option<[f64; 2]>,
    /// The start's standard deviation per axis [m].
    pub start_sigma: Option<f64>,
    /// Not a `[gpf]` key: the mission's `[mission].time_scale` (mission seconds per
    /// wall second), filled in by `oberon gpf`'s `parse_mission`.
    #[serde(skip)]
    pub time_scale: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionSeed {
    pub landmark: u32,
    pub x: f64,
    pub y: f64,
    pub var: f64,
}
