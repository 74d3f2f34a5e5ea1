//! ACRM observations (aligned cartesian relative map, thesis 1.4.2) formed from two VLM
//! observations of distinct landmarks (eq. 6.2-6.5), and the rule deciding which pairs
//! of VLM observations may be combined (thesis 4.3.8).
//!
//! # The pairing rule
//!
//! An ACRM observation `z_r(i,j) = p_j - p_i` is only independent of the vehicle if both
//! VLM observations were taken from the *same vehicle pose*; otherwise the vehicle motion
//! between them enters the observation, and a motion error shared by several ACRM
//! observations correlates the relative states, which breaks the block-diagonal `P_r`
//! the RMF depends on (4.3.8). So [`AcrmPairer`] pairs two observations only if
//! 1. they are **simultaneous**: their times differ by at most
//!    [`PairingRule::simultaneity`] (one scan, one camera frame), or
//! 2. the vehicle was **held still** between them: the caller reported no motion
//!    ([`AcrmPairer::note_motion`]) after the earlier one was taken, and
//!    [`PairingRule::use_still_windows`] is set.
//!
//! With [`PairingPolicy::Disjoint`] (the default) each VLM observation is used in at
//! most one ACRM observation, so the ACRM observations do not share range or bearing
//! errors; their only common error is the heading error when two pairs are referenced
//! to the same heading sample. [`PairingPolicy::AllPairs`] forms every pair in view (as
//! a camera frame allows); it reuses each VLM observation and therefore double counts
//! its information: use it only for comparison.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::GpfError;
use crate::observation::{LandmarkId, VlmObservation};

/// A relative observation of `p_r(i,j) = p_j - p_i` with covariance `R_r(i,j)`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct AcrmObservation {
    /// Start landmark i.
    pub i: LandmarkId,
    /// End landmark j.
    pub j: LandmarkId,
    /// z_r(i,j), eq. 6.2-6.3.
    pub z_r: Vector2<f64>,
    /// R_r(i,j), eq. 6.4.
    pub R_r: Matrix2<f64>,
    /// Time of the later of the two VLM observations.
    pub t: f64,
}

/// Forms the ACRM observation of `p_r(i,j)` from a VLM observation `obs_i` of landmark
/// `i` and `obs_j` of landmark `j` (eq. 6.2-6.5).
///
/// The global bearing is `theta = bearing + psi`, with variance
/// `sigma_bearing^2 + sigma_psi^2` (6.3.3). If both observations were referenced to the
/// same heading sample (equal `heading_stamp`), their bearing errors share the heading
/// error; the cross term `sigma_psi^2 (g_j g_i^T + g_i g_j^T)` is then added to eq. 6.4
/// (the thesis's diagonal `R_epsilon` omits it).
#[allow(non_snake_case)]
pub fn acrm_observation(
    i: LandmarkId,
    obs_i: &VlmObservation,
    j: LandmarkId,
    obs_j: &VlmObservation,
) -> Result<AcrmObservation, GpfError> {
    if i == j {
        return Err(GpfError::InvalidObservation(format!(
            "an ACRM observation needs two distinct landmarks, got {i} twice"
        )));
    }
    obs_i.validate()?;
    obs_j.validate()?;
    let (r_i, th_i) = (obs_i.range, obs_i.global_bearing());
    let (r_j, th_j) = (obs_j.range, obs_j.global_bearing());
    let (s_i, c_i) = th_i.sin_cos();
    let (s_j, c_j) = th_j.sin_cos();
    // eq. 6.3: H_epsilon(epsilon), epsilon = [r_j, theta_j, r_i, theta_i]
    let z_r = Vector2::new(r_j * c_j - r_i * c_i, r_j * s_j - r_i * s_i);
    // eq. 6.5: the columns of grad_epsilon H_epsilon
    let u_j = Vector2::new(c_j, s_j); // d/d r_j
    let g_j = Vector2::new(-r_j * s_j, r_j * c_j); // d/d theta_j
    let u_i = Vector2::new(-c_i, -s_i); // d/d r_i
    let g_i = Vector2::new(r_i * s_i, -r_i * c_i); // d/d theta_i
                                                   // eq. 6.4: R_r = grad H R_epsilon grad H^T, R_epsilon diagonal
    let mut R_r = u_j * u_j.transpose() * obs_j.sigma_range.powi(2)
        + g_j * g_j.transpose() * obs_j.global_bearing_variance()
        + u_i * u_i.transpose() * obs_i.sigma_range.powi(2)
        + g_i * g_i.transpose() * obs_i.global_bearing_variance();
    if obs_i.heading_stamp == obs_j.heading_stamp {
        // common heading sample: cov(theta_i, theta_j) = sigma_psi^2
        let c = obs_i.sigma_heading * obs_j.sigma_heading;
        R_r += (g_j * g_i.transpose() + g_i * g_j.transpose()) * c;
    }
    Ok(AcrmObservation {
        i,
        j,
        z_r,
        R_r: crate::linalg::sym2(&R_r),
        t: obs_i.t.max(obs_j.t),
    })
}

