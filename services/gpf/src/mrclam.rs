//! Loader for the UTIAS MRCLAM dataset text files (Leung, Halpern, Barfoot, Liu, "The
//! UTIAS Multi-Robot Cooperative Localization and Mapping Dataset", IJRR 30(8), 2011),
//! and its conversion to the offline event stream.
//!
//! The dataset has **no compass**. The GPF needs a global heading, so
//! [`to_events`] synthesises it from the Vicon ground truth plus white Gaussian noise
//! of a stated standard deviation; every result obtained this way must say so.
//!
//! This is the only module of the crate that reads files.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::GpfError;
use crate::observation::{wrap_angle, LandmarkId};
use crate::vocabulary::Event;

/// One camera measurement, barcode already mapped to the subject (landmark) id.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Time [s].
    pub t: f64,
    /// Subject id (6-20 are landmarks).
    pub subject: LandmarkId,
    /// Range [m].
    pub range: f64,
    /// Bearing in the robot frame [rad].
    pub bearing: f64,
}

/// A robot pose from the Vicon ground truth.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Time [s].
    pub t: f64,
    /// x [m].
    pub x: f64,
    /// y [m].
    pub y: f64,
    /// Heading [rad].
    pub theta: f64,
}

/// An odometry sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Odometry {
    /// Time [s].
    pub t: f64,
    /// Forward speed [m/s].
    pub v: f64,
    /// Yaw rate [rad/s].
    pub w: f64,
}

/// A landmark's surveyed position.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LandmarkTruth {
    /// Subject id.
    pub id: LandmarkId,
    /// x [m].
    pub x: f64,
    /// y [m].
    pub y: f64,
}

/// One robot's data from one MRCLAM dataset.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct MrclamDataset {
    /// Landmark measurements (observations of other robots removed).
    pub measurements: Vec<Measurement>,
    /// Odometry.
    pub odometry: Vec<Odometry>,
    /// Ground truth poses.
    pub groundtruth: Vec<Pose>,
    /// Landmark positions.
    pub landmarks: Vec<LandmarkTruth>,
    /// Measurements of other robots (subjects 1-5), skipped.
    pub robot_measurements: usize,
    /// Measurements whose barcode is not in `Barcodes.dat`, skipped.
    pub unknown_barcodes: usize,
}

/// Parses a whitespace-separated numeric table with `#` comments; every data line must
/// have exactly `cols` finite numbers. Errors name `file` and the 1-based line.
pub fn parse_table(
    text: &str,
    file: &Path,
    cols: usize,
) -> Result<Vec<(usize, Vec<f64>)>, GpfError> {
    let mut rows = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let err = |msg: String| GpfError::Parse {
            file: file.to_path_buf(),
            line: k + 1,
            msg,
        };
        let mut row = Vec::with_capacity(cols);
        for tok in line.split_whitespace() {
            let v: f64 = tok
                .parse()
                .map_err(|_| err(format!("'{tok}' is not a number")))?;
            if !v.is_finite() {
                return Err(err(format!("'{tok}' is not finite")));
            }
            row.push(v);
        }
        if row.len() != cols {
            return Err(err(format!("expected {cols} columns, found {}", row.len())));
        }
        rows.push((k + 1, row));
    }
    Ok(rows)
}

fn as_id(v: f64, file: &Path, line: usize, what: &str) -> Result<LandmarkId, GpfError> {
    if v.fract() != 0.0 || v < 0.0 || v > f64::from(u32::MAX) {
        return Err(GpfError::Parse {
            file: file.to_path_buf(),
            line,
            msg: format!("{what} {v} is not a non-negative integer"),
        });
    }
    Ok(v as LandmarkId)
}

fn read(path: &Path) -> Result<String, GpfError> {
    std::fs::read_to_string(path).map_err(|source| GpfError::Io {
        file: path.to_path_buf(),
        source,
    })
}

