//! The geometric projection (thesis 4.7.3): the constrained estimator of chapter 3
//! applied to a relative (sub-)map.
//!
//! ```text
//! p_rc = p_r + K (b - C p_r)                      (4.34)
//! P_rc = (I - K C) P_r (I - K C)^T                (4.35) = P_r - K Sigma K^T (4.37)
//! K    = P_r C^T (C P_r C^T)^-1                   (4.36), Sigma = C P_r C^T (4.38)
//! ```
//!
//! `P_r` is block diagonal, so `Sigma` is formed as a sum over the 2x2 blocks, touching
//! only the rows that mention each state. `Sigma` is factorised by Cholesky; no inverse
//! is formed. When the rows of C are linearly dependent (the triangle rule on a dense
//! network) `Sigma` is singular: a rank-revealing pass (Cholesky in row order, a row
//! whose pivot falls below `rank_tol` times its diagonal is dropped) keeps a maximal
//! independent subset. Dropped rows of consistent constraints are implied by the kept
//! ones, so the constrained map is unchanged; any residual they still show is reported.

use nalgebra::{DMatrix, DVector, Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::constraints::{
    external_rows, form_loops, loop_rows, ConstraintCounts, ConstraintRow, ExternalConstraint,
    LoopRule,
};
use crate::error::GpfError;
use crate::linalg::{cov4, solve2m, sym2, symmetrise};
use crate::observation::LandmarkId;
use crate::rmf::{RelativeState, Rmf};

/// Default relative pivot tolerance of the rank-revealing factorisation.
pub const DEFAULT_RANK_TOL: f64 = 1e-9;

/// A constrained relative (sub-)map.
#[derive(Clone, Debug)]
#[allow(non_snake_case)]
pub struct ConstrainedMap {
    /// The unconstrained sub-map `p_r^(-)`, `P_r^(-)` (eq. 4.46), in local order.
    pub states: Vec<RelativeState>,
    /// Constrained estimates `p_rc`, one per local state.
    pub p_rc: Vec<Vector2<f64>>,
    /// Full constrained covariance `P_rc` (2n x 2n; the projection correlates states).
    pub P_rc: DMatrix<f64>,
    /// Table 6.2 counts and the rank used.
    pub counts: ConstraintCounts,
    /// Largest |C p_rc - b| over all rows, kept or dropped (loop sums after projection).
    pub max_residual: f64,
}

/// Serializable view of one state before and after projection.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedStateOut {
    /// Start landmark.
    pub i: LandmarkId,
    /// End landmark.
    pub j: LandmarkId,
    /// Unconstrained x.
    pub x: f64,
    /// Unconstrained y.
    pub y: f64,
    /// Unconstrained covariance, row-major.
    pub cov: [f64; 4],
    /// After projection.
    pub constrained: ConstrainedPart,
}

/// The constrained estimate of one state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedPart {
    /// Constrained x.
    pub x: f64,
    /// Constrained y.
    pub y: f64,
    /// Constrained covariance block, row-major.
    pub cov: [f64; 4],
}

impl ConstrainedMap {
    /// The 2x2 block (k, l) of `P_rc`.
    #[allow(non_snake_case)]
    pub fn P_rc_block(&self, k: usize, l: usize) -> Matrix2<f64> {
        self.P_rc.fixed_view::<2, 2>(2 * k, 2 * l).into_owned()
    }

    /// Local index of the state between `a` and `b`, with the sign that orients it
    /// from `a` to `b`.
    pub fn find(&self, a: LandmarkId, b: LandmarkId) -> Option<(usize, f64)> {
        self.states.iter().enumerate().find_map(|(k, s)| {
            if s.i == a && s.j == b {
                Some((k, 1.0))
            } else if s.i == b && s.j == a {
                Some((k, -1.0))
            } else {
                None
            }
        })
    }

