//! The absolute map filter: EKF-SLAM over `x_a = [x_v, p_1, ..., p_N]` (thesis ch. 2,
//! eq. 2.1-2.14, EKF of Appendix A.3) with range-bearing observations (eq. 2.30).
//!
//! Vehicle models ([`VehicleModel`]):
//! - `Position`: `x_v = [x, y]`, heading from the gyro as an input (6.3.2-6.3.3). The
//!   move-then-stop model `x_v(k+1) = x_v(k) + Delta_v(k+1) + v_v(k+1)` injects process
//!   noise only while the vehicle moves ([`Amf::predict_move`]), or the displacement is
//!   dead-reckoned from a speed and the gyro heading ([`Amf::predict_odometry`]). The
//!   heading variance enters the bearing variance.
//! - `Pose`: `x_v = [x, y, psi]` driven by odometry `(v, w)` (the model of 2.6), again
//!   with process noise only while moving.
//!
//! Observation model options: a constant range bias per landmark estimated with it
//! (`AmfConfig::range_bias_sigma`: each landmark is `[x, y, b]`, range `|p - x_v| + b`),
//! and Huber weights on admitted observations (`AmfConfig::huber_k`).
//!
//! The update keeps `P` symmetric positive semi-definite: it is computed in **Joseph
//! form** `(I - W H) P (I - W H)^T + W R W^T`, evaluated as two rank-2 corrections in
//! O(n^2) by using the sparsity of H, and then **symmetrised**.

use std::collections::HashMap;

use nalgebra::{DMatrix, DVector, Matrix2, OMatrix, Vector2, U2};
use serde::{Deserialize, Serialize};

use crate::absolute::AbsoluteLandmark;
use crate::association::Candidate;
use crate::error::GpfError;
use crate::linalg::{chi2_gate_2dof, cov4, symmetrise};
use crate::motion::OdometryNoise;
use crate::observation::{wrap_angle, LandmarkId, VlmObservation};

/// The vehicle state of the AMF.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum VehicleModel {
    /// `[x, y]`, heading from the gyro (6.3.2).
    #[default]
    Position,
    /// `[x, y, psi]` with odometry.
    Pose,
}

/// AMF configuration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AmfConfig {
    /// Vehicle model.
    pub model: VehicleModel,
    /// Initial vehicle position [m].
    pub x0: [f64; 2],
    /// Initial heading [rad] (Pose model).
    pub psi0: f64,
    /// Initial position standard deviation (each axis) [m].
    pub sigma0_xy: f64,
    /// Initial heading standard deviation [rad] (Pose model).
    pub sigma0_psi: f64,
    /// NIS gate probability (chi-square, 2 dof), e.g. 0.99.
    pub gate_probability: f64,
    /// Position random-walk density while moving [m^2/s].
    pub q_xy: f64,
    /// Heading random-walk density while moving [rad^2/s] (Pose model).
    pub q_psi: f64,
    /// Odometry error growing with distance and turn ([`crate::motion`]); when set,
    /// [`Amf::predict_odometry`] uses it instead of the random walks above.
    #[serde(default)]
    pub odometry: Option<OdometryNoise>,
    /// Huber threshold on the innovation's Mahalanobis length: an admitted observation
    /// with `sqrt(NIS) > k` has its noise inflated by `sqrt(NIS) / k` (one step of the
    /// Huber M-estimator), so a heavy-tailed error pulls the map less. `None`: plain EKF.
    #[serde(default)]
    pub huber_k: Option<f64>,
    /// Prior sigma of a constant range bias per landmark [m], estimated with it (each
    /// landmark's state is then `[x, y, b]` and its range `|p - x_v| + b`): a sensor
    /// whose range error is biased per landmark (the camera ranging tubes of different
    /// sizes) otherwise makes the map over-confident. `None`: no bias state.
    #[serde(default)]
    pub range_bias_sigma: Option<f64>,
}

impl Default for AmfConfig {
    fn default() -> Self {
        Self {
            model: VehicleModel::Position,
            x0: [0.0, 0.0],
            psi0: 0.0,
            sigma0_xy: 0.3_f64.sqrt(),
            sigma0_psi: 0.0,
            gate_probability: 0.99,
            q_xy: 0.01,
            q_psi: 0.001,
            odometry: None,
            huber_k: None,
            range_bias_sigma: None,
        }
    }
}

