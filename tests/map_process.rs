//! End to end: `oberon gpf` against a real hub, fed LANDMARK_OBS and HEADING by test
//! clients, publishes MAP_RELATIVE, MAP_ABSOLUTE and VEHICLE_POSE for both filters.

mod common;

use std::collections::HashMap;
use std::time::Duration;

use common::{within, Hub, Proc};
use oberon_protocol::payloads::{
    Heading, LandmarkObs, MapAbsolute, MapFilter, MapRelative, ThrusterCmd, VehiclePose, HEADING,
    HUB_PROCESS_JOINED, LANDMARK_OBS, MAP_ABSOLUTE, MAP_RELATIVE, THRUSTER_CMD, VEHICLE_POSE,
};

/// Four point targets and a vehicle held still at (5, 3) with heading 0.3 rad.
const TARGETS: [(u32, f64, f64); 4] = [
    (1, 12.0, 4.0),
    (2, 10.0, 9.0),
    (3, 4.0, 11.0),
    (4, 14.0, -2.0),
];
const VEHICLE: (f64, f64) = (5.0, 3.0);
const PSI: f64 = 0.3;

fn obs(k: usize, label: bool) -> LandmarkObs {
    let (id, x, y) = TARGETS[k];
    let (dx, dy) = (x - VEHICLE.0, y - VEHICLE.1);
    LandmarkObs {
        range: dx.hypot(dy),
        bearing: dy.atan2(dx) - PSI,
        sigma_range: 0.1,
        sigma_bearing: 0.02,
        heading: PSI,
        sigma_heading: 0.01,
        label: label.then_some(id),
        stamp: 0,
    }
}

#[derive(Default)]
struct Seen {
    relative: Option<MapRelative>,
    gpf_map: Option<MapAbsolute>,
    amf_map: Option<MapAbsolute>,
    gpf_pose: Option<VehiclePose>,
    amf_pose: Option<VehiclePose>,
}

impl Seen {
    fn complete(&self) -> bool {
        let full = |m: &Option<MapAbsolute>| m.as_ref().is_some_and(|m| m.landmarks.len() == 4);
        self.relative
            .as_ref()
            .is_some_and(|r| r.constrained.len() == 6)
            && full(&self.gpf_map)
            && full(&self.amf_map)
            && self.gpf_pose.is_some()
            && self.amf_pose.is_some()
    }
}

/// The estimated map must equal the truth: the mission gives the vehicle's start and
/// the observations are noise-free, so up to 1e-6.
fn assert_map_is_truth(m: &MapAbsolute, labelled: bool) {
    assert_eq!(m.landmarks.len(), 4, "{m:?}");
    for l in &m.landmarks {
        let (x, y) = (l.x, l.y);
        let hit = TARGETS
            .iter()
            .find(|t| (t.1 - x).abs() < 1e-6 && (t.2 - y).abs() < 1e-6)
            .unwrap_or_else(|| panic!("{:?} landmark {l:?} is at no target", m.filter));
        if labelled {
            assert_eq!(hit.0, l.id, "{l:?}");
        }
        assert!(l.cov[0] > 0.0 && l.cov[3] > 0.0, "{l:?}");
    }
}

