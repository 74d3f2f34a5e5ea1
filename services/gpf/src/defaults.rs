//! Settings chosen from what the input carries, so that `oberon map run --input FILE`
//! with no flags works on real data (issue 15): with odometry that carries a yaw
//! rate the AMF runs the pose model `[x, y, psi]` driven by the unicycle (heading
//! events update psi); with speed-only odometry it keeps the position model with the
//! heading as an input; either way the noise grows with distance and turn
//! ([`crate::motion`]) and the GPF bridges pairings through dead reckoning. Without
//! odometry, today's move-then-stop random walk stays. With truth in the input, both filters
//! start at the first truth pose (as the textbook baseline does), so that the maps'
//! frame is the truth's and the NEES means something; truth is used for nothing else.
//!
//! The values were chosen on the MRCLAM dataset 6 robots by leave-one-out (docs/mapping.md).

use crate::amf::VehicleModel;
use crate::motion::OdometryNoise;
use crate::sensor_noise::{AdaptiveBearing, RangeNoise};
use crate::vocabulary::{Event, OfflineConfig};

/// The longest bridge [s] with odometry (leave-one-out choice, docs/mapping.md).
pub const BRIDGE_GAP: f64 = 40.0;

/// The longest range of a bridge's observations [m] (leave-one-out choice).
pub const BRIDGE_RANGE: f64 = 3.0;

/// The AMF's prior sigma of each landmark's range bias [m] (leave-one-out choice).
pub const RANGE_BIAS_SIGMA: f64 = 0.2;

/// The range sigma's model: the stated sigma at 3 m, proportional to the range above
/// 1 m (measured on the dev set, [`crate::sensor_noise`]).
pub const RANGE_NOISE: RangeNoise = RangeNoise {
    at_range: 3.0,
    min_range: 1.0,
};

/// The GPF's bearing variance learnt from its innovations, between 0.04 and 1 times the
/// stated one (sigma 0.2-1x), step 0.05 per unit of NIS excess ([`crate::sensor_noise`];
/// leave-one-out choice).
pub const ADAPTIVE_BEARING: AdaptiveBearing = AdaptiveBearing {
    floor: 0.04,
    gain: 0.05,
    with_range: false,
};

/// What the input carries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct InputKinds {
    /// Odometry events.
    pub odometry: bool,
    /// Odometry with a non-zero yaw rate somewhere (speed-only odometry turns with the
    /// heading input instead).
    pub yaw_rate: bool,
    /// Heading events.
    pub heading: bool,
    /// Truth poses.
    pub truth: bool,
}

impl InputKinds {
    /// Scans `events`.
    pub fn of(events: &[Event]) -> Self {
        let mut k = Self::default();
        for e in events {
            match e {
                Event::Odometry { w, .. } => {
                    k.odometry = true;
                    k.yaw_rate |= *w != 0.0;
                }
                Event::Heading { .. } => k.heading = true,
                Event::Truth { .. } => k.truth = true,
                _ => {}
            }
        }
        k
    }
}

/// The default configuration for an input carrying `kinds`, with `noise` as the
/// odometry error model.
pub fn config_with(kinds: InputKinds, noise: OdometryNoise) -> OfflineConfig {
    let mut cfg = OfflineConfig::default();
    if kinds.odometry {
        if kinds.yaw_rate {
            cfg.amf.model = VehicleModel::Pose;
        }
        cfg.odometry = Some(noise);
        cfg.amf.gate_probability = 0.999;
        cfg.gpf.pairing.max_bridge_gap = BRIDGE_GAP;
        cfg.gpf.pairing.max_bridge_range = Some(BRIDGE_RANGE);
        cfg.gpf.pairing.bridge_window = true;
        cfg.amf.range_bias_sigma = Some(RANGE_BIAS_SIGMA);
        cfg.range_noise = Some(RANGE_NOISE);
        cfg.adaptive_bearing = Some(ADAPTIVE_BEARING);
    }
    if kinds.truth {
        cfg.initial_from_truth = true;
        cfg.amf.sigma0_xy = 0.01;
        cfg.amf.sigma0_psi = 0.01;
    }
    cfg
}

/// The default configuration for `events`.
pub fn config_for(events: &[Event]) -> OfflineConfig {
    config_with(InputKinds::of(events), OdometryNoise::default())
}
