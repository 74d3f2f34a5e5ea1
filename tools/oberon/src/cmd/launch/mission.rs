//! Mission files (TOML): what the launcher starts and every process's
//! settings. Every key is checked: an unknown key, a value of the wrong
//! type or out of range is an error naming the file, line and key.
//!
//! Adding a process to a mission is one `[[process]]` table; giving it
//! settings is one section here (a field of `Document` with its type) and
//! one table in the file.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use oberon_protocol::units::de as units;
use serde::Deserialize;
use toml::Spanned;

use super::locate::{line_col, parse_path, path_at, span_of};
use super::machine::{check_machines, resolve_paths, MachineSpec};

/// The default mission, compiled in: the thesis's pool trial.
pub const POOL_TRIAL: &str = include_str!("../../../../../missions/pool-trial.toml");

/// Where a mission came from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    Embedded,
    File(PathBuf),
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::Embedded => write!(f, "missions/pool-trial.toml (embedded)"),
            Origin::File(p) => write!(f, "{}", p.display()),
        }
    }
}

/// A parsed, checked mission.
#[derive(Debug, Clone)]
pub struct Mission {
    pub origin: Origin,
    pub info: MissionInfo,
    pub launch: LaunchSettings,
    pub processes: Vec<ProcessSpec>,
    pub sim: oberon_sim::Settings,
    pub sampler: oberon_sampler::Settings,
    pub vsi: oberon_vsi::Settings,
    pub pid: oberon_pid::Settings,
    pub sonar: oberon_sonar::SonarConfig,
    /// `[[machine]]`: which machine runs which groups, and its hub.
    pub machines: Vec<MachineSpec>,
    /// The mission text, for errors found after parsing (a machine's files).
    pub text: String,
}

impl Mission {
    /// An error at `key` of this mission, with its line.
    pub fn error_at(&self, key: &str, message: String) -> MissionError {
        error_at(&self.text, &self.origin.to_string(), key, message)
    }
}

fn error_at(text: &str, file: &str, key: &str, message: String) -> MissionError {
    let span = span_of(text, &parse_path(key));
    let (line, column) = span.map(|s| line_col(text, s.start)).unzip();
    MissionError {
        file: file.to_owned(),
        line,
        column,
        key: Some(key.to_owned()),
        message,
    }
}

/// The file's top level.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Document {
    mission: MissionInfo,
    #[serde(default)]
    launch: LaunchSettings,
    #[serde(default)]
    process: Vec<ProcessSpec>,
    #[serde(default)]
    machine: Vec<MachineSpec>,
    #[serde(default)]
    sim: oberon_sim::Settings,
    #[serde(default)]
    sampler: oberon_sampler::Settings,
    #[serde(default)]
    vsi: oberon_vsi::Settings,
    #[serde(default)]
    pid: oberon_pid::Settings,
    #[serde(default)]
    sonar: oberon_sonar::SonarConfig,
    /// Read by `oberon gpf` itself; parsed here so a bad key fails at launch.
    #[serde(default)]
    #[allow(dead_code)]
    gpf: crate::cmd::gpf::MissionGpf,
}

/// `[mission]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionInfo {
    pub name: String,
    #[serde(default)]
    pub description: String,
    /// Mission seconds after which the launcher ends the mission.
    #[serde(default, deserialize_with = "units::seconds")]
    pub duration: Option<f64>,
    /// Mission seconds per wall-clock second: every rate, period and
    /// duration of the mission is in mission time (tests run faster).
    #[serde(default = "one")]
    pub time_scale: f64,
}

fn one() -> f64 {
    1.0
}

/// `[launch]`: the launcher's own settings (wall-clock seconds).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LaunchSettings {
    /// Seconds from SIGTERM to SIGKILL when stopping a process.
    #[serde(deserialize_with = "units::seconds")]
    pub stop_timeout: f64,
    /// Seconds between starting one process and the next.
    #[serde(deserialize_with = "units::seconds")]
    pub start_interval: f64,
    /// Directory handed to processes with `log_dir = true` (--log-dir wins).
    pub log_dir: String,
}

impl Default for LaunchSettings {
    fn default() -> Self {
        LaunchSettings {
            stop_timeout: 3.0,
            start_interval: 0.05,
            log_dir: "logs".into(),
        }
    }
}

/// When a process that ended is started again.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Restart {
    Never,
    /// After a non-zero exit or a signal, with backoff, up to `max_restarts`.
    OnFailure,
}

