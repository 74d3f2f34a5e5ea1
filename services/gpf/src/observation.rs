//! Vehicle-landmark (VLM) observations: range and bearing in the vehicle frame, plus the
//! heading that references the bearing to the global direction (thesis 6.3.3).

use serde::{Deserialize, Serialize};

use crate::error::GpfError;

pub use crate::id::LandmarkId;

/// One range-bearing observation of a point landmark.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VlmObservation {
    /// Time of the observation [s].
    pub t: f64,
    /// Range r [m].
    pub range: f64,
    /// Bearing in the vehicle frame [rad].
    pub bearing: f64,
    /// Standard deviation of the range [m].
    pub sigma_range: f64,
    /// Standard deviation of the bearing [rad].
    pub sigma_bearing: f64,
    /// Indicated vehicle heading psi at that time [rad] (eq. 6.1).
    pub heading: f64,
    /// Standard deviation of the heading [rad].
    pub sigma_heading: f64,
    /// Time stamp of the heading sample used. Two observations referenced to the same
    /// heading sample share its error, which the ACRM covariance accounts for.
    pub heading_stamp: f64,
    /// Sensor label, if any.
    pub label: Option<LandmarkId>,
}

impl VlmObservation {
    /// Checks that every field is finite and in range.
    pub fn validate(&self) -> Result<(), GpfError> {
        let fields = [
            ("t", self.t),
            ("range", self.range),
            ("bearing", self.bearing),
            ("sigma_range", self.sigma_range),
            ("sigma_bearing", self.sigma_bearing),
            ("heading", self.heading),
            ("sigma_heading", self.sigma_heading),
            ("heading_stamp", self.heading_stamp),
        ];
        for (name, v) in fields {
            if !v.is_finite() {
                return Err(GpfError::InvalidObservation(format!(
                    "{name} is not finite at t={}",
                    self.t
                )));
            }
        }
        if self.range <= 0.0 {
            return Err(GpfError::InvalidObservation(format!(
                "range {} <= 0 at t={}",
                self.range, self.t
            )));
        }
        if self.sigma_range <= 0.0 || self.sigma_bearing <= 0.0 || self.sigma_heading < 0.0 {
            return Err(GpfError::InvalidObservation(format!(
                "non-positive sigma at t={}",
                self.t
            )));
        }
        Ok(())
    }

    /// Global bearing theta = bearing + psi (thesis 6.3.3).
    pub fn global_bearing(&self) -> f64 {
        self.bearing + self.heading
    }

    /// Variance of the global bearing: sigma_theta^2 includes the heading's variance
    /// (thesis 6.3.3, below eq. 6.1).
    pub fn global_bearing_variance(&self) -> f64 {
        self.sigma_bearing * self.sigma_bearing + self.sigma_heading * self.sigma_heading
    }
}

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    let mut x = a % two_pi;
    if x <= -std::f64::consts::PI {
        x += two_pi;
    } else if x > std::f64::consts::PI {
        x -= two_pi;
    }
    x
}
