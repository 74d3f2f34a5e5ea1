//! Constraint formation for the GPF (thesis 4.7.1, 4.9.1, 4.10).
//!
//! A consistent ACRM map closes every loop of the map network: the vector sum of the
//! signed relative states around a loop is zero (eq. 4.32), written `C p_r = 0`
//! (eq. 4.33), two rows (x and y) per loop. Two loop rules are offered:
//! - [`LoopRule::Triangles`], the thesis's rule (6.4.3): every 3-loop among the
//!   sub-map's states. For a dense network this set is linearly dependent (a complete
//!   network on 6 landmarks has 20 triangles, 40 rows, rank 20), so `C P C^T` is
//!   singular; the projection handles this with a rank-revealing Cholesky.
//! - [`LoopRule::CycleBasis`]: the fundamental cycles of a spanning forest, exactly
//!   `E - V + c` independent loops, which also closes loops longer than three.
//!
//! Both give the same constrained map whenever the triangles span the cycle space (for
//! example a complete network); with holes (a 4-cycle without chords) only the cycle
//! basis constrains everything. External information (4.10.2) adds rows: a known
//! relative vector (eq. 4.49) or a known distance, linearised (eq. 3.17-3.18).

use std::collections::{HashMap, HashSet};

use nalgebra::{RowVector2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::GpfError;
use crate::network::{MapNetwork, SignedPath};
use crate::observation::LandmarkId;
use crate::rmf::RelativeState;

/// Which loops constrain the map.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LoopRule {
    /// All 3-loops (the thesis's rule, 6.4.3).
    Triangles,
    /// An independent cycle basis (fundamental cycles of a spanning forest).
    #[default]
    CycleBasis,
}

/// A loop of relative states, as signed local state indices (eq. 4.31).
#[derive(Clone, Debug, PartialEq)]
pub struct Loop {
    /// `(local state index, +1 or -1)`.
    pub terms: SignedPath,
}

/// External information about the relative map (thesis 4.10.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ExternalConstraint {
    /// `p_j - p_i = (x, y)` is known (eq. 4.49).
    KnownRelative {
        /// From landmark.
        i: LandmarkId,
        /// To landmark.
        j: LandmarkId,
        /// Known x component.
        x: f64,
        /// Known y component.
        y: f64,
    },
    /// `|p_j - p_i| = d` is known: a non-linear constraint, linearised (3.17-3.18).
    KnownDistance {
        /// From landmark.
        i: LandmarkId,
        /// To landmark.
        j: LandmarkId,
        /// Known distance [m].
        d: f64,
    },
}

/// One scalar row of `C x = b`, stored sparsely: each term is a 1x2 block on a state.
#[derive(Clone, Debug, PartialEq)]
pub struct ConstraintRow {
    /// `(local state index, 1x2 coefficient block)`.
    pub terms: Vec<(usize, RowVector2<f64>)>,
    /// Right-hand side b (for a linearised row, chosen so that `b - C x^-` is
    /// `b - C(x^-)` of eq. 3.17).
    pub b: f64,
}

/// The counts the thesis reports in Table 6.2, plus the rank actually used.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ConstraintCounts {
    /// Relative states in the sub-map.
    pub states: usize,
    /// Landmarks in the sub-map.
    pub landmarks: usize,
    /// Triangles (3-loops) present: the thesis's "possible constraints".
    pub possible_triangles: usize,
    /// Loops in the constraint equation (by the rule in use).
    pub loops_used: usize,
    /// External constraints.
    pub external: usize,
    /// Scalar rows of C.
    pub rows: usize,
    /// Independent rows kept by the rank-revealing factorisation (filled by projection).
    pub rank: usize,
    /// Landmarks that lie on at least one loop.
    pub landmarks_in_loops: Vec<LandmarkId>,
    /// States mentioned by at least one loop.
    pub constrained_states: usize,
}

/// All 3-loops among `states`: `a -> b -> c -> a` for each triangle with `a < b < c`.
pub fn triangles(states: &[RelativeState]) -> Vec<Loop> {
    let mut index: HashMap<(LandmarkId, LandmarkId), usize> = HashMap::new();
    let mut adj: HashMap<LandmarkId, Vec<LandmarkId>> = HashMap::new();
    for (k, s) in states.iter().enumerate() {
        index.insert((s.i.min(s.j), s.i.max(s.j)), k);
        adj.entry(s.i).or_default().push(s.j);
        adj.entry(s.j).or_default().push(s.i);
    }
    // signed term for traversing landmark u -> v
    let term = |u: LandmarkId, v: LandmarkId| -> Option<(usize, f64)> {
        let k = *index.get(&(u.min(v), u.max(v)))?;
        let s = &states[k];
        Some((k, if s.i == u { 1.0 } else { -1.0 }))
    };
    let mut loops = Vec::new();
    let mut keys: Vec<_> = index.keys().copied().collect();
    keys.sort_unstable();
    for (a, b) in keys {
        let Some(na) = adj.get(&a) else { continue };
        let mut cs: Vec<LandmarkId> = na.iter().copied().filter(|&c| c > b).collect();
        cs.sort_unstable();
        cs.dedup();
        for c in cs {
            if let (Some(t1), Some(t2), Some(t3)) = (term(a, b), term(b, c), term(c, a)) {
                loops.push(Loop {
                    terms: vec![t1, t2, t3],
                });
            }
        }
    }
    loops
}

