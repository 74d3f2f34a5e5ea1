//! Helpers for the suite tests: an `oberon launch` child whose output is
//! collected line by line, and /proc checks for its children.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

pub const OBERON: &str = env!("CARGO_BIN_EXE_oberon");

/// A mission file of this repository.
pub fn mission(name: &str) -> String {
    format!("{}/missions/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// A port free on loopback now.
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .expect("bind")
        .local_addr()
        .expect("addr")
        .port()
}

/// A running launcher; killed on drop (its children die with it).
#[derive(Debug)]
pub struct Launch {
    pub child: Child,
    pub hub: String,
    lines: Receiver<(bool, String)>,
    /// Every line so far: (from stderr, text).
    pub seen: Vec<(bool, String)>,
}

impl Launch {
    /// `oberon launch ARGS... --hub 127.0.0.1:<free port>`.
    pub fn start(args: &[&str]) -> Launch {
        Launch::start_on(args, Some(&format!("127.0.0.1:{}", free_port())))
    }

    /// `oberon launch ARGS...` with `--hub HUB`, or without (the mission's
    /// hub); a hub on port 0 is learnt from `wait_hub`.
    pub fn start_on(args: &[&str], hub: Option<&str>) -> Launch {
        let mut cmd = Command::new(OBERON);
        cmd.arg("launch").args(args).env_remove("OBERON_HUB");
        if let Some(h) = hub {
            cmd.args(["--hub", h]);
        }
        let hub = hub.unwrap_or(":0").to_owned();
        let mut child = cmd
            .env("RUST_LOG", "warn")
            .env_remove("OBERON_MISSION")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn oberon launch");
        let (tx, rx) = channel();
        let out = child.stdout.take().expect("stdout");
        let err = child.stderr.take().expect("stderr");
        for (is_err, stream) in [
            (false, Box::new(out) as Box<dyn Read + Send>),
            (true, Box::new(err)),
        ] {
            let tx = tx.clone();
            std::thread::spawn(move || {
                for line in BufReader::new(stream).lines() {
                    let Ok(line) = line else { return };
                    if tx.send((is_err, line)).is_err() {
                        return;
                    }
                }
            });
        }
        Launch {
            child,
            hub,
            lines: rx,
            seen: Vec::new(),
        }
    }

    /// Waits for a line satisfying `pred` (among new lines); panics after `timeout`.
    pub fn wait_line(
        &mut self,
        what: &str,
        timeout: Duration,
        pred: impl Fn(&str) -> bool,
    ) -> String {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok((e, l)) => {
                    self.seen.push((e, l.clone()));
                    if pred(&l) {
                        return l;
                    }
                }
                Err(RecvTimeoutError::Timeout) => {
                    panic!(
                        "timed out waiting for {what}; output so far:\n{}",
                        self.dump()
                    )
                }
                Err(RecvTimeoutError::Disconnected) => {
                    panic!("the launcher ended before {what}; output:\n{}", self.dump())
                }
            }
        }
    }

    /// Waits until the hub listens and the vehicle's processes (sim,
    /// sampler, vsi, pid) have started.
    pub fn wait_vehicle(&mut self) {
        self.wait_hub();
        for name in ["sim", "sampler", "vsi", "pid"] {
            self.wait_started(name);
        }
    }

    /// Waits until the hub listens (and learns its port if it was 0).
    pub fn wait_hub(&mut self) {
        let want = format!("hub listening on {}", self.hub);
        let any = self.hub.ends_with(":0");
        let line = self.wait_line("the hub", Duration::from_secs(20), |l| {
            l.contains(&want) || (any && l.contains("hub listening on "))
        });
        if any {
            let addr = line.split("hub listening on ").nth(1).unwrap_or_default();
            self.hub = addr.trim().to_owned();
        }
    }

    /// The pid the launcher reported for the latest start of `name`.
    pub fn wait_started(&mut self, name: &str) -> u32 {
        let prefix = format!("started {name} (pid ");
        let line = self.wait_line(&format!("{name} to start"), Duration::from_secs(20), |l| {
            l.contains(&prefix)
        });
        parse_pid(&line, &prefix)
    }

    /// Pids of every start seen so far, by name.
    pub fn started(&self) -> Vec<(String, u32)> {
        self.seen
            .iter()
            .filter_map(|(_, l)| {
                let rest = l.split("started ").nth(1)?;
                let name = rest.split(' ').next()?.to_owned();
                let prefix = format!("started {name} (pid ");
                Some((name, parse_pid(l, &prefix)))
            })
            .collect()
    }

    /// Reads everything until the launcher exits; returns its status.
    pub fn wait_exit(&mut self, timeout: Duration) -> ExitStatus {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(status) = self.child.try_wait().expect("try_wait") {
                // Drain what the reader threads still hold.
                while let Ok(l) = self.lines.recv_timeout(Duration::from_millis(200)) {
                    self.seen.push(l);
                }
                return status;
            }
            if Instant::now() > deadline {
                panic!("the launcher did not exit; output:\n{}", self.dump());
            }
            while let Ok(l) = self.lines.try_recv() {
                self.seen.push(l);
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    pub fn signal(&self, signal: &str) {
        let status = Command::new("kill")
            .args([signal, &self.child.id().to_string()])
            .status()
            .expect("run kill");
        assert!(status.success(), "kill {signal} failed");
    }

    pub fn stdout_text(&self) -> String {
        self.seen
            .iter()
            .filter(|(e, _)| !e)
            .map(|(_, l)| format!("{l}\n"))
            .collect()
    }

    pub fn dump(&self) -> String {
        self.seen
            .iter()
            .map(|(e, l)| format!("{}{l}\n", if *e { "E " } else { "O " }))
            .collect()
    }
}

impl Drop for Launch {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn parse_pid(line: &str, prefix: &str) -> u32 {
    line.split(prefix)
        .nth(1)
        .and_then(|r| r.split(')').next())
        .and_then(|p| p.parse().ok())
        .unwrap_or_else(|| panic!("no pid in {line:?}"))
}

/// Sends a signal to any pid with the `kill` tool.
pub fn kill(signal: &str, pid: u32) {
    let status = Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .expect("run kill");
    assert!(status.success(), "kill {signal} {pid} failed");
}

/// The process's start time (field 22 of /proc/PID/stat) and state, if it exists.
pub fn proc_stat(pid: u32) -> Option<(u64, char)> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name is in parentheses and may hold spaces: split after it.
    let after = &stat[stat.rfind(')')? + 2..];
    let fields: Vec<&str> = after.split(' ').collect();
    let state = fields.first()?.chars().next()?;
    let start = fields.get(19)?.parse().ok()?;
    Some((start, state))
}

/// True while the process that had `start` time still runs (zombies and
/// reused pids count as gone).
pub fn still_running(pid: u32, start: u64) -> bool {
    matches!(proc_stat(pid), Some((s, state)) if s == start && state != 'Z' && state != 'X')
}
