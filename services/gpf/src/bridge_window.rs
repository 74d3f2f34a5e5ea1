//! A bridge window: the relative position of two landmarks estimated from every
//! observation of them made over one odometry interval, by a small linear Kalman
//! filter over `[x_v, p_a, p_b]` (vehicle and the two landmarks, positions relative to
//! the vehicle at the window's start).
//!
//! A single bridge (`acrm::bridged_observation`) relates the last sighting of one
//! landmark to one later sighting of another through the dead reckoning between them.
//! When the second landmark is first seen from far, that bridge either uses the far
//! sighting (large range error) or waits for a near one (long dead reckoning). The
//! window uses both, as an EKF-SLAM would over that interval: the thesis's linear
//! model (eq. 2.2-2.7, with the heading as an input, so the vehicle state is its
//! position, `F_v = I` and `u_v` the dead-reckoned displacement) and its filter (eq.
//! 2.10-2.14, the update in Joseph form): the far sightings pin the vehicle to `p_b` early and the near
//! ones refine it. Its result, `p_b - p_a` with the marginal covariance, is one
//! relative observation; the pairer keeps it independent of all others (each
//! observation in the window is in no other pairing, and the window's odometry
//! interval overlaps no other bridge's).

use nalgebra::{Matrix2, SMatrix, SVector, Vector2};

use crate::acrm::{AcrmObservation, OdoMark};
use crate::error::GpfError;
use crate::observation::{LandmarkId, VlmObservation};

type Vec6 = SVector<f64, 6>;
type Mat6 = SMatrix<f64, 6, 6>;

/// The vehicle-to-landmark vector of an observation in the global frame and its
/// covariance (the per-observation terms of eq. 6.4).
pub fn cartesian(obs: &VlmObservation) -> (Vector2<f64>, Matrix2<f64>) {
    let (s, c) = obs.global_bearing().sin_cos();
    let u = Vector2::new(c, s);
    let g = Vector2::new(-obs.range * s, obs.range * c);
    let r = u * u.transpose() * obs.sigma_range.powi(2)
        + g * g.transpose() * obs.global_bearing_variance();
    (u * obs.range, r)
}

/// The window's filter (see the module documentation).
#[derive(Clone, Debug)]
pub struct BridgeWindow {
    a: LandmarkId,
    b: LandmarkId,
    /// Time of the first observation (of `a`).
    pub start: f64,
    /// Time of the latest observation fused.
    pub last: f64,
    mark: OdoMark,
    x: Vec6,
    p: Mat6,
    b_seen: bool,
}

impl BridgeWindow {
    /// Opens a window at the observation `obs_a` of landmark `a`, taken at the dead
    /// reckoning mark `mark`, for a relative observation of `p_b - p_a`.
    pub fn open(
        a: LandmarkId,
        obs_a: &VlmObservation,
        mark: OdoMark,
        b: LandmarkId,
    ) -> Result<Self, GpfError> {
        obs_a.validate()?;
        let (z, r) = cartesian(obs_a);
        let mut x = Vec6::zeros();
        let mut p = Mat6::zeros();
        x.fixed_rows_mut::<2>(2).copy_from(&z);
        p.fixed_view_mut::<2, 2>(2, 2).copy_from(&r);
        Ok(Self {
            a,
            b,
            start: obs_a.t,
            last: obs_a.t,
            mark,
            x,
            p,
            b_seen: false,
        })
    }

    /// The start landmark.
    pub fn a(&self) -> LandmarkId {
        self.a
    }

    /// The end landmark.
    pub fn b(&self) -> LandmarkId {
        self.b
    }

