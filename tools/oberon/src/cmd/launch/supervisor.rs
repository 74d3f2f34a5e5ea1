//! Process supervision: start the hub, wait until it accepts, start each
//! process in order, print their output with their names, restart per
//! policy, end on the duration or a signal, stop everyone gracefully
//! (SIGTERM, then SIGKILL after a timeout; the hub last). A `command`
//! that has not joined the hub after `join_timeout` is warned about.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitStatus;
use std::time::Duration;

use anyhow::Context;
use tokio::sync::mpsc::{unbounded_channel, UnboundedReceiver, UnboundedSender};
use tokio::time::Instant;

use super::child::{self, Event, Spawn, Stream};
use super::joins::Joins;
use super::mission::{Mission, ProcessSpec};
use super::process_spec::Restart;
use super::program::{Context as Cx, Program};
use super::summary::{self, Report, Row};
use super::sys;

/// Everything the supervisor needs to run a mission.
#[derive(Debug)]
pub struct Plan {
    pub exe: PathBuf,
    /// The address the hub listens on (port 0 picks one).
    pub hub: String,
    /// `oberon hub` arguments of this machine's zenoh bridge (none: no bridge).
    pub hub_zenoh: Vec<String>,
    pub mission: Mission,
    /// What each of `mission.processes` runs (None: disabled).
    pub programs: Vec<Option<Program>>,
    /// OBERON_MISSION (absolute): the file, or the file as it runs with
    /// `--set` overrides written in; None for the embedded mission.
    pub mission_path: Option<PathBuf>,
    /// A file holding the mission text, for processes with `mission = true`
    /// (the mission path, or the embedded mission written to the log dir).
    pub mission_file: Option<PathBuf>,
    /// The hub's token file (absolute) and the token in it.
    pub token_file: Option<(PathBuf, Option<String>)>,
    /// TLS of the hub link.
    pub tls: Option<super::link_tls::LinkTls>,
    pub log_dir: PathBuf,
    /// Wall-clock time after which the mission ends.
    pub wall_duration: Option<Duration>,
}

#[derive(Debug, Clone, PartialEq)]
enum State {
    Running { pid: u32, since: Instant },
    Waiting { until: Instant },
    Ended { how: String, failed: bool },
}

/// Whether a `command` process has joined the hub since its last start.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Join {
    /// Not a `command`, or no watch (`join_timeout = 0`).
    Unwatched,
    Waiting {
        until: Instant,
    },
    Joined,
    /// The timeout passed: warned.
    Missed,
}

#[derive(Debug)]
struct Slot {
    name: String,
    spec: Option<ProcessSpec>,
    program: Program,
    state: State,
    join: Join,
    /// Its latest non-empty stderr line since its last start.
    last_stderr: Option<String>,
    generation: u32,
    restarts: u32,
    consecutive_failures: u32,
    gave_up: bool,
    pids: Vec<u32>,
}

impl Slot {
    fn pid(&self) -> Option<u32> {
        match self.state {
            State::Running { pid, .. } => Some(pid),
            _ => None,
        }
    }
}

/// What woke the main loop.
enum Wake {
    Event(Event),
    Signal,
    Deadline,
    RestartDue,
    Joined(String),
    JoinDue,
}

/// How long a process must have run for its next failure to count as new
/// (the backoff starts again from `backoff`).
const STABLE_RUN: Duration = Duration::from_secs(30);
const HUB_START_TIMEOUT: Duration = Duration::from_secs(10);
const HUB: usize = 0;

pub struct Supervisor {
    plan: Plan,
    slots: Vec<Slot>,
    tx: UnboundedSender<Event>,
    first_error: Option<(String, String)>,
    width: usize,
    hub_addr: String,
    stopping: bool,
    joins: Option<Joins>,
    warnings: Vec<String>,
}

impl std::fmt::Debug for Supervisor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Supervisor")
            .field("hub", &self.hub_addr)
            .finish()
    }
}

