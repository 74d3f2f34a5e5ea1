//! The absolute map deduced from a constrained relative map (thesis 4.8.5, 1.5.2) and
//! the vehicle fix from current VLM observations (1.7.2, 6.4.5).
//!
//! From a seed landmark s with position `p_s` and covariance `P_ss` (from the mission,
//! or by default the first landmark seen), each landmark n is reached along a spanning
//! tree of the constrained map: `p_n = p_s + T_(s,n) p_rc` (4.25) and
//! `P_nn = P_ss + T_(s,n) P_rc T_(s,n)^T` (4.42); cross-covariances follow the same
//! way, `P_nm = P_ss + T_(s,n) P_rc T_(s,m)^T`. Because `p_rc` is consistent, the result
//! does not depend on the tree (tested with breadth-first and depth-first trees).

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::GpfError;
use crate::linalg::{cov4, solve2m, symmetrise};
use crate::network::SignedPath;
use crate::observation::{LandmarkId, VlmObservation};
use crate::projection::ConstrainedMap;

/// The seeding landmark and its absolute position (1.5.2).
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(non_snake_case)]
pub struct Seed {
    /// The seed landmark.
    pub landmark: LandmarkId,
    /// Its absolute position p_s.
    pub p: Vector2<f64>,
    /// Its covariance P_ss.
    pub P: Matrix2<f64>,
}

/// How the spanning tree of the constrained map is grown from the seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Traversal {
    /// Breadth first (shortest paths in edges).
    #[default]
    BreadthFirst,
    /// Depth first (long paths; used to show path independence).
    DepthFirst,
}

/// One landmark of an absolute map.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AbsoluteLandmark {
    /// Landmark id.
    pub id: LandmarkId,
    /// x [m].
    pub x: f64,
    /// y [m].
    pub y: f64,
    /// Covariance, row-major.
    pub cov: [f64; 4],
}

/// An absolute map with its joint covariance.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AbsoluteMap {
    /// The seed landmark.
    pub seed: LandmarkId,
    /// Landmarks reached from the seed.
    pub landmarks: Vec<AbsoluteLandmark>,
    /// Landmarks of the sub-map not connected to the seed.
    pub unreachable: Vec<LandmarkId>,
    /// Joint covariance of `landmarks` (2N x 2N), in the same order.
    #[serde(skip)]
    pub joint: DMatrix<f64>,
}

/// A vehicle position fix from VLM observations of mapped landmarks.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VehicleFix {
    /// Time [s].
    pub t: f64,
    /// x [m].
    pub x: f64,
    /// y [m].
    pub y: f64,
    /// Covariance, row-major.
    pub cov: [f64; 4],
    /// Observations used.
    pub used: usize,
}

/// One observation's contribution to a vehicle fix: landmark slot, fix, its sensor
/// covariance, its heading derivative, and the observation.
type FixTerm<'a> = (
    usize,
    Vector2<f64>,
    Matrix2<f64>,
    Vector2<f64>,
    &'a VlmObservation,
);

impl AbsoluteMap {
    /// Deduces the absolute map from `cm` and `seed` along a spanning tree grown by
    /// `traversal` (eq. 4.25, 4.42).
    pub fn from_constrained(
        cm: &ConstrainedMap,
        seed: &Seed,
        traversal: Traversal,
    ) -> Result<Self, GpfError> {
        if !(seed.p.iter().all(|v| v.is_finite()) && seed.P.iter().all(|v| v.is_finite())) {
            return Err(GpfError::Config("seed is not finite".into()));
        }
        let mut adj: HashMap<LandmarkId, Vec<(LandmarkId, usize, f64)>> = HashMap::new();
        let mut order: Vec<LandmarkId> = Vec::new();
        for (k, s) in cm.states.iter().enumerate() {
            for id in [s.i, s.j] {
                if let std::collections::hash_map::Entry::Vacant(e) = adj.entry(id) {
                    order.push(id);
                    e.insert(Vec::new());
                }
            }
            // from i to j adds +p_r(i,j); from j to i adds -p_r(i,j)
            adj.entry(s.i).or_default().push((s.j, k, 1.0));
            adj.entry(s.j).or_default().push((s.i, k, -1.0));
        }
        let mut paths: Vec<(LandmarkId, SignedPath)> = vec![(seed.landmark, Vec::new())];
        let mut seen: HashMap<LandmarkId, usize> = HashMap::from([(seed.landmark, 0)]);
        let mut frontier = std::collections::VecDeque::from([seed.landmark]);
        while let Some(a) = match traversal {
            Traversal::BreadthFirst => frontier.pop_front(),
            Traversal::DepthFirst => frontier.pop_back(),
        } {
            let pa = paths[seen[&a]].1.clone();
            for &(b, k, s) in adj.get(&a).map(Vec::as_slice).unwrap_or(&[]) {
                if seen.contains_key(&b) {
                    continue;
                }
                let mut pb = pa.clone();
                pb.push((k, s));
                seen.insert(b, paths.len());
                paths.push((b, pb));
                frontier.push_back(b);
            }
        }
        let unreachable: Vec<LandmarkId> = order
            .iter()
            .copied()
            .filter(|id| !seen.contains_key(id))
            .collect();
        let n = paths.len();
        let mut joint = DMatrix::zeros(2 * n, 2 * n);
        let mut landmarks = Vec::with_capacity(n);
        for (a, (id, ta)) in paths.iter().enumerate() {
            // eq. 4.25
            let p: Vector2<f64> = seed.p
                + ta.iter()
                    .map(|&(k, s)| cm.p_rc[k] * s)
                    .sum::<Vector2<f64>>();
            for (b, (_, tb)) in paths.iter().enumerate().skip(a) {
                // eq. 4.42 (and its cross-covariance form)
                let mut c = seed.P;
                for &(k, s) in ta {
                    for &(l, t) in tb {
                        c += cm.P_rc_block(k, l) * (s * t);
                    }
                }
                joint.fixed_view_mut::<2, 2>(2 * a, 2 * b).copy_from(&c);
                joint
                    .fixed_view_mut::<2, 2>(2 * b, 2 * a)
                    .copy_from(&c.transpose());
            }
            let cov = joint.fixed_view::<2, 2>(2 * a, 2 * a).into_owned();
            landmarks.push(AbsoluteLandmark {
                id: *id,
                x: p.x,
                y: p.y,
                cov: cov4(&crate::linalg::sym2(&cov)),
            });
        }
        symmetrise(&mut joint);
        Ok(Self {
            seed: seed.landmark,
            landmarks,
            unreachable,
            joint,
        })
    }

