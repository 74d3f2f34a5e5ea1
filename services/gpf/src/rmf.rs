//! The relative map filter (thesis 4.2): one independent 2x2 Kalman filter per relative
//! state `p_r(i,j)` (Appendix A with `h_r(i,j) = I`).
//!
//! `P_r` stays block diagonal for all time (4.3.2), so only its diagonal blocks are
//! stored (the `P_r^(+)` of eq. 4.27): storage is linear in the number of states, and an
//! update touches exactly one state: O(1) in the map size (4.3.6).

use std::collections::HashMap;

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::acrm::AcrmObservation;
use crate::error::GpfError;
use crate::linalg::{cov4, solve2, solve2m, sym2};
use crate::network::MapNetwork;
use crate::observation::LandmarkId;

/// One relative map state `p_r(i,j) = p_j - p_i`, stored with `i < j`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct RelativeState {
    /// Start landmark (the smaller id).
    pub i: LandmarkId,
    /// End landmark.
    pub j: LandmarkId,
    /// Estimate p_r(i,j).
    pub p_r: Vector2<f64>,
    /// Covariance P_r(i,j).
    pub P_r: Matrix2<f64>,
    /// Number of observations fused.
    pub updates: u64,
}

/// Serializable view of a relative state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RelativeStateOut {
    /// Start landmark.
    pub i: LandmarkId,
    /// End landmark.
    pub j: LandmarkId,
    /// x component.
    pub x: f64,
    /// y component.
    pub y: f64,
    /// Covariance, row-major.
    pub cov: [f64; 4],
}

impl From<&RelativeState> for RelativeStateOut {
    fn from(s: &RelativeState) -> Self {
        Self {
            i: s.i,
            j: s.j,
            x: s.p_r.x,
            y: s.p_r.y,
            cov: cov4(&s.P_r),
        }
    }
}

/// What one RMF update did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RmfUpdate {
    /// Index of the updated (or created) state.
    pub state: usize,
    /// Whether the state was created by this observation.
    pub created: bool,
    /// Normalised innovation squared (0 for a new state).
    pub nis: f64,
}

/// The relative map filter.
#[derive(Clone, Debug, Default)]
pub struct Rmf {
    states: Vec<RelativeState>,
    index: HashMap<(LandmarkId, LandmarkId), usize>,
    network: MapNetwork,
    touched: u64,
}

impl Rmf {
    /// An empty relative map.
    pub fn new() -> Self {
        Self::default()
    }

    /// All states, in order of creation.
    pub fn states(&self) -> &[RelativeState] {
        &self.states
    }

    /// The state between `a` and `b` (either order), oriented as stored (`i < j`).
    pub fn state(&self, a: LandmarkId, b: LandmarkId) -> Option<&RelativeState> {
        self.index
            .get(&(a.min(b), a.max(b)))
            .and_then(|&k| self.states.get(k))
    }

    /// Index of the state between `a` and `b`.
    pub fn state_index(&self, a: LandmarkId, b: LandmarkId) -> Option<usize> {
        self.index.get(&(a.min(b), a.max(b))).copied()
    }

    /// The incrementally maintained map network (edge k = state k).
    pub fn network(&self) -> &MapNetwork {
        &self.network
    }

    /// Total number of state writes since creation: each update writes exactly one
    /// state, whatever the map size (the O(1) property, counted rather than timed).
    pub fn states_touched(&self) -> u64 {
        self.touched
    }

    /// Fuses one ACRM observation (eq. 4.14-4.17 reduced to the single state, 4.18).
    ///
    /// A state seen for the first time is initialised from the observation
    /// (`p_r = z_r`, `P_r = R_r`), uncorrelated with all others (4.3.2). The update uses
    /// the Joseph form `(I - W) P (I - W)^T + W R W^T`, symmetrised, so that `P_r(i,j)`
    /// stays symmetric positive definite.
    #[allow(non_snake_case)]
    pub fn update(&mut self, obs: &AcrmObservation) -> Result<RmfUpdate, GpfError> {
        if obs.i == obs.j {
            return Err(GpfError::InvalidObservation(format!(
                "relative observation of landmark {} to itself",
                obs.i
            )));
        }
        if !(obs.z_r.iter().all(|v| v.is_finite()) && obs.R_r.iter().all(|v| v.is_finite())) {
            return Err(GpfError::InvalidObservation(format!(
                "non-finite ACRM observation {}-{}",
                obs.i, obs.j
            )));
        }
        if obs.R_r.cholesky().is_none() {
            return Err(GpfError::InvalidObservation(format!(
                "ACRM covariance {}-{} not positive definite",
                obs.i, obs.j
            )));
        }
        // orient as stored: p_r(j,i) = -p_r(i,j), same covariance
        let (i, j, z) = if obs.i < obs.j {
            (obs.i, obs.j, obs.z_r)
        } else {
            (obs.j, obs.i, -obs.z_r)
        };
        let R = obs.R_r;
        self.touched += 1;
        if let Some(&k) = self.index.get(&(i, j)) {
            let s = &mut self.states[k];
            // eq. 4.17: s_r = h P h^T + R, h = I
            let S = s.P_r + R;
            // eq. 4.14 innovation
            let nu = z - s.p_r;
            let nis = nu.dot(&solve2(&S, &nu)?);
            // eq. 4.16: w_r = P h^T S^-1 (S symmetric: W = (S^-1 P)^T)
            let W = solve2m(&S, &s.P_r)?.transpose();
            s.p_r += W * nu;
            // eq. 4.15 in Joseph form
            let I_W = Matrix2::identity() - W;
            s.P_r = sym2(&(I_W * s.P_r * I_W.transpose() + W * R * W.transpose()));
            s.updates += 1;
            Ok(RmfUpdate {
                state: k,
                created: false,
                nis,
            })
        } else {
            let k = self.states.len();
            self.states.push(RelativeState {
                i,
                j,
                p_r: z,
                P_r: sym2(&R),
                updates: 1,
            });
            self.index.insert((i, j), k);
            self.network.add_edge(i, j);
            Ok(RmfUpdate {
                state: k,
                created: true,
                nis: 0.0,
            })
        }
    }

    /// Indices of all states with both ends in `landmarks` (a sub-map, 4.9.3), in
    /// creation order. `None` selects every state.
    pub fn submap(&self, landmarks: Option<&[LandmarkId]>) -> Vec<usize> {
        match landmarks {
            None => (0..self.states.len()).collect(),
            Some(set) => {
                let set: std::collections::HashSet<_> = set.iter().copied().collect();
                self.states
                    .iter()
                    .enumerate()
                    .filter(|(_, s)| set.contains(&s.i) && set.contains(&s.j))
                    .map(|(k, _)| k)
                    .collect()
            }
        }
    }
}
