//! Starting one child (`oberon ARGS... --hub ADDR` re-executed from this
//! binary, or a mission's `command`), in its own process group (so that a terminal's Ctrl-C reaches
//! only the launcher, which then stops everyone in order), killed by the
//! kernel if the launcher dies, with its output lines sent to the
//! supervisor to be printed with the child's name.

use std::path::PathBuf;
use std::process::{ExitStatus, Stdio};
use std::time::Duration;

use anyhow::Context;
use tokio::io::{AsyncBufReadExt, AsyncRead, BufReader};
use tokio::process::Command;
use tokio::sync::mpsc::UnboundedSender;

use super::sys;

/// Which stream a line came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stream {
    Stdout,
    Stderr,
}

/// What children tell the supervisor.
#[derive(Debug)]
pub enum Event {
    Line {
        slot: usize,
        stream: Stream,
        text: String,
    },
    Exited {
        slot: usize,
        generation: u32,
        status: std::io::Result<ExitStatus>,
    },
}

/// What to run.
#[derive(Debug, Clone)]
pub struct Spawn<'a> {
    pub slot: usize,
    pub generation: u32,
    pub program: PathBuf,
    pub args: Vec<String>,
    /// Working directory; None: the launcher's.
    pub cwd: Option<PathBuf>,
    pub env: Vec<(String, String)>,
    pub remove_env: Vec<&'a str>,
}

/// Starts the child; returns its pid. Its output and its exit arrive as
/// events. `first_stdout`, when given, receives the first stdout line
/// instead of the event stream (the hub's "listening on" line). A child's
/// lines all arrive before its exit (unless something it started keeps
/// its output open).
pub fn spawn(
    what: Spawn<'_>,
    events: &UnboundedSender<Event>,
    first_stdout: Option<tokio::sync::oneshot::Sender<String>>,
) -> anyhow::Result<u32> {
    let mut cmd = Command::new(&what.program);
    if let Some(dir) = &what.cwd {
        cmd.current_dir(dir);
    }
    cmd.args(&what.args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .kill_on_drop(true)
        .process_group(0);
    for (k, v) in &what.env {
        cmd.env(k, v);
    }
    for k in &what.remove_env {
        cmd.env_remove(k);
    }
    sys::die_with_launcher(&mut cmd);
    let mut child = cmd.spawn().with_context(|| {
        format!(
            "cannot start {} {}",
            what.program.display(),
            what.args.join(" ")
        )
    })?;
    let pid = child.id().context("the child has no pid")?;
    let slot = what.slot;
    let mut readers = Vec::new();
    if let Some(out) = child.stdout.take() {
        readers.push(tokio::spawn(forward(
            out,
            slot,
            Stream::Stdout,
            events.clone(),
            first_stdout,
        )));
    }
    if let Some(err) = child.stderr.take() {
        readers.push(tokio::spawn(forward(
            err,
            slot,
            Stream::Stderr,
            events.clone(),
            None,
        )));
    }
    let events = events.clone();
    let generation = what.generation;
    tokio::spawn(async move {
        let status = child.wait().await;
        // Its last lines first (the summary quotes its last stderr line);
        // a grandchild holding the pipes open must not delay the exit.
        let drained = async {
            for r in readers {
                let _ = r.await;
            }
        };
        let _ = tokio::time::timeout(Duration::from_millis(500), drained).await;
        let _ = events.send(Event::Exited {
            slot,
            generation,
            status,
        });
    });
    Ok(pid)
}

/// Sends each line as an event; lossy on bad UTF-8, never fails.
async fn forward(
    stream: impl AsyncRead + Unpin,
    slot: usize,
    which: Stream,
    events: UnboundedSender<Event>,
    mut first: Option<tokio::sync::oneshot::Sender<String>>,
) {
    let mut reader = BufReader::new(stream);
    let mut buf = Vec::new();
    loop {
        buf.clear();
        match reader.read_until(b'\n', &mut buf).await {
            Ok(0) | Err(_) => return,
            Ok(_) => {}
        }
        while matches!(buf.last(), Some(b'\n' | b'\r')) {
            buf.pop();
        }
        let text = String::from_utf8_lossy(&buf).into_owned();
        if let Some(tx) = first.take() {
            let _ = tx.send(text);
            continue;
        }
        if events
            .send(Event::Line {
                slot,
                stream: which,
                text,
            })
            .is_err()
        {
            return;
        }
    }
}