/// Parses the five files of one robot from their texts (`robot` names the files in
/// errors, e.g. "Robot1").
pub fn parse(
    dir: &Path,
    robot: &str,
    barcodes: &str,
    landmarks: &str,
    measurements: &str,
    odometry: &str,
    groundtruth: &str,
) -> Result<MrclamDataset, GpfError> {
    let f = |name: String| -> PathBuf { dir.join(name) };
    let bfile = f("Barcodes.dat".into());
    let mut bar: HashMap<LandmarkId, LandmarkId> = HashMap::new();
    for (ln, r) in parse_table(barcodes, &bfile, 2)? {
        bar.insert(
            as_id(r[1], &bfile, ln, "barcode")?,
            as_id(r[0], &bfile, ln, "subject")?,
        );
    }
    let lfile = f("Landmark_Groundtruth.dat".into());
    let mut lms = Vec::new();
    for (ln, r) in parse_table(landmarks, &lfile, 5)? {
        lms.push(LandmarkTruth {
            id: as_id(r[0], &lfile, ln, "subject")?,
            x: r[1],
            y: r[2],
        });
    }
    let mfile = f(format!("{robot}_Measurement.dat"));
    let mut ds = MrclamDataset {
        landmarks: lms,
        ..Default::default()
    };
    for (ln, r) in parse_table(measurements, &mfile, 4)? {
        let code = as_id(r[1], &mfile, ln, "barcode")?;
        match bar.get(&code) {
            None => ds.unknown_barcodes += 1,
            Some(&s) if s <= 5 => ds.robot_measurements += 1,
            Some(&s) => {
                if r[2] <= 0.0 {
                    return Err(GpfError::Parse {
                        file: mfile.clone(),
                        line: ln,
                        msg: format!("non-positive range {} at t={}", r[2], r[0]),
                    });
                }
                ds.measurements.push(Measurement {
                    t: r[0],
                    subject: s,
                    range: r[2],
                    bearing: r[3],
                })
            }
        }
    }
    let ofile = f(format!("{robot}_Odometry.dat"));
    ds.odometry = parse_table(odometry, &ofile, 3)?
        .into_iter()
        .map(|(_, r)| Odometry {
            t: r[0],
            v: r[1],
            w: r[2],
        })
        .collect();
    let gfile = f(format!("{robot}_Groundtruth.dat"));
    ds.groundtruth = parse_table(groundtruth, &gfile, 4)?
        .into_iter()
        .map(|(_, r)| Pose {
            t: r[0],
            x: r[1],
            y: r[2],
            theta: r[3],
        })
        .collect();
    for (name, sorted) in [
        (&mfile, ds.measurements.windows(2).all(|w| w[0].t <= w[1].t)),
        (&ofile, ds.odometry.windows(2).all(|w| w[0].t <= w[1].t)),
        (&gfile, ds.groundtruth.windows(2).all(|w| w[0].t <= w[1].t)),
    ] {
        if !sorted {
            return Err(GpfError::Parse {
                file: name.clone(),
                line: 0,
                msg: "times are not in increasing order".into(),
            });
        }
    }
    Ok(ds)
}

/// Loads robot `robot` (e.g. "Robot1") of the dataset in `dir`.
pub fn load(dir: &Path, robot: &str) -> Result<MrclamDataset, GpfError> {
    parse(
        dir,
        robot,
        &read(&dir.join("Barcodes.dat"))?,
        &read(&dir.join("Landmark_Groundtruth.dat"))?,
        &read(&dir.join(format!("{robot}_Measurement.dat")))?,
        &read(&dir.join(format!("{robot}_Odometry.dat")))?,
        &read(&dir.join(format!("{robot}_Groundtruth.dat")))?,
    )
}

impl MrclamDataset {
    /// Ground-truth pose at `t`, linearly interpolated (angle on the shortest arc).
    pub fn pose_at(&self, t: f64) -> Option<Pose> {
        let g = &self.groundtruth;
        let k = g.partition_point(|p| p.t <= t);
        if k == 0 || k >= g.len() {
            return None;
        }
        let (a, b) = (g[k - 1], g[k]);
        let dt = b.t - a.t;
        let u = if dt > 0.0 { (t - a.t) / dt } else { 0.0 };
        Some(Pose {
            t,
            x: a.x + u * (b.x - a.x),
            y: a.y + u * (b.y - a.y),
            theta: wrap_angle(a.theta + u * wrap_angle(b.theta - a.theta)),
        })
    }
}

/// How to turn a dataset into events.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImportOptions {
    /// Standard deviation of the synthetic heading noise added to the ground truth [rad].
    pub heading_sigma: f64,
    /// Seed of the noise generator.
    pub seed: u64,
    /// Range standard deviation assigned to the camera measurements [m].
    pub sigma_range: f64,
    /// Bearing standard deviation assigned to the camera measurements [rad].
    pub sigma_bearing: f64,
    /// Skip this much time from the start of the ground truth [s].
    pub start: f64,
    /// Keep at most this much time [s].
    pub duration: Option<f64>,
    /// Emit every n-th ground-truth pose as a truth event (0: none).
    pub truth_every: usize,
}