/// What [`Amf::observe`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AmfOutcome {
    /// The observation passed the gate and updated the state.
    Updated {
        /// Its NIS.
        nis: f64,
    },
    /// A new landmark was initialised from it.
    Initialised,
    /// The NIS gate rejected it.
    Rejected {
        /// Its NIS.
        nis: f64,
    },
}

/// The EKF-SLAM filter.
#[derive(Clone, Debug)]
#[allow(non_snake_case)]
pub struct Amf {
    cfg: AmfConfig,
    nv: usize,
    x: DVector<f64>,
    P: DMatrix<f64>,
    ids: Vec<LandmarkId>,
    slot: HashMap<LandmarkId, usize>,
    gate: f64,
    /// States per landmark: 2 (`[x, y]`) or 3 (`[x, y, b]`, with a range bias).
    lb: usize,
}

/// Linearised observation of one landmark: prediction, Jacobian blocks and noise.
#[allow(non_snake_case)]
struct Linearised {
    z_hat: Vector2<f64>,
    /// columns of H on the vehicle state (2 x nv, nv <= 3: stored as 2x3)
    H_v: nalgebra::Matrix2x3<f64>,
    /// columns of H on the landmark (the third, on its range bias, is used only with
    /// a bias state)
    H_l: nalgebra::Matrix2x3<f64>,
    R: Matrix2<f64>,
    off: usize,
}

impl Amf {
    /// A filter with no landmarks.
    pub fn new(cfg: AmfConfig) -> Result<Self, GpfError> {
        let gate = chi2_gate_2dof(cfg.gate_probability)?;
        let all = [
            cfg.x0[0],
            cfg.x0[1],
            cfg.psi0,
            cfg.sigma0_xy,
            cfg.sigma0_psi,
            cfg.q_xy,
            cfg.q_psi,
        ];
        if all.iter().any(|v| !v.is_finite()) || cfg.sigma0_xy < 0.0 || cfg.sigma0_psi < 0.0 {
            return Err(GpfError::Config(
                "AMF initial state must be finite, sigmas >= 0".into(),
            ));
        }
        if cfg.q_xy < 0.0 || cfg.q_psi < 0.0 {
            return Err(GpfError::Config("AMF process noise must be >= 0".into()));
        }
        if let Some(o) = &cfg.odometry {
            o.validate()?;
        }
        if cfg.huber_k.is_some_and(|k| !(k.is_finite() && k > 0.0)) {
            return Err(GpfError::Config(
                "AMF huber_k must be finite and > 0".into(),
            ));
        }
        if cfg
            .range_bias_sigma
            .is_some_and(|b| !(b.is_finite() && b > 0.0))
        {
            return Err(GpfError::Config(
                "AMF range_bias_sigma must be finite and > 0".into(),
            ));
        }
        let nv = match cfg.model {
            VehicleModel::Position => 2,
            VehicleModel::Pose => 3,
        };
        let mut x = DVector::zeros(nv);
        x[0] = cfg.x0[0];
        x[1] = cfg.x0[1];
        let mut p = DMatrix::zeros(nv, nv);
        p[(0, 0)] = cfg.sigma0_xy.powi(2);
        p[(1, 1)] = cfg.sigma0_xy.powi(2);
        if nv == 3 {
            x[2] = cfg.psi0;
            p[(2, 2)] = cfg.sigma0_psi.powi(2);
        }
        Ok(Self {
            cfg,
            nv,
            x,
            P: p,
            ids: Vec::new(),
            slot: HashMap::new(),
            gate,
            lb: if cfg.range_bias_sigma.is_some() { 3 } else { 2 },
        })
    }

    /// The configuration.
    pub fn config(&self) -> &AmfConfig {
        &self.cfg
    }

    /// The state vector `x_a`.
    pub fn state(&self) -> &DVector<f64> {
        &self.x
    }

    /// The covariance `P_a`.
    #[allow(non_snake_case)]
    pub fn covariance(&self) -> &DMatrix<f64> {
        &self.P
    }

    /// Landmark ids in state order.
    pub fn landmark_ids(&self) -> &[LandmarkId] {
        &self.ids
    }

    /// Whether landmark `id` is in the state.
    pub fn has(&self, id: LandmarkId) -> bool {
        self.slot.contains_key(&id)
    }

    /// The NIS gate in use.
    pub fn gate(&self) -> f64 {
        self.gate
    }

    /// Vehicle position and its 2x2 covariance.
    pub fn vehicle(&self) -> (Vector2<f64>, Matrix2<f64>) {
        (
            Vector2::new(self.x[0], self.x[1]),
            self.P.fixed_view::<2, 2>(0, 0).into_owned(),
        )
    }

