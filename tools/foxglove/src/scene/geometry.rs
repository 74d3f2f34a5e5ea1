//! Small geometry for the scene: yaw quaternions, 1-sigma ellipses of
//! 2x2 covariances, Foxglove times. Pure functions, no JSON.

/// A rotation of `yaw` radians about +z, as (x, y, z, w).
pub fn yaw_quaternion(yaw: f64) -> [f64; 4] {
    let h = if yaw.is_finite() { yaw / 2.0 } else { 0.0 };
    [0.0, 0.0, h.sin(), h.cos()]
}

/// Nanoseconds since the epoch as Foxglove's `{sec, nsec}`.
pub fn split_ns(ns: u64) -> (u64, u32) {
    (ns / 1_000_000_000, (ns % 1_000_000_000) as u32)
}

/// Points (relative to the centre) on the 1-sigma ellipse of the row-major
/// covariance `cov` = [xx, xy, yx, yy]: the axes are the eigenvectors, the
/// semi-axes the square roots of the eigenvalues. `None` for a covariance
/// that is not finite, or not symmetric positive semi-definite.
pub fn sigma_ellipse(cov: [f64; 4], n: usize) -> Option<Vec<[f64; 2]>> {
    let [a, b1, b2, d] = cov;
    if !cov.iter().all(|v| v.is_finite()) {
        return None;
    }
    let b = (b1 + b2) / 2.0;
    // Eigenvalues of [[a, b], [b, d]].
    let mean = (a + d) / 2.0;
    let r = (((a - d) / 2.0).powi(2) + b * b).sqrt();
    let (l1, l2) = (mean + r, mean - r);
    if l2 < -1e-12 * l1.abs().max(1.0) {
        return None;
    }
    let theta = 0.5 * (2.0 * b).atan2(a - d);
    let (s1, s2) = (l1.max(0.0).sqrt(), l2.max(0.0).sqrt());
    let (c, s) = (theta.cos(), theta.sin());
    let n = n.max(3);
    Some(
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                let (u, v) = (s1 * t.cos(), s2 * t.sin());
                [c * u - s * v, s * u + c * v]
            })
            .collect(),
    )
}

/// The signed smallest difference `b - a` of two angles, in (-pi, pi].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    let d = (b - a).rem_euclid(std::f64::consts::TAU);
    if d > std::f64::consts::PI {
        d - std::f64::consts::TAU
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_axes_follow_the_covariance() {
        // sigma_x = 2, sigma_y = 1, no correlation: x extends to 2, y to 1.
        let pts = sigma_ellipse([4.0, 0.0, 0.0, 1.0], 4).expect("valid");
        assert!((pts[0][0] - 2.0).abs() < 1e-9 && pts[0][1].abs() < 1e-9);
        assert!(pts[1][0].abs() < 1e-9 && (pts[1][1] - 1.0).abs() < 1e-9);
        // Rotated by 45 degrees: [[2.5, 1.5], [1.5, 2.5]] has eigenvalues 4 and 1.
        let pts = sigma_ellipse([2.5, 1.5, 1.5, 2.5], 4).expect("valid");
        let r = (pts[0][0].powi(2) + pts[0][1].powi(2)).sqrt();
        assert!((r - 2.0).abs() < 1e-9 && (pts[0][0] - pts[0][1]).abs() < 1e-9);
        assert!(sigma_ellipse([1.0, 0.0, 0.0, -1.0], 8).is_none());
        assert!(sigma_ellipse([f64::NAN, 0.0, 0.0, 1.0], 8).is_none());
    }

    #[test]
    fn quaternion_and_angles() {
        let q = yaw_quaternion(std::f64::consts::PI);
        assert!((q[2] - 1.0).abs() < 1e-12 && q[3].abs() < 1e-12);
        assert!((angle_diff(3.0, -3.0) - (std::f64::consts::TAU - 6.0)).abs() < 1e-12);
        assert_eq!(split_ns(1_500_000_001), (1, 500_000_001));
    }
}
