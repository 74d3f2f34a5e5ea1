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
//! 3. **bridged by odometry** (this suite's generalisation, for vehicles that carry
//!    odometry): an observation left unpaired when its frame closed is related to the
//!    next unpaired observation of another landmark through the vehicle's dead-reckoned
//!    displacement `d` between the two times, `z_r = d + r_j u_j - r_i u_i`, with the
//!    displacement's covariance added to eq. 6.4 ([`bridged_observation`]). The
//!    thesis's condition is the special case `d = 0` with zero covariance. To keep the
//!    relative observations independent, as the RMF assumes (4.3.8): each VLM
//!    observation is in at most one pairing, the odometry intervals of two bridges
//!    never overlap (a bridge starts no earlier than the previous one ended, so no
//!    odometry step is counted twice), and the two observations are at most
//!    [`PairingRule::max_bridge_gap`] seconds apart (dead-reckoning error grows with
//!    the gap and its linear model stops holding). The heading samples inside the
//!    interval are independent of the two observations' own heading samples.
//!    With [`PairingRule::bridge_window`], a bridge whose end is first seen beyond
//!    [`PairingRule::max_bridge_range`] takes every later observation of its two
//!    landmarks into a [`BridgeWindow`] and is estimated from all of them: still one
//!    relative observation, from observations in no other pairing, over an odometry
//!    interval no other bridge uses.
//!
//! With [`PairingPolicy::Disjoint`] (the default) each VLM observation is used in at
//! most one ACRM observation, so the ACRM observations do not share range or bearing
//! errors; their only common error is the heading error when two pairs are referenced
//! to the same heading sample. [`PairingPolicy::AllPairs`] forms every pair in view (as
//! a camera frame allows); it reuses each VLM observation and therefore double counts
//! its information: use it only for comparison.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::bridge_window::BridgeWindow;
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

/// The vehicle's dead-reckoned position at an observation's time: the cumulative
/// displacement since the start of the run and its cumulative covariance. Steps are
/// independent, so the displacement between two marks has covariance `C_2 - C_1`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct OdoMark {
    /// Cumulative dead-reckoned position [m].
    pub p: Vector2<f64>,
    /// Cumulative covariance of `p` [m^2].
    pub C: Matrix2<f64>,
}

/// The ACRM observation of `p_r(i,j)` from observations at two vehicle poses related
/// by odometry: eq. 6.2-6.5 at each pose plus the displacement `b.p - a.p` between
/// them, whose covariance `b.C - a.C` adds to `R_r`.
#[allow(non_snake_case)]
pub fn bridged_observation(
    i: LandmarkId,
    obs_i: &VlmObservation,
    odo_i: &OdoMark,
    j: LandmarkId,
    obs_j: &VlmObservation,
    odo_j: &OdoMark,
) -> Result<AcrmObservation, GpfError> {
    // a heading sample shared by both (a held heading) keeps its cross term
    let mut z = acrm_observation(i, obs_i, j, obs_j)?;
    let d = odo_j.p - odo_i.p;
    let c = crate::linalg::sym2(&(odo_j.C - odo_i.C));
    if !(d.iter().all(|v| v.is_finite())
        && c.iter().all(|v| v.is_finite())
        && c[(0, 0)] >= 0.0
        && c[(1, 1)] >= 0.0)
    {
        return Err(GpfError::InvalidObservation(format!(
            "odometry displacement between t={} and t={} is not valid",
            obs_i.t, obs_j.t
        )));
    }
    z.z_r += d;
    z.R_r = crate::linalg::sym2(&(z.R_r + c));
    Ok(z)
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
    /// Bridge unpaired observations through odometry when the observations carry an
    /// [`OdoMark`] (Disjoint policy only; see the module documentation).
    #[serde(default = "yes")]
    pub bridge: bool,
    /// Longest time between the two observations of a bridge [s].
    #[serde(default = "default_bridge_gap")]
    pub max_bridge_gap: f64,
    /// Longest range of either observation of a bridge [m]: a far observation's
    /// range and bearing errors dominate the bridge's (the GPF's clusters are linked
    /// by a few bridges, so one bad one shifts a whole cluster).
    /// `None`: no limit.
    #[serde(default)]
    pub max_bridge_range: Option<f64>,
    /// A bridge whose end is first seen beyond `max_bridge_range` opens a
    /// [`BridgeWindow`] instead of being skipped: every later observation of its two
    /// landmarks is fused there until the end is seen within range (or the gap runs
    /// out), and the window's estimate is the bridge.
    #[serde(default)]
    pub bridge_window: bool,
}

fn yes() -> bool {
    true
}

fn default_bridge_gap() -> f64 {
    10.0
}

