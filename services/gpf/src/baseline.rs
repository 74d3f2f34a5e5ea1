//! The textbook EKF-SLAM baseline (`oberon map run --baseline ekf`), written apart from
//! the AMF on purpose, so that comparing the two means something. Its specification is
//! fixed (issue 15) so that it cannot be weak or tuned:
//! - state `[x, y, psi, p_1, ..., p_N]`, started at the first truth pose with zero
//!   covariance;
//! - unicycle prediction at each odometry step, over the time since the previous one
//!   with the previous `(v, w)`; process noise `G diag(0.1^2, 0.2^2) G^T`, with `G` the
//!   3x2 input Jacobian times `dt` (0.1 m/s on v, 0.2 rad/s on w);
//! - range-bearing updates with the input's sigmas and known labels, gated at 99.9 %
//!   (chi-square 13.8, 2 dof), Joseph form; a label seen for the first time is
//!   initialised from that observation with its full cross-covariances;
//! - heading updates with the input's sigma.
//!
//! It only runs on labelled input with truth (the start pose); anything else is an
//! error. It shares nothing with the AMF but the output types.

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector, Matrix2, Matrix3, Matrix3x2, Vector2};

use crate::absolute::AbsoluteLandmark;
use crate::error::GpfError;
use crate::id::LandmarkId;
use crate::linalg::cov4;
use crate::metrics::{map_errors, MapErrors};
use crate::observation::wrap_angle;
use crate::vocabulary::Event;

/// Input noise of the prediction: sigma on v [m/s] and on w [rad/s].
const SIGMA_V: f64 = 0.1;
const SIGMA_W: f64 = 0.2;
/// chi-square, 2 dof, 99.9 %.
const GATE: f64 = 13.8;

/// The baseline's results.
#[derive(Clone, Debug, Default)]
pub struct BaselineResult {
    /// Landmarks in the state, in the order first seen.
    pub landmarks: Vec<AbsoluteLandmark>,
    /// Range-bearing updates made.
    pub updates: usize,
    /// Range-bearing observations rejected by the gate.
    pub rejected: usize,
}

#[allow(non_snake_case)]
struct Ekf {
    x: DVector<f64>,
    P: DMatrix<f64>,
    slot: HashMap<LandmarkId, usize>,
    ids: Vec<LandmarkId>,
}

#[allow(non_snake_case)]
impl Ekf {
    /// eq. 2.10-2.11 with the unicycle `f`: only the vehicle rows and columns change,
    /// `P_vv <- F P_vv F^T + G M G^T`, `P_vm <- F P_vm`.
    fn predict(&mut self, v: f64, w: f64, dt: f64) {
        let psi = self.x[2];
        let (s, c) = psi.sin_cos();
        self.x[0] += v * dt * c;
        self.x[1] += v * dt * s;
        self.x[2] = wrap_angle(psi + w * dt);
        let F = Matrix3::new(1.0, 0.0, -v * dt * s, 0.0, 1.0, v * dt * c, 0.0, 0.0, 1.0);
        let G = Matrix3x2::new(c * dt, 0.0, s * dt, 0.0, 0.0, dt);
        let M = Matrix2::new(SIGMA_V * SIGMA_V, 0.0, 0.0, SIGMA_W * SIGMA_W);
        let n = self.x.len();
        let rows = F * self.P.fixed_rows::<3>(0); // 3 x n
        self.P.fixed_rows_mut::<3>(0).copy_from(&rows);
        let cols = self.P.fixed_columns::<3>(0) * F.transpose(); // n x 3
        self.P.fixed_columns_mut::<3>(0).copy_from(&cols);
        let pvv = self.P.fixed_view::<3, 3>(0, 0) + G * M * G.transpose();
        self.P.fixed_view_mut::<3, 3>(0, 0).copy_from(&pvv);
        debug_assert_eq!(self.P.ncols(), n);
    }

