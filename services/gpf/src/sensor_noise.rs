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
