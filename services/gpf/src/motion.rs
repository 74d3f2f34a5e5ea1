//! The vehicle's odometry error model, shared by the AMF's prediction and the GPF's
//! dead reckoning: the noise of one odometry step grows with the distance travelled and
//! the angle turned (not with time, so a vehicle at rest gains no uncertainty).
//!
//! Thesis eq. 2.2 is the linear model `x_v(k+1) = F_v x_v(k) + u_v(k+1) + v_v(k+1)`; it
//! is generalised here to the unicycle `x_v(k+1) = f(x_v(k), u(k)) + v_v(k+1)` with
//! `u = (d, dpsi) = (v dt, w dt)`, `F_v = df/dx_v` in eq. 2.10-2.11, and
//! `Q(k) = G Sigma_u G^T` in eq. 2.11 with `G = df/du` and
//! `Sigma_u = diag(k_d |d|, k_turn |dpsi| + k_drift |d|)`, plus a cross-track
//! `k_lat |d|` for wheel slip and `k_xy_turn |dpsi|` for a reference point off the
//! turning axis.

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::GpfError;

/// Variances per metre travelled and per radian turned.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OdometryNoise {
    /// Along-track variance per metre travelled [m^2/m].
    pub k_d: f64,
    /// Cross-track (slip) variance per metre travelled [m^2/m].
    pub k_lat: f64,
    /// Heading variance per radian turned [rad^2/rad].
    pub k_turn: f64,
    /// Heading variance per metre travelled [rad^2/m].
    pub k_drift: f64,
    /// Position variance per radian turned, each axis [m^2/rad]: the vehicle's
    /// reference point (and its sensor) is not on the axis it turns about.
    #[serde(default)]
    pub k_xy_turn: f64,
}

impl Default for OdometryNoise {
    /// The values chosen on the MRCLAM dev set (leave-one-out, see docs/mapping.md).
    fn default() -> Self {
        Self {
            k_d: 3e-3,
            k_lat: 3e-3,
            k_turn: 1e-3,
            k_drift: 1e-3,
            k_xy_turn: 0.0,
        }
    }
}

impl OdometryNoise {
    /// Checks that every variance is finite and >= 0.
    pub fn validate(&self) -> Result<(), GpfError> {
        let all = [
            self.k_d,
            self.k_lat,
            self.k_turn,
            self.k_drift,
            self.k_xy_turn,
        ];
        if all.iter().all(|v| v.is_finite() && *v >= 0.0) {
            Ok(())
        } else {
            Err(GpfError::Config(
                "odometry noise must be finite and >= 0".into(),
            ))
        }
    }

    /// Covariance of the displacement `d [cos psi, sin psi]` of one step along the
    /// heading `psi` turning `dpsi`: along-track `k_d |d|`, cross-track `k_lat |d|`
    /// plus the effect of the heading's own variance `var_psi`, `d^2 var_psi`, and
    /// `k_xy_turn |dpsi|` on each axis.
    pub fn step_xy(&self, d: f64, dpsi: f64, psi: f64, var_psi: f64) -> Matrix2<f64> {
        let (s, c) = psi.sin_cos();
        let u = Vector2::new(c, s);
        let n = Vector2::new(-s, c);
        u * u.transpose() * (self.k_d * d.abs())
            + n * n.transpose() * (self.k_lat * d.abs() + d * d * var_psi)
            + Matrix2::identity() * (self.k_xy_turn * dpsi.abs())
    }

    /// Heading variance of one step of length `d` turning `dpsi`.
    pub fn step_psi(&self, d: f64, dpsi: f64) -> f64 {
        self.k_turn * dpsi.abs() + self.k_drift * d.abs()
    }
}
