//! The range sensor's noise as the filters model it, which may differ from the sigma an
//! input states: a camera that ranges a landmark by its apparent size (MRCLAM) or a
//! sonar whose beam widens has a range error that grows with the range (measured on the
//! MRCLAM dev set: about 0.07 m at 1-2 m, 0.15 m at 3-4 m, 0.25 m at 6 m, against a
//! stated 0.15 m everywhere). Both filters see the same modelled observation, so the
//! GPF and the AMF stay comparable and live = offline still holds.
//!
//! What it must not do: look at truth, or change anything but the observation's sigmas.

use serde::{Deserialize, Serialize};

use crate::error::GpfError;
use crate::observation::VlmObservation;

/// How the range sigma of an observation is modelled from the stated one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RangeNoise {
    /// The stated sigma holds at this range [m]; elsewhere it scales with the range,
    /// `sigma_r(r) = sigma_stated max(r, min_range) / at_range`.
    pub at_range: f64,
    /// Below this range the sigma stops shrinking [m].
    pub min_range: f64,
}

impl RangeNoise {
    /// Checks that both ranges are finite and > 0.
    pub fn validate(&self) -> Result<(), GpfError> {
        if [self.at_range, self.min_range]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0)
        {
            Ok(())
        } else {
            Err(GpfError::Config(format!(
                "range noise: at_range {} and min_range {} must be finite and > 0",
                self.at_range, self.min_range
            )))
        }
    }

    /// `obs` with its range sigma modelled.
    pub fn apply(&self, obs: &VlmObservation) -> VlmObservation {
        let mut o = *obs;
        o.sigma_range = obs.sigma_range * obs.range.max(self.min_range) / self.at_range;
        o
    }
}

/// The bearing variance of the GPF's relative observations, estimated from the GPF's own
/// innovations (covariance matching, Mehra 1972, as one scalar): a stated bearing sigma
/// may be several times the sensor's (MRCLAM's camera: 0.005-0.02 rad against a stated
/// 0.05 rad, and the bearing errors of one frame are shared), which makes the
/// simultaneous pairings far too cautious. The estimator keeps a factor `alpha` on the
/// stated bearing variance and moves `ln alpha` by `gain (NIS / 2 - 1)` after each
/// simultaneous pairing fused against an existing relative state (2 dof: a consistent
/// NIS averages 2), bounded to `[floor, 1]`: never above the stated sigma.
///
/// What it must not do: read truth, or change the AMF's observations.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveBearing {
    /// Least factor on the stated bearing variance.
    pub floor: f64,
    /// Step of `ln alpha` per unit of `NIS / 2 - 1`.
    pub gain: f64,
    /// Scale the range variance by the same factor.
    #[serde(default)]
    pub with_range: bool,
}

impl AdaptiveBearing {
    /// Checks `0 < floor <= 1` and `0 <= gain <= 1`.
    pub fn validate(&self) -> Result<(), GpfError> {
        if self.floor > 0.0 && self.floor <= 1.0 && (0.0..=1.0).contains(&self.gain) {
            Ok(())
        } else {
            Err(GpfError::Config(format!(
                "adaptive bearing noise: floor {} must be in (0, 1] and gain {} in [0, 1]",
                self.floor, self.gain
            )))
        }
    }
}

/// The running state of an [`AdaptiveBearing`] estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BearingScale {
    model: AdaptiveBearing,
    ln_alpha: f64,
}

impl BearingScale {
    /// Starts at the stated sigma (`alpha = 1`).
    pub fn new(model: AdaptiveBearing) -> Self {
        Self {
            model,
            ln_alpha: 0.0,
        }
    }

    /// The current factor on the stated bearing variance.
    pub fn alpha(&self) -> f64 {
        self.ln_alpha.exp()
    }

    /// `obs` with its bearing sigma scaled by `sqrt(alpha)`.
    pub fn apply(&self, obs: &VlmObservation) -> VlmObservation {
        let mut o = *obs;
        let f = (0.5 * self.ln_alpha).exp();
        o.sigma_bearing = obs.sigma_bearing * f;
        if self.model.with_range {
            o.sigma_range = obs.sigma_range * f;
        }
        o
    }

    /// Learns from one innovation's NIS (2 dof); a non-finite NIS is ignored.
    pub fn learn(&mut self, nis: f64) {
        if !nis.is_finite() {
            return;
        }
        // a chi-square tail must not throw the estimate: cap one step's excess
        let step = self.model.gain * (nis / 2.0 - 1.0).min(4.0);
        self.ln_alpha = (self.ln_alpha + step).clamp(self.model.floor.ln(), 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(range: f64) -> VlmObservation {
        VlmObservation {
            t: 0.0,
            range,
            bearing: 0.1,
            sigma_range: 0.15,
            sigma_bearing: 0.05,
            heading: 0.0,
            sigma_heading: 0.01,
            heading_stamp: 0.0,
            label: Some(1),
        }
    }

    #[test]
    fn the_bearing_scale_settles_where_the_nis_averages_two_and_stays_bounded() {
        let m = AdaptiveBearing {
            floor: 0.04,
            gain: 0.05,
            with_range: false,
        };
        m.validate().expect("valid");
        let mut s = BearingScale::new(m);
        // an innovation whose true variance is a quarter of the modelled one at alpha 1:
        // its NIS scales as 1 / alpha, so the estimate should settle near 0.25
        for _ in 0..2000 {
            s.learn(0.5 / s.alpha());
        }
        assert!((s.alpha() - 0.25).abs() < 0.01, "{}", s.alpha());
        let o = s.apply(&obs(2.0));
        assert!((o.sigma_bearing - 0.05 * s.alpha().sqrt()).abs() < 1e-12);
        // never below the floor, never above the stated sigma
        for _ in 0..2000 {
            s.learn(0.0);
        }
        assert!((s.alpha() - 0.04).abs() < 1e-12);
        for _ in 0..2000 {
            s.learn(50.0);
        }
        assert_eq!(s.alpha(), 1.0);
        s.learn(f64::NAN);
        assert_eq!(s.alpha(), 1.0);
        for bad in [(0.0, 0.1), (1.5, 0.1), (0.1, -1.0), (f64::NAN, 0.1)] {
            let m = AdaptiveBearing {
                floor: bad.0,
                gain: bad.1,
                with_range: false,
            };
            assert!(m.validate().is_err(), "{bad:?}");
        }
    }

    #[test]
    fn the_stated_sigma_holds_at_its_range_and_scales_with_it() {
        let m = RangeNoise {
            at_range: 3.0,
            min_range: 1.0,
        };
        m.validate().expect("valid");
        assert!((m.apply(&obs(3.0)).sigma_range - 0.15).abs() < 1e-15);
        assert!((m.apply(&obs(6.0)).sigma_range - 0.30).abs() < 1e-15);
        // below min_range it stops shrinking
        assert!((m.apply(&obs(0.2)).sigma_range - 0.05).abs() < 1e-15);
        let o = m.apply(&obs(4.5));
        assert_eq!((o.range, o.bearing, o.sigma_bearing), (4.5, 0.1, 0.05));
        for bad in [0.0, -1.0, f64::NAN] {
            let m = RangeNoise {
                at_range: bad,
                min_range: 1.0,
            };
            assert!(m.validate().is_err(), "{bad}");
        }
    }
}