    /// Estimated heading (Pose model), `None` for the Position model.
    pub fn heading(&self) -> Option<f64> {
        (self.nv == 3).then(|| self.x[2])
    }

    /// Position and covariance of landmark `id`.
    pub fn landmark(&self, id: LandmarkId) -> Option<(Vector2<f64>, Matrix2<f64>)> {
        let off = self.nv + self.lb * *self.slot.get(&id)?;
        Some((
            Vector2::new(self.x[off], self.x[off + 1]),
            self.P.fixed_view::<2, 2>(off, off).into_owned(),
        ))
    }

    /// All landmarks, for output.
    pub fn landmarks(&self) -> Vec<AbsoluteLandmark> {
        self.ids
            .iter()
            .filter_map(|&id| {
                let (p, c) = self.landmark(id)?;
                Some(AbsoluteLandmark {
                    id,
                    x: p.x,
                    y: p.y,
                    cov: cov4(&c),
                })
            })
            .collect()
    }

    /// Propagates the vehicle block: `x_v <- f(x_v)`, `P_vv <- F P_vv F^T + Q`,
    /// `P_vm <- F P_vm` (eq. 2.10-2.11; landmarks are stationary, eq. 2.3).
    #[allow(non_snake_case)]
    fn propagate(&mut self, F: &DMatrix<f64>, Q: &DMatrix<f64>) {
        let nv = self.nv;
        let n = self.x.len();
        let pv = self.P.rows(0, nv).into_owned(); // nv x n
        let fpv = F * pv; // nv x n
        let fpvf = fpv.columns(0, nv) * F.transpose() + Q;
        self.P.rows_mut(0, nv).copy_from(&fpv);
        self.P.columns_mut(0, nv).copy_from(&fpv.transpose());
        self.P.view_mut((0, 0), (nv, nv)).copy_from(&fpvf);
        let _ = n;
    }

    /// Move-then-stop prediction (6.3.2): the vehicle moves by `delta` with process
    /// noise `q`. Call it only for moves; while stopped the state is unchanged and no
    /// noise is injected.
    pub fn predict_move(&mut self, delta: Vector2<f64>, q: Matrix2<f64>) -> Result<(), GpfError> {
        if !(delta.iter().all(|v| v.is_finite()) && q.iter().all(|v| v.is_finite())) {
            return Err(GpfError::InvalidObservation("non-finite move".into()));
        }
        self.x[0] += delta.x;
        self.x[1] += delta.y;
        let mut qq = DMatrix::zeros(self.nv, self.nv);
        qq.view_mut((0, 0), (2, 2))
            .copy_from(&crate::linalg::sym2(&q));
        let f = DMatrix::identity(self.nv, self.nv);
        self.propagate(&f, &qq);
        Ok(())
    }

    /// Odometry prediction over `dt` with forward speed `v` and yaw rate `w`. In the
    /// Position model the direction is the gyro heading `psi` (variance `var_psi`); in
    /// the Pose model it is the state's heading and `psi` is ignored. Process noise is
    /// injected only while moving (`v != 0` or `w != 0`).
    #[allow(non_snake_case)]
    pub fn predict_odometry(
        &mut self,
        v: f64,
        w: f64,
        dt: f64,
        psi: f64,
        var_psi: f64,
    ) -> Result<(), GpfError> {
        if ![v, w, dt, psi, var_psi].iter().all(|x| x.is_finite()) || dt < 0.0 {
            return Err(GpfError::InvalidObservation(format!(
                "bad odometry v={v} w={w} dt={dt}"
            )));
        }
        let moving = v != 0.0 || w != 0.0;
        if !moving || dt == 0.0 {
            return Ok(());
        }
        let nv = self.nv;
        let mut F = DMatrix::identity(nv, nv);
        let mut Q = DMatrix::zeros(nv, nv);
        let d = v * dt;
        let dpsi = w * dt;
        match self.cfg.model {
            VehicleModel::Position => {
                let (s, c) = psi.sin_cos();
                self.x[0] += d * c;
                self.x[1] += d * s;
                let q = match &self.cfg.odometry {
                    Some(o) => o.step_xy(d, dpsi, psi, var_psi),
                    None => {
                        // along-track random walk plus the cross-track effect of heading noise
                        let nrm = Vector2::new(-s, c);
                        Matrix2::identity() * (self.cfg.q_xy * dt)
                            + nrm * nrm.transpose() * (d * d * var_psi)
                    }
                };
                Q.view_mut((0, 0), (2, 2)).copy_from(&q);
            }
            VehicleModel::Pose => {
                // the unicycle f(x_v, u) (eq. 2.2 generalised, see crate::motion)
                let th = self.x[2];
                let (s, c) = th.sin_cos();
                self.x[0] += d * c;
                self.x[1] += d * s;
                self.x[2] = wrap_angle(th + dpsi);
                F[(0, 2)] = -d * s;
                F[(1, 2)] = d * c;
                match &self.cfg.odometry {
                    Some(o) => {
                        // Q = G Sigma_u G^T (eq. 2.11)
                        Q.view_mut((0, 0), (2, 2))
                            .copy_from(&o.step_xy(d, dpsi, th, 0.0));
                        Q[(2, 2)] = o.step_psi(d, dpsi);
                    }
                    None => {
                        Q[(0, 0)] = self.cfg.q_xy * dt;
                        Q[(1, 1)] = self.cfg.q_xy * dt;
                        Q[(2, 2)] = self.cfg.q_psi * dt;
                    }
                }
            }
        }
        self.propagate(&F, &Q);
        Ok(())
    }