    /// Every state, unconstrained and constrained, for output.
    pub fn output(&self) -> Vec<ConstrainedStateOut> {
        self.states
            .iter()
            .enumerate()
            .map(|(k, s)| ConstrainedStateOut {
                i: s.i,
                j: s.j,
                x: s.p_r.x,
                y: s.p_r.y,
                cov: cov4(&s.P_r),
                constrained: ConstrainedPart {
                    x: self.p_rc[k].x,
                    y: self.p_rc[k].y,
                    cov: cov4(&self.P_rc_block(k, k)),
                },
            })
            .collect()
    }
}

/// Projects the sub-map of `rmf` on the landmarks `landmarks` (`None`: the whole map)
/// onto the loop constraints of `rule` plus `externals` (4.9.3, 4.43-4.46).
pub fn project_submap(
    rmf: &Rmf,
    landmarks: Option<&[LandmarkId]>,
    rule: LoopRule,
    externals: &[ExternalConstraint],
    rank_tol: f64,
) -> Result<ConstrainedMap, GpfError> {
    let states: Vec<RelativeState> = rmf
        .submap(landmarks)
        .into_iter()
        .map(|k| rmf.states()[k])
        .collect();
    let (loops, mut counts) = form_loops(&states, rule);
    let mut rows = loop_rows(&loops);
    let ext = external_rows(&states, externals)?;
    counts.external = externals.len();
    rows.extend(ext);
    counts.rows = rows.len();
    if rule == LoopRule::CycleBasis && externals.is_empty() {
        // the cycle basis spans the whole cycle space: the fast, equivalent path
        match project_cycle_space(states.clone(), &rows, counts.clone()) {
            Ok(cm) => return Ok(cm),
            Err(GpfError::Numerical(_)) => {} // fall back to the general solve
            Err(e) => return Err(e),
        }
    }
    project(states, &rows, counts, rank_tol)
}