/// One `[[process]]`: a separate OS process running `oberon ARGS...`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProcessSpec {
    /// The label of its output lines and its row in the summary.
    pub name: Spanned<String>,
    /// The `oberon` subcommand and its arguments; the launcher appends
    /// `--hub ADDR` (and `--log-dir DIR` when `log_dir = true`).
    pub args: Spanned<Vec<String>>,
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
    /// Pass `--log-dir DIR` (the logger wants it).
    #[serde(default)]
    pub log_dir: bool,
    /// Pass `--mission FILE` (the logger stores the mission in its log).
    #[serde(default)]
    pub mission: bool,
    /// `enabled = false` keeps the entry in the file without starting it.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Extra environment variables.
    #[serde(default)]
    pub env: BTreeMap<String, String>,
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

/// A bad mission file: where and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissionError {
    pub file: String,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub key: Option<String>,
    pub message: String,
}

impl fmt::Display for MissionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        write!(f, ": ")?;
        if let Some(k) = &self.key {
            write!(f, "key `{k}`: ")?;
        }
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for MissionError {}

/// Loads the mission at `path`, or the embedded pool trial.
pub fn load(path: Option<&Path>) -> Result<Mission, MissionError> {
    match path {
        None => parse(POOL_TRIAL, Origin::Embedded),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| MissionError {
                file: p.display().to_string(),
                line: None,
                column: None,
                key: None,
                message: format!("cannot read the mission file: {e}"),
            })?;
            parse(&text, Origin::File(p.to_owned()))
        }
    }
}

/// Parses and checks a mission text.
pub fn parse(text: &str, origin: Origin) -> Result<Mission, MissionError> {
    let file = origin.to_string();
    let doc: Document = toml::from_str(text).map_err(|e| {
        let span = e.span();
        let (line, column) = span.clone().map(|s| line_col(text, s.start)).unzip();
        let key = span
            .and_then(|s| path_at(text, s.start))
            .or_else(|| unknown_field(e.message()));
        MissionError {
            file: file.clone(),
            line,
            column,
            key,
            message: e.message().trim().to_owned(),
        }
    })?;
    let at = |key: String, message: String| error_at(text, &file, &key, message);
    check_info(&doc.mission).map_err(|(k, m)| at(format!("mission.{k}"), m))?;
    check_launch(&doc.launch).map_err(|(k, m)| at(format!("launch.{k}"), m))?;
    check_processes(&doc.process).map_err(|(k, m)| at(k, m))?;
    check_machines(&doc.machine).map_err(|(k, m)| at(k, m))?;
    let mut machines = doc.machine;
    // Paths in a mission are relative to the mission file.
    let base = match &origin {
        Origin::File(p) => p.parent().map(Path::to_owned).unwrap_or_default(),
        Origin::Embedded => PathBuf::new(),
    };
    let base = if base.is_relative() {
        std::env::current_dir()
            .map(|d| d.join(&base))
            .unwrap_or(base)
    } else {
        base
    };
    resolve_paths(&mut machines, &base);
    doc.sim
        .validate()
        .map_err(|e| at(format!("sim.{}", e.key), e.message))?;
    doc.sampler
        .validate()
        .map_err(|e| at(format!("sampler.{}", e.key), e.message))?;
    doc.vsi
        .validate()
        .map_err(|e| at(format!("vsi.{}", e.key), e.message))?;
    doc.pid
        .validate()
        .map_err(|e| at(format!("pid.{}", e.key), e.message))?;
    doc.sonar
        .validate()
        .map_err(|e| at(format!("sonar.{}", e.key), e.reason))?;
    Ok(Mission {
        origin,
        info: doc.mission,
        launch: doc.launch,
        processes: doc.process,
        sim: doc.sim,
        sampler: doc.sampler,
        vsi: doc.vsi,
        pid: doc.pid,
        sonar: doc.sonar,
        machines,
        text: text.to_owned(),
    })
}

/// "unknown field `x`, expected ..." names the key even without a span.
fn unknown_field(message: &str) -> Option<String> {
    let rest = message.split("unknown field `").nth(1)?;
    Some(rest.split('`').next()?.to_owned())
}

type Invalid = (String, String);