    /// Fuses a heading measurement into the Pose model's `psi` (Joseph form). Ignored
    /// by the Position model, whose heading is an input.
    #[allow(non_snake_case)]
    pub fn update_heading(&mut self, psi: f64, sigma: f64) -> Result<(), GpfError> {
        if self.nv != 3 {
            return Ok(());
        }
        if !(psi.is_finite() && sigma.is_finite() && sigma > 0.0) {
            return Err(GpfError::InvalidObservation("bad heading".into()));
        }
        let n = self.x.len();
        let r = sigma * sigma;
        let s = self.P[(2, 2)] + r;
        let nu = wrap_angle(psi - self.x[2]);
        let W = self.P.column(2) / s; // n
        self.x += &W * nu;
        self.x[2] = wrap_angle(self.x[2]);
        // Joseph: A = P - W (H P), then A - (A H^T) W^T + W r W^T
        let hp = self.P.row(2).into_owned();
        let mut A = self.P.clone();
        A.ger(-1.0, &W, &hp.transpose(), 1.0);
        let ah = A.column(2).into_owned();
        A.ger(-1.0, &ah, &W, 1.0);
        A.ger(r, &W, &W, 1.0);
        symmetrise(&mut A);
        debug_assert_eq!(A.nrows(), n);
        self.P = A;
        Ok(())
    }

    fn heading_for(&self, obs: &VlmObservation) -> (f64, f64) {
        match self.cfg.model {
            VehicleModel::Position => (obs.heading, obs.sigma_heading.powi(2)),
            VehicleModel::Pose => (self.x[2], 0.0),
        }
    }

    /// eq. 2.30 and its Jacobian about the current estimate.
    #[allow(non_snake_case)]
    fn linearise(&self, id: LandmarkId, obs: &VlmObservation) -> Option<Linearised> {
        let off = self.nv + self.lb * *self.slot.get(&id)?;
        let (psi, var_psi) = self.heading_for(obs);
        let dx = self.x[off] - self.x[0];
        let dy = self.x[off + 1] - self.x[1];
        let q = dx * dx + dy * dy;
        if q < 1e-12 {
            return None;
        }
        let r = q.sqrt();
        let bias = if self.lb == 3 { self.x[off + 2] } else { 0.0 };
        let z_hat = Vector2::new(r + bias, wrap_angle(dy.atan2(dx) - psi));
        let mut H_v = nalgebra::Matrix2x3::zeros();
        H_v[(0, 0)] = -dx / r;
        H_v[(0, 1)] = -dy / r;
        H_v[(1, 0)] = dy / q;
        H_v[(1, 1)] = -dx / q;
        if self.nv == 3 {
            H_v[(1, 2)] = -1.0;
        }
        let H_l = nalgebra::Matrix2x3::new(dx / r, dy / r, 1.0, -dy / q, dx / q, 0.0);
        let R = Matrix2::new(
            obs.sigma_range.powi(2),
            0.0,
            0.0,
            obs.sigma_bearing.powi(2) + var_psi,
        );
        Some(Linearised {
            z_hat,
            H_v,
            H_l,
            R,
            off,
        })
    }

