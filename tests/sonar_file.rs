//! The sonar's file back end: raw captures of both protocols, written here
//! with the crate's own codecs, played by a real `oberon sonar --backend
//! file` on a hub on port 0 and checked ping for ping.

mod common;

use std::path::PathBuf;
use std::time::Duration;

use common::{Hub, Proc};
use oberon_client::{Comms, Options, Subscription};
use oberon_protocol::payloads::{LandmarkObs, SonarPing, LANDMARK_OBS, SONAR_PING};
use oberon_sonar::head_command::HeadCommand;
use oberon_sonar::head_sim::HeadSim;
use oberon_sonar::imagenex::{ReturnData, ReturnKind};
use oberon_sonar::seanet::{self, Body, Message};
use oberon_sonar::{Pose, ScanConfig, SynthConfig, Target, World};

/// The pool trial's targets, seen from inside the ring.
const TARGETS: [(f64, f64); 6] = [
    (20.0, 10.0),
    (22.5, 15.0),
    (27.5, 15.0),
    (30.0, 10.0),
    (27.5, 5.0),
    (22.5, 5.0),
];
const POSE: (f64, f64, f64) = (24.0, 9.0, 30.0);

fn head() -> HeadSim {
    let world = World {
        width: 50.0,
        height: 20.0,
        targets: TARGETS
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| Target {
                id: i as u32 + 1,
                x,
                y,
            })
            .collect(),
    };
    let pose = Pose {
        x: POSE.0,
        y: POSE.1,
        psi: POSE.2.to_radians(),
    };
    HeadSim::new(2, world, pose, SynthConfig::default(), 11)
}

fn temp_file(name: &str, bytes: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("oberon-sonar-file-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join(name);
    std::fs::write(&path, bytes).expect("write capture");
    path
}

struct Checker {
    _comms: Comms,
    pings: Subscription<SonarPing>,
    observations: Subscription<LandmarkObs>,
}

async fn checker(hub: &Hub) -> Checker {
    let comms = Comms::connect(Options::new("checker", &hub.addr).queue(1 << 16, 1 << 28))
        .await
        .expect("connect");
    let mut pings = comms.subscribe(&SONAR_PING).from("sonar");
    let mut observations = comms.subscribe(&LANDMARK_OBS).from("sonar");
    pings.ready().await;
    observations.ready().await;
    Checker {
        _comms: comms,
        pings,
        observations,
    }
}

/// Plays `file` to its end; everything published meanwhile.
async fn play(
    hub: &Hub,
    file: &std::path::Path,
    args: &[&str],
) -> (Vec<SonarPing>, Vec<LandmarkObs>) {
    let mut c = checker(hub).await;
    let mut full = vec![
        "sonar",
        "--backend",
        "file",
        "--file",
        file.to_str().expect("utf8"),
        "--hub",
        &hub.addr,
    ];
    full.extend_from_slice(args);
    let mut sonar = Proc::spawn(&full);
    let (mut pings, mut obs) = (Vec::new(), Vec::new());
    // The process ends at the end of the capture; then drain what is left.
    let status = loop {
        tokio::select! {
            p = c.pings.recv() => pings.push(p.expect("open").expect("typed").value),
            o = c.observations.recv() => obs.push(o.expect("open").expect("typed").value),
            _ = tokio::time::sleep(Duration::from_millis(100)) => {
                if let Some(s) = sonar.child.try_wait().expect("status") {
                    break s;
                }
            }
        }
    };
    loop {
        tokio::select! {
            p = c.pings.recv() => pings.push(p.expect("open").expect("typed").value),
            o = c.observations.recv() => obs.push(o.expect("open").expect("typed").value),
            _ = tokio::time::sleep(Duration::from_millis(500)) => break,
        }
    }
    let mut err = String::new();
    if let Some(mut e) = sonar.child.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut err);
    }
    assert!(status.success(), "sonar --backend file failed: {err}");
    (pings, obs)
}