/// The projection (eq. 4.34-4.37) when C is an independent basis of the network's
/// whole cycle space and there are no external constraints, computed in landmark
/// coordinates.
///
/// Then `{p : C p = 0}` is exactly the range of the incidence map `A x = (x_j - x_i)`
/// over landmark positions x (one landmark per component held at the origin, since
/// only differences are observable). The projection (4.34) is the `P_r^-1`-weighted
/// least-squares point of that subspace, so `p_rc = A x^`, with
/// `x^ = (A^T P_r^-1 A)^-1 A^T P_r^-1 p_r`, and (4.35) becomes
/// `P_rc = A (A^T P_r^-1 A)^-1 A^T`. `A^T P_r^-1 A` is the sparse 2(V-c) information
/// matrix of the landmarks, assembled from the 2x2 blocks of the block-diagonal
/// `P_r`; it is factorised by Cholesky. This costs O(V^3) instead of the
/// O(R^2 n + n^2 R) of forming `P_rc` through `C P_r C^T` with R = 2(E - V + c) rows,
/// which is what makes a 100-landmark sub-map take milliseconds. The result is the same
/// map (tested against [`project`]).
#[allow(non_snake_case)]
pub fn project_cycle_space(
    states: Vec<RelativeState>,
    rows: &[ConstraintRow],
    mut counts: ConstraintCounts,
) -> Result<ConstrainedMap, GpfError> {
    let n = states.len();
    // landmarks in first-seen order, and their adjacency
    let mut index: std::collections::HashMap<LandmarkId, usize> = std::collections::HashMap::new();
    let mut ends: Vec<(usize, usize)> = Vec::with_capacity(n);
    for s in &states {
        let mut slot = |id: LandmarkId| {
            let next = index.len();
            *index.entry(id).or_insert(next)
        };
        let (a, b) = (slot(s.i), slot(s.j));
        ends.push((a, b));
    }
    let v = index.len();
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); v];
    for &(a, b) in &ends {
        adj[a].push(b);
        adj[b].push(a);
    }
    // one gauge landmark per component (the first seen) stays at the origin; the
    // others get unknowns
    let mut unknown: Vec<Option<usize>> = vec![None; v];
    let mut seen = vec![false; v];
    let mut m = 0usize;
    for root in 0..v {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let mut stack = vec![root];
        while let Some(a) = stack.pop() {
            for &b in &adj[a] {
                if !seen[b] {
                    seen[b] = true;
                    unknown[b] = Some(m);
                    m += 1;
                    stack.push(b);
                }
            }
        }
    }
    // information matrix J = A^T P_r^-1 A and vector g = A^T P_r^-1 p_r
    let mut J = DMatrix::<f64>::zeros(2 * m, 2 * m);
    let mut g = DVector::<f64>::zeros(2 * m);
    for (s, &(a, b)) in states.iter().zip(&ends) {
        let W = solve2m(&s.P_r, &Matrix2::identity())
            .map_err(|_| GpfError::Numerical("a relative state covariance is singular".into()))?;
        let W = sym2(&W);
        let wz = W * s.p_r;
        let (ua, ub) = (unknown[a], unknown[b]);
        if let Some(ub) = ub {
            let mut blk = J.fixed_view_mut::<2, 2>(2 * ub, 2 * ub);
            blk += W;
            g[2 * ub] += wz.x;
            g[2 * ub + 1] += wz.y;
        }
        if let Some(ua) = ua {
            let mut blk = J.fixed_view_mut::<2, 2>(2 * ua, 2 * ua);
            blk += W;
            g[2 * ua] -= wz.x;
            g[2 * ua + 1] -= wz.y;
        }
        if let (Some(ua), Some(ub)) = (ua, ub) {
            let mut blk = J.fixed_view_mut::<2, 2>(2 * ua, 2 * ub);
            blk -= W;
            let mut blk = J.fixed_view_mut::<2, 2>(2 * ub, 2 * ua);
            blk -= W;
        }
    }
    let (x, S) = if m > 0 {
        let chol = J.cholesky().ok_or_else(|| {
            GpfError::Numerical("the landmark information matrix is not positive definite".into())
        })?;
        let x = chol.solve(&g);
        let S = inverse_from_cholesky(&chol.l());
        (x, S)
    } else {
        (DVector::zeros(0), DMatrix::zeros(0, 0))
    };
    let pos =
        |a: usize| unknown[a].map_or_else(Vector2::zeros, |u| Vector2::new(x[2 * u], x[2 * u + 1]));
    // eq. 4.34 in landmark coordinates: p_rc = x_j - x_i
    let p_rc: Vec<Vector2<f64>> = ends.iter().map(|&(a, b)| pos(b) - pos(a)).collect();
    // eq. 4.35: P_rc(k, l) = D_k S D_l^T, D_k = e_j - e_i, entry by entry on the
    // column-major storage (written exactly symmetric: no symmetrisation needed)
    let (s2, n2) = (2 * m, 2 * n);
    let ss = S.as_slice();
    let idx: Vec<[Option<usize>; 2]> = ends
        .iter()
        .map(|&(a, b)| [unknown[a], unknown[b]])
        .collect();
    // S entry (2p + u, 2q + v), zero for a gauge landmark
    let sv = |p: Option<usize>, u: usize, q: Option<usize>, v: usize| -> f64 {
        match (p, q) {
            (Some(p), Some(q)) => ss[(2 * p + u) + (2 * q + v) * s2],
            _ => 0.0,
        }
    };
    let mut P_rc = DMatrix::<f64>::zeros(n2, n2);
    {
        let pr = P_rc.as_mut_slice();
        for (l, &[la, lb]) in idx.iter().enumerate() {
            for (k, &[ka, kb]) in idx.iter().enumerate().take(l + 1) {
                for u in 0..2 {
                    for v in 0..2 {
                        if k == l && v < u {
                            continue;
                        }
                        let val = sv(kb, u, lb, v) - sv(kb, u, la, v) - sv(ka, u, lb, v)
                            + sv(ka, u, la, v);
                        let (r, c) = (2 * k + u, 2 * l + v);
                        pr[r + c * n2] = val;
                        pr[c + r * n2] = val;
                    }
                }
            }
        }
    }
    // fundamental cycles are independent: every row is kept
    counts.rank = rows.len();
    let max_residual = rows
        .iter()
        .map(|r| (r.b - r.terms.iter().map(|(k, c)| (c * p_rc[*k])[0]).sum::<f64>()).abs())
        .fold(0.0, f64::max);
    Ok(ConstrainedMap {
        states,
        p_rc,
        P_rc,
        counts,
        max_residual,
    })
}

