//! The sonar's serial back end (a SeaNet host) against `oberon sonar
//! fake-head`, a simulated SeaNet head on a pseudo-terminal, both real
//! `oberon` processes, on a hub on port 0.
//!
//! The fake head sees the pool trial's six targets from a fixed pose and
//! seeds its noise by bearing, so the test can rebuild every ping it must
//! send (`HeadSim::expected_bins`) and knows where every landmark is.

mod common;

use std::io::{BufRead, BufReader};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{Hub, Proc};
use oberon_client::{Comms, Options, Subscription};
use oberon_protocol::payloads::{
    Heading, LandmarkObs, SonarPing, HEADING, LANDMARK_OBS, SONAR_PING,
};
use oberon_sonar::head_sim::HeadSim;
use oberon_sonar::seanet::rad_to_bearing_units;
use oberon_sonar::{Pose, SynthConfig, Target, World};

const MISSION: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/missions/test-sonar-serial.toml"
);
/// The mission's [sim] targets (the pool trial's), ids 1..6.
const TARGETS: [(f64, f64); 6] = [
    (20.0, 10.0),
    (22.5, 15.0),
    (27.5, 15.0),
    (30.0, 10.0),
    (27.5, 5.0),
    (22.5, 5.0),
];
/// The fake head's pose: inside the ring, every target 4-7 m away.
const POSE: (f64, f64, f64) = (24.0, 9.0, 30.0);
const POSE_ARG: &str = "24,9,30";
const SEED: &str = "5";
/// The mission's [sonar.scan]: 0.9 degree steps are 16 sixteenths of a
/// gradian, 400 pings a turn.
const STEP_UNITS: u16 = 16;
const PINGS_PER_SCAN: usize = 400;
const BINS: usize = 400;
const RANGE_M: f64 = 20.0;

fn expected_head() -> HeadSim {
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
    HeadSim::new(2, world, pose, SynthConfig::default(), 5)
}

/// A process whose stderr is collected line by line as it runs.
struct Watched {
    proc: Proc,
    stderr: Arc<Mutex<Vec<String>>>,
}

impl Watched {
    fn new(mut proc: Proc) -> Self {
        let stderr = Arc::new(Mutex::new(Vec::new()));
        if let Some(err) = proc.child.stderr.take() {
            let lines = Arc::clone(&stderr);
            std::thread::spawn(move || {
                for line in BufReader::new(err).lines().map_while(Result::ok) {
                    lines.lock().expect("lock").push(line);
                }
            });
        }
        Self { proc, stderr }
    }

    fn stderr(&self) -> String {
        self.stderr.lock().expect("lock").join("\n")
    }