/// Runs the mission to its end; returns the summary's report.
pub async fn run(
    plan: Plan,
    shutdown: impl std::future::Future<Output = ()>,
) -> anyhow::Result<Report> {
    let (tx, mut rx) = unbounded_channel();
    let slot = |name: String, spec: Option<ProcessSpec>, program: Program| Slot {
        name,
        spec,
        program,
        state: State::Ended {
            how: "not started".into(),
            failed: false,
        },
        join: Join::Unwatched,
        last_stderr: None,
        generation: 0,
        restarts: 0,
        consecutive_failures: 0,
        gave_up: false,
        pids: Vec::new(),
    };
    let hub = Program {
        path: plan.exe.clone(),
        args: hub_args(&plan, &plan.hub),
        cwd: None,
        oberon: false,
        shown: "oberon".into(),
    };
    let mut slots = vec![slot("commhub".into(), None, hub)];
    for (p, program) in plan.mission.processes.iter().zip(&plan.programs) {
        if let (true, Some(program)) = (p.enabled, program) {
            slots.push(slot(
                p.name.get_ref().clone(),
                Some(p.clone()),
                program.clone(),
            ));
        }
    }
    let width = slots.iter().map(|s| s.name.len()).max().unwrap_or(7);
    let mut sup = Supervisor {
        hub_addr: plan.hub.clone(),
        plan,
        slots,
        tx,
        first_error: None,
        width,
        stopping: false,
        joins: None,
        warnings: Vec::new(),
    };
    let info = &sup.plan.mission.info;
    sup.say(&format!(
        "mission {} from {}: {}",
        info.name, sup.plan.mission.origin, info.description
    ));
    let started = Instant::now();
    tokio::pin!(shutdown);
    // Poll the shutdown future once now: that installs the SIGINT and
    // SIGTERM handlers, so that a signal during the starts is kept for the
    // main loop instead of killing the launcher outright.
    let early = tokio::select! {
        biased;
        _ = &mut shutdown => true,
        _ = std::future::ready(()) => false,
    };
    let reason = match sup.start_hub(&mut rx).await {
        Ok(()) if early => "stopped by a signal (Ctrl-C or SIGTERM)".to_owned(),
        Ok(()) => sup.supervise(&mut rx, &mut shutdown, started).await,
        Err(e) => {
            sup.say(&format!("{e:#}"));
            sup.first_error
                .get_or_insert(("commhub".into(), format!("{e:#}")));
            "the hub did not start".to_owned()
        }
    };
    let wall = started.elapsed();
    let status = if sup.slots[HUB].pid().is_some() {
        let logger = sup
            .slots
            .iter()
            .any(|s| s.pid().is_some() && s.spec.as_ref().is_some_and(|p| p.log_dir));
        let token = sup.plan.token_file.as_ref().and_then(|(_, t)| t.clone());
        let tls = sup.plan.tls.as_ref().map(|t| t.client());
        summary::fetch(&sup.hub_addr, token, tls, logger).await
    } else {
        summary::Fetched::default()
    };
    sup.stop_all(&mut rx).await;
    Ok(sup.report(reason, wall, status))
}