fn check_info(m: &MissionInfo) -> Result<(), (&'static str, String)> {
    if m.name.trim().is_empty() {
        return Err(("name", "must not be empty".into()));
    }
    if let Some(d) = m.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err((
                "duration",
                format!("must be a positive number of seconds, not {d}"),
            ));
        }
    }
    if !(m.time_scale.is_finite() && m.time_scale > 0.0 && m.time_scale <= 100.0) {
        return Err((
            "time_scale",
            format!("must be in (0, 100], not {}", m.time_scale),
        ));
    }
    Ok(())
}

fn check_launch(l: &LaunchSettings) -> Result<(), (&'static str, String)> {
    if !(l.stop_timeout.is_finite() && l.stop_timeout > 0.0) {
        return Err((
            "stop_timeout",
            "must be a positive number of seconds".into(),
        ));
    }
    if !(l.start_interval.is_finite() && l.start_interval >= 0.0) {
        return Err(("start_interval", "must be a number of seconds >= 0".into()));
    }
    if l.log_dir.is_empty() {
        return Err(("log_dir", "must not be empty".into()));
    }
    Ok(())
}

/// Subcommands a mission may not start: the launcher starts the hub itself.
const NOT_A_PROCESS: &[&str] = &["launch", "hub"];

fn check_processes(ps: &[ProcessSpec]) -> Result<(), Invalid> {
    for (i, p) in ps.iter().enumerate() {
        let key = |k: &str| format!("process[{i}].{k}");
        let name = p.name.get_ref();
        if !oberon_protocol::names::is_process_name(name) || name == "commhub" {
            return Err((
                key("name"),
                format!("{name:?} is not a process name ([a-z0-9_-]{{1,32}}, not commhub)"),
            ));
        }
        if let Some(j) = ps[..i].iter().position(|q| q.name.get_ref() == name) {
            return Err((
                key("name"),
                format!("{name:?} is already the name of process[{j}]"),
            ));
        }
        match p.args.get_ref().first() {
            None => return Err((key("args"), "must name an oberon subcommand".into())),
            Some(cmd) if NOT_A_PROCESS.contains(&cmd.as_str()) => {
                return Err((
                    key("args"),
                    format!("`{cmd}` cannot be a mission process (the launcher runs the hub)"),
                ))
            }
            Some(_) => {}
        }
        if !(p.backoff.is_finite() && p.backoff > 0.0) {
            return Err((
                key("backoff"),
                "must be a positive number of seconds".into(),
            ));
        }
        if !(p.backoff_max.is_finite() && p.backoff_max >= p.backoff) {
            return Err((key("backoff_max"), "must be a number >= backoff".into()));
        }
        if let Some(g) = &p.group {
            if !oberon_protocol::names::is_process_name(g) {
                return Err((
                    key("group"),
                    format!("{g:?} is not a name ([a-z0-9_-]{{1,32}})"),
                ));
            }
        }
        for k in p.env.keys() {
            if k.is_empty() || k.contains('=') || k.contains('\0') {
                return Err((
                    key("env"),
                    format!("{k:?} is not an environment variable name"),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn err(text: &str) -> MissionError {
        parse(text, Origin::File("m.toml".into())).expect_err("should be rejected")
    }

    const HEAD: &str = "[mission]\nname = \"t\"\n";

    #[test]
    fn the_embedded_pool_trial_parses() {
        let m = load(None).expect("the embedded mission is valid");
        assert_eq!(m.info.name, "pool-trial");
        assert_eq!(m.pid.helm.waypoints.len(), 11);
        assert_eq!(m.sim.targets.len(), 6);
        assert_eq!(m.sim.start, [5.0, 3.0]);
        assert_eq!(
            m.pid.helm.start, m.sim.start,
            "the helm starts where the sim does"
        );
        let names: Vec<&str> = m
            .processes
            .iter()
            .map(|p| p.name.get_ref().as_str())
            .collect();
        for p in ["sim", "sampler", "vsi", "pid"] {
            assert!(names.contains(&p), "{p} is in the pool trial");
        }
        assert!(
            m.info.duration.is_some(),
            "the default mission ends by itself"
        );
    }

    #[test]
    fn unknown_keys_name_file_line_and_key() {
        let e = err(&format!("{HEAD}\n[pid.helm]\nradius = 1.0\nradios = 2.0\n"));
        assert_eq!(e.file, "m.toml");
        assert_eq!(e.line, Some(6));
        assert!(e.message.contains("radios"), "{e}");
        assert!(e.to_string().starts_with("m.toml:6:"), "{e}");
        let e = err(&format!("{HEAD}colour = 1\n"));
        assert_eq!(e.line, Some(3));
        assert!(e.to_string().contains("colour"), "{e}");
    }

    #[test]
    fn bad_types_name_the_key() {
        let e = err(&format!("{HEAD}\n[sim]\ntruth_rate = \"fast\"\n"));
        assert_eq!(e.line, Some(5));
        assert_eq!(e.key.as_deref(), Some("sim.truth_rate"), "{e}");
        let e = err(&format!(
            "{HEAD}\n[[process]]\nname = \"sim\"\nargs = [\"sim\"]\nrestart = \"sometimes\"\n"
        ));
        assert_eq!(e.line, Some(7));
        assert_eq!(e.key.as_deref(), Some("process[0].restart"), "{e}");
    }

    #[test]
    fn bad_values_name_the_key_and_line() {
        let e = err(&format!(
            "{HEAD}\n[pid.helm]\nwaypoints = [[1, 1]]\nradius = -1.0\n"
        ));
        assert_eq!(e.key.as_deref(), Some("pid.helm.radius"));
        assert_eq!(e.line, Some(6));
        let e = err(&format!("{HEAD}time_scale = 0.0\n"));
        assert_eq!(e.key.as_deref(), Some("mission.time_scale"));
        assert_eq!(e.line, Some(3));
        let two = "[[process]]\nname = \"a\"\nargs = [\"sim\"]\n";
        let e = err(&format!("{HEAD}{two}{two}"));
        assert_eq!(e.key.as_deref(), Some("process[1].name"));
        assert_eq!(e.line, Some(7));
        let e = err(&format!(
            "{HEAD}[[process]]\nname = \"h\"\nargs = [\"hub\"]\n"
        ));
        assert_eq!(e.key.as_deref(), Some("process[0].args"));
        let e = err(&format!("{HEAD}\n[sim]\ntargets = [[1, 1], [99, 1]]\n"));
        assert_eq!(e.key.as_deref(), Some("sim.targets[1]"));
        assert_eq!((e.line, e.column), (Some(5), Some(20)));
    }

    #[test]
    fn unit_suffixes_convert_and_bad_ones_name_file_line_and_key() {
        let m = parse(
            &format!(
                "{HEAD}duration = \"2min\"\n\n[pid]\nheading_deg = 90\nreply_timeout_ms = \"0.5s\"\n\
                 [pid.helm]\nstart_heading_deg = \"1.5rad\"\nradius = \"50cm\"\n\
                 waypoints = [[\"900cm\", 3.0]]\n"
            ),
            Origin::File("m.toml".into()),
        )
        .expect("valid suffixes");
        assert_eq!(m.info.duration, Some(120.0));
        assert_eq!(m.pid.heading_deg, 90.0, "a bare number stays degrees");
        assert_eq!(m.pid.reply_timeout_ms, 500.0);
        assert!((m.pid.helm.start_heading_deg - 1.5f64.to_degrees()).abs() < 1e-9);
        assert_eq!(m.pid.helm.radius, 0.5);
        assert_eq!(m.pid.helm.waypoints, vec![[9.0, 3.0]]);
        let e = err(&format!(
            "{HEAD}\n[pid.helm]\nhold = 1.0\nradius = \"5deg\"\n"
        ));
        assert_eq!(e.line, Some(6), "{e}");
        assert_eq!(e.key.as_deref(), Some("pid.helm.radius"), "{e}");
        assert!(e.message.contains("deg") && e.message.contains("m"), "{e}");
        let e = err(&format!("{HEAD}\n[sim]\ntruth_rate = \"50furlongs\"\n"));
        assert_eq!(e.key.as_deref(), Some("sim.truth_rate"), "{e}");
    }

    #[test]
    fn missing_mission_table_and_syntax_errors_are_reported() {
        let e = err("[sim]\n");
        assert!(e.message.contains("mission"), "{e}");
        let e = err(&format!("{HEAD}duration = \n"));
        assert_eq!(e.line, Some(3), "{e}");
    }

    #[test]
    fn unreadable_files_are_named() {
        let e = load(Some(Path::new("/nonexistent/m.toml"))).expect_err("no such file");
        assert!(
            e.to_string()
                .starts_with("/nonexistent/m.toml: cannot read"),
            "{e}"
        );
    }
}