    /// Wait (up to `limit`) for the process to exit; its status.
    fn wait_exit(&mut self, limit: Duration) -> Option<std::process::ExitStatus> {
        let end = Instant::now() + limit;
        while Instant::now() < end {
            if let Ok(Some(status)) = self.proc.child.try_wait() {
                // let the reader thread drain the last lines
                std::thread::sleep(Duration::from_millis(200));
                return Some(status);
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        None
    }
}

/// Starts `oberon sonar fake-head` on a new pty; returns it and the pty path.
fn fake_head(extra: &[&str]) -> (Watched, String) {
    let mut args = vec![
        "sonar",
        "fake-head",
        "--pty",
        "--mission",
        MISSION,
        "--pose",
        POSE_ARG,
        "--seed",
        SEED,
    ];
    args.extend_from_slice(extra);
    let mut proc = Proc::spawn(&args);
    let stdout = proc.child.stdout.take().expect("stdout");
    let mut line = String::new();
    BufReader::new(stdout)
        .read_line(&mut line)
        .expect("fake head output");
    let path = line.trim().to_owned();
    assert!(
        path.starts_with("/dev/"),
        "unexpected fake-head output {line:?}"
    );
    (Watched::new(proc), path)
}

fn serial_sonar(hub: &Hub, device: &str) -> Watched {
    Watched::new(Proc::spawn(&[
        "sonar",
        "--backend",
        "serial",
        "--device",
        device,
        "--hub",
        &hub.addr,
        "--mission",
        MISSION,
    ]))
}

struct Checker {
    comms: Comms,
    pings: Subscription<SonarPing>,
    observations: Subscription<LandmarkObs>,
}

/// Subscribes to the sonar's pings and observations, and publishes the
/// vehicle's HEADING (the pose's) as the sampler would, 10 times a second.
async fn checker(hub: &Hub) -> Checker {
    let comms = Comms::connect(Options::new("checker", &hub.addr).queue(1 << 16, 1 << 28))
        .await
        .expect("connect");
    let mut pings = comms.subscribe(&SONAR_PING).from("sonar");
    let mut observations = comms.subscribe(&LANDMARK_OBS).from("sonar");
    pings.ready().await;
    observations.ready().await;
    let heading = comms.clone();
    tokio::spawn(async move {
        loop {
            let h = Heading {
                heading: POSE.2.to_radians(),
                sigma: 0.01,
            };
            if heading.publish(&HEADING, &h).await.is_err() {
                return;
            }
            tokio::time::sleep(Duration::from_millis(100)).await;
        }
    });
    Checker {
        comms,
        pings,
        observations,
    }
}

/// Pings (bearing in 1/16 gradian, the ping) and observations until `n` pings.
async fn collect(c: &mut Checker, n: usize) -> (Vec<(u16, SonarPing)>, Vec<LandmarkObs>) {
    let mut pings = Vec::new();
    let mut obs = Vec::new();
    let deadline = tokio::time::Instant::now() + Duration::from_secs(30);
    while pings.len() < n {
        tokio::select! {
            p = c.pings.recv() => {
                let p = p.expect("open").expect("typed").value;
                pings.push((rad_to_bearing_units(p.bearing), p));
            }
            o = c.observations.recv() => obs.push(o.expect("open").expect("typed").value),
            _ = tokio::time::sleep_until(deadline) => panic!("only {} of {n} pings in 30 s", pings.len()),
        }
    }
    (pings, obs)
}

/// Every ping is the one the head sends at its bearing, at 20 m with 400
/// bins, and each follows the one before by one step.
fn assert_pings_are_the_heads(pings: &[(u16, SonarPing)]) {
    let head = expected_head();
    for (i, (units, p)) in pings.iter().enumerate() {
        assert_eq!(
            units % STEP_UNITS,
            0,
            "ping {i}: bearing {units} is not on a step"
        );
        assert_eq!(p.max_range, RANGE_M, "ping {i}");
        assert_eq!(p.bins.len(), BINS, "ping {i}");
        assert_eq!(
            p.bins,
            head.expected_bins(*units, RANGE_M, BINS),
            "ping {i} at bearing {units}: bins differ from the head's"
        );
        if i > 0 {
            let prev = pings[i - 1].0;
            assert_eq!(
                (prev + STEP_UNITS) % 6400,
                *units,
                "ping {i} does not follow ping {}",
                i - 1
            );
        }
    }
}

/// Which target an observation falls on (within 0.5 m), seen from the pose.
fn target_of(o: &LandmarkObs) -> Option<usize> {
    let a = o.heading + o.bearing;
    let (x, y) = (POSE.0 + o.range * a.cos(), POSE.1 + o.range * a.sin());
    TARGETS
        .iter()
        .position(|&(tx, ty)| (tx - x).hypot(ty - y) <= 0.5)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn serial_backend_publishes_the_heads_pings_and_finds_its_targets() {
    let hub = Hub::start();
    let mut c = checker(&hub).await;
    let (_head, device) = fake_head(&[]);
    let _sonar = serial_sonar(&hub, &device);
    // A bit over three turns: at least two whole scans after the first ping
    // wherever the first ping falls.
    let (pings, obs) = collect(&mut c, 3 * PINGS_PER_SCAN + 20).await;
    assert_pings_are_the_heads(&pings);

    assert!(!obs.is_empty(), "no LANDMARK_OBS");
    for o in &obs {
        assert!(
            (o.heading - POSE.2.to_radians()).abs() < 1e-9,
            "observation without the vehicle's HEADING: {o:?}"
        );
    }
    let on_target: Vec<Option<usize>> = obs.iter().map(target_of).collect();
    let good = on_target.iter().flatten().count();
    assert!(
        good as f64 >= 0.9 * obs.len() as f64,
        "only {good} of {} observations within 0.5 m of a target: {obs:?}",
        obs.len()
    );
    // Seen from a fixed pose inside the ring, every target is in range and
    // in the clear: each must be seen in each of the (at least 2) whole
    // turns, so at least twice.
    let whole_scans = pings.len() / PINGS_PER_SCAN - 1;
    for t in 0..TARGETS.len() {
        let n = on_target.iter().filter(|&&o| o == Some(t)).count();
        assert!(
            n >= whole_scans,
            "target {} seen {n} times in {} pings ({whole_scans} whole scans)",
            t + 1,
            pings.len()
        );
    }
    drop(c.comms);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_head_that_pauses_is_asked_again_and_one_that_stops_is_an_error() {
    let hub = Hub::start();
    let mut c = checker(&hub).await;
    // Silent for 0.8 s after 60 pings: the host re-sends mtSendData every
    // 0.3 s (the mission's reply_timeout_s) and carries on.
    let (_head, device) = fake_head(&["--silent-after", "60", "--silent-for", "0.8"]);
    let mut sonar = serial_sonar(&hub, &device);
    let (pings, _) = collect(&mut c, 200).await;
    assert_pings_are_the_heads(&pings);
    let log = sonar.stderr();
    assert!(
        log.contains("no mtHeadData from the head within 0.3 s; sending mtSendData again"),
        "no re-request in the sonar's log:\n{log}"
    );
    assert!(
        sonar.proc.child.try_wait().expect("status").is_none(),
        "sonar exited:\n{log}"
    );
    drop(sonar);

    // Silent for good after 30 pings: 5 requests 0.3 s apart, then an error
    // naming the device, and a non-zero exit.
    let (_head, device) = fake_head(&["--silent-after", "30"]);
    let mut sonar = serial_sonar(&hub, &device);
    let status = sonar
        .wait_exit(Duration::from_secs(20))
        .expect("the sonar gives up on a silent head");
    let log = sonar.stderr();
    assert!(!status.success(), "{log}");
    assert!(
        log.contains(&format!(
            "the head on {device} stopped answering: no mtHeadData after sending mtSendData 5 times"
        )),
        "unclear error:\n{log}"
    );
    drop(c.comms);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn garbage_on_the_line_is_skipped_and_decoding_resumes() {
    let hub = Hub::start();
    let mut c = checker(&hub).await;
    let (_head, device) = fake_head(&["--garbage-every", "7"]);
    let sonar = serial_sonar(&hub, &device);
    let (pings, _) = collect(&mut c, 120).await;
    // Not one ping lost or damaged, though garbage came before every 7th.
    assert_pings_are_the_heads(&pings);
    let log = sonar.stderr();
    assert!(
        log.contains("undecodable bytes from the head"),
        "the skipped garbage is not reported:\n{log}"
    );
    drop(c.comms);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_head_that_goes_away_is_an_error_naming_the_device() {
    let hub = Hub::start();
    let mut c = checker(&hub).await;
    let (mut head, device) = fake_head(&[]);
    let mut sonar = serial_sonar(&hub, &device);
    collect(&mut c, 20).await;
    // Pull the plug: the pty's master side closes with the fake head.
    head.proc.kill9();
    let status = sonar
        .wait_exit(Duration::from_secs(20))
        .expect("the sonar stops when its device goes");
    let log = sonar.stderr();
    assert!(!status.success(), "{log}");
    assert!(
        log.contains(&format!("serial device {device}")) && !log.contains("panicked"),
        "unclear error:\n{log}"
    );
    drop(c.comms);
}
