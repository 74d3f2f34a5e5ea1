//! Helpers for the end-to-end tests: real `oberon` processes on port 0,
//! real sockets, killed when the test ends.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use oberon_client::{Comms, Options};

pub const OBERON: &str = env!("CARGO_BIN_EXE_oberon");

/// A child process killed on drop.
#[derive(Debug)]
pub struct Proc {
    pub child: Child,
}

impl Proc {
    pub fn spawn(args: &[&str]) -> Proc {
        let child = Command::new(OBERON)
            .args(args)
            .env("RUST_LOG", "warn")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn oberon");
        Proc { child }
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    pub fn kill9(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Proc {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A running `oberon hub`.
#[derive(Debug)]
pub struct Hub {
    pub proc: Proc,
    pub addr: String,
}

impl Hub {
    pub fn start() -> Hub {
        Hub::start_with(&["--listen", "127.0.0.1:0"])
    }

    /// Starts a hub with extra arguments; reads the address it prints.
    pub fn start_with(args: &[&str]) -> Hub {
        let mut full = vec!["hub"];
        full.extend_from_slice(args);
        let mut proc = Proc::spawn(&full);
        let stdout = proc.child.stdout.take().expect("stdout");
        let mut line = String::new();
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("hub output");
        let addr = line
            .trim()
            .strip_prefix("commhub listening on ")
            .unwrap_or_else(|| panic!("unexpected hub output {line:?}"))
            .to_owned();
        Hub { proc, addr }
    }

    pub fn opts(&self, name: &str) -> Options {
        Options::new(name, &self.addr)
    }

    pub async fn client(&self, name: &str) -> Comms {
        Comms::connect(self.opts(name)).await.expect("connect")
    }
}

/// A port free on loopback now, for tests that restart a hub in place.
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .expect("bind")
        .local_addr()
        .expect("addr")
        .port()
}

pub const WAIT: Duration = Duration::from_secs(10);

/// Awaits `f` or fails the test after `WAIT`.
pub async fn within<F: std::future::Future>(what: &str, f: F) -> F::Output {
    tokio::time::timeout(WAIT, f)
        .await
        .unwrap_or_else(|_| panic!("timed out waiting for {what}"))
}

/// Makes sure `python3` can import `module`, installing `package` from PyPI
/// on first use (a fresh machine has neither). Serialised across test
/// processes by a lock file, since parallel pip runs trample each other.
pub fn python_with(module: &str, package: &str) {
    let importable = || {
        Command::new("python3")
            .args(["-c", &format!("import {module}")])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .map(|s| s.success())
            .unwrap_or(false)
    };
    if importable() {
        return;
    }
    let lock = std::env::temp_dir().join("oberon-tests-pip.lock");
    let status = Command::new("flock")
        .arg(&lock)
        .args(["python3", "-m", "pip", "install", "--quiet", package])
        .status()
        .expect("run pip");
    assert!(
        status.success() && importable(),
        "cannot install {package} for python3"
    );
}

/// Makes sure the command `tool` is on the machine, installing Debian's
/// `packages` with apt-get on first use (as root, as CI is), so that
/// `cargo test --workspace` alone sets up a fresh machine. Serialised
/// across test processes by a lock file. Fails the test, never skips it.
pub fn debian_tool(tool: &str, packages: &[&str]) {
    let present = || {
        Command::new("sh")
            .args(["-c", &format!("command -v {tool}")])
            .stdout(Stdio::null())
            .status()
            .map(|s| s.success())
            .unwrap_or(false)
    };
    if present() {
        return;
    }
    let lock = std::env::temp_dir().join("oberon-tests-apt.lock");
    let script = format!(
        "command -v {tool} >/dev/null || {{ apt-get update -qq && apt-get install -y -qq {}; }}",
        packages.join(" ")
    );
    let status = Command::new("flock")
        .arg(&lock)
        .args(["sh", "-c", &script])
        .env("DEBIAN_FRONTEND", "noninteractive")
        .status();
    assert!(
        matches!(status, Ok(s) if s.success()) && present(),
        "{tool} is missing and `apt-get install {}` failed (run as root, or install it; .ci/run does)",
        packages.join(" ")
    );
}

/// A real `oberon logger` on `hub` with its LOGGER_STATUS stream, started
/// once its first status has arrived (so it is subscribed and writing).
pub struct LoggerUnderTest {
    pub proc: Proc,
    pub status: oberon_client::Subscription<oberon_protocol::payloads::LoggerStatus>,
    _watcher: Comms,
}

/// Starts `oberon logger --hub ADDR ARGS...` and waits for its first status.
pub async fn start_logger(hub: &Hub, watcher_name: &str, args: &[&str]) -> LoggerUnderTest {
    let watcher = hub.client(watcher_name).await;
    let mut status = watcher
        .subscribe(&oberon_protocol::payloads::LOGGER_STATUS)
        .from("logger");
    status.ready().await;
    let mut full = vec!["logger", "--hub", hub.addr.as_str()];
    full.extend_from_slice(args);
    let proc = Proc::spawn(&full);
    within("the logger's first status", status.recv())
        .await
        .expect("status")
        .expect("decodes");
    LoggerUnderTest {
        proc,
        status,
        _watcher: watcher,
    }
}

/// Publishes a probe HEADING (heading -1) until `sub` hears one, then lets
/// the probe's stragglers pass: zenoh routes take a moment to form.
pub async fn until_heard(
    publisher: &Comms,
    sub: &mut oberon_client::Subscription<oberon_protocol::payloads::Heading>,
) {
    use oberon_protocol::payloads::{Heading, HEADING};
    let probe = Heading {
        heading: -1.0,
        sigma: 0.0,
    };
    within("a route to carry the probe", async {
        loop {
            publisher.publish(&HEADING, &probe).await.expect("pub");
            if let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(200), sub.recv()).await
            {
                if m.expect("typed").value.heading == -1.0 {
                    return;
                }
            }
        }
    })
    .await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    while let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(50), sub.recv()).await {}
}

/// A scratch directory under the system's temp dir, named after the test
/// and this process, emptied at start and removed on drop.
#[derive(Debug)]
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("oberon-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch dir");
        Scratch(dir)
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Runs `oberon ARGS...` to its end (stdin closed, RUST_LOG=warn).
pub fn run_oberon(args: &[&str]) -> std::process::Output {
    Command::new(OBERON)
        .args(args)
        .env("RUST_LOG", "warn")
        .stdin(Stdio::null())
        .output()
        .expect("run oberon")
}

/// [`run_oberon`] off the test's runtime.
pub async fn run_oberon_async(args: Vec<String>) -> std::process::Output {
    tokio::task::spawn_blocking(move || {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        run_oberon(&args)
    })
    .await
    .expect("join")
}

pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// `n` HEADING frames from sampler, seq = i, `gap_ms` apart, heading = i.
pub fn heading_log(path: &std::path::Path, n: u64, gap_ms: u64) {
    let opts = oberon_logfile::WriterOptions {
        chunk_size: 2048,
        ..oberon_logfile::WriterOptions::default()
    };
    let mut w = oberon_logfile::LogWriter::create(path, &opts).expect("create log");
    let t0 = 1_800_000_000_000_000_000u64;
    for i in 0..n {
        let t = t0 + i * gap_ms * 1_000_000;
        let header = oberon_protocol::HeaderRef {
            name: "HEADING",
            source: "sampler",
            dest: None,
            seq: i,
            stamp: t,
            schema: <oberon_protocol::payloads::Heading as oberon_protocol::Payload>::SCHEMA,
        };
        let value = oberon_protocol::payloads::Heading {
            heading: i as f64,
            sigma: 0.0,
        };
        let frame = oberon_protocol::frame::message_frame(&header, &value).expect("frame");
        w.write_frame(t, &frame).expect("write");
    }
    w.close().expect("close");
}