    /// `P H^T` (n x 2) using the sparsity of H.
    #[allow(non_snake_case)]
    fn p_ht(&self, m: &DMatrix<f64>, lin: &Linearised) -> OMatrix<f64, nalgebra::Dyn, U2> {
        let n = m.nrows();
        let mut out = OMatrix::<f64, nalgebra::Dyn, U2>::zeros(n);
        for c in 0..self.nv {
            let hc = lin.H_v.column(c);
            for r in 0..n {
                let pv = m[(r, c)];
                out[(r, 0)] += pv * hc[0];
                out[(r, 1)] += pv * hc[1];
            }
        }
        for c in 0..self.lb {
            let hc = lin.H_l.column(c);
            for r in 0..n {
                let pv = m[(r, lin.off + c)];
                out[(r, 0)] += pv * hc[0];
                out[(r, 1)] += pv * hc[1];
            }
        }
        out
    }

    /// Innovation `nu` and its covariance `S` (eq. 2.12) for landmark `id`.
    #[allow(non_snake_case)]
    pub fn innovation(
        &self,
        id: LandmarkId,
        obs: &VlmObservation,
    ) -> Option<(Vector2<f64>, Matrix2<f64>)> {
        let lin = self.linearise(id, obs)?;
        let pht = self.p_ht(&self.P, &lin);
        let mut HPHt = Matrix2::zeros();
        for r in 0..self.nv {
            HPHt += lin.H_v.column(r) * pht.row(r);
        }
        for r in 0..self.lb {
            HPHt += lin.H_l.column(r) * pht.row(lin.off + r);
        }
        let S = crate::linalg::sym2(&(HPHt + lin.R));
        let z = Vector2::new(obs.range, obs.bearing);
        let mut nu = z - lin.z_hat;
        nu.y = wrap_angle(nu.y);
        Some((nu, S))
    }

    /// Association candidates: innovation of `obs` against every mapped landmark.
    pub fn candidates(&self, obs: &VlmObservation) -> Vec<Candidate> {
        self.ids
            .iter()
            .filter_map(|&id| {
                let (nu, s) = self.innovation(id, obs)?;
                Some(Candidate { id, nu, s })
            })
            .collect()
    }

    /// The observed point in world coordinates and its covariance (vehicle + sensor).
    pub fn world_point(&self, obs: &VlmObservation) -> (Vector2<f64>, Matrix2<f64>) {
        let (psi, var_psi) = self.heading_for(obs);
        let th = obs.bearing + psi;
        let (s, c) = th.sin_cos();
        let p = Vector2::new(self.x[0] + obs.range * c, self.x[1] + obs.range * s);
        let g = Matrix2::new(c, -obs.range * s, s, obs.range * c);
        let var_th =
            obs.sigma_bearing.powi(2) + var_psi + if self.nv == 3 { self.P[(2, 2)] } else { 0.0 };
        let r = Matrix2::new(obs.sigma_range.powi(2), 0.0, 0.0, var_th);
        let cov = self.P.fixed_view::<2, 2>(0, 0).into_owned() + g * r * g.transpose();
        (p, cov)
    }

    /// Updates with an observation of the mapped landmark `id` if it passes the NIS
    /// gate (eq. 2.12-2.14, Joseph form).
    #[allow(non_snake_case)]
    pub fn update(&mut self, id: LandmarkId, obs: &VlmObservation) -> Result<AmfOutcome, GpfError> {
        obs.validate()?;
        let lin = self
            .linearise(id, obs)
            .ok_or(GpfError::UnknownLandmark(id))?;
        let (nu, S) = self
            .innovation(id, obs)
            .ok_or(GpfError::UnknownLandmark(id))?;
        let chol = S
            .cholesky()
            .ok_or_else(|| GpfError::Numerical("innovation covariance not pd".into()))?;
        let nis = nu.dot(&chol.solve(&nu));
        if nis.is_nan() || nis > self.gate {
            return Ok(AmfOutcome::Rejected { nis });
        }
        let mut lin = lin;
        let chol = match self.cfg.huber_k {
            Some(k) if nis > k * k => {
                // Huber weight k / sqrt(NIS) on the observation: R / weight, S follows
                let f = nis.sqrt() / k;
                let s2 = crate::linalg::sym2(&(S + lin.R * (f - 1.0)));
                lin.R *= f;
                s2.cholesky()
                    .ok_or_else(|| GpfError::Numerical("innovation covariance not pd".into()))?
            }
            _ => chol,
        };
        let pht = self.p_ht(&self.P, &lin); // n x 2
                                            // W = P H^T S^-1 (gain of 2.13)
        let Wt = chol.solve(&pht.transpose()); // 2 x n
        let W = Wt.transpose(); // n x 2
        self.x += &W * nu;
        if self.nv == 3 {
            self.x[2] = wrap_angle(self.x[2]);
        }
        // Joseph form in two rank-2 steps: A = (I - W H) P = P - W (P H^T)^T
        let mut A = self.P.clone();
        A.gemm(-1.0, &W, &pht.transpose(), 1.0);
        // A (I - W H)^T = A - (A H^T) W^T
        let aht = self.p_ht(&A, &lin);
        A.gemm(-1.0, &aht, &Wt, 1.0);
        // + W R W^T
        let wr = &W * lin.R;
        A.gemm(1.0, &wr, &Wt, 1.0);
        symmetrise(&mut A);
        self.P = A;
        Ok(AmfOutcome::Updated { nis })
    }

