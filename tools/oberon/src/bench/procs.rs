//! Child processes of a bench run: spawned from this same binary, their
//! stdout read line by line, all killed when the run ends.

use std::io::{BufRead, BufReader, Lines};
use std::path::Path;
use std::process::{Child, ChildStdout, Command, Stdio};

use anyhow::{bail, Context};

use super::Role;

#[derive(Debug, Default)]
pub struct Children {
    procs: Vec<(String, Child, Lines<BufReader<ChildStdout>>)>,
    /// Files the children read, removed after them.
    certs: Option<super::tls_certs::ThrowawayCerts>,
}

impl Children {
    fn spawn(&mut self, label: String, args: &[&str]) -> anyhow::Result<usize> {
        let exe = std::env::current_exe().context("cannot find the oberon binary")?;
        self.spawn_exe(label, &exe, args)
    }

    /// Every child is spawned here and none is pinned to a CPU: all
    /// parties run with the affinity this process has.
    fn spawn_exe(&mut self, label: String, exe: &Path, args: &[&str]) -> anyhow::Result<usize> {
        let mut child = Command::new(exe)
            .args(args)
            .env(
                "RUST_LOG",
                std::env::var("RUST_LOG").unwrap_or_else(|_| "warn".into()),
            )
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .with_context(|| format!("cannot start {label}"))?;
        let stdout = child.stdout.take().context("child stdout")?;
        self.procs
            .push((label, child, BufReader::new(stdout).lines()));
        Ok(self.procs.len() - 1)
    }

    /// Keeps `certs` until the children are gone.
    pub fn keep(&mut self, certs: super::tls_certs::ThrowawayCerts) {
        self.certs = Some(certs);
    }

    /// Starts a hub on a free port with `extra` arguments; returns its address.
    pub fn hub(&mut self, extra: &[&str]) -> anyhow::Result<String> {
        let mut args = vec!["hub", "--listen", "127.0.0.1:0"];
        args.extend_from_slice(extra);
        let i = self.spawn("hub".into(), &args)?;
        self.listening(i, "commhub listening on ")
    }

    /// Starts a floor relay, the `floor-relay` role or the C twin at
    /// `exe`; returns its address.
    pub fn relay(&mut self, exe: Option<&Path>) -> anyhow::Result<String> {
        let i = match exe {
            Some(exe) => self.spawn_exe("floor_relay.c".into(), exe, &[])?,
            None => self.spawn("floor-relay".into(), &["bench-role", "floor-relay"])?,
        };
        self.listening(i, "relay listening on ")
    }

    fn listening(&mut self, i: usize, prefix: &str) -> anyhow::Result<String> {
        let line = self.next_line(i)?;
        match line.strip_prefix(prefix) {
            Some(addr) => Ok(addr.trim().to_owned()),
            None => bail!("{}: unexpected output {line:?}", self.procs[i].0),
        }
    }

    pub fn role(&mut self, role: Role, args: &[&str]) -> anyhow::Result<usize> {
        let name = clap::ValueEnum::to_possible_value(&role)
            .map(|v| v.get_name().to_owned())
            .unwrap_or_default();
        let mut full = vec!["bench-role", name.as_str()];
        full.extend_from_slice(args);
        self.spawn(name.clone(), &full)
    }

    fn next_line(&mut self, i: usize) -> anyhow::Result<String> {
        let (label, _, lines) = &mut self.procs[i];
        match lines.next() {
            Some(Ok(line)) => Ok(line),
            Some(Err(e)) => bail!("{label}: {e}"),
            None => bail!("{label} exited early"),
        }
    }

    pub fn wait_ready(&mut self, i: usize) -> anyhow::Result<()> {
        let line = self.next_line(i)?;
        anyhow::ensure!(
            line == "ready",
            "{}: expected ready, got {line:?}",
            self.procs[i].0
        );
        Ok(())
    }

    /// Reads JSON lines until the child exits, and checks its exit status.
    pub fn json_lines(&mut self, i: usize) -> anyhow::Result<Vec<serde_json::Value>> {
        let (label, child, lines) = &mut self.procs[i];
        let mut out = Vec::new();
        for line in lines.by_ref() {
            let line = line.with_context(|| format!("{label}: reading output"))?;
            if line == "ready" {
                continue;
            }
            out.push(
                serde_json::from_str(&line)
                    .with_context(|| format!("{label}: bad output {line:?}"))?,
            );
        }
        let status = child.wait()?;
        anyhow::ensure!(status.success(), "{label} failed: {status}");
        Ok(out)
    }
}

impl Drop for Children {
    fn drop(&mut self) {
        for (_, child, _) in &mut self.procs {
            let _ = child.kill();
            let _ = child.wait();
        }
    }
}

/// A TCP port free right now on loopback (zenoh endpoints need a number).
pub fn free_port() -> anyhow::Result<u16> {
    let listener = std::net::TcpListener::bind("127.0.0.1:0")?;
    Ok(listener.local_addr()?.port())
}
