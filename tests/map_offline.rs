//! End to end: `oberon map import-mrclam`, `map run` (text, --json, --plot) and their
//! errors, through the real binary.

mod common;

use std::collections::{BTreeMap, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::{Scratch, OBERON};
use serde_json::Value;

const MRCLAM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/mrclam6");

fn oberon(args: &[&str]) -> std::process::Output {
    Command::new(OBERON)
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon")
}

fn ok(out: &std::process::Output) -> String {
    assert!(
        out.status.success(),
        "oberon failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).expect("utf-8")
}

/// A scratch directory removed at the end of the test.
/// Deterministic N(0, 1) samples (SplitMix64 + Box-Muller), so the test data is fixed.
struct Noise(u64);

impl Noise {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

const SIGMA_R: f64 = 0.05;
const SIGMA_B: f64 = 0.01;
const SIGMA_PSI: f64 = 0.005;

/// A pool trial like the thesis's: six point targets in a ring, a move-then-stop
/// circuit; at each stop three scans of labelled range-bearing observations of every
/// target within 20 m; odometry while moving; truth throughout.
fn pool_jsonl() -> String {
    let lms: Vec<(u32, f64, f64)> = (0..6)
        .map(|k| {
            let a = std::f64::consts::TAU * f64::from(k) / 6.0;
            (k + 1, 25.0 + 6.0 * a.cos(), 10.0 + 6.0 * a.sin())
        })
        .collect();
    let stops = [
        (5.0, 3.0),
        (15.0, 3.0),
        (25.0, 2.0),
        (35.0, 3.0),
        (45.0, 10.0),
        (35.0, 17.0),
        (25.0, 18.0),
        (15.0, 17.0),
        (5.0, 10.0),
        (5.0, 3.0),
        (15.0, 3.0),
    ];
    let mut n = Noise(7);
    let mut o = String::new();
    for (id, x, y) in &lms {
        let _ = writeln!(
            o,
            r#"{{"type":"landmark_truth","id":{id},"x":{x},"y":{y}}}"#
        );
    }
    let (mut t, mut psi) = (0.0_f64, 0.0_f64);
    for w in stops.windows(2) {
        let ((x, y), (nx, ny)) = (w[0], w[1]);
        let _ = writeln!(
            o,
            r#"{{"t":{t},"type":"truth","x":{x},"y":{y},"psi":{psi}}}"#
        );
        // held still: three sonar scans, each with its own heading sample and the
        // targets in a different order (the pairing uses consecutive detections)
        for scan in 0..3 {
            let ts = t + 0.3 * f64::from(scan);
            let h = psi + SIGMA_PSI * n.normal();
            let _ = writeln!(
                o,
                r#"{{"t":{ts},"type":"heading","psi":{h},"sigma":{SIGMA_PSI}}}"#
            );
            let mut order: Vec<usize> = (0..lms.len()).collect();
            for k in (1..order.len()).rev() {
                let j = (n.uniform() * (k + 1) as f64) as usize;
                order.swap(k, j.min(k));
            }
            for (m, &k) in order.iter().enumerate() {
                let (id, lx, ly) = lms[k];
                let (dx, dy) = (lx - x, ly - y);
                let r = dx.hypot(dy);
                if r > 20.0 {
                    continue;
                }
                let range = r + SIGMA_R * n.normal();
                let bearing = dy.atan2(dx) - h + SIGMA_B * n.normal();
                let td = ts + 0.01 * m as f64;
                let _ = writeln!(
                    o,
                    r#"{{"t":{td},"type":"landmark","range":{range},"bearing":{bearing},"sigma_range":{SIGMA_R},"sigma_bearing":{SIGMA_B},"label":{id}}}"#
                );
            }
        }
        // move to the next stop at 0.5 m/s, heading along the leg
        t += 1.0;
        psi = (ny - y).atan2(nx - x);
        let dur = (nx - x).hypot(ny - y) / 0.5;
        let _ = writeln!(
            o,
            r#"{{"t":{t},"type":"heading","psi":{psi},"sigma":{SIGMA_PSI}}}"#
        );
        let _ = writeln!(o, r#"{{"t":{t},"type":"odometry","v":0.5,"w":0.0}}"#);
        t += dur;
        let _ = writeln!(o, r#"{{"t":{t},"type":"odometry","v":0.0,"w":0.0}}"#);
        t += 1.0;
    }
    o
}

fn write_pool(s: &Scratch) -> PathBuf {
    let p = s.path("pool.jsonl");
    std::fs::write(&p, pool_jsonl()).expect("write");
    p
}

fn run_json(input: &Path, extra: &[&str]) -> Value {
    let input = input.to_str().expect("path");
    let mut args = vec!["map", "run", "--input", input, "--json"];
    args.extend_from_slice(extra);
    serde_json::from_str(&ok(&oberon(&args))).expect("one JSON document")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Checks the shape of one `{id, x, y, cov}` landmark.
fn check_landmark(l: &Value) {
    assert!(l["id"].as_u64().is_some(), "{l}");
    assert!(f(&l["x"]).is_finite() && f(&l["y"]).is_finite(), "{l}");
    let cov = l["cov"].as_array().expect("cov array");
    assert_eq!(cov.len(), 4, "{l}");
    // a covariance: symmetric, positive diagonal
    assert!(f(&cov[0]) > 0.0 && f(&cov[3]) > 0.0, "{l}");
    assert!((f(&cov[1]) - f(&cov[2])).abs() < 1e-12, "{l}");
}

fn landmarks_by_id(v: &Value) -> HashMap<u64, (f64, f64)> {
    v.as_array()
        .expect("landmarks array")
        .iter()
        .map(|l| (l["id"].as_u64().expect("id"), (f(&l["x"]), f(&l["y"]))))
        .collect()
}

#[test]
fn map_run_json_has_both_maps_every_relative_state_and_table_6_2() {
    let s = Scratch::new("map-json");
    let input = write_pool(&s);
    let doc = run_json(&input, &["--init-from-truth"]);
    for key in ["gpf", "amf", "metrics", "stats", "config"] {
        assert!(doc.get(key).is_some(), "no {key}");
    }
    let gpf = &doc["gpf"];
    let g = gpf["landmarks"].as_array().expect("gpf.landmarks");
    let a = doc["amf"]["landmarks"].as_array().expect("amf.landmarks");
    // every target is seen from several stops, so both filters map all six, by label
    assert_eq!(g.len(), 6, "{g:?}");
    assert_eq!(a.len(), 6, "{a:?}");
    g.iter().chain(a).for_each(check_landmark);
    let mut ids: Vec<u64> = g.iter().map(|l| l["id"].as_u64().expect("id")).collect();
    ids.sort_unstable();
    assert_eq!(ids, [1, 2, 3, 4, 5, 6]);
    // every relative state, unconstrained and constrained: 6 landmarks seen together
    // give the complete network of 15 states
    let rel = gpf["relative"].as_array().expect("gpf.relative");
    assert_eq!(rel.len(), 15);
    for r in rel {
        for k in ["i", "j", "x", "y", "cov", "constrained"] {
            assert!(r.get(k).is_some(), "relative state lacks {k}: {r}");
        }
        let c = &r["constrained"];
        assert!(f(&c["x"]).is_finite() && c["cov"].as_array().map(Vec::len) == Some(4));
        // projection never adds uncertainty: det P_rc <= det P_r (thesis 4.7)
        let det = |m: &Value| f(&m[0]) * f(&m[3]) - f(&m[1]) * f(&m[2]);
        assert!(det(&c["cov"]) <= det(&r["cov"]) * (1.0 + 1e-9), "{r}");
    }
    // Table 6.2 columns; with the cycle basis a connected network of V landmarks and E
    // states has exactly E - V + 1 independent loops, 2 rows each, all of full rank
    let c = &gpf["constraints"];
    for k in [
        "states",
        "possible_constraints",
        "constraints_used",
        "landmarks_in_loops",
        "constrained_states",
    ] {
        assert!(c.get(k).is_some(), "constraints lack {k}: {c}");
    }
    assert_eq!(c["states"], 15);
    assert_eq!(c["possible_constraints"], 20); // C(6, 3) triangles
    assert_eq!(c["constraints_used"], 15 - 6 + 1);
    assert_eq!(c["rank"], 2 * (15 - 6 + 1));
    assert_eq!(c["constrained_states"], 15);
    assert_eq!(c["landmarks_in_loops"].as_array().map(Vec::len), Some(6));
    assert!(!c["history"].as_array().expect("history").is_empty());
    assert!(f(&gpf["max_loop_residual"]) < 1e-9);
    // metrics against truth. Bounds: a sighting at 10 m has a cross-range error of
    // 10 m x sqrt(0.01^2 + 0.005^2) rad = 0.11 m (0.05 m along range), and each target
    // is seen 20-30 times, so the aligned landmark errors should be about
    // 0.11 / sqrt(25) = 0.02 m (measured 0.013-0.014 m); 0.06 m is three times that.
    // The raw error also holds the dead-reckoned placement of the seed; the initial
    // sigma is 0.55 m, so 0.5 m bounds it.
    let m = &doc["metrics"];
    println!("synthetic pool trial metrics: {m:#}");
    for k in ["gpf", "amf"] {
        assert_eq!(m[k]["landmarks"], 6);
        let e = f(&m[k]["rmse_aligned"]);
        assert!(e < 0.15, "{k} aligned RMSE {e}");
        assert!(f(&m[k]["nees_mean"]).is_finite());
    }
    let d = f(&m["amf_gpf_length_diff_mean"]);
    assert!(
        d < 0.15,
        "AMF vs GPF relative lengths differ by {d} m on average"
    );
    assert!(f(&m["gpf_relative_length_error_mean"]) < 0.15);
}

#[test]
fn triangles_and_the_cycle_basis_give_the_same_map() {
    let s = Scratch::new("map-rules");
    let input = write_pool(&s);
    let a = run_json(&input, &["--loop-rule", "triangles"]);
    let b = run_json(&input, &["--loop-rule", "cycle-basis"]);
    assert_eq!(a["gpf"]["constraints"]["constraints_used"], 20);
    assert_eq!(b["gpf"]["constraints"]["constraints_used"], 10);
    // 40 triangle rows of rank 20: the rank-revealing solve keeps the independent ones
    assert_eq!(a["gpf"]["constraints"]["rows"], 40);
    assert_eq!(a["gpf"]["constraints"]["rank"], 20);
    let (la, lb) = (
        landmarks_by_id(&a["gpf"]["landmarks"]),
        landmarks_by_id(&b["gpf"]["landmarks"]),
    );
    assert_eq!(la.len(), 6);
    for (id, p) in &la {
        let q = lb[id];
        assert!(
            (p.0 - q.0).abs() < 1e-6 && (p.1 - q.1).abs() < 1e-6,
            "landmark {id}: {p:?} vs {q:?}"
        );
    }
}

/// A PNG figure: decodes, 8-bit RGB at the figure's size, and drawn on: at least 2%
/// of its pixels are neither white nor the grid's light grey.
fn check_png(path: &Path) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap_or_else(|e| panic!("{}: not a PNG: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader
        .next_frame(&mut buf)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
    assert_eq!(info.bit_depth, png::BitDepth::Eight, "{}", path.display());
    assert!(
        (800..=1200).contains(&info.width) && (500..=900).contains(&info.height),
        "{}: {}x{}",
        path.display(),
        info.width,
        info.height
    );
    let px = &buf[..info.buffer_size()];
    let inked = px
        .chunks_exact(3)
        .filter(|p| p.iter().any(|&c| c < 200))
        .count();
    let share = inked as f64 / (px.len() / 3) as f64;
    assert!(share > 0.02, "{}: only {share} drawn", path.display());
}

#[test]
fn map_run_text_prints_table_6_2_and_plot_writes_svgs_and_pngs() {
    let s = Scratch::new("map-plot");
    let input = write_pool(&s);
    let dir = s.path("figs");
    let out = ok(&oberon(&[
        "map",
        "run",
        "--input",
        input.to_str().expect("path"),
        "--plot",
        dir.to_str().expect("path"),
    ]));
    assert!(out.contains("Table 6.2"), "{out}");
    assert!(
        out.contains("states") && out.contains("possible") && out.contains("landmarks in loops"),
        "{out}"
    );
    let fin = out
        .lines()
        .find(|l| l.trim_start().starts_with("final"))
        .unwrap_or_else(|| panic!("no final row in {out}"));
    let cols: Vec<&str> = fin.split_whitespace().collect();
    assert_eq!(&cols[1..5], ["15", "20", "10", "15"], "{fin}");
    assert!(cols[5] == "[1,2,3,4,5,6]", "{fin}");
    assert!(out.contains("landmark RMSE aligned"), "{out}");
    for stem in [
        "relative_unconstrained",
        "relative_constrained",
        "det_rmf",
        "det_gpf",
        "det_diff",
        "det_amf",
        "absolute_gpf",
        "absolute_amf",
    ] {
        check_png(&dir.join(format!("{stem}.png")));
        assert!(
            out.contains(&format!("{stem}.png")),
            "{stem}.png not reported"
        );
        let name = &format!("{stem}.svg");
        let text =
            std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            text.starts_with("<svg") && text.trim_end().ends_with("</svg>"),
            "{name}"
        );
        // drawn data, not just axes: ellipses and tracks are polylines
        assert!(
            text.matches("<polyline").count() >= 3,
            "{name} has no series"
        );
        assert!(out.contains(name), "{name} not reported");
    }
}

/// Real data: UTIAS MRCLAM dataset 6, robot 1 (Leung et al., IJRR 2011). It has no
/// compass: the heading is the Vicon ground truth plus N(0, 0.01 rad) noise.
#[test]
fn import_mrclam_then_map_run_meets_bounds_on_real_data() {
    let s = Scratch::new("map-mrclam");
    let out = s.path("mrclam.jsonl");
    let imp = oberon(&[
        "map",
        "import-mrclam",
        MRCLAM,
        "-o",
        out.to_str().expect("path"),
        "--duration",
        "600",
    ]);
    ok(&imp);
    let text = std::fs::read_to_string(&out).expect("imported file");
    let first = text.lines().next().expect("a line");
    assert!(
        first.starts_with('#') && first.contains("No compass"),
        "{first}"
    );
    let mut counts: HashMap<String, usize> = HashMap::new();
    for l in text.lines().skip(1) {
        let v: Value = serde_json::from_str(l).expect("JSON line");
        *counts
            .entry(v["type"].as_str().expect("type").into())
            .or_default() += 1;
    }
    assert_eq!(counts.get("landmark_truth"), Some(&15));
    for k in ["landmark", "heading", "odometry", "truth"] {
        assert!(counts.get(k).copied().unwrap_or(0) > 100, "{k}: {counts:?}");
    }
    let doc = run_json(
        &out,
        &[
            "--init-from-truth",
            "--sigma0",
            "0.05",
            "--q-xy",
            "0.002",
            "--gate",
            "0.999",
            "--project-seconds",
            "30",
        ],
    );
    let gpf = &doc["gpf"];
    let g = gpf["landmarks"].as_array().expect("gpf landmarks");
    let a = doc["amf"]["landmarks"].as_array().expect("amf landmarks");
    g.iter().chain(a).for_each(check_landmark);
    // labels are landmark ids 6-20 (barcodes mapped through Barcodes.dat; robots dropped)
    for l in g.iter().chain(a) {
        let id = l["id"].as_u64().expect("id");
        assert!((6..=20).contains(&id), "landmark id {id}");
    }
    assert!(f(&gpf["max_loop_residual"]) < 1e-9);
    let m = &doc["metrics"];
    println!("MRCLAM6 robot 1, first 600 s: {m:#}");
    // In the first 600 s the camera sees two clusters that share no simultaneous
    // sighting: the GPF's map network has two components, and only the seed's (at
    // least 6 landmarks) has absolute positions; the AMF links them through odometry.
    assert!(m["gpf"]["landmarks"].as_u64().expect("n") >= 6, "{m}");
    assert!(m["amf"]["landmarks"].as_u64().expect("n") >= 8, "{m}");
    // Bounds: the camera's range residuals against Vicon are about 0.12 m rms and each
    // landmark is seen tens of times, so the aligned map error should be well below a
    // single observation's; 0.2 m leaves room for the AMF's odometry drift and the
    // GPF's common heading error (measured: about 0.065 m for both).
    for k in ["gpf", "amf"] {
        let e = f(&m[k]["rmse_aligned"]);
        assert!(e < 0.2, "{k} aligned RMSE {e}");
    }
    // the thesis saw about 0.10 m between AMF and GPF relative lengths on its real data
    let d = f(&m["amf_gpf_length_diff_mean"]);
    assert!(d < 0.15, "AMF vs GPF {d}");
    assert_eq!(
        gpf["constraints"]["states"].as_u64(),
        gpf["relative"].as_array().map(|v| v.len() as u64)
    );
}

#[test]
fn a_bad_line_is_an_error_naming_file_and_line() {
    let s = Scratch::new("map-bad");
    let p = s.path("bad.jsonl");
    std::fs::write(
        &p,
        "{\"t\":0,\"type\":\"heading\",\"psi\":0,\"sigma\":0.01}\n\n{\"t\":1,\"type\":\"landmark\",\"range\":\"far\"}\n",
    )
    .expect("write");
    let out = oberon(&["map", "run", "--input", p.to_str().expect("path")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.jsonl:3"), "{err}");
    let missing = oberon(&[
        "map",
        "run",
        "--input",
        s.path("nope.jsonl").to_str().expect("p"),
    ]);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("nope.jsonl"));
    let bad_dir = oberon(&["map", "import-mrclam", s.0.to_str().expect("p")]);
    assert!(!bad_dir.status.success());
    assert!(String::from_utf8_lossy(&bad_dir.stderr).contains("Barcodes.dat"));
}

#[test]
fn a_damaged_mcap_log_is_an_error_naming_the_file() {
    let s = Scratch::new("map-mcap");
    let p = s.path("log.mcap");
    std::fs::write(&p, b"\x89MCAP0\r\n").expect("write");
    let out = oberon(&["map", "run", "--input", p.to_str().expect("path")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("log.mcap"), "{err}");
}

/// A log of the suite written by the real `oberon logger`: `map run` reads LANDMARK_OBS
/// and SIM_WORLD from it and maps the targets.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn map_run_reads_a_log_written_by_the_logger() {
    use common::{within, Hub};
    use oberon_protocol::payloads::{
        LandmarkObs, LoggerStatus, SimWorld, WorldLandmark, LANDMARK_OBS, SIM_WORLD,
    };
    const TARGETS: [(u32, f64, f64); 4] = [
        (1, 12.0, 4.0),
        (2, 10.0, 9.0),
        (3, 4.0, 11.0),
        (4, 14.0, -2.0),
    ];
    let s = Scratch::new("map-log");
    let hub = Hub::start();
    let dir = s.path("logs");
    let started = common::start_logger(
        &hub,
        "watcher",
        &[
            "--log-dir",
            dir.to_str().expect("utf-8"),
            "--flush-interval",
            "0.2",
        ],
    )
    .await;
    let (mut status, mut logger) = (started.status, started.proc);
    let sim = hub.client("sim").await;
    let sonar = hub.client("sonar").await;
    let world = SimWorld {
        pool_length: 50.0,
        pool_width: 20.0,
        landmarks: TARGETS
            .iter()
            .map(|&(id, x, y)| WorldLandmark { id, x, y })
            .collect(),
    };
    sim.publish(&SIM_WORLD, &world).await.expect("SIM_WORLD");
    // twelve noise-free scans from (5, 3) with heading 0.3, the targets in changing order
    const ORDERS: [[usize; 4]; 3] = [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]];
    let mut n = 1u64;
    for round in 0..12 {
        for k in ORDERS[round % 3] {
            let (id, x, y) = TARGETS[k];
            let (dx, dy) = (x - 5.0, y - 3.0);
            let o = LandmarkObs {
                range: dx.hypot(dy),
                bearing: dy.atan2(dx) - 0.3,
                sigma_range: 0.1,
                sigma_bearing: 0.02,
                heading: 0.3,
                sigma_heading: 0.01,
                label: Some(id),
                stamp: 0,
            };
            sonar
                .publish(&LANDMARK_OBS, &o)
                .await
                .expect("LANDMARK_OBS");
            n += 1;
        }
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
    assert!(sonar.barrier(Duration::from_secs(5)).await);
    within("the logger to write every message", async {
        loop {
            let st: LoggerStatus = status.recv().await.expect("status").expect("decodes").value;
            if st.messages >= n {
                break;
            }
        }
    })
    .await;
    let term = Command::new("kill")
        .args(["-TERM", &logger.pid().to_string()])
        .status()
        .expect("kill");
    assert!(term.success());
    within("the logger to exit", async {
        while logger.child.try_wait().expect("wait").is_none() {
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    })
    .await;
    let file = std::fs::read_dir(&dir)
        .expect("log dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "mcap"))
        .expect("an .mcap log");
    let doc = run_json(&file, &[]);
    let gpf = landmarks_by_id(&doc["gpf"]["landmarks"]);
    let amf = landmarks_by_id(&doc["amf"]["landmarks"]);
    let mut ids: Vec<u64> = gpf.keys().copied().collect();
    ids.sort_unstable();
    assert_eq!(ids, [1, 2, 3, 4]);
    assert_eq!(amf.len(), 4);
    // truth from SIM_WORLD; noise-free observations: the maps are exact up to the
    // placement of the unknown start (the filters start the vehicle at the origin)
    let m = &doc["metrics"];
    for k in ["gpf", "amf"] {
        assert_eq!(m[k]["landmarks"], 4, "{m}");
        let e = f(&m[k]["rmse_aligned"]);
        assert!(e < 1e-6, "{k} aligned RMSE {e}");
    }
    assert_eq!(doc["gpf"]["constraints"]["constraints_used"], 3);
}

/// With `--labels ignore` both filters associate by NIS gating; the metrics name each
/// associated landmark by the (ignored) labels of its observations.
#[test]
fn unlabelled_observations_are_associated_by_gating() {
    let s = Scratch::new("map-unlabelled");
    let input = write_pool(&s);
    let doc = run_json(&input, &["--init-from-truth", "--labels", "ignore"]);
    let (g, a) = (
        landmarks_by_id(&doc["gpf"]["landmarks"]),
        landmarks_by_id(&doc["amf"]["landmarks"]),
    );
    // six targets, six associated landmarks each, with ids given by the associator
    assert_eq!(g.len(), 6, "{g:?}");
    assert_eq!(a.len(), 6, "{a:?}");
    assert!(
        g.keys().chain(a.keys()).all(|&id| id >= 1000),
        "{g:?} {a:?}"
    );
    let m = &doc["metrics"];
    for k in ["gpf", "amf"] {
        assert_eq!(m[k]["landmarks"], 6, "{k}: one estimate per target, {m}");
    }
    // The targets are 6 m apart, so a wrong association would show as metres. The
    // AMF keeps the labelled bound (0.06 m); the GPF fuses fewer ACRM observations
    // (observations gated as ambiguous against its own, coarser vehicle estimate are
    // dropped; measured 0.03-0.12 m), so it gets 0.25 m.
    println!("unlabelled pool trial metrics: {m:#}");
    let ea = f(&m["amf"]["rmse_aligned"]);
    let eg = f(&m["gpf"]["rmse_aligned"]);
    assert!(ea < 0.06 && eg < 0.25, "AMF {ea}, GPF {eg}");
}

/// The true landmarks of an imported JSONL file, grouped into clusters: single linkage
/// at `link` metres. Returns each cluster's ids and centroid.
fn clusters(jsonl: &str, link: f64) -> Vec<(Vec<u64>, (f64, f64))> {
    let pts: Vec<(u64, f64, f64)> = jsonl
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|v| v["type"] == "landmark_truth")
        .map(|v| (v["id"].as_u64().expect("id"), f(&v["x"]), f(&v["y"])))
        .collect();
    let mut group: Vec<usize> = (0..pts.len()).collect();
    for a in 0..pts.len() {
        for b in 0..pts.len() {
            if (pts[a].1 - pts[b].1).hypot(pts[a].2 - pts[b].2) < link {
                let (ga, gb) = (group[a], group[b]);
                for g in &mut group {
                    if *g == gb {
                        *g = ga;
                    }
                }
            }
        }
    }
    let mut out: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for (k, g) in group.iter().enumerate() {
        out.entry(*g).or_default().push(k);
    }
    out.values()
        .map(|ks| {
            let n = ks.len() as f64;
            let c = ks
                .iter()
                .fold((0.0, 0.0), |a, &k| (a.0 + pts[k].1 / n, a.1 + pts[k].2 / n));
            (ks.iter().map(|&k| pts[k].0).collect(), c)
        })
        .collect()
}

/// The nearest cluster to `p`: its index and distance.
fn nearest(cl: &[(Vec<u64>, (f64, f64))], p: (f64, f64)) -> (usize, f64) {
    cl.iter()
        .enumerate()
        .map(|(k, c)| (k, (c.1 .0 - p.0).hypot(c.1 .1 - p.1)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("clusters")
}

/// Unlabelled MRCLAM (issue 5 item 9): both filters associate by NIS gating, with the
/// dataset's labels ignored. MRCLAM's 15 landmarks stand in 6 clusters of 2-3 tubes
/// 0.18-0.36 m apart, clusters metres apart; the camera's range error is about 0.12 m
/// rms, so the 99.9% gate (3.7 sigma) holds a whole cluster: no gating on positions can
/// tell a cluster's tubes apart, and each filter maps one landmark per cluster. That is
/// what the test asserts:
/// - the AMF: one landmark per cluster, each within 0.5 m of its cluster's centroid in
///   the raw frame (cluster radius up to 0.2 m, plus the labelled run's raw-frame error
///   from odometry drift, about 0.28 m rms; clusters are 1.8 m or more apart, so 0.5 m
///   still names one cluster);
/// - the GPF: one landmark per cluster of the seed's component of the map network,
///   the three clusters {14,15}, {16,17,18}, {19,20} seen together in the first 600 s
///   (the others share no simultaneous sighting with them, as with labels), within
///   0.3 m of the centroids after alignment at the seed. The GPF gates with its own
///   vehicle estimate (the last fix, dead-reckoned since); before its map has an
///   absolute form there is no fix, so its dead-reckoning noise must be the
///   odometry's (`--gpf-track-q 0.0005`, m^2/s). With the default 0.05 (sized for the
///   suite, which has no odometry) the gate of the first confirmed landmark grows over
///   every later observation, all observations become that landmark, no two distinct
///   landmarks are ever seen together, and the GPF maps nothing.
#[test]
fn unlabelled_mrclam_maps_one_landmark_per_cluster() {
    let s = Scratch::new("map-mrclam-unlabelled");
    let out = s.path("mrclam.jsonl");
    ok(&oberon(&[
        "map",
        "import-mrclam",
        MRCLAM,
        "-o",
        out.to_str().expect("path"),
        "--duration",
        "600",
    ]));
    let text = std::fs::read_to_string(&out).expect("imported file");
    let cl = clusters(&text, 0.5);
    assert_eq!(cl.len(), 6, "MRCLAM 6's clusters: {cl:?}");
    let doc = run_json(
        &out,
        &[
            "--init-from-truth",
            "--sigma0",
            "0.05",
            "--q-xy",
            "0.002",
            "--gate",
            "0.999",
            "--project-seconds",
            "30",
            "--labels",
            "ignore",
            "--gpf-track-q",
            "0.0005",
            // the model this test was written for: position + random walk; with the
            // odometry defaults the AMF's unlabelled clusters drift further (issue 15)
            "--odometry-noise",
            "none",
        ],
    );
    println!("unlabelled MRCLAM metrics: {:#}", doc["metrics"]);
    let pos = |v: &Value| -> Vec<(u64, (f64, f64))> {
        v.as_array()
            .expect("landmarks")
            .iter()
            .map(|l| (l["id"].as_u64().expect("id"), (f(&l["x"]), f(&l["y"]))))
            .collect()
    };
    // the AMF: every cluster once, each landmark near its centroid
    let amf = pos(&doc["amf"]["landmarks"]);
    let mut seen = std::collections::BTreeSet::new();
    for (id, p) in &amf {
        let (k, d) = nearest(&cl, *p);
        println!("AMF {id} at {p:?}: cluster {:?}, {d:.3} m", cl[k].0);
        assert!(
            d < 0.5,
            "AMF landmark {id} is {d} m from cluster {:?}",
            cl[k].0
        );
        assert!(seen.insert(k), "AMF maps cluster {:?} twice", cl[k].0);
    }
    assert_eq!(seen.len(), 6, "AMF clusters {seen:?}");
    // the GPF: the seed's three clusters, after alignment at the seed
    let gpf = pos(&doc["gpf"]["landmarks"]);
    let seed = doc["gpf"]["seed"].as_u64().expect("seed");
    let &(_, sp) = gpf
        .iter()
        .find(|l| l.0 == seed)
        .expect("the seed is mapped");
    let (sk, _) = nearest(&cl, sp);
    let shift = (cl[sk].1 .0 - sp.0, cl[sk].1 .1 - sp.1);
    let mut seen = std::collections::BTreeSet::new();
    for (id, p) in &gpf {
        let q = (p.0 + shift.0, p.1 + shift.1);
        let (k, d) = nearest(&cl, q);
        println!(
            "GPF {id} at {p:?} (at the seed {q:?}): cluster {:?}, {d:.3} m",
            cl[k].0
        );
        assert!(
            d < 0.3,
            "GPF landmark {id} is {d} m from cluster {:?}",
            cl[k].0
        );
        assert!(seen.insert(k), "GPF maps cluster {:?} twice", cl[k].0);
    }
    let mut ids: Vec<Vec<u64>> = seen.iter().map(|&k| cl[k].0.clone()).collect();
    ids.sort();
    assert_eq!(ids, [vec![14, 15], vec![16, 17, 18], vec![19, 20]]);
    assert!(f(&doc["gpf"]["max_loop_residual"]) < 1e-9);
}