/// The fundamental cycles of the network of `states` (built in the given order, which
/// reproduces the incremental forest of the RMF when `states` is the whole map).
pub fn cycle_basis(states: &[RelativeState]) -> Vec<Loop> {
    let net = MapNetwork::from_edges(states.iter().map(|s| (s.i, s.j)));
    net.fundamental_cycles()
        .into_iter()
        .map(|terms| Loop { terms })
        .collect()
}

/// The two rows (x and y) of the zero vector sum around each loop (eq. 4.32-4.33).
pub fn loop_rows(loops: &[Loop]) -> Vec<ConstraintRow> {
    let mut rows = Vec::with_capacity(2 * loops.len());
    for l in loops {
        for axis in 0..2 {
            let terms = l
                .terms
                .iter()
                .map(|&(k, s)| {
                    let mut c = RowVector2::zeros();
                    c[axis] = s;
                    (k, c)
                })
                .collect();
            rows.push(ConstraintRow { terms, b: 0.0 });
        }
    }
    rows
}

/// Signed local path from landmark `i` to `j`: the direct state if there is one, else
/// the path through the sub-map's spanning forest (the `T_(i,j)` of eq. 4.42).
fn path_between(
    states: &[RelativeState],
    net: &MapNetwork,
    i: LandmarkId,
    j: LandmarkId,
) -> Result<SignedPath, GpfError> {
    if let Some((k, s)) = states
        .iter()
        .enumerate()
        .find(|(_, s)| (s.i == i && s.j == j) || (s.i == j && s.j == i))
    {
        return Ok(vec![(k, if s.i == i { 1.0 } else { -1.0 })]);
    }
    for id in [i, j] {
        if !net.landmarks().contains(&id) {
            return Err(GpfError::UnknownLandmark(id));
        }
    }
    net.tree_path(&net.rooted(), i, j)
        .ok_or(GpfError::NotConnected(i, j))
}

/// Rows for external constraints, linearised about the current estimate `states`.
pub fn external_rows(
    states: &[RelativeState],
    externals: &[ExternalConstraint],
) -> Result<Vec<ConstraintRow>, GpfError> {
    if externals.is_empty() {
        return Ok(Vec::new());
    }
    let net = MapNetwork::from_edges(states.iter().map(|s| (s.i, s.j)));
    let mut rows = Vec::new();
    for ext in externals {
        match *ext {
            ExternalConstraint::KnownRelative { i, j, x, y } => {
                if !(x.is_finite() && y.is_finite()) {
                    return Err(GpfError::Config(format!(
                        "known relative {i}-{j} is not finite"
                    )));
                }
                let path = path_between(states, &net, i, j)?;
                // eq. 4.49: T p_r = v, two rows
                for (axis, v) in [x, y].into_iter().enumerate() {
                    let terms = path
                        .iter()
                        .map(|&(k, s)| {
                            let mut c = RowVector2::zeros();
                            c[axis] = s;
                            (k, c)
                        })
                        .collect();
                    rows.push(ConstraintRow { terms, b: v });
                }
            }
            ExternalConstraint::KnownDistance { i, j, d } => {
                if !(d.is_finite() && d > 0.0) {
                    return Err(GpfError::Config(format!(
                        "known distance {i}-{j} must be positive, got {d}"
                    )));
                }
                let path = path_between(states, &net, i, j)?;
                let v: Vector2<f64> = path.iter().map(|&(k, s)| states[k].p_r * s).sum();
                let n = v.norm();
                if n < 1e-9 {
                    return Err(GpfError::Numerical(format!(
                        "cannot linearise distance {i}-{j} about a zero vector"
                    )));
                }
                // eq. 3.17-3.18: C(x) = |T x|, grad C = (T x)^T / |T x| T. Since
                // grad C x^- = C(x^-) here, b = d gives b - grad C x^- = d - C(x^-).
                let u = (v / n).transpose();
                rows.push(ConstraintRow {
                    terms: path.iter().map(|&(k, s)| (k, u * s)).collect(),
                    b: d,
                });
            }
        }
    }
    Ok(rows)
}

/// The loops for `rule` and the Table 6.2 counts (rank filled in later).
pub fn form_loops(states: &[RelativeState], rule: LoopRule) -> (Vec<Loop>, ConstraintCounts) {
    let tri = triangles(states);
    let possible_triangles = tri.len();
    let loops = match rule {
        LoopRule::Triangles => tri,
        LoopRule::CycleBasis => cycle_basis(states),
    };
    let mut lm: HashSet<LandmarkId> = HashSet::new();
    for s in states {
        lm.insert(s.i);
        lm.insert(s.j);
    }
    let mut in_loops: HashSet<LandmarkId> = HashSet::new();
    let mut constrained: HashSet<usize> = HashSet::new();
    for l in &loops {
        for &(k, _) in &l.terms {
            constrained.insert(k);
            in_loops.insert(states[k].i);
            in_loops.insert(states[k].j);
        }
    }
    let mut landmarks_in_loops: Vec<_> = in_loops.into_iter().collect();
    landmarks_in_loops.sort_unstable();
    let counts = ConstraintCounts {
        states: states.len(),
        landmarks: lm.len(),
        possible_triangles,
        loops_used: loops.len(),
        external: 0,
        rows: 2 * loops.len(),
        rank: 0,
        landmarks_in_loops,
        constrained_states: constrained.len(),
    };
    (loops, counts)
}