    /// Joseph-form update with innovation `nu`, Jacobian `H` (m x n) and noise `R`:
    /// `(I - K H) P (I - K H)^T + K R K^T`, expanded as
    /// `P - K (H P) - (H P)^T K^T + K S K^T` so that it costs O(m n^2), not O(n^3).
    fn update(
        &mut self,
        nu: &DVector<f64>,
        H: &DMatrix<f64>,
        R: &DMatrix<f64>,
    ) -> Result<(), GpfError> {
        let HP = H * &self.P; // m x n
        let S = &HP * H.transpose() + R;
        let Si = S.clone().try_inverse().ok_or_else(|| {
            GpfError::Numerical("baseline: innovation covariance singular".into())
        })?;
        let K = HP.transpose() * Si; // n x m
        self.x += &K * nu;
        self.x[2] = wrap_angle(self.x[2]);
        let KHP = &K * &HP;
        let KS = &K * S;
        self.P -= &KHP;
        self.P -= KHP.transpose();
        self.P += KS * K.transpose();
        self.P = (&self.P + self.P.transpose()) * 0.5;
        Ok(())
    }

    fn heading(&mut self, psi: f64, sigma: f64) -> Result<(), GpfError> {
        let n = self.x.len();
        let mut H = DMatrix::zeros(1, n);
        H[(0, 2)] = 1.0;
        let nu = DVector::from_element(1, wrap_angle(psi - self.x[2]));
        self.update(&nu, &H, &DMatrix::from_element(1, 1, sigma * sigma))
    }

    fn landmark(
        &mut self,
        id: LandmarkId,
        r: f64,
        b: f64,
        sr: f64,
        sb: f64,
    ) -> Result<bool, GpfError> {
        let R = DMatrix::from_diagonal(&DVector::from_vec(vec![sr * sr, sb * sb]));
        let Some(&k) = self.slot.get(&id) else {
            self.add(id, r, b, &R);
            return Ok(true);
        };
        let n = self.x.len();
        let off = 3 + 2 * k;
        let dx = self.x[off] - self.x[0];
        let dy = self.x[off + 1] - self.x[1];
        let q = dx * dx + dy * dy;
        if q < 1e-12 {
            return Ok(false);
        }
        let rq = q.sqrt();
        let mut H = DMatrix::zeros(2, n);
        H[(0, 0)] = -dx / rq;
        H[(0, 1)] = -dy / rq;
        H[(0, off)] = dx / rq;
        H[(0, off + 1)] = dy / rq;
        H[(1, 0)] = dy / q;
        H[(1, 1)] = -dx / q;
        H[(1, 2)] = -1.0;
        H[(1, off)] = -dy / q;
        H[(1, off + 1)] = dx / q;
        let nu = DVector::from_vec(vec![r - rq, wrap_angle(b - (dy.atan2(dx) - self.x[2]))]);
        let S = &H * &self.P * H.transpose() + &R;
        let S2 = Matrix2::new(S[(0, 0)], S[(0, 1)], S[(1, 0)], S[(1, 1)]);
        let d2 = crate::linalg::nis(&Vector2::new(nu[0], nu[1]), &S2)?;
        if d2 > GATE {
            return Ok(false);
        }
        self.update(&nu, &H, &R)?;
        Ok(true)
    }

    fn add(&mut self, id: LandmarkId, r: f64, b: f64, R: &DMatrix<f64>) {
        let n = self.x.len();
        let th = self.x[2] + b;
        let (s, c) = th.sin_cos();
        let mut Gx = DMatrix::zeros(2, n);
        Gx[(0, 0)] = 1.0;
        Gx[(1, 1)] = 1.0;
        Gx[(0, 2)] = -r * s;
        Gx[(1, 2)] = r * c;
        let Gz = DMatrix::from_row_slice(2, 2, &[c, -r * s, s, r * c]);
        let cross = &Gx * &self.P; // 2 x n
        let pll = &cross * Gx.transpose() + &Gz * R * Gz.transpose();
        let mut x = DVector::zeros(n + 2);
        x.rows_mut(0, n).copy_from(&self.x);
        x[n] = self.x[0] + r * c;
        x[n + 1] = self.x[1] + r * s;
        let mut P = DMatrix::zeros(n + 2, n + 2);
        P.view_mut((0, 0), (n, n)).copy_from(&self.P);
        P.view_mut((n, 0), (2, n)).copy_from(&cross);
        P.view_mut((0, n), (n, 2)).copy_from(&cross.transpose());
        P.view_mut((n, n), (2, 2)).copy_from(&pll);
        self.x = x;
        self.P = P;
        self.slot.insert(id, self.ids.len());
        self.ids.push(id);
    }
}