    /// Adds landmark `id` initialised from `obs`, with its full cross-covariances:
    /// `p = x_v + r [cos theta, sin theta]`, `P_ll = G_v P_vv G_v^T + G_z R G_z^T`,
    /// `P_l* = G_v P_v*`. With a range bias state `b` (prior `N(0, sigma_b^2)`,
    /// independent of the rest): `p = x_v + (r - b) u`, so `P_ll` gains
    /// `sigma_b^2 u u^T` and `P_pb = -sigma_b^2 u`.
    #[allow(non_snake_case)]
    pub fn add_landmark(&mut self, id: LandmarkId, obs: &VlmObservation) -> Result<(), GpfError> {
        obs.validate()?;
        if self.slot.contains_key(&id) {
            return Err(GpfError::Config(format!(
                "landmark {id} already in the AMF"
            )));
        }
        let (psi, var_psi) = self.heading_for(obs);
        let th = obs.bearing + psi;
        let (s, c) = th.sin_cos();
        let r = obs.range;
        let nv = self.nv;
        let n = self.x.len();
        let lb = self.lb;
        let mut Gv = DMatrix::zeros(2, nv);
        Gv[(0, 0)] = 1.0;
        Gv[(1, 1)] = 1.0;
        if nv == 3 {
            Gv[(0, 2)] = -r * s;
            Gv[(1, 2)] = r * c;
        }
        let Gz = Matrix2::new(c, -r * s, s, r * c);
        let R = Matrix2::new(
            obs.sigma_range.powi(2),
            0.0,
            0.0,
            obs.sigma_bearing.powi(2) + var_psi,
        );
        let pv = self.P.rows(0, nv).into_owned(); // nv x n
        let cross = &Gv * pv; // 2 x n
        let pvv = self.P.view((0, 0), (nv, nv)).into_owned();
        let pll = &Gv * pvv * Gv.transpose();
        let mut pll = Matrix2::new(pll[(0, 0)], pll[(0, 1)], pll[(1, 0)], pll[(1, 1)])
            + Gz * R * Gz.transpose();
        let u = Vector2::new(c, s);
        let var_b = self.cfg.range_bias_sigma.map_or(0.0, |b| b * b);
        if lb == 3 {
            pll += u * u.transpose() * var_b;
        }
        let mut x = DVector::zeros(n + lb);
        x.rows_mut(0, n).copy_from(&self.x);
        x[n] = self.x[0] + r * c;
        x[n + 1] = self.x[1] + r * s;
        let mut P = DMatrix::zeros(n + lb, n + lb);
        P.view_mut((0, 0), (n, n)).copy_from(&self.P);
        P.view_mut((n, 0), (2, n)).copy_from(&cross);
        P.view_mut((0, n), (n, 2)).copy_from(&cross.transpose());
        P.view_mut((n, n), (2, 2))
            .copy_from(&crate::linalg::sym2(&pll));
        if lb == 3 {
            P[(n + 2, n + 2)] = var_b;
            for k in 0..2 {
                P[(n + k, n + 2)] = -var_b * u[k];
                P[(n + 2, n + k)] = -var_b * u[k];
            }
        }
        self.x = x;
        self.P = P;
        self.slot.insert(id, self.ids.len());
        self.ids.push(id);
        Ok(())
    }

    /// Initialises `id` if new, else a gated update.
    pub fn observe(
        &mut self,
        id: LandmarkId,
        obs: &VlmObservation,
    ) -> Result<AmfOutcome, GpfError> {
        if self.slot.contains_key(&id) {
            self.update(id, obs)
        } else {
            self.add_landmark(id, obs)?;
            Ok(AmfOutcome::Initialised)
        }
    }
}