    /// Position and covariance of landmark `id`.
    pub fn get(&self, id: LandmarkId) -> Option<(Vector2<f64>, Matrix2<f64>)> {
        let a = self.landmarks.iter().position(|l| l.id == id)?;
        let l = &self.landmarks[a];
        Some((
            Vector2::new(l.x, l.y),
            self.joint.fixed_view::<2, 2>(2 * a, 2 * a).into_owned(),
        ))
    }

    /// The vehicle position from simultaneous VLM observations `obs` of mapped
    /// landmarks (observations of unmapped landmarks are skipped), by generalised least
    /// squares over the stacked fixes `x_v = p_n - r [cos theta, sin theta]`, whose
    /// errors are correlated through the map (`joint`) and through a shared heading.
    /// Returns `None` when no observed landmark is mapped.
    #[allow(non_snake_case)]
    pub fn vehicle_fix(
        &self,
        t: f64,
        obs: &[(LandmarkId, VlmObservation)],
    ) -> Result<Option<VehicleFix>, GpfError> {
        let mut used: Vec<FixTerm<'_>> = Vec::new();
        for (id, o) in obs {
            o.validate()?;
            let Some(a) = self.landmarks.iter().position(|l| l.id == *id) else {
                continue;
            };
            let l = &self.landmarks[a];
            let th = o.global_bearing();
            let (s, c) = th.sin_cos();
            let y = Vector2::new(l.x - o.range * c, l.y - o.range * s);
            // Jacobian of r [cos th, sin th] w.r.t. (r, th)
            let J = Matrix2::new(c, -o.range * s, s, o.range * c);
            let R = Matrix2::new(o.sigma_range.powi(2), 0.0, 0.0, o.global_bearing_variance());
            let g = Vector2::new(-o.range * s, o.range * c); // d/d psi
            used.push((a, y, J * R * J.transpose(), g, o));
        }
        if used.is_empty() {
            return Ok(None);
        }
        let m = used.len();
        let mut Sigma = DMatrix::<f64>::zeros(2 * m, 2 * m);
        let mut ys = DVector::<f64>::zeros(2 * m);
        for (u, (a, y, Ru, gu, ou)) in used.iter().enumerate() {
            ys[2 * u] = y.x;
            ys[2 * u + 1] = y.y;
            for (v, (b, _, _, gv, ov)) in used.iter().enumerate() {
                let mut blk = self.joint.fixed_view::<2, 2>(2 * a, 2 * b).into_owned();
                if u == v {
                    blk += Ru;
                } else if ou.heading_stamp == ov.heading_stamp {
                    blk += gu * gv.transpose() * (ou.sigma_heading * ov.sigma_heading);
                }
                Sigma.fixed_view_mut::<2, 2>(2 * u, 2 * v).copy_from(&blk);
            }
        }
        symmetrise(&mut Sigma);
        let chol = Sigma.cholesky().ok_or_else(|| {
            GpfError::Numerical("vehicle fix covariance not positive definite".into())
        })?;
        let A = DMatrix::from_fn(2 * m, 2, |r, c| if r % 2 == c { 1.0 } else { 0.0 });
        let X = chol.solve(&A); // Sigma^-1 A
        let M = A.transpose() * &X; // A^T Sigma^-1 A (information)
        let M2 = Matrix2::new(M[(0, 0)], M[(0, 1)], M[(1, 0)], M[(1, 1)]);
        let rhs = X.transpose() * ys; // A^T Sigma^-1 y
        let cov = solve2m(&M2, &Matrix2::identity())?;
        let x = cov * Vector2::new(rhs[0], rhs[1]);
        Ok(Some(VehicleFix {
            t,
            x: x.x,
            y: x.y,
            cov: cov4(&crate::linalg::sym2(&cov)),
            used: m,
        }))
    }
}
