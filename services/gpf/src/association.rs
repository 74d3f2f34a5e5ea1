//! Online data association for unlabeled observations (thesis 2.7, 4.13).
//!
//! An observation is tested against every mapped landmark by its normalised innovation
//! squared `eps = nu^T S^-1 nu`, chi-square with 2 degrees of freedom. Exactly one
//! landmark inside the gate: matched. More than one: ambiguous, rejected. None: it is
//! compared (in world coordinates) with the tentative landmarks; a tentative landmark
//! seen `confirm_after` times is confirmed and given a new id, and the caller adds it
//! to its map. Labels from the sensor are used instead when the policy says so.
//!
//! The [`Associator`] does not know which map it is working for: the caller supplies
//! the candidates (the AMF from its own state, the GPF from the absolute map deduced
//! from the constrained map and its vehicle estimate).

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::GpfError;
use crate::linalg::{chi2_gate_2dof, nis};
use crate::observation::LandmarkId;

/// Whether sensor labels are trusted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LabelPolicy {
    /// Use the label when present (`--labels trust`).
    #[default]
    Trust,
    /// Ignore labels; associate by NIS gating (`--labels ignore`).
    Ignore,
}

/// Association parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AssociationConfig {
    /// Label policy.
    pub labels: LabelPolicy,
    /// Gate probability for matching (chi-square 2 dof).
    pub gate_probability: f64,
    /// Sightings needed to confirm a tentative landmark (M).
    pub confirm_after: u32,
    /// First id given to confirmed landmarks.
    pub first_id: LandmarkId,
    /// Most tentative landmarks kept; the oldest is dropped for a new one, so that an
    /// input of endless unmatched observations costs O(max_tentative) per observation.
    #[serde(default = "default_max_tentative")]
    pub max_tentative: usize,
}

fn default_max_tentative() -> usize {
    1000
}

impl Default for AssociationConfig {
    fn default() -> Self {
        Self {
            labels: LabelPolicy::Trust,
            gate_probability: 0.99,
            confirm_after: 3,
            first_id: 1000,
            max_tentative: default_max_tentative(),
        }
    }
}

/// A mapped landmark as seen by one observation: innovation and its covariance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Landmark id.
    pub id: LandmarkId,
    /// Innovation nu.
    pub nu: Vector2<f64>,
    /// Innovation covariance S.
    pub s: Matrix2<f64>,
}

/// The decision for one observation.
#[derive(Clone, Debug, PartialEq)]
pub enum Association {
    /// Use the sensor label.
    Labelled(LandmarkId),
    /// Exactly one landmark in the gate.
    Matched {
        /// The landmark.
        id: LandmarkId,
        /// Its NIS.
        nis: f64,
    },
    /// Several landmarks in the gate: rejected.
    Ambiguous(Vec<LandmarkId>),
    /// Counted towards a tentative landmark, not yet confirmed.
    Tentative {
        /// Sightings so far.
        sightings: u32,
    },
    /// A tentative landmark just reached M sightings and is now `id`.
    Confirmed {
        /// The new landmark id.
        id: LandmarkId,
        /// Fused world position of its sightings.
        p: Vector2<f64>,
    },
}

#[derive(Clone, Debug)]
#[allow(non_snake_case)]
struct Tentative {
    p: Vector2<f64>,
    P: Matrix2<f64>,
    sightings: u32,
}

/// NIS-gating associator with tentative landmarks.
#[derive(Clone, Debug)]
pub struct Associator {
    cfg: AssociationConfig,
    gate: f64,
    tentative: Vec<Tentative>,
    next_id: LandmarkId,
}

impl Associator {
    /// An associator with `cfg`.
    pub fn new(cfg: AssociationConfig) -> Result<Self, GpfError> {
        if cfg.confirm_after == 0 {
            return Err(GpfError::Config("confirm_after must be at least 1".into()));
        }
        Ok(Self {
            gate: chi2_gate_2dof(cfg.gate_probability)?,
            next_id: cfg.first_id,
            cfg,
            tentative: Vec::new(),
        })
    }

    /// The gate value.
    pub fn gate(&self) -> f64 {
        self.gate
    }

    /// Number of tentative landmarks.
    pub fn tentative_count(&self) -> usize {
        self.tentative.len()
    }