    /// Fuses an observation of `a` or `b` taken at `mark`: the vehicle moves by the
    /// dead-reckoned displacement since the last one (its covariance the difference of
    /// the cumulative ones), then `z = p_L - x_v + v` updates the state.
    pub fn fuse(
        &mut self,
        id: LandmarkId,
        obs: &VlmObservation,
        mark: OdoMark,
    ) -> Result<(), GpfError> {
        obs.validate()?;
        let slot = if id == self.a {
            2
        } else if id == self.b {
            4
        } else {
            return Err(GpfError::InvalidObservation(format!(
                "landmark {id} is not in the bridge window {}-{}",
                self.a, self.b
            )));
        };
        let d = mark.p - self.mark.p;
        let q = crate::linalg::sym2(&(mark.C - self.mark.C));
        if !(d.iter().chain(q.iter()).all(|v| v.is_finite())
            && q[(0, 0)] >= 0.0
            && q[(1, 1)] >= 0.0)
        {
            return Err(GpfError::InvalidObservation(format!(
                "odometry displacement between t={} and t={} is not valid",
                self.last, obs.t
            )));
        }
        // prediction (eq. 2.10-2.11 with F_v = I): x_v += d, P_vv += Q
        let xv = self.x.fixed_rows::<2>(0) + d;
        self.x.fixed_rows_mut::<2>(0).copy_from(&xv);
        let pvv = self.p.fixed_view::<2, 2>(0, 0) + q;
        self.p.fixed_view_mut::<2, 2>(0, 0).copy_from(&pvv);
        self.mark = mark;
        self.last = self.last.max(obs.t);
        let (z, r) = cartesian(obs);
        if slot == 4 && !self.b_seen {
            // initialise p_b = x_v + z: its covariance and cross terms follow x_v's
            self.b_seen = true;
            let pb = self.x.fixed_rows::<2>(0) + z;
            self.x.fixed_rows_mut::<2>(4).copy_from(&pb);
            let rows = self.p.fixed_rows::<2>(0).into_owned();
            self.p.fixed_rows_mut::<2>(4).copy_from(&rows);
            let cols = self.p.fixed_columns::<2>(0).into_owned();
            self.p.fixed_columns_mut::<2>(4).copy_from(&cols);
            let pbb = self.p.fixed_view::<2, 2>(0, 0) + r;
            self.p.fixed_view_mut::<2, 2>(4, 4).copy_from(&pbb);
            return Ok(());
        }
        // update (eq. 2.12-2.13) with H = [-I, I at the landmark's slot] (eq. 2.6, H_v =
        // H_p = I); Joseph form instead of eq. 2.14, for symmetry
        let mut h = SMatrix::<f64, 2, 6>::zeros();
        h.fixed_view_mut::<2, 2>(0, 0)
            .copy_from(&(-Matrix2::identity()));
        h.fixed_view_mut::<2, 2>(0, slot)
            .copy_from(&Matrix2::identity());
        let nu = z - h * self.x;
        let s = crate::linalg::sym2(&(h * self.p * h.transpose() + r));
        let s_inv_h = crate::linalg::solve2m(&s, &Matrix2::identity())?;
        let k = self.p * h.transpose() * s_inv_h;
        self.x += k * nu;
        let i_kh = Mat6::identity() - k * h;
        self.p = i_kh * self.p * i_kh.transpose() + k * r * k.transpose();
        self.p = (self.p + self.p.transpose()) * 0.5;
        Ok(())
    }

    /// The relative observation `p_b - p_a` with its marginal covariance, once `b` has
    /// been seen.
    #[allow(non_snake_case)]
    pub fn relative(&self) -> Option<AcrmObservation> {
        if !self.b_seen {
            return None;
        }
        let z_r = self.x.fixed_rows::<2>(4) - self.x.fixed_rows::<2>(2);
        let paa = self.p.fixed_view::<2, 2>(2, 2);
        let pbb = self.p.fixed_view::<2, 2>(4, 4);
        let pab = self.p.fixed_view::<2, 2>(2, 4);
        let R_r = pbb + paa - pab - pab.transpose();
        Some(AcrmObservation {
            i: self.a,
            j: self.b,
            z_r,
            R_r: crate::linalg::sym2(&R_r),
            t: self.last,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acrm::bridged_observation;

    fn obs(t: f64, range: f64, bearing: f64) -> VlmObservation {
        VlmObservation {
            t,
            range,
            bearing,
            sigma_range: 0.1,
            sigma_bearing: 0.02,
            heading: 0.3,
            sigma_heading: 0.01,
            heading_stamp: t,
            label: None,
        }
    }

    fn mark(x: f64, var: f64) -> OdoMark {
        OdoMark {
            p: Vector2::new(x, 0.0),
            C: Matrix2::identity() * var,
        }
    }

    #[test]
    fn one_sighting_each_is_the_single_bridge() {
        let (oa, ob) = (obs(0.0, 2.0, 0.4), obs(5.0, 3.0, -0.2));
        let (ma, mb) = (mark(0.0, 1e-4), mark(1.5, 4e-4));
        let mut w = BridgeWindow::open(1, &oa, ma, 2).expect("open");
        assert!(w.relative().is_none());
        w.fuse(2, &ob, mb).expect("fuse");
        let got = w.relative().expect("relative");
        let want = bridged_observation(1, &oa, &ma, 2, &ob, &mb).expect("bridge");
        assert!((got.z_r - want.z_r).norm() < 1e-12);
        assert!((got.R_r - want.R_r).norm() < 1e-12);
    }

    #[test]
    fn more_sightings_shrink_the_covariance() {
        let oa = obs(0.0, 2.0, 0.4);
        let mut w = BridgeWindow::open(1, &oa, mark(0.0, 0.0), 2).expect("open");
        w.fuse(2, &obs(1.0, 5.0, 0.1), mark(0.2, 1e-4))
            .expect("fuse");
        let first = w.relative().expect("relative").R_r.determinant();
        for k in 2..8 {
            let x = 0.2 * k as f64;
            w.fuse(2, &obs(k as f64, 5.0 - x, 0.1), mark(x, 1e-4 * k as f64))
                .expect("fuse");
        }
        let last = w.relative().expect("relative").R_r.determinant();
        assert!(last < first * 0.5, "{last} vs {first}");
    }

    #[test]
    fn a_third_landmark_is_refused() {
        let mut w = BridgeWindow::open(1, &obs(0.0, 2.0, 0.0), mark(0.0, 0.0), 2).expect("open");
        assert!(w.fuse(3, &obs(1.0, 2.0, 0.0), mark(0.1, 1e-4)).is_err());
    }
}