impl Supervisor {
    /// A launcher line, on stdout.
    fn say(&self, text: &str) {
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "{:>w$} | {text}", "launch", w = self.width);
        let _ = out.flush();
    }

    fn print_line(&mut self, slot: usize, stream: Stream, text: &str) {
        let name = &self.slots[slot].name;
        let line = format!("{name:>w$} | {text}", w = self.width);
        let _ = match stream {
            Stream::Stdout => writeln!(std::io::stdout().lock(), "{line}"),
            Stream::Stderr => writeln!(std::io::stderr().lock(), "{line}"),
        };
        // Surface the first real error in the summary instead of burying it.
        if self.first_error.is_none() && (text.contains(" ERROR ") || text.starts_with("oberon: "))
        {
            self.first_error = Some((name.clone(), text.to_owned()));
        }
        if stream == Stream::Stderr && !text.trim().is_empty() {
            self.slots[slot].last_stderr = Some(text.to_owned());
        }
    }

    /// How a failure reads in the summary: the exit and the process's own
    /// last word on stderr.
    fn failure(&self, index: usize, what: &str) -> String {
        match &self.slots[index].last_stderr {
            Some(line) => format!("{what}; its last stderr line: {}", line.trim()),
            None => format!("{what} (nothing on stderr)"),
        }
    }

    fn context(&self) -> Cx<'_> {
        Cx {
            hub: &self.hub_addr,
            token_file: self.plan.token_file.as_ref().map(|(p, _)| p.as_path()),
            tls: self.plan.tls.as_ref(),
            mission_path: self.plan.mission_path.as_deref(),
            mission_file: self.plan.mission_file.as_deref(),
            log_dir: &self.plan.log_dir,
            clock: self.plan.mission.launch.clock,
        }
    }

    fn start(
        &mut self,
        index: usize,
        first: Option<tokio::sync::oneshot::Sender<String>>,
    ) -> anyhow::Result<u32> {
        let cx = self.context();
        let slot = &self.slots[index];
        let (args, (env, remove_env)) = match &slot.spec {
            Some(spec) => (slot.program.argv(spec, &cx), slot.program.env(spec, &cx)),
            // The hub: its arguments name everything it needs.
            None => (slot.program.args.clone(), (Vec::new(), Vec::new())),
        };
        let join_timeout = self.plan.mission.launch.join_timeout;
        let slot = &mut self.slots[index];
        slot.generation += 1;
        let what = Spawn {
            slot: index,
            generation: slot.generation,
            program: slot.program.path.clone(),
            args: args.clone(),
            cwd: slot.program.cwd.clone(),
            env,
            remove_env,
        };
        let pid = child::spawn(what, &self.tx, first)?;
        let now = Instant::now();
        slot.state = State::Running { pid, since: now };
        slot.pids.push(pid);
        slot.last_stderr = None;
        if !slot.program.oberon && slot.spec.is_some() && join_timeout > 0.0 {
            slot.join = Join::Waiting {
                until: now + Duration::from_secs_f64(join_timeout),
            };
        }
        let name = slot.name.clone();
        let shown = slot.program.shown.clone();
        let mut line = format!("started {name} (pid {pid}): {shown}");
        for a in &args {
            line.push(' ');
            line.push_str(a);
        }
        self.say(&line);
        Ok(pid)
    }

    async fn start_hub(&mut self, rx: &mut UnboundedReceiver<Event>) -> anyhow::Result<()> {
        let (first_tx, mut first_rx) = tokio::sync::oneshot::channel();
        self.start(HUB, Some(first_tx))?;
        let deadline = Instant::now() + HUB_START_TIMEOUT;
        let mut stderr_tail: Vec<String> = Vec::new();
        let line = loop {
            tokio::select! {
                line = &mut first_rx => match line {
                    Ok(l) => break l,
                    Err(_) => {
                        // stdout closed without a line: wait for the exit report.
                        let more = tokio::time::timeout(Duration::from_secs(2), rx.recv()).await;
                        if let Ok(Some(ev)) = more { self.hub_start_event(ev, &mut stderr_tail)?; }
                        anyhow::bail!("the hub closed its output without listening{}", tail(&stderr_tail));
                    }
                },
                ev = rx.recv() => match ev {
                    Some(ev) => self.hub_start_event(ev, &mut stderr_tail)?,
                    None => anyhow::bail!("internal: event channel closed"),
                },
                _ = tokio::time::sleep_until(deadline) => {
                    anyhow::bail!("the hub did not listen within {} s{}", HUB_START_TIMEOUT.as_secs(), tail(&stderr_tail));
                }
            }
        };
        let addr = line
            .trim()
            .strip_prefix("commhub listening on ")
            .with_context(|| format!("unexpected first line from the hub: {line:?}"))?
            .to_owned();
        // The hub prints the line after bind and listen: from now on the
        // kernel accepts connections to it, even before its first accept().
        self.hub_addr = addr.clone();
        // A restarted hub must come back on the same address.
        self.slots[HUB].program.args = hub_args(&self.plan, &addr);
        self.say(&format!("hub listening on {addr}"));
        let watched = self
            .slots
            .iter()
            .any(|s| s.spec.is_some() && !s.program.oberon);
        if watched && self.plan.mission.launch.join_timeout > 0.0 {
            let token = self.plan.token_file.as_ref().and_then(|(_, t)| t.clone());
            let tls = self.plan.tls.as_ref().map(|t| t.client());
            self.joins = Some(Joins::watch(&addr, token, tls));
        }
        Ok(())
    }

    fn hub_start_event(&mut self, ev: Event, tail: &mut Vec<String>) -> anyhow::Result<()> {
        match ev {
            Event::Line { slot, stream, text } => {
                if slot == HUB && stream == Stream::Stderr {
                    tail.push(text.clone());
                    if tail.len() > 5 {
                        tail.remove(0);
                    }
                }
                self.print_line(slot, stream, &text);
                Ok(())
            }
            Event::Exited { status, .. } => {
                let how = describe(&status);
                self.slots[HUB].state = State::Ended {
                    how: how.clone(),
                    failed: true,
                };
                anyhow::bail!(
                    "the hub {how} before listening on {}{}",
                    self.plan.hub,
                    self::tail(tail)
                )
            }
        }
    }

    async fn supervise(
        &mut self,
        rx: &mut UnboundedReceiver<Event>,
        shutdown: &mut std::pin::Pin<&mut impl std::future::Future<Output = ()>>,
        started: Instant,
    ) -> String {
        let deadline = self.plan.wall_duration.map(|d| started + d);
        let interval = Duration::from_secs_f64(self.plan.mission.launch.start_interval);
        for i in 1..self.slots.len() {
            if let Err(e) = self.start(i, None) {
                self.say(&format!("{e:#}"));
                self.slots[i].state = State::Ended {
                    how: format!("{e:#}"),
                    failed: true,
                };
                self.first_error
                    .get_or_insert((self.slots[i].name.clone(), format!("{e:#}")));
            }
            // Keep printing output while pacing the starts.
            let until = Instant::now() + interval;
            while let Ok(Some(ev)) = tokio::time::timeout_at(until, rx.recv()).await {
                self.on_event(ev);
            }
        }
        loop {
            if self.slots.len() > 1
                && self.slots[1..]
                    .iter()
                    .all(|s| matches!(s.state, State::Ended { .. }))
            {
                return "every process ended".into();
            }
            let restart_due = self
                .slots
                .iter()
                .filter_map(|s| match s.state {
                    State::Waiting { until } => Some(until),
                    _ => None,
                })
                .min();
            let join_due = self
                .slots
                .iter()
                .filter(|s| s.pid().is_some())
                .filter_map(|s| match s.join {
                    Join::Waiting { until } => Some(until),
                    _ => None,
                })
                .min();
            let wake = tokio::select! {
                _ = shutdown.as_mut() => Wake::Signal,
                _ = sleep_opt(deadline) => Wake::Deadline,
                _ = sleep_opt(restart_due) => Wake::RestartDue,
                _ = sleep_opt(join_due) => Wake::JoinDue,
                name = next_join(&mut self.joins) => Wake::Joined(name),
                ev = rx.recv() => match ev {
                    Some(ev) => Wake::Event(ev),
                    None => return "internal: event channel closed".into(),
                },
            };
            match wake {
                Wake::Signal => return "stopped by a signal (Ctrl-C or SIGTERM)".into(),
                Wake::Deadline => {
                    return format!(
                        "duration reached ({} s of mission time)",
                        fmt_secs(
                            self.plan.wall_duration.unwrap_or_default().as_secs_f64()
                                * self.plan.mission.info.time_scale
                        )
                    )
                }
                Wake::Event(ev) => self.on_event(ev),
                Wake::RestartDue => self.restart_due(),
                Wake::Joined(name) => self.joined(&name),
                Wake::JoinDue => self.join_due(),
            }
        }
    }

    fn joined(&mut self, name: &str) {
        let Some(i) = self.slots.iter().position(|s| s.name == name) else {
            return;
        };
        if self.slots[i].join == Join::Missed {
            self.say(&format!("{name} joined the hub after all"));
        }
        if self.slots[i].join != Join::Unwatched {
            self.slots[i].join = Join::Joined;
        }
    }

    fn join_due(&mut self) {
        let now = Instant::now();
        let timeout = fmt_secs(self.plan.mission.launch.join_timeout);
        for i in 0..self.slots.len() {
            let s = &mut self.slots[i];
            let Some(pid) = s.pid() else { continue };
            if !matches!(s.join, Join::Waiting { until } if until <= now) {
                continue;
            }
            s.join = Join::Missed;
            let msg = format!(
                "{} (pid {pid}) has not joined the hub within {timeout} s: it should connect to OBERON_HUB={} as OBERON_NAME={}",
                s.name, self.hub_addr, s.name
            );
            self.say(&format!("warning: {msg}"));
            self.warnings.push(msg);
        }
    }

    fn restart_due(&mut self) {
        let now = Instant::now();
        for i in 0..self.slots.len() {
            if matches!(self.slots[i].state, State::Waiting { until } if until <= now) {
                self.slots[i].restarts += 1;
                if let Err(e) = self.start(i, None) {
                    self.say(&format!("cannot restart {}: {e:#}", self.slots[i].name));
                    self.slots[i].state = State::Ended {
                        how: format!("{e:#}"),
                        failed: true,
                    };
                    self.slots[i].gave_up = true;
                }
            }
        }
    }

    fn on_event(&mut self, ev: Event) {
        match ev {
            Event::Line { slot, stream, text } => self.print_line(slot, stream, &text),
            Event::Exited {
                slot,
                generation,
                status,
            } => {
                if generation != self.slots[slot].generation {
                    return;
                }
                self.on_exit(slot, &status);
            }
        }
    }

    fn on_exit(&mut self, index: usize, status: &std::io::Result<ExitStatus>) {
        let how = describe(status);
        let failed = !matches!(status, Ok(s) if s.success());
        let stopping = self.stopping;
        let s = &mut self.slots[index];
        let ran = match s.state {
            State::Running { since, .. } => since.elapsed(),
            _ => Duration::ZERO,
        };
        let (policy, max, backoff, backoff_max) = match &s.spec {
            Some(p) => (p.restart, p.max_restarts, p.backoff, p.backoff_max),
            // The hub comes back on its address; clients reconnect by themselves.
            None => (Restart::OnFailure, 5, 0.5, 5.0),
        };
        s.state = State::Ended {
            how: how.clone(),
            failed: failed && !stopping,
        };
        if stopping {
            return;
        }
        let name = s.name.clone();
        if !failed || policy == Restart::Never {
            let level = if failed { "failed" } else { "ended" };
            self.say(&format!(
                "{name} {how} ({level}; restart = never or a clean exit: not restarted)"
            ));
            if failed && self.first_error.is_none() {
                self.first_error = Some((name, self.failure(index, &how)));
            }
            return;
        }
        if ran >= STABLE_RUN {
            s.consecutive_failures = 0;
        }
        if s.restarts >= max {
            s.gave_up = true;
            let msg = format!("{name} {how}; it was restarted {max} times already: giving up");
            self.say(&msg);
            if self.first_error.is_none() {
                self.first_error = Some((name, self.failure(index, &msg)));
            }
            return;
        }
        let delay = (backoff * 2f64.powi(s.consecutive_failures.min(16) as i32)).min(backoff_max);
        s.consecutive_failures += 1;
        s.state = State::Waiting {
            until: Instant::now() + Duration::from_secs_f64(delay),
        };
        let n = s.restarts + 1;
        self.say(&format!(
            "{name} {how}; restarting in {} s (restart {n} of {max})",
            fmt_secs(delay)
        ));
    }

    /// Stops every process (SIGTERM, then SIGKILL after the stop timeout),
    /// last started first; the hub last of all.
    async fn stop_all(&mut self, rx: &mut UnboundedReceiver<Event>) {
        self.stopping = true;
        self.joins = None;
        for s in self.slots.iter_mut() {
            if matches!(s.state, State::Waiting { .. }) {
                s.state = State::Ended {
                    how: "not restarted: the mission ended".into(),
                    failed: false,
                };
            }
        }
        let timeout = Duration::from_secs_f64(self.plan.mission.launch.stop_timeout);
        let processes: Vec<usize> = (1..self.slots.len()).rev().collect();
        self.stop_group(&processes, timeout, rx).await;
        self.stop_group(&[HUB], timeout, rx).await;
        // Print whatever output is still buffered.
        while let Ok(ev) = rx.try_recv() {
            if let Event::Line { slot, stream, text } = ev {
                self.print_line(slot, stream, &text);
            }
        }
    }

    async fn stop_group(
        &mut self,
        group: &[usize],
        timeout: Duration,
        rx: &mut UnboundedReceiver<Event>,
    ) {
        for &i in group {
            if let Some(pid) = self.slots[i].pid() {
                let _ = sys::signal_group(pid, libc::SIGTERM);
            }
        }
        let running = |sup: &Supervisor| group.iter().any(|&i| sup.slots[i].pid().is_some());
        let deadline = Instant::now() + timeout;
        while running(self) {
            match tokio::time::timeout_at(deadline, rx.recv()).await {
                Ok(Some(ev)) => self.on_event(ev),
                _ => break,
            }
        }
        if !running(self) {
            return;
        }
        for &i in group {
            if let Some(pid) = self.slots[i].pid() {
                self.say(&format!(
                    "{} (pid {pid}) did not stop within {} s of SIGTERM: killing it",
                    self.slots[i].name,
                    fmt_secs(timeout.as_secs_f64())
                ));
                let _ = sys::signal_group(pid, libc::SIGKILL);
            }
        }
        let deadline = Instant::now() + Duration::from_secs(5);
        while running(self) {
            match tokio::time::timeout_at(deadline, rx.recv()).await {
                Ok(Some(ev)) => self.on_event(ev),
                _ => break,
            }
        }
    }

    fn report(&self, reason: String, wall: Duration, fetched: summary::Fetched) -> Report {
        let rows = self
            .slots
            .iter()
            .map(|s| {
                let bus = fetched
                    .hub
                    .as_ref()
                    .and_then(|h| h.processes.iter().find(|p| p.name == s.name));
                let (mut how, failed) = match &s.state {
                    State::Ended { how, failed } => (how.clone(), *failed),
                    State::Running { .. } => ("still running".into(), true),
                    State::Waiting { .. } => ("waiting to restart".into(), false),
                };
                if s.join == Join::Missed {
                    how.push_str(" (never joined the hub)");
                }
                Row {
                    name: s.name.clone(),
                    pids: s.pids.clone(),
                    restarts: s.restarts,
                    ended: how,
                    failed: failed || s.gave_up,
                    gave_up: s.gave_up,
                    msgs_out: bus.map(|p| p.msgs_in),
                    msgs_in: bus.map(|p| p.msgs_out),
                }
            })
            .collect();
        let logger = self
            .slots
            .iter()
            .any(|s| !s.pids.is_empty() && s.spec.as_ref().is_some_and(|p| p.log_dir));
        Report {
            mission: self.plan.mission.info.name.clone(),
            origin: self.plan.mission.origin.to_string(),
            hub: self.hub_addr.clone(),
            reason,
            wall,
            time_scale: self.plan.mission.info.time_scale,
            rows,
            routed: fetched.hub.as_ref().map(|h| h.frames_routed),
            log_dir: logger.then(|| self.plan.log_dir.clone()),
            logger: fetched.logger,
            first_error: self.first_error.clone(),
            warnings: self.warnings.clone(),
        }
    }
}