impl Default for ImportOptions {
    fn default() -> Self {
        Self {
            heading_sigma: 0.01,
            seed: 1,
            sigma_range: 0.1,
            sigma_bearing: 0.03,
            start: 0.0,
            duration: None,
            truth_every: 10,
        }
    }
}

/// SplitMix64 with Box-Muller: a tiny deterministic normal generator, so the library
/// needs no RNG dependency for the heading synthesis.
#[derive(Clone, Debug)]
pub struct NormalNoise {
    state: u64,
    spare: Option<f64>,
}

impl NormalNoise {
    /// A generator with `seed`.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// One N(0, 1) sample.
    pub fn sample(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// One robot of the dev set as issue 15 prescribes its input: `Robot{robot}` of `dir`,
/// heading = ground truth + N(0, `heading_deg` degrees), range and bearing sigmas
/// 0.15 m / 0.05 rad, the import's other defaults.
pub fn dev_set_events(dir: &Path, robot: usize, heading_deg: f64) -> Result<Vec<Event>, GpfError> {
    let ds = load(dir, &format!("Robot{robot}"))?;
    let opt = ImportOptions {
        heading_sigma: heading_deg.to_radians(),
        sigma_range: 0.15,
        sigma_bearing: 0.05,
        ..ImportOptions::default()
    };
    to_events(&ds, &opt)
}

/// Converts the dataset to the offline event stream, times relative to the first
/// ground-truth pose. Heading events (ground truth + noise, see the module docs) are
/// emitted at every odometry and measurement time; measurements carry their subject as
/// the label.
pub fn to_events(ds: &MrclamDataset, opt: &ImportOptions) -> Result<Vec<Event>, GpfError> {
    if !(opt.heading_sigma > 0.0 && opt.sigma_range > 0.0 && opt.sigma_bearing > 0.0) {
        return Err(GpfError::Config("import sigmas must be > 0".into()));
    }
    let t0 = ds
        .groundtruth
        .first()
        .map(|p| p.t)
        .ok_or_else(|| GpfError::Config("dataset has no ground truth".into()))?;
    let lo = t0 + opt.start;
    let hi = opt.duration.map_or(f64::INFINITY, |d| lo + d);
    let inside = |t: f64| t >= lo && t <= hi;
    let mut noise = NormalNoise::new(opt.seed);
    let mut ev: Vec<(f64, u8, Event)> = Vec::new();
    let mut heading = |t: f64, ev: &mut Vec<(f64, u8, Event)>| {
        if let Some(p) = ds.pose_at(t) {
            ev.push((
                t,
                0,
                Event::Heading {
                    t: t - t0,
                    psi: wrap_angle(p.theta + opt.heading_sigma * noise.sample()),
                    sigma: opt.heading_sigma,
                },
            ));
        }
    };
    for o in ds.odometry.iter().filter(|o| inside(o.t)) {
        heading(o.t, &mut ev);
        ev.push((
            o.t,
            1,
            Event::Odometry {
                t: o.t - t0,
                v: o.v,
                w: o.w,
            },
        ));
    }
    let mut last_heading_t = f64::NAN;
    for m in ds.measurements.iter().filter(|m| inside(m.t)) {
        if m.t != last_heading_t {
            heading(m.t, &mut ev);
            last_heading_t = m.t;
        }
        ev.push((
            m.t,
            3,
            Event::Landmark {
                t: m.t - t0,
                range: m.range,
                bearing: m.bearing,
                sigma_range: opt.sigma_range,
                sigma_bearing: opt.sigma_bearing,
                label: Some(m.subject),
            },
        ));
    }
    if opt.truth_every > 0 {
        for p in ds
            .groundtruth
            .iter()
            .step_by(opt.truth_every)
            .filter(|p| inside(p.t))
        {
            ev.push((
                p.t,
                2,
                Event::Truth {
                    t: p.t - t0,
                    x: p.x,
                    y: p.y,
                    psi: p.theta,
                },
            ));
        }
    }
    ev.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut out: Vec<Event> = ds
        .landmarks
        .iter()
        .map(|l| Event::LandmarkTruth {
            id: l.id,
            x: l.x,
            y: l.y,
        })
        .collect();
    out.extend(ev.into_iter().map(|e| e.2));
    Ok(out)
}