/// The projection itself (eq. 4.34-4.38) on explicit rows.
#[allow(non_snake_case)]
pub fn project(
    states: Vec<RelativeState>,
    rows: &[ConstraintRow],
    mut counts: ConstraintCounts,
    rank_tol: f64,
) -> Result<ConstrainedMap, GpfError> {
    let n = states.len();
    for r in rows {
        if let Some(&(k, _)) = r.terms.iter().find(|(k, _)| *k >= n) {
            return Err(GpfError::Config(format!(
                "constraint row refers to state {k} of a {n}-state sub-map"
            )));
        }
    }
    // residual b - C p_r of every row
    let residual = |p: &[Vector2<f64>], r: &ConstraintRow| -> f64 {
        r.b - r.terms.iter().map(|(k, c)| (c * p[*k])[0]).sum::<f64>()
    };
    let p_r: Vec<Vector2<f64>> = states.iter().map(|s| s.p_r).collect();
    let mut P = DMatrix::zeros(2 * n, 2 * n);
    for (k, s) in states.iter().enumerate() {
        P.fixed_view_mut::<2, 2>(2 * k, 2 * k).copy_from(&s.P_r);
    }
    if rows.is_empty() || n == 0 {
        counts.rank = 0;
        return Ok(ConstrainedMap {
            states,
            p_rc: p_r,
            P_rc: P,
            counts,
            max_residual: 0.0,
        });
    }
    let m = rows.len();
    // per state: the rows that mention it, with their 1x2 coefficient
    let mut incidence: Vec<Vec<(usize, nalgebra::RowVector2<f64>)>> = vec![Vec::new(); n];
    for (a, r) in rows.iter().enumerate() {
        for &(k, c) in &r.terms {
            incidence[k].push((a, c));
        }
    }
    // eq. 4.38: Sigma = C P_r C^T = sum over blocks k of C_k P_r(k) C_k^T
    let mut sigma = DMatrix::<f64>::zeros(m, m);
    for (k, inc) in incidence.iter().enumerate() {
        let pk = states[k].P_r;
        for &(a, ca) in inc {
            let cap = ca * pk;
            for &(b, cb) in inc {
                sigma[(a, b)] += (cap * cb.transpose())[0];
            }
        }
    }
    // rank-revealing Cholesky in row order: keep a maximal independent set of rows
    let keep = independent_rows(&sigma, rank_tol);
    let r = keep.len();
    counts.rank = r;
    if r == 0 {
        return Err(GpfError::Numerical(
            "every constraint row is degenerate (zero C P C^T)".into(),
        ));
    }
    let sigma_k = DMatrix::from_fn(r, r, |x, y| sigma[(keep[x], keep[y])]);
    let chol = sigma_k.cholesky().ok_or_else(|| {
        GpfError::Numerical("C P C^T of the independent rows is not positive definite".into())
    })?;
    // eq. 4.34 with K = P C^T Sigma^-1 (4.36): p_rc = p_r + P C^T lambda,
    // lambda = Sigma^-1 (b - C p_r) by a Cholesky solve
    let innov = DVector::from_iterator(r, keep.iter().map(|&a| residual(&p_r, &rows[a])));
    let lambda = chol.solve(&innov);
    let mut p_rc = p_r.clone();
    for (x, &a) in keep.iter().enumerate() {
        for &(k, c) in &rows[a].terms {
            p_rc[k] += states[k].P_r * c.transpose() * lambda[x];
        }
    }
    // eq. 4.37: P_rc = P_r - K Sigma K^T = P_r - U^T Sigma^-1 U, U = C P_r (r x 2n)
    let mut U = DMatrix::<f64>::zeros(r, 2 * n);
    for (x, &a) in keep.iter().enumerate() {
        for &(k, c) in &rows[a].terms {
            let blk = c * states[k].P_r;
            U[(x, 2 * k)] += blk[0];
            U[(x, 2 * k + 1)] += blk[1];
        }
    }
    let Y = chol.solve(&U);
    let mut P_rc = P;
    P_rc.gemm_tr(-1.0, &U, &Y, 1.0);
    symmetrise(&mut P_rc);
    let max_residual = rows
        .iter()
        .map(|row| residual(&p_rc, row).abs())
        .fold(0.0, f64::max);
    Ok(ConstrainedMap {
        states,
        p_rc,
        P_rc,
        counts,
        max_residual,
    })
}