/// At least 90 % of the observations within 0.5 m of a target, and each
/// target seen at least `times` times.
fn assert_landmarks_on_targets(obs: &[LandmarkObs], heading: f64, times: usize) {
    let on: Vec<Option<usize>> = obs
        .iter()
        .map(|o| {
            let a = heading + o.bearing;
            let (x, y) = (POSE.0 + o.range * a.cos(), POSE.1 + o.range * a.sin());
            TARGETS
                .iter()
                .position(|&(tx, ty)| (tx - x).hypot(ty - y) <= 0.5)
        })
        .collect();
    let good = on.iter().flatten().count();
    assert!(
        !obs.is_empty() && good as f64 >= 0.9 * obs.len() as f64,
        "{good} of {} observations on a target: {obs:?}",
        obs.len()
    );
    for t in 0..TARGETS.len() {
        let n = on.iter().filter(|&&o| o == Some(t)).count();
        assert!(
            n >= times,
            "target {} seen {n} times, expected {times}",
            t + 1
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_seanet_capture_is_published_ping_for_ping() {
    // Both directions of a session, as a line logger records it: the
    // host's mtHeadCommand and its mtSendData (time of day, 2 ms apart,
    // across midnight), the head's mtAlive and two turns of mtHeadData,
    // with a burst of garbage in the middle.
    let mut h = head();
    let mut capture = Vec::new();
    let push = |m: &Message, out: &mut Vec<u8>| out.extend(m.encode().expect("encode"));
    let cmd = HeadCommand::for_scan(&ScanConfig::default()).expect("command");
    push(&cmd.to_message(255, 2), &mut capture);
    for r in h.handle(&cmd.to_message(255, 2), 0) {
        push(&r, &mut capture);
    }
    let mut expected = Vec::new();
    let mut t_ms: u32 = 86_400_000 - 500;
    for i in 0..800 {
        let request = Message::send_data(255, 2, t_ms);
        push(&request, &mut capture);
        t_ms = (t_ms + 2) % 86_400_000;
        for r in h.handle(&request, t_ms) {
            if let Body::HeadData(d) = &r.body {
                expected.push((d.bearing, d.bins()));
            }
            push(&r, &mut capture);
        }
        if i == 300 {
            capture.extend_from_slice(b"\x00@@00G junk \xff\xfe@0008\x08\x00");
        }
    }
    assert_eq!(expected.len(), 800);
    let file = temp_file("seanet.bin", &capture);

    let hub = Hub::start();
    let (pings, obs) = play(&hub, &file, &["--protocol", "seanet"]).await;
    assert_eq!(pings.len(), expected.len(), "every mtHeadData, once");
    for (i, (p, (units, bins))) in pings.iter().zip(&expected).enumerate() {
        assert_eq!(seanet::rad_to_bearing_units(p.bearing), *units, "ping {i}");
        assert_eq!(p.max_range, 20.0, "ping {i}");
        assert_eq!(&p.bins, bins, "ping {i}");
    }
    // No HEADING on the bus: observations carry heading 0; from the pose's
    // heading each of the six targets is seen once a turn.
    assert_landmarks_on_targets(&obs, POSE.2.to_radians(), 2);
    let _ = std::fs::remove_file(&file);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_imagenex_capture_is_published_at_the_given_rate() {
    // A full turn of 881A IGX returns, 0.9 degrees apart (3 head
    // positions), 20 m, 500 bins synthesised from the same world.
    let h = head();
    let mut capture = Vec::new();
    let mut expected = Vec::new();
    for k in 0..400u16 {
        let position = 3 * k;
        let angle = 0.3 * (f64::from(position) - 600.0);
        let units = seanet::rad_to_bearing_units(angle.to_radians());
        let echo = h.expected_bins(units, 20.0, 500);
        let r = ReturnData {
            kind: ReturnKind::Igx,
            head_id: 0x10,
            serial_status: 0,
            head_position: position,
            clockwise: true,
            range_m: 20,
            profile_range: 0,
            echo: echo.clone(),
        };
        capture.extend(r.encode().expect("encode"));
        expected.push((angle, echo));
    }
    capture.extend_from_slice(b"IMX\x10 truncated");
    let file = temp_file("imagenex.bin", &capture);

    let hub = Hub::start();
    let (pings, obs) = play(&hub, &file, &["--protocol", "imagenex881", "--rate", "500"]).await;
    assert_eq!(pings.len(), expected.len());
    for (i, (p, (angle, echo))) in pings.iter().zip(&expected).enumerate() {
        let want = angle.to_radians().rem_euclid(std::f64::consts::TAU);
        assert!(
            (p.bearing - want).abs() < 1e-9,
            "ping {i}: bearing {} for {angle} degrees",
            p.bearing
        );
        assert_eq!(p.max_range, 20.0, "ping {i}");
        assert_eq!(&p.bins, echo, "ping {i}");
    }
    // One turn starting at -180 degrees: each target once.
    assert_landmarks_on_targets(&obs, POSE.2.to_radians(), 1);
    let _ = std::fs::remove_file(&file);
}

/// Runs to the end; exit status and stderr.
fn finish(mut p: Proc) -> (std::process::ExitStatus, String) {
    let mut err = String::new();
    if let Some(mut e) = p.child.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut err);
    }
    (p.child.wait().expect("wait"), err)
}

#[test]
fn bad_file_arguments_are_clear_errors() {
    let hub = Hub::start();
    let (status, err) = finish(Proc::spawn(&[
        "sonar",
        "--backend",
        "file",
        "--file",
        "/nonexistent/capture.bin",
        "--protocol",
        "seanet",
        "--hub",
        &hub.addr,
    ]));
    assert!(!status.success());
    assert!(err.contains("/nonexistent/capture.bin"), "{err}");
    let (status, err) = finish(Proc::spawn(&[
        "sonar",
        "--backend",
        "file",
        "--file",
        "x.bin",
        "--hub",
        &hub.addr,
    ]));
    assert!(!status.success());
    assert!(err.contains("--protocol seanet|imagenex881"), "{err}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn loop_starts_the_capture_again_at_its_end() {
    // 50 SeaNet pings without host requests: paced by --rate.
    let mut h = head();
    let cmd = HeadCommand::for_scan(&ScanConfig::default()).expect("command");
    h.handle(&cmd.to_message(255, 2), 0);
    let mut capture = Vec::new();
    for _ in 0..50 {
        for r in h.handle(&Message::send_data(255, 2, 0), 0) {
            if matches!(r.body, Body::HeadData(_)) {
                capture.extend(r.encode().expect("encode"));
            }
        }
    }
    let file = temp_file("loop.bin", &capture);
    let hub = Hub::start();
    let mut c = checker(&hub).await;
    let _sonar = Proc::spawn(&[
        "sonar",
        "--backend",
        "file",
        "--file",
        file.to_str().expect("utf8"),
        "--protocol",
        "seanet",
        "--rate",
        "1000",
        "--loop",
        "--hub",
        &hub.addr,
    ]);
    let mut pings = Vec::new();
    while pings.len() < 130 {
        let p = common::within("looped pings", c.pings.recv())
            .await
            .expect("open")
            .expect("typed");
        pings.push(p.value);
    }
    for k in 0..80 {
        assert_eq!(pings[k], pings[k + 50], "pass 2, ping {k}");
    }
    let _ = std::fs::remove_file(&file);
}