    /// Decides what an observation is. `label` is the sensor's label, `candidates` the
    /// mapped landmarks' innovations, `world` the observed point and its covariance in
    /// world coordinates (used for tentative landmarks).
    #[allow(non_snake_case)]
    pub fn associate(
        &mut self,
        label: Option<LandmarkId>,
        candidates: &[Candidate],
        world: (Vector2<f64>, Matrix2<f64>),
    ) -> Result<Association, GpfError> {
        if let (LabelPolicy::Trust, Some(id)) = (self.cfg.labels, label) {
            return Ok(Association::Labelled(id));
        }
        let mut inside: Vec<(LandmarkId, f64)> = Vec::new();
        for c in candidates {
            let e = nis(&c.nu, &c.s)?;
            if e <= self.gate {
                inside.push((c.id, e));
            }
        }
        match inside.len() {
            1 => {
                return Ok(Association::Matched {
                    id: inside[0].0,
                    nis: inside[0].1,
                })
            }
            n if n > 1 => return Ok(Association::Ambiguous(inside.iter().map(|x| x.0).collect())),
            _ => {}
        }
        // tentative landmarks, compared in world coordinates
        let (p, P) = world;
        let mut hits: Vec<usize> = Vec::new();
        for (k, t) in self.tentative.iter().enumerate() {
            if nis(&(p - t.p), &(t.P + P))? <= self.gate {
                hits.push(k);
            }
        }
        match hits.len() {
            0 => {
                if self.tentative.len() >= self.cfg.max_tentative.max(1) {
                    self.tentative.remove(0);
                }
                self.tentative.push(Tentative { p, P, sightings: 1 });
                self.confirm_or_count(self.tentative.len() - 1)
            }
            1 => {
                let t = &mut self.tentative[hits[0]];
                // fuse the sighting (information-weighted mean)
                let S = t.P + P;
                let K = crate::linalg::solve2m(&S, &t.P)?.transpose();
                t.p += K * (p - t.p);
                t.P = crate::linalg::sym2(&((Matrix2::identity() - K) * t.P));
                t.sightings += 1;
                self.confirm_or_count(hits[0])
            }
            _ => Ok(Association::Ambiguous(Vec::new())),
        }
    }

    fn confirm_or_count(&mut self, k: usize) -> Result<Association, GpfError> {
        let s = self.tentative[k].sightings;
        if s >= self.cfg.confirm_after {
            let t = self.tentative.swap_remove(k);
            let id = self.next_id;
            self.next_id = self
                .next_id
                .checked_add(1)
                .ok_or_else(|| GpfError::Config("landmark id space exhausted".into()))?;
            Ok(Association::Confirmed { id, p: t.p })
        } else {
            Ok(Association::Tentative { sightings: s })
        }
    }
}

/// A candidate for a landmark known only by position `(p_l, P_l)` (for example from
/// the GPF's absolute map) seen from a vehicle at `(p_v, P_v)` with the global heading
/// of `obs`: eq. 2.30 linearised, `S = H_v P_v H_v^T + H_l P_l H_l^T + R`. Correlation
/// between the vehicle and landmark estimates is ignored.
#[allow(non_snake_case)]
pub fn range_bearing_candidate(
    id: LandmarkId,
    vehicle: (Vector2<f64>, Matrix2<f64>),
    landmark: (Vector2<f64>, Matrix2<f64>),
    obs: &crate::observation::VlmObservation,
) -> Option<Candidate> {
    let d = landmark.0 - vehicle.0;
    let q = d.norm_squared();
    if q < 1e-12 {
        return None;
    }
    let r = q.sqrt();
    let z_hat = Vector2::new(
        r,
        crate::observation::wrap_angle(d.y.atan2(d.x) - obs.heading),
    );
    let H_l = Matrix2::new(d.x / r, d.y / r, -d.y / q, d.x / q);
    let R = Matrix2::new(
        obs.sigma_range.powi(2),
        0.0,
        0.0,
        obs.global_bearing_variance(),
    );
    let s = H_l * (vehicle.1 + landmark.1) * H_l.transpose() + R;
    let mut nu = Vector2::new(obs.range, obs.bearing) - z_hat;
    nu.y = crate::observation::wrap_angle(nu.y);
    Some(Candidate {
        id,
        nu,
        s: crate::linalg::sym2(&s),
    })
}