impl Default for PairingRule {
    fn default() -> Self {
        Self {
            simultaneity: 1e-3,
            use_still_windows: true,
            policy: PairingPolicy::Disjoint,
            bridge: true,
            max_bridge_gap: default_bridge_gap(),
            max_bridge_range: None,
            bridge_window: false,
        }
    }
}

#[derive(Clone, Copy, Debug)]
struct Pending {
    id: LandmarkId,
    obs: VlmObservation,
    odo: Option<OdoMark>,
}

/// Buffers VLM observations taken at the current vehicle pose and emits ACRM
/// observations by the pairing rule. Its buffer holds at most one observation per
/// landmark in view, so each push is O(landmarks in view), independent of map size.
#[derive(Clone, Debug)]
pub struct AcrmPairer {
    rule: PairingRule,
    pending: Vec<Pending>,
    moved_at: f64,
    /// The latest observation that left the pending buffer unpaired (bridge start).
    candidate: Option<Pending>,
    /// End time of the last bridge: the next one may not start before it.
    bridge_end: f64,
    bridges: u64,
    /// The open bridge window, if any: its two landmarks' observations go there.
    window: Option<BridgeWindow>,
}

impl AcrmPairer {
    /// A pairer with the given rule.
    pub fn new(rule: PairingRule) -> Self {
        Self {
            rule,
            pending: Vec::new(),
            moved_at: f64::NEG_INFINITY,
            candidate: None,
            bridge_end: f64::NEG_INFINITY,
            bridges: 0,
            window: None,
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

    /// Bridged ACRM observations formed so far.
    pub fn bridges(&self) -> u64 {
        self.bridges
    }

    /// Adds the observation `obs` of landmark `id` and appends the ACRM observations it
    /// completes to `out`.
    pub fn push(
        &mut self,
        id: LandmarkId,
        obs: VlmObservation,
        out: &mut Vec<AcrmObservation>,
    ) -> Result<(), GpfError> {
        self.push_with_odometry(id, obs, None, out)
    }

    /// [`AcrmPairer::push`] for an observation with the vehicle's dead-reckoned
    /// position at its time, which makes it eligible for a bridge.
    pub fn push_with_odometry(
        &mut self,
        id: LandmarkId,
        obs: VlmObservation,
        odo: Option<OdoMark>,
        out: &mut Vec<AcrmObservation>,
    ) -> Result<(), GpfError> {
        obs.validate()?;
        let tol = self.rule.simultaneity;
        let still = self.rule.use_still_windows;
        let moved_at = self.moved_at;
        // drop what the pairing rule no longer admits: an observation that leaves the
        // buffer unpaired (alone in its frame, or the odd one out) is a leftover, and
        // two leftovers make a bridge
        let mut left: Vec<Pending> = Vec::new();
        let mut k = 0;
        while k < self.pending.len() {
            let p = self.pending[k];
            let simultaneous = (obs.t - p.obs.t).abs() <= tol;
            let held_still = still && p.obs.t + 1e-9 >= moved_at;
            if simultaneous || held_still {
                k += 1;
            } else {
                left.push(self.pending.swap_remove(k));
            }
        }
        if self.rule.policy == PairingPolicy::Disjoint {
            left.sort_by(|a, b| a.obs.t.total_cmp(&b.obs.t));
            for l in left {
                self.leftover(l, out)?;
            }
            if self.windowed(id, &obs, odo, out)? {
                return Ok(());
            }
        }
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
                    self.pending.push(Pending { id, obs, odo });
                }
            }
            PairingPolicy::AllPairs => {
                for p in self.pending.iter().filter(|p| p.id != id) {
                    out.push(acrm_observation(p.id, &p.obs, id, &obs)?);
                }
                self.pending.retain(|p| p.id != id);
                self.pending.push(Pending { id, obs, odo });
            }
        }
        Ok(())
    }

    /// An observation left unpaired: bridged to the previous leftover if the rule
    /// admits it, else it becomes the candidate for the next bridge.
    fn leftover(&mut self, l: Pending, out: &mut Vec<AcrmObservation>) -> Result<(), GpfError> {
        let Some(b) = l.odo else { return Ok(()) };
        let far = self.rule.max_bridge_range.is_some_and(|r| l.obs.range > r);
        if self.window.is_some() {
            if far {
                return Ok(());
            }
            // a near observation of a third landmark: the window has what it has
            self.close_window(out)?;
        }
        if far && !self.rule.bridge_window {
            return Ok(());
        }
        if let Some((c, a)) = self.candidate.and_then(|c| Some((c, c.odo?))) {
            let ok = self.rule.bridge
                && c.id != l.id
                && c.obs.t >= self.bridge_end
                && l.obs.t >= c.obs.t
                && l.obs.t - c.obs.t <= self.rule.max_bridge_gap;
            if ok && far {
                let mut w = BridgeWindow::open(c.id, &c.obs, a, l.id)?;
                w.fuse(l.id, &l.obs, b)?;
                self.candidate = None;
                self.window = Some(w);
                return Ok(());
            }
            if ok {
                self.candidate = None;
                self.bridge_end = l.obs.t;
                self.bridges += 1;
                out.push(bridged_observation(c.id, &c.obs, &a, l.id, &l.obs, &b)?);
                return Ok(());
            }
        }
        if !far {
            self.candidate = Some(l);
        }
        Ok(())
    }

    /// Routes an observation of the open window's landmarks into it (closing it when
    /// the end is seen within range or the gap has run out). True if it was taken.
    fn windowed(
        &mut self,
        id: LandmarkId,
        obs: &VlmObservation,
        odo: Option<OdoMark>,
        out: &mut Vec<AcrmObservation>,
    ) -> Result<bool, GpfError> {
        let Some(w) = self.window.as_mut() else {
            return Ok(false);
        };
        if obs.t - w.start > self.rule.max_bridge_gap {
            self.close_window(out)?;
            return Ok(false);
        }
        let Some(mark) = odo else { return Ok(false) };
        if id != w.a() && id != w.b() {
            return Ok(false);
        }
        w.fuse(id, obs, mark)?;
        let near = self.rule.max_bridge_range.is_none_or(|r| obs.range <= r);
        if id == w.b() && near {
            self.close_window(out)?;
        }
        Ok(true)
    }

    /// Closes the open window: its estimate is a bridge, and no later bridge may use
    /// its odometry interval.
    fn close_window(&mut self, out: &mut Vec<AcrmObservation>) -> Result<(), GpfError> {
        if let Some(w) = self.window.take() {
            if let Some(z) = w.relative() {
                self.bridge_end = w.last;
                self.bridges += 1;
                out.push(z);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn obs(t: f64, range: f64) -> VlmObservation {
        VlmObservation {
            t,
            range,
            bearing: 0.2,
            sigma_range: 0.1,
            sigma_bearing: 0.02,
            heading: 0.0,
            sigma_heading: 0.01,
            heading_stamp: t,
            label: None,
        }
    }

    /// Four single sightings with a move between each: the bridges formed, as (i, j).
    fn bridges(max_bridge_range: Option<f64>) -> Vec<(LandmarkId, LandmarkId)> {
        let mut p = AcrmPairer::new(PairingRule {
            max_bridge_range,
            ..PairingRule::default()
        });
        let odo = OdoMark {
            p: Vector2::zeros(),
            C: Matrix2::identity() * 1e-4,
        };
        let mut out = Vec::new();
        for (k, (id, range)) in [(1, 2.0), (2, 5.0), (3, 2.0), (4, 2.0)].iter().enumerate() {
            let t = 2.0 * k as f64;
            p.note_motion(t - 1.0);
            p.push_with_odometry(*id, obs(t, *range), Some(odo), &mut out)
                .expect("push");
        }
        out.iter().map(|z| (z.i, z.j)).collect()
    }

    /// Landmark 1 seen near, then landmark 2 approached from 5 m to 2.5 m, the dead
    /// reckoning's variance growing with time: the bridges formed.
    fn approach(window: bool) -> Vec<AcrmObservation> {
        let mut p = AcrmPairer::new(PairingRule {
            max_bridge_range: Some(3.0),
            bridge_window: window,
            ..PairingRule::default()
        });
        let mut out = Vec::new();
        for (k, (id, range)) in [(1, 2.0), (2, 5.0), (2, 4.0), (2, 2.5), (3, 2.0)]
            .iter()
            .enumerate()
        {
            let t = 2.0 * k as f64;
            let odo = OdoMark {
                p: Vector2::new(0.5 * t, 0.0),
                C: Matrix2::identity() * (0.01 * t),
            };
            p.note_motion(t - 1.0);
            p.push_with_odometry(*id, obs(t, *range), Some(odo), &mut out)
                .expect("push");
        }
        out
    }

    #[test]
    fn a_window_fuses_the_far_sightings_of_a_bridge_end() {
        let (single, windowed) = (approach(false), approach(true));
        assert_eq!(single.len(), 1);
        assert_eq!(windowed.len(), 1);
        assert_eq!((windowed[0].i, windowed[0].j), (1, 2));
        assert_eq!((single[0].i, single[0].j), (1, 2));
        // the early far sightings pin the vehicle before its dead reckoning grows
        let (d1, dw) = (single[0].R_r.determinant(), windowed[0].R_r.determinant());
        assert!(dw < d1, "window {dw} vs single bridge {d1}");
    }

    #[test]
    fn a_far_observation_never_ends_a_bridge() {
        assert_eq!(bridges(None), [(1, 2)]);
        // landmark 2 at 5 m is skipped: landmark 1 bridges to landmark 3 instead
        assert_eq!(bridges(Some(3.0)), [(1, 3)]);
    }
}
