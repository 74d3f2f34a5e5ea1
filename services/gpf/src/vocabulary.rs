//! The vocabulary of a mapping run, shared by the incremental [`crate::mapper`] and the
//! runners built on it ([`crate::offline`], [`crate::feed`]): the input events, the
//! run's configuration, its results and counters. It sits in its own module so that the
//! mapper and the runners import it and never each other.
//!
//! [`Event`] deserialises the JSONL input format one object per line, e.g.
//! `{"t":..,"type":"landmark","range":..,"bearing":..,"sigma_range":..,"sigma_bearing":..,"label":..}`,
//! `{"t":..,"type":"heading","psi":..,"sigma":..}`, `{"t":..,"type":"odometry","v":..,"w":..}`,
//! `{"t":..,"type":"truth","x":..,"y":..,"psi":..}`, `{"type":"landmark_truth","id":..,"x":..,"y":..}`,
//! and `{"t":..,"type":"moving","moving":true|false}` for sources without odometry.

use serde::{Deserialize, Serialize};

use crate::absolute::{AbsoluteLandmark, VehicleFix};
use crate::amf::AmfConfig;
use crate::association::AssociationConfig;
use crate::constraints::ConstraintCounts;
use crate::gpf::GpfConfig;
use crate::metrics::MapErrors;
use crate::motion::OdometryNoise;
use crate::observation::LandmarkId;
use crate::projection::ConstrainedStateOut;
use crate::sensor_noise::{AdaptiveBearing, RangeNoise};

/// One input event.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Event {
    /// A range-bearing landmark observation in the vehicle frame.
    Landmark {
        /// Time [s].
        t: f64,
        /// Range [m].
        range: f64,
        /// Bearing [rad].
        bearing: f64,
        /// Range sigma [m].
        sigma_range: f64,
        /// Bearing sigma [rad].
        sigma_bearing: f64,
        /// Sensor label.
        #[serde(default)]
        label: Option<LandmarkId>,
    },
    /// Indicated heading.
    Heading {
        /// Time [s].
        t: f64,
        /// Heading [rad].
        psi: f64,
        /// Its sigma [rad].
        sigma: f64,
    },
    /// Odometry rates, held until the next odometry event.
    Odometry {
        /// Time [s].
        t: f64,
        /// Forward speed [m/s].
        v: f64,
        /// Yaw rate [rad/s].
        w: f64,
    },
    /// The vehicle starts (`true`) or stops (`false`) moving, for sources without
    /// odometry (move-then-stop, 6.3.2): while moving the AMF adds process noise and
    /// the pairer does not pair across the move.
    Moving {
        /// Time [s].
        t: f64,
        /// Whether it moves from `t` on.
        moving: bool,
    },
    /// Ground-truth pose (metrics only).
    Truth {
        /// Time [s].
        t: f64,
        /// x [m].
        x: f64,
        /// y [m].
        y: f64,
        /// Heading [rad].
        psi: f64,
    },
    /// Ground-truth landmark position (metrics only).
    LandmarkTruth {
        /// Landmark id.
        id: LandmarkId,
        /// x [m].
        x: f64,
        /// y [m].
        y: f64,
    },
}

impl Event {
    /// Event time (`None` for landmark truth).
    pub fn time(&self) -> Option<f64> {
        match *self {
            Event::Landmark { t, .. }
            | Event::Heading { t, .. }
            | Event::Odometry { t, .. }
            | Event::Moving { t, .. }
            | Event::Truth { t, .. } => Some(t),
            Event::LandmarkTruth { .. } => None,
        }
    }
}

/// How the GPF's absolute map is seeded (1.5.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SeedPolicy {
    /// The first landmark the GPF sees, placed where the vehicle's initial estimate
    /// (dead-reckoned to that time) and that first observation put it, with that
    /// covariance.
    #[default]
    FirstSeen,
    /// A landmark with a known position and isotropic variance.
    Fixed {
        /// Landmark.
        landmark: LandmarkId,
        /// x [m].
        x: f64,
        /// y [m].
        y: f64,
        /// Variance of each axis [m^2].
        var: f64,
    },
}

/// Offline run configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OfflineConfig {
    /// GPF settings.
    pub gpf: GpfConfig,
    /// AMF settings.
    pub amf: AmfConfig,
    /// Association settings (shared by both filters, one associator each).
    pub association: AssociationConfig,
    /// GPF seed.
    pub seed: SeedPolicy,
    /// Take the initial vehicle pose from the first truth event.
    pub initial_from_truth: bool,
    /// Speeds below these are "held still": |v| [m/s], |w| [rad/s].
    pub still_v: f64,
    /// See `still_v`.
    pub still_w: f64,
    /// Fuse heading events into the AMF's psi (Pose model only).
    pub amf_uses_heading: bool,
    /// Dead-reckoning noise density of the GPF's vehicle estimate used for gating
    /// between fixes [m^2/s] (without odometry).
    pub gpf_track_q: f64,
    /// The vehicle's odometry error model: the AMF's prediction and the GPF's dead
    /// reckoning (vehicle estimate and bridged pairings) when the input has odometry.
    #[serde(default)]
    pub odometry: Option<OdometryNoise>,
    /// Most landmarks each filter maps: an observation of a new landmark beyond it is
    /// counted (`RunStats::capped`) and skipped. This bounds memory and time per
    /// observation whatever the input (the AMF's covariance is dense, O(N^2)).
    #[serde(default = "default_max_landmarks")]
    pub max_landmarks: usize,
    /// Gate probability of the GPF's ACRM observations against its own map.
    #[serde(default = "default_acrm_gate")]
    pub gpf_gate_probability: f64,
    /// The range sigma as both filters model it ([`crate::sensor_noise`]); `None`: as
    /// the input states it.
    #[serde(default)]
    pub range_noise: Option<RangeNoise>,
    /// The GPF's bearing variance estimated from its own innovations
    /// ([`crate::sensor_noise::AdaptiveBearing`]); `None`: as the input states it.
    #[serde(default)]
    pub adaptive_bearing: Option<AdaptiveBearing>,
}

