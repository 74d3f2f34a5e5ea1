//! End to end: one mission on two machines. `oberon launch
//! missions/test-machines.toml --only vehicle` and `--only base` run as two
//! launchers on loopback, each with its own hub (the ports of the mission's
//! `[[machine]]` tables), bridged over zenoh TLS with user/password
//! authentication; the vehicle's HEADING reaches a subscriber on the base,
//! the base's status lists the vehicle's processes, and each launcher
//! starts only its own machine's processes.

mod common;
mod zenoh_support;

use std::process::{Child, Command, Stdio};
use std::time::Duration;

use common::free_port;
use oberon_client::{Comms, Options};
use oberon_protocol::payloads::HEADING;
use zenoh_support::{make_ca, make_leaf, Lines, TempDir};

/// A launcher, stopped by SIGTERM (or killed) when dropped.
struct Launcher {
    child: Child,
    out: Lines,
    err: Lines,
}

impl Launcher {
    fn start(mission: &std::path::Path, only: &str) -> Launcher {
        let mut child = Command::new(common::OBERON)
            .arg("launch")
            .arg(mission)
            .args(["--only", only])
            .env("RUST_LOG", "warn")
            .env_remove("OBERON_HUB")
            .env_remove("OBERON_TOKEN_FILE")
            .env_remove("OBERON_MISSION")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn oberon launch");
        let out = Lines::collect(child.stdout.take().expect("stdout"));
        let err = Lines::collect(child.stderr.take().expect("stderr"));
        Launcher { child, out, err }
    }

    fn dump(&self) -> String {
        format!("stdout:\n{}\nstderr:\n{}", self.out.text(), self.err.text())
    }

    async fn wait_for(&mut self, what: &str, needle: &str) {
        let deadline = tokio::time::Instant::now() + Duration::from_secs(30);
        while !self.out.contains(needle) {
            if let Ok(Some(status)) = self.child.try_wait() {
                panic!(
                    "the launcher ended ({status}) before {what}:\n{}",
                    self.dump()
                );
            }
            if tokio::time::Instant::now() > deadline {
                panic!("timed out waiting for {what}:\n{}", self.dump());
            }
            tokio::time::sleep(Duration::from_millis(50)).await;
        }
    }

    /// SIGTERM, then the exit status.
    fn stop(&mut self) -> std::process::ExitStatus {
        let _ = Command::new("kill")
            .args(["-TERM", &self.child.id().to_string()])
            .status();
        let deadline = std::time::Instant::now() + Duration::from_secs(30);
        loop {
            if let Ok(Some(status)) = self.child.try_wait() {
                std::thread::sleep(Duration::from_millis(200));
                return status;
            }
            assert!(
                std::time::Instant::now() < deadline,
                "the launcher did not stop:\n{}",
                self.dump()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Launcher {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_vehicle_and_a_base_station_form_one_bus_over_zenoh_tls() {
    let dir = TempDir::new("zenoh-mission");
    make_ca(&dir.path("certs"), "ca");
    make_leaf(&dir.path("certs"), "ca", "base");
    dir.write("secrets/users.txt", "vehicle:tide-table\n");
    dir.write("secrets/vehicle.pwd", "tide-table\n");
    let (vehicle_port, base_port, zenoh_port) = (free_port(), free_port(), free_port());
    let template = std::fs::read_to_string(format!(
        "{}/missions/test-machines.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("read the test mission");
    let text = template
        .replace("17500", &vehicle_port.to_string())
        .replace("17501", &base_port.to_string())
        .replace("17447", &zenoh_port.to_string());
    // The certificates' paths are relative to the mission file.
    let mission = dir.write("test-machines.toml", &text);

    let mut base = Launcher::start(&mission, "base");
    let base_hub = format!("127.0.0.1:{base_port}");
    base.wait_for("the base's hub", &format!("hub listening on {base_hub}"))
        .await;
    let mut vehicle = Launcher::start(&mission, "vehicle");
    vehicle
        .wait_for(
            "the vehicle's hub",
            &format!("hub listening on 127.0.0.1:{vehicle_port}"),
        )
        .await;
    vehicle.wait_for("the sampler", "started sampler").await;

    let observer = Comms::connect(Options::new("observer", &base_hub))
        .await
        .expect("join the base's hub");
    let mut headings = observer.subscribe(&HEADING).from("sampler");
    headings.ready().await;
    let m = tokio::time::timeout(Duration::from_secs(30), headings.recv())
        .await
        .unwrap_or_else(|_| {
            panic!(
                "no HEADING from the vehicle on the base:\nbase {}\nvehicle {}",
                base.dump(),
                vehicle.dump()
            )
        })
        .expect("open")
        .expect("typed");
    assert_eq!(m.header.source, "sampler");

    // The base's status: the vehicle's processes on the zenoh side, its own
    // vsi local.
    let out = Command::new(common::OBERON)
        .args(["status", "--json", "--hub", &base_hub])
        .output()
        .expect("status");
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("status json");
    let rows = doc["processes"].as_array().expect("processes");
    let address = |name: &str| {
        rows.iter()
            .find(|p| p["name"] == name)
            .map(|p| p["address"].as_str().unwrap_or("").to_owned())
    };
    assert_eq!(address("sampler").as_deref(), Some("zenoh"), "{rows:?}");
    assert_eq!(address("sim").as_deref(), Some("zenoh"), "{rows:?}");
    assert!(
        address("vsi").is_some_and(|a| a != "zenoh"),
        "vsi runs on the base: {rows:?}"
    );

    // Each launcher started its own machine's share only.
    let started = |l: &Launcher, name: &str| l.out.contains(&format!("started {name} (pid"));
    assert!(started(&vehicle, "sim") && started(&vehicle, "sampler"));
    assert!(!started(&vehicle, "vsi"), "{}", vehicle.dump());
    assert!(started(&base, "vsi"));
    assert!(
        !started(&base, "sim") && !started(&base, "sampler"),
        "{}",
        base.dump()
    );
    drop(headings);
    drop(observer);
    let v = vehicle.stop();
    let b = base.stop();
    assert!(v.success(), "vehicle: {}", vehicle.dump());
    assert!(b.success(), "base: {}", base.dump());
}

#[test]
fn a_machine_missing_its_certificate_is_refused_with_file_line_and_key() {
    let dir = TempDir::new("zenoh-mission-bad");
    let template = std::fs::read_to_string(format!(
        "{}/missions/test-machines.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("read the test mission");
    let mission = dir.write("m.toml", &template);
    let out = Command::new(common::OBERON)
        .arg("launch")
        .arg(&mission)
        .args(["--only", "base"])
        .env_remove("OBERON_HUB")
        .output()
        .expect("run oberon launch");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    let base_ca_line = template
        .lines()
        .enumerate()
        .filter(|(_, l)| l.starts_with("ca = \"certs/ca.pem\""))
        .nth(1)
        .map(|(i, _)| i + 1)
        .expect("the base's ca line");
    let want = format!(
        "{}:{base_ca_line}:1: key `machine[1].zenoh.tls.ca`",
        mission.display()
    );
    assert!(err.contains(&want), "want {want:?} in {err}");
    assert!(
        err.contains(&dir.path("certs/ca.pem").display().to_string()),
        "the file is named, resolved next to the mission: {err}"
    );
}