/// `hub --listen ADDR [--token-file FILE] [--tls-cert ...]`.
fn hub_args(plan: &Plan, listen: &str) -> Vec<String> {
    let mut args = vec!["hub".into(), "--listen".into(), listen.to_owned()];
    if let Some((path, _)) = &plan.token_file {
        args.extend(["--token-file".into(), path.display().to_string()]);
    }
    if let Some(tls) = &plan.tls {
        args.extend(tls.hub_args());
    }
    args.extend(plan.hub_zenoh.iter().cloned());
    args
}

/// The next name the join watcher saw; pending without a watcher.
async fn next_join(joins: &mut Option<Joins>) -> String {
    match joins {
        Some(j) => j.next().await,
        None => std::future::pending().await,
    }
}

async fn sleep_opt(at: Option<Instant>) {
    match at {
        Some(at) => tokio::time::sleep_until(at).await,
        None => std::future::pending().await,
    }
}

fn tail(lines: &[String]) -> String {
    if lines.is_empty() {
        String::new()
    } else {
        format!(": {}", lines.join(" / "))
    }
}

/// "exited 0", "exited with code 2", "killed by SIGKILL".
pub fn describe(status: &std::io::Result<ExitStatus>) -> String {
    use std::os::unix::process::ExitStatusExt;
    match status {
        Err(e) => format!("could not be waited for: {e}"),
        Ok(s) => match (s.code(), s.signal()) {
            (Some(0), _) => "exited 0".into(),
            (Some(c), _) => format!("exited with code {c}"),
            (None, Some(sig)) => format!("killed by {}", sys::signal_name(sig)),
            (None, None) => "ended".into(),
        },
    }
}

pub fn fmt_secs(s: f64) -> String {
    if (s - s.round()).abs() < 1e-9 {
        format!("{s:.0}")
    } else {
        format!("{s:.1}")
    }
}
