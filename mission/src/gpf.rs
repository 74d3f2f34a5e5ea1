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

impl MissionGpf {
    /// The values `oberon gpf` can run with, checked when the mission
    /// loads (the launcher's check) as well as when the mapper starts.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let finite = |v: f64| v.is_finite();
        if let Some(l) = &self.labels {
            if !matches!(l.as_str(), "trust" | "ignore") {
                return Err(("labels", "must be \"trust\" or \"ignore\"".into()));
            }
        }
        if let Some(r) = &self.loop_rule {
            if !matches!(r.as_str(), "cycle_basis" | "triangles") {
                return Err((
                    "loop_rule",
                    "must be \"cycle_basis\" or \"triangles\"".into(),
                ));
            }
        }
        match (self.project_every, self.project_seconds) {
            (Some(_), Some(_)) => {
                return Err((
                    "project_every",
                    "give project_every or project_seconds, not both".into(),
                ))
            }
            (Some(0), None) => return Err(("project_every", "must be at least 1".into())),
            (None, Some(s)) if !(s > 0.0 && finite(s)) => {
                return Err(("project_seconds", "must be > 0".into()))
            }
            _ => {}
        }
        if let Some(s) = &self.seed {
            if !(finite(s.x) && finite(s.y) && finite(s.var) && s.var >= 0.0) {
                return Err(("seed", "x, y must be finite and var >= 0".into()));
            }
        }
        if let Some([x, y]) = self.start {
            if !(finite(x) && finite(y)) {
                return Err(("start", "must be finite".into()));
            }
        }
        if let Some(s) = self.start_sigma {
            if !(s > 0.0 && finite(s)) {
                return Err(("start_sigma", "must be > 0".into()));
            }
        }
        Ok(())
    }
}