/// The landmark covariance `S = J^-1` from the Cholesky factor `L` of `J = L L^T`:
/// `W = L^-1` by forward substitution (lower triangular, so each column starts at its
/// diagonal), then `S = W^T W` (upper half, mirrored): m^3/3 operations instead of the
/// 2 m^3 of two triangular solves against the identity.
fn inverse_from_cholesky(l: &DMatrix<f64>) -> DMatrix<f64> {
    let m = l.nrows();
    // column-major storage: lt's column i is L's row i, contiguous
    let lt = l.transpose();
    let lt = lt.as_slice();
    let mut w = vec![0.0_f64; m * m];
    for j in 0..m {
        let col = j * m;
        w[col + j] = 1.0 / lt[j * m + j];
        for i in j + 1..m {
            let row = &lt[i * m + j..i * m + i]; // L[i, j..i]
            let acc: f64 = row
                .iter()
                .zip(&w[col + j..col + i])
                .map(|(a, b)| a * b)
                .sum();
            w[col + i] = -acc / lt[i * m + i];
        }
    }
    let mut s = DMatrix::<f64>::zeros(m, m);
    for a in 0..m {
        for b in a..m {
            // W[k, a] = 0 for k < a, so the sum starts at k = b
            let acc: f64 = w[a * m + b..(a + 1) * m]
                .iter()
                .zip(&w[b * m + b..(b + 1) * m])
                .map(|(x, y)| x * y)
                .sum();
            s[(a, b)] = acc;
            s[(b, a)] = acc;
        }
    }
    s
}

/// Indices of a maximal linearly independent set of rows of the psd matrix `sigma`,
/// chosen greedily in row order by an incremental Cholesky factorisation: row a is kept
/// if its pivot `sigma_aa - |l_a|^2` exceeds `tol * sigma_aa`.
fn independent_rows(sigma: &DMatrix<f64>, tol: f64) -> Vec<usize> {
    let m = sigma.nrows();
    let mut keep: Vec<usize> = Vec::new();
    let mut l_rows: Vec<Vec<f64>> = Vec::new(); // rows of the lower factor L
    for a in 0..m {
        let d = sigma[(a, a)];
        if d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        // forward substitution: L l = sigma[keep, a]
        let mut l = Vec::with_capacity(keep.len());
        for (x, &kx) in keep.iter().enumerate() {
            let mut v = sigma[(kx, a)];
            for (y, ly) in l.iter().enumerate() {
                v -= l_rows[x][y] * ly;
            }
            l.push(v / l_rows[x][x]);
        }
        let pivot2 = d - l.iter().map(|v| v * v).sum::<f64>();
        if pivot2 > tol * d {
            l.push(pivot2.sqrt());
            l_rows.push(l);
            keep.push(a);
        }
    }
    keep
}