fn default_max_landmarks() -> usize {
    DEFAULT_MAX_LANDMARKS
}

/// The default of [`OfflineConfig::max_landmarks`].
pub const DEFAULT_MAX_LANDMARKS: usize = 300;

fn default_acrm_gate() -> f64 {
    0.999
}

impl Default for OfflineConfig {
    fn default() -> Self {
        Self {
            gpf: GpfConfig::default(),
            amf: AmfConfig::default(),
            association: AssociationConfig::default(),
            seed: SeedPolicy::FirstSeen,
            initial_from_truth: false,
            still_v: 1e-6,
            still_w: 1e-6,
            amf_uses_heading: true,
            gpf_track_q: 0.05,
            odometry: None,
            gpf_gate_probability: default_acrm_gate(),
            max_landmarks: DEFAULT_MAX_LANDMARKS,
            range_noise: None,
            adaptive_bearing: None,
        }
    }
}

/// The GPF's results.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct GpfOutput {
    /// Absolute landmarks from the final constrained map.
    pub landmarks: Vec<AbsoluteLandmark>,
    /// Every relative state, unconstrained and constrained.
    pub relative: Vec<ConstrainedStateOut>,
    /// Constraint counts of the final projection.
    pub constraints: ConstraintCounts,
    /// Largest loop residual after the final projection.
    pub max_loop_residual: f64,
    /// Vehicle fixes, one per scan with mapped landmarks.
    pub track: Vec<VehicleFix>,
    /// Projections run.
    pub projections: u64,
    /// Seed used.
    pub seed: Option<LandmarkId>,
    /// Landmarks not connected to the seed.
    pub unreachable: Vec<LandmarkId>,
    /// Connected components of the relative map's network; only the seed's is placed.
    #[serde(default)]
    pub components: usize,
}

/// A vehicle position.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrackPoint {
    /// Time [s].
    pub t: f64,
    /// x [m].
    pub x: f64,
    /// y [m].
    pub y: f64,
    /// Covariance, row-major.
    pub cov: [f64; 4],
}

/// The AMF's results.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct AmfOutput {
    /// Landmarks.
    pub landmarks: Vec<AbsoluteLandmark>,
    /// Vehicle estimate after each landmark observation.
    pub track: Vec<TrackPoint>,
}

/// Counters of the run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunStats {
    /// Landmark observations read.
    pub landmark_obs: usize,
    /// Observations dropped for lack of a heading.
    pub no_heading: usize,
    /// ACRM observations fused by the RMF.
    pub acrm_obs: usize,
    /// AMF updates.
    pub amf_updates: usize,
    /// AMF observations rejected by the NIS gate.
    pub amf_rejected: usize,
    /// AMF landmarks initialised.
    pub amf_initialised: usize,
    /// Observations rejected as ambiguous (both associators).
    pub ambiguous: usize,
    /// Observations held as tentative (both associators).
    pub tentative: usize,
    /// ACRM observations bridged through odometry (of `acrm_obs`).
    #[serde(default)]
    pub acrm_bridged: usize,
    /// ACRM observations rejected by the GPF's gate.
    #[serde(default)]
    pub acrm_rejected: usize,
    /// VLM observations rejected by the GPF's gate against its own map.
    #[serde(default)]
    pub gpf_rejected: usize,
    /// Observations of new landmarks skipped because a filter's map was full
    /// (`max_landmarks`; both filters).
    #[serde(default)]
    pub capped: usize,
}

/// Metrics against truth.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Metrics {
    /// GPF absolute landmarks.
    pub gpf: MapErrors,
    /// AMF landmarks.
    pub amf: MapErrors,
    /// Mean | |p_rc(i,j)| - true distance | over constrained states [m].
    pub gpf_relative_length_error_mean: Option<f64>,
    /// The same for the unconstrained RMF states [m].
    pub rmf_relative_length_error_mean: Option<f64>,
    /// Mean | AMF-derived length - GPF constrained length | on the same pairs [m].
    pub amf_gpf_length_diff_mean: Option<f64>,
    /// Pairs compared.
    pub pairs_compared: usize,
    /// Vehicle track RMSE of the GPF fixes against interpolated truth [m].
    pub gpf_track_rmse: Option<f64>,
    /// Vehicle track RMSE of the AMF [m].
    pub amf_track_rmse: Option<f64>,
}

/// Everything a run produces.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct OfflineResult {
    /// GPF maps.
    pub gpf: GpfOutput,
    /// AMF map.
    pub amf: AmfOutput,
    /// Metrics, when truth is present.
    pub metrics: Option<Metrics>,
    /// Counters.
    pub stats: RunStats,
}