async fn feed_until_maps(labels: &str, labelled: bool) {
    let hub = Hub::start();
    let dir = std::env::temp_dir().join(format!("oberon-gpf-{labels}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("mkdir");
    let mission = dir.join("mission.toml");
    // the launcher's sections are ignored; [gpf] gives the start
    std::fs::write(
        &mission,
        "[mission]\nname = \"t\"\n[gpf]\nstart = [5.0, 3.0]\nproject_every = 10\n",
    )
    .expect("write mission");
    let _gpf = Proc::spawn(&[
        "gpf",
        "--hub",
        &hub.addr,
        "--labels",
        labels,
        "--mission",
        mission.to_str().expect("path"),
    ]);
    let sonar = hub.client("sonar").await;
    let sampler = hub.client("sampler").await;
    let psd = hub.client("psd").await;
    let mut rel = psd.subscribe(&MAP_RELATIVE).from("gpf");
    let mut abs = psd.subscribe(&MAP_ABSOLUTE).from("gpf");
    let mut pose = psd.subscribe(&VEHICLE_POSE).from("gpf");
    rel.ready().await;
    abs.ready().await;
    pose.ready().await;
    let mut seen = Seen::default();
    let mut round = 0usize;
    within("MAP_RELATIVE, MAP_ABSOLUTE and VEHICLE_POSE of both filters", async {
        while !seen.complete() {
            // one sonar scan: a heading sample, then the four targets in an order that
            // changes from scan to scan (the pairer pairs consecutive detections)
            sampler
                .publish(&HEADING, &Heading { heading: PSI, sigma: 0.01 })
                .await
                .expect("HEADING");
            if round == 0 {
                // a bad observation is skipped, not fatal
                let mut bad = obs(0, labelled);
                bad.range = -1.0;
                bad.bearing = f64::NAN;
                sonar.publish(&LANDMARK_OBS, &bad).await.expect("LANDMARK_OBS");
            }
            const ORDERS: [[usize; 4]; 3] = [[0, 1, 2, 3], [0, 2, 1, 3], [0, 3, 1, 2]];
            for k in ORDERS[round % 3] {
                sonar
                    .publish(&LANDMARK_OBS, &obs(k, labelled))
                    .await
                    .expect("LANDMARK_OBS");
            }
            round += 1;
            let tick = tokio::time::sleep(Duration::from_millis(30));
            tokio::pin!(tick);
            loop {
                tokio::select! {
                    _ = &mut tick => break,
                    Some(m) = rel.recv() => seen.relative = Some(m.expect("MAP_RELATIVE").value),
                    Some(m) = abs.recv() => {
                        let m = m.expect("MAP_ABSOLUTE").value;
                        match m.filter {
                            MapFilter::Gpf => seen.gpf_map = Some(m),
                            MapFilter::Amf => seen.amf_map = Some(m),
                        }
                    }
                    Some(m) = pose.recv() => {
                        let p = m.expect("VEHICLE_POSE").value;
                        match p.filter {
                            MapFilter::Gpf => seen.gpf_pose = Some(p),
                            MapFilter::Amf => seen.amf_pose = Some(p),
                        }
                    }
                }
            }
        }
    })
    .await;
    // the constrained relative map: every pair of the four targets, each state equal
    // to the true p_j - p_i, loops used E - V + 1 = 3 (the default cycle basis)
    let r = seen.relative.expect("relative");
    assert_eq!(r.unconstrained.len(), 6);
    assert_eq!(r.loops_used, 3);
    if labelled {
        let truth: HashMap<u32, (f64, f64)> = TARGETS.iter().map(|t| (t.0, (t.1, t.2))).collect();
        for s in &r.constrained {
            let (a, b) = (truth[&s.i], truth[&s.j]);
            assert!(
                (s.estimate[0] - (b.0 - a.0)).abs() < 1e-6
                    && (s.estimate[1] - (b.1 - a.1)).abs() < 1e-6,
                "{s:?}"
            );
            // the projection never adds uncertainty
            let det = |c: &[f64; 4]| c[0] * c[3] - c[1] * c[2];
            let u = r
                .unconstrained
                .iter()
                .find(|u| u.i == s.i && u.j == s.j)
                .expect("same state unconstrained");
            assert!(det(&s.cov) <= det(&u.cov) * (1.0 + 1e-9), "{s:?} vs {u:?}");
        }
    }
    assert_map_is_truth(&seen.gpf_map.expect("gpf map"), labelled);
    assert_map_is_truth(&seen.amf_map.expect("amf map"), labelled);
    let _ = std::fs::remove_dir_all(&dir);
    // both filters put the vehicle where it is
    for p in [
        seen.gpf_pose.expect("gpf pose"),
        seen.amf_pose.expect("amf pose"),
    ] {
        assert!(
            (p.x - VEHICLE.0).abs() < 1e-6 && (p.y - VEHICLE.1).abs() < 1e-6,
            "{p:?}"
        );
        assert!(p.cov[0] > 0.0 && p.cov[3] > 0.0, "{p:?}");
    }
}

#[tokio::test]
async fn gpf_process_publishes_maps_of_both_filters_from_labelled_observations() {
    feed_until_maps("trust", true).await;
}

#[tokio::test]
async fn gpf_process_associates_unlabelled_observations_by_gating() {
    feed_until_maps("ignore", false).await;
}

#[tokio::test]
async fn gpf_process_stops_cleanly_on_sigterm() {
    let hub = Hub::start();
    let psd = hub.client("psd").await;
    let mut joined = psd.subscribe(&HUB_PROCESS_JOINED).from("commhub");
    joined.ready().await;
    let mut gpf = Proc::spawn(&["gpf", "--hub", &hub.addr]);
    within("gpf to join", async {
        while let Some(m) = joined.recv().await {
            if m.expect("HUB_PROCESS_JOINED").value.name == "gpf" {
                return;
            }
        }
        panic!("the hub closed the connection");
    })
    .await;
    let status = std::process::Command::new("kill")
        .args(["-TERM", &gpf.pid().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let code = within("gpf to exit", async {
        loop {
            if let Some(s) = gpf.child.try_wait().expect("wait") {
                return s;
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
    })
    .await;
    assert!(code.success(), "gpf exited with {code}");
}

#[test]
fn a_bad_mission_file_names_the_key() {
    let dir = std::env::temp_dir().join(format!("oberon-gpf-mission-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("mkdir");
    let p = dir.join("bad.toml");
    let gpf_on = |text: &str| {
        std::fs::write(&p, text).expect("write");
        let out = std::process::Command::new(common::OBERON)
            .args([
                "gpf",
                "--hub",
                "127.0.0.1:1",
                "--mission",
                p.to_str().expect("path"),
            ])
            .env("RUST_LOG", "warn")
            .output()
            .expect("run");
        assert!(!out.status.success());
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let err = gpf_on("[mission]\nname = \"m\"\n[gpf]\nloop_rule = \"squares\"\n");
    assert!(
        err.contains("bad.toml") && err.contains("loop_rule"),
        "{err}"
    );
    // The gpf checks the whole mission as the launcher does (oberon-app).
    let err = gpf_on("[mission]\nname = \"m\"\n[sim]\nanything = 1\n");
    assert!(
        err.contains("bad.toml:4:") && err.contains("key `sim.anything`"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// THRUSTER_CMD above the threshold means the vehicle moves (the suite publishes no
/// odometry): the AMF adds process noise, so its vehicle covariance after the move is
/// larger than before it at the same place.
#[tokio::test]
async fn thruster_commands_make_the_amf_add_process_noise() {
    let hub = Hub::start();
    let _gpf = Proc::spawn(&["gpf", "--hub", &hub.addr]);
    let sonar = hub.client("sonar").await;
    let pid = hub.client("pid").await;
    let psd = hub.client("psd").await;
    let mut pose = psd.subscribe(&VEHICLE_POSE).from("gpf");
    pose.ready().await;
    let scan = || async {
        for k in 0..4 {
            sonar
                .publish(&LANDMARK_OBS, &obs(k, true))
                .await
                .expect("LANDMARK_OBS");
        }
    };
    // the latest AMF pose received so far
    async fn amf_pose(pose: &mut oberon_client::Subscription<VehiclePose>) -> Option<VehiclePose> {
        let mut last = None;
        while let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(5), pose.recv()).await {
            let m = m.expect("VEHICLE_POSE");
            if m.value.filter == MapFilter::Amf {
                last = Some(m.value);
            }
        }
        last
    }
    let before = within("AMF poses while held still", async {
        let mut settled = None;
        for _ in 0..200 {
            scan().await;
            tokio::time::sleep(Duration::from_millis(20)).await;
            if let Some(p) = amf_pose(&mut pose).await {
                settled = Some(p);
                break;
            }
        }
        // a few more scans at the same place
        for _ in 0..5 {
            scan().await;
            tokio::time::sleep(Duration::from_millis(20)).await;
            if let Some(p) = amf_pose(&mut pose).await {
                settled = Some(p);
            }
        }
        settled.expect("an AMF pose")
    })
    .await;
    // drive for 0.3 s, then stop (the vehicle settles 2 s after the last command)
    for _ in 0..6 {
        let c = ThrusterCmd {
            port: 0.5,
            starboard: 0.5,
            vertical: 0.0,
        };
        pid.publish(&THRUSTER_CMD, &c).await.expect("THRUSTER_CMD");
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
    let after = within("an AMF pose after the move", async {
        loop {
            scan().await;
            tokio::time::sleep(Duration::from_millis(20)).await;
            if let Some(p) = amf_pose(&mut pose).await {
                return p;
            }
        }
    })
    .await;
    assert!(
        after.cov[0] > before.cov[0] && after.cov[3] > before.cov[3],
        "before {before:?}, after {after:?}"
    );
}
