//! Small numerical helpers shared by the filters: symmetric 2x2 solves by Cholesky,
//! symmetrisation, and the chi-square gate for two degrees of freedom.

use nalgebra::{DMatrix, Matrix2, Vector2};

use crate::error::GpfError;

/// Solves `S x = b` for a symmetric positive definite 2x2 `S` by Cholesky.
pub fn solve2(s: &Matrix2<f64>, b: &Vector2<f64>) -> Result<Vector2<f64>, GpfError> {
    let chol = s
        .cholesky()
        .ok_or_else(|| GpfError::Numerical(format!("2x2 matrix not positive definite: {s}")))?;
    Ok(chol.solve(b))
}

/// Solves `S X = B` (B 2x2) for a symmetric positive definite `S`.
pub fn solve2m(s: &Matrix2<f64>, b: &Matrix2<f64>) -> Result<Matrix2<f64>, GpfError> {
    let chol = s
        .cholesky()
        .ok_or_else(|| GpfError::Numerical(format!("2x2 matrix not positive definite: {s}")))?;
    Ok(chol.solve(b))
}

/// Normalised innovation squared nu^T S^-1 nu (thesis 2.7), by a Cholesky solve.
pub fn nis(nu: &Vector2<f64>, s: &Matrix2<f64>) -> Result<f64, GpfError> {
    Ok(nu.dot(&solve2(s, nu)?))
}

/// The chi-square quantile for 2 degrees of freedom at probability `p`: exactly
/// `-2 ln(1 - p)`, so no table is needed (for example 9.21 at p = 0.99).
pub fn chi2_gate_2dof(p: f64) -> Result<f64, GpfError> {
    if !(p > 0.0 && p < 1.0) {
        return Err(GpfError::Config(format!(
            "gate probability {p} not in (0, 1)"
        )));
    }
    Ok(-2.0 * (1.0 - p).ln())
}

/// Replaces `m` by `(m + m^T) / 2`.
pub fn symmetrise(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    for i in 0..n {
        for j in (i + 1)..n {
            let a = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = a;
            m[(j, i)] = a;
        }
    }
}

/// `(m + m^T) / 2` for a 2x2 block.
pub fn sym2(m: &Matrix2<f64>) -> Matrix2<f64> {
    0.5 * (m + m.transpose())
}

/// The four entries of a 2x2 matrix, row-major, as the JSON output carries them.
pub fn cov4(m: &Matrix2<f64>) -> [f64; 4] {
    [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]
}
