//! One `[[process]]` of a mission: what to run (an `oberon` subcommand or
//! any program), how to restart it, and the checks that need only the
//! text. Whether a `command` exists on this machine is `program`'s job.

use std::collections::BTreeMap;

use oberon_protocol::units as bounds;
use oberon_protocol::units::de as units;
use serde::Deserialize;
use toml::Spanned;

/// When a process that ended is started again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Restart {
    Never,
    /// After a non-zero exit or a signal, with backoff, up to `max_restarts`.
    OnFailure,
}

/// One `[[process]]`: a separate OS process running `oberon ARGS...`
/// (`args`) or any program (`command`), exactly one of the two.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProcessSpec {
    /// The label of its output lines, its row in the summary and, for a
    /// `command`, the bus name it is given as OBERON_NAME.
    pub name: Spanned<String>,
    /// The `oberon` subcommand and its arguments; the launcher appends
    /// `--hub ADDR` (and `--log-dir DIR` when `log_dir = true`).
    #[serde(default)]
    pub args: Option<Spanned<Vec<String>>>,
    /// Any program and its arguments, run as they are: a relative program
    /// path is relative to the mission file's folder, a bare name is looked
    /// up on PATH.
    #[serde(default)]
    pub command: Option<Spanned<Vec<String>>>,
    /// Working directory, relative to the mission file's folder (default:
    /// that folder for a `command`, the launcher's for `args`).
    #[serde(default)]
    pub cwd: Option<String>,
    #[serde(default = "on_failure")]
    pub restart: Restart,
    #[serde(default = "five")]
    pub max_restarts: u32,
    /// First restart delay, seconds; doubles per consecutive failure.
    #[serde(default = "half", deserialize_with = "units::seconds")]
    pub backoff: f64,
    #[serde(default = "ten", deserialize_with = "units::seconds")]
    pub backoff_max: f64,
    /// A group name, for starting part of a mission.
    #[serde(default)]
    pub group: Option<String>,
    /// Pass `--log-dir DIR` (a `command`: OBERON_LOG_DIR).
    #[serde(default)]
    pub log_dir: bool,
    /// Pass `--mission FILE` (the logger stores the mission in its log); a
    /// `command` always has OBERON_MISSION.
    #[serde(default)]
    pub mission: bool,
    /// `enabled = false` keeps the entry in the file without starting it.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Extra environment variables.
    #[serde(default)]
    pub env: BTreeMap<String, String>,
}

/// What a process runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Run<'a> {
    /// `oberon ARGS...`, this binary re-executed.
    Oberon(&'a [String]),
    /// `PROGRAM ARGS...`.
    Command(&'a [String]),
}

impl ProcessSpec {
    pub fn run(&self) -> Run<'_> {
        match (&self.command, &self.args) {
            (Some(c), _) => Run::Command(c.get_ref()),
            (None, Some(a)) => Run::Oberon(a.get_ref()),
            (None, None) => Run::Oberon(&[]),
        }
    }
}

fn on_failure() -> Restart {
    Restart::OnFailure
}
fn five() -> u32 {
    5
}
fn half() -> f64 {
    0.5
}
fn ten() -> f64 {
    10.0
}
fn yes() -> bool {
    true
}

/// Subcommands a mission may not start: the launcher starts the hub itself.
const NOT_A_PROCESS: &[&str] = &["launch", "hub"];

type Invalid = (String, String);

/// Checks every `[[process]]`; the error names `process[i].KEY`.
pub fn check_processes(ps: &[ProcessSpec]) -> Result<(), Invalid> {
    // Names seen so far, with their index: linear in the number of processes.
    let mut seen: std::collections::HashMap<&str, usize> = std::collections::HashMap::new();
    for (i, p) in ps.iter().enumerate() {
        let key = |k: &str| format!("process[{i}].{k}");
        let name = p.name.get_ref();
        if !oberon_protocol::names::is_process_name(name) || name == "commhub" {
            return Err((
                key("name"),
                format!("{name:?} is not a process name ([a-z0-9_-]{{1,32}}, not commhub)"),
            ));
        }
        if let Some(j) = seen.insert(name.as_str(), i) {
            return Err((
                key("name"),
                format!("{name:?} is already the name of process[{j}]"),
            ));
        }
        match (&p.args, &p.command) {
            (Some(_), Some(_)) => {
                return Err((
                    key("command"),
                    "give either args (an oberon subcommand) or command (any program), not both"
                        .into(),
                ))
            }
            (None, None) => {
                return Err((
                    key("name"),
                    "needs args (an oberon subcommand) or command (any program)".into(),
                ))
            }
            (Some(args), None) => match args.get_ref().first() {
                None => return Err((key("args"), "must name an oberon subcommand".into())),
                Some(cmd) if NOT_A_PROCESS.contains(&cmd.as_str()) => {
                    return Err((
                        key("args"),
                        format!("`{cmd}` cannot be a mission process (the launcher runs the hub)"),
                    ))
                }
                Some(_) => {}
            },
            (None, Some(command)) => {
                let command = command.get_ref();
                match command.first() {
                    None => return Err((key("command"), "must name a program".into())),
                    Some(prog) if prog.trim().is_empty() => {
                        return Err((key("command[0]"), "the program name is empty".into()))
                    }
                    Some(_) => {}
                }
                if let Some(j) = command.iter().position(|a| a.contains('\0')) {
                    return Err((key(&format!("command[{j}]")), "contains a NUL byte".into()));
                }
            }
        }
        if p.cwd
            .as_ref()
            .is_some_and(|c| c.is_empty() || c.contains('\0'))
        {
            return Err((key("cwd"), "must be a directory path".into()));
        }
        bounds::check_seconds(p.backoff, false)
            .map_err(|e| (key("backoff"), format!("must be a time: {e}")))?;
        bounds::check_seconds(p.backoff_max, false)
            .map_err(|e| (key("backoff_max"), format!("must be a time: {e}")))?;
        if p.backoff_max < p.backoff {
            return Err((key("backoff_max"), "must be >= backoff".into()));
        }
        if let Some(g) = &p.group {
            if !oberon_protocol::names::is_process_name(g) {
                return Err((
                    key("group"),
                    format!("{g:?} is not a name ([a-z0-9_-]{{1,32}})"),
                ));
            }
        }
        for (k, v) in &p.env {
            if k.is_empty() || k.contains('=') || k.contains('\0') || v.contains('\0') {
                return Err((
                    key("env"),
                    format!("{k:?} is not an environment variable name and value"),
                ));
            }
        }
    }
    Ok(())
}