/// Which pairs of admissible VLM observations are turned into ACRM observations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PairingPolicy {
    /// Each VLM observation is used in at most one ACRM observation (independent errors).
    #[default]
    Disjoint,
    /// Every admissible pair (reuses observations; information is double counted).
    AllPairs,
}

/// The pairing rule (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairingRule {
    /// Two observations at most this far apart in time are simultaneous [s].
    pub simultaneity: f64,
    /// Also pair observations taken while the vehicle is held still (4.3.8).
    pub use_still_windows: bool,
    /// Disjoint or all pairs.
    pub policy: PairingPolicy,
}

impl Default for PairingRule {
    fn default() -> Self {
        Self {
            simultaneity: 1e-3,
            use_still_windows: true,
            policy: PairingPolicy::Disjoint,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Pending {
    id: LandmarkId,
    obs: VlmObservation,
}

/// Buffers VLM observations taken at the current vehicle pose and emits ACRM
/// observations by the pairing rule. Its buffer holds at most one observation per
/// landmark in view, so each push is O(landmarks in view), independent of map size.
#[derive(Clone, Debug)]
pub struct AcrmPairer {
    rule: PairingRule,
    pending: Vec<Pending>,
    moved_at: f64,
}

impl AcrmPairer {
    /// A pairer with the given rule.
    pub fn new(rule: PairingRule) -> Self {
        Self {
            rule,
            pending: Vec::new(),
            moved_at: f64::NEG_INFINITY,
        }
    }

    /// The rule in use.
    pub fn rule(&self) -> &PairingRule {
        &self.rule
    }

    /// Reports that the vehicle moved during an interval ending at `t`: observations
    /// taken before `t` can no longer be paired with later ones (except simultaneous).
    pub fn note_motion(&mut self, t: f64) {
        if t > self.moved_at {
            self.moved_at = t;
        }
    }

    /// Number of buffered, unpaired observations.
    pub fn pending(&self) -> usize {
        self.pending.len()
    }

    /// Adds the observation `obs` of landmark `id` and appends the ACRM observations it
    /// completes to `out`.
    pub fn push(
        &mut self,
        id: LandmarkId,
        obs: VlmObservation,
        out: &mut Vec<AcrmObservation>,
    ) -> Result<(), GpfError> {
        obs.validate()?;
        let tol = self.rule.simultaneity;
        let still = self.rule.use_still_windows;
        let moved_at = self.moved_at;
        // drop what the pairing rule no longer admits
        self.pending.retain(|p| {
            let simultaneous = (obs.t - p.obs.t).abs() <= tol;
            let held_still = still && p.obs.t + 1e-9 >= moved_at;
            simultaneous || held_still
        });
        match self.rule.policy {
            PairingPolicy::Disjoint => {
                // the most recent admissible observation of another landmark
                let partner = self
                    .pending
                    .iter()
                    .enumerate()
                    .filter(|(_, p)| p.id != id)
                    .max_by(|a, b| a.1.obs.t.total_cmp(&b.1.obs.t))
                    .map(|(k, _)| k);
                if let Some(k) = partner {
                    let p = self.pending.swap_remove(k);
                    out.push(acrm_observation(p.id, &p.obs, id, &obs)?);
                } else {
                    self.pending.retain(|p| p.id != id);
                    self.pending.push(Pending { id, obs });
                }
            }
            PairingPolicy::AllPairs => {
                for p in self.pending.iter().filter(|p| p.id != id) {
                    out.push(acrm_observation(p.id, &p.obs, id, &obs)?);
                }
                self.pending.retain(|p| p.id != id);
                self.pending.push(Pending { id, obs });
            }
        }
        Ok(())
    }
}