/// Runs the baseline over `events` (any order; sorted by time here, stably).
pub fn run_baseline(events: &[Event]) -> Result<BaselineResult, GpfError> {
    let mut evs: Vec<&Event> = events.iter().filter(|e| e.time().is_some()).collect();
    if evs.iter().any(|e| e.time().is_some_and(|t| !t.is_finite())) {
        return Err(GpfError::InvalidObservation(
            "baseline: event time not finite".into(),
        ));
    }
    evs.sort_by(|a, b| a.time().unwrap_or(0.0).total_cmp(&b.time().unwrap_or(0.0)));
    let start = evs
        .iter()
        .find_map(|e| match **e {
            Event::Truth { x, y, psi, .. } => Some([x, y, psi]),
            _ => None,
        })
        .ok_or_else(|| {
            GpfError::Config("baseline ekf: the input has no truth pose to start at".into())
        })?;
    let mut f = Ekf {
        x: DVector::from_vec(start.to_vec()),
        P: DMatrix::zeros(3, 3),
        slot: HashMap::new(),
        ids: Vec::new(),
    };
    let mut out = BaselineResult::default();
    let mut odo: Option<(f64, f64, f64)> = None; // t, v, w of the previous odometry step
    for e in evs {
        match *e {
            Event::Odometry { t, v, w } => {
                if !(v.is_finite() && w.is_finite()) {
                    return Err(GpfError::InvalidObservation(format!(
                        "baseline: bad odometry at t={t}"
                    )));
                }
                if let Some((t0, v0, w0)) = odo {
                    if t > t0 {
                        f.predict(v0, w0, t - t0);
                    }
                }
                odo = Some((t, v, w));
            }
            Event::Heading { psi, sigma, t } => {
                if !(psi.is_finite() && sigma.is_finite() && sigma > 0.0) {
                    return Err(GpfError::InvalidObservation(format!(
                        "baseline: bad heading at t={t}"
                    )));
                }
                f.heading(psi, sigma)?;
            }
            Event::Landmark {
                t,
                range,
                bearing,
                sigma_range,
                sigma_bearing,
                label,
            } => {
                let Some(id) = label else {
                    return Err(GpfError::Config(format!(
                        "baseline ekf needs labelled landmarks; none at t={t}"
                    )));
                };
                let ok = [range, bearing, sigma_range, sigma_bearing]
                    .iter()
                    .all(|v| v.is_finite())
                    && range > 0.0
                    && sigma_range > 0.0
                    && sigma_bearing > 0.0;
                if !ok {
                    return Err(GpfError::InvalidObservation(format!(
                        "baseline: bad landmark at t={t}"
                    )));
                }
                if f.landmark(id, range, bearing, sigma_range, sigma_bearing)? {
                    out.updates += 1;
                } else {
                    out.rejected += 1;
                }
            }
            Event::Moving { .. } | Event::Truth { .. } | Event::LandmarkTruth { .. } => {}
        }
    }
    out.landmarks = f
        .ids
        .iter()
        .enumerate()
        .map(|(k, &id)| {
            let off = 3 + 2 * k;
            let c = f.P.fixed_view::<2, 2>(off, off).into_owned();
            AbsoluteLandmark {
                id,
                x: f.x[off],
                y: f.x[off + 1],
                cov: cov4(&c),
            }
        })
        .collect();
    Ok(out)
}

/// Runs the baseline over `events` and scores its map against the landmark truth the
/// events carry (an error if they carry none).
pub fn run_and_score(events: &[Event]) -> Result<(BaselineResult, MapErrors), GpfError> {
    let truth: HashMap<LandmarkId, Vector2<f64>> = events
        .iter()
        .filter_map(|e| match *e {
            Event::LandmarkTruth { id, x, y } => Some((id, Vector2::new(x, y))),
            _ => None,
        })
        .collect();
    if truth.is_empty() {
        return Err(GpfError::Config(
            "baseline ekf: the input has no landmark truth".into(),
        ));
    }
    let r = run_baseline(events)?;
    let e = map_errors(&r.landmarks, &truth);
    Ok((r, e))
}
