//! Mission files (TOML): what the launcher starts and every process's
//! settings. Every key is checked: an unknown key, a value of the wrong
//! type or out of range is an error naming the file, line and key (or the
//! `--set KEY=VALUE` that put it there).
//!
//! Adding a process to a mission is one `[[process]]` table; giving it
//! settings is one section here (a field of `Document` with its type) and
//! one table in the file. `--set` overrides are written into the text
//! first (`overrides`), so they are checked exactly as the file is.

use std::fmt;
use std::path::{Path, PathBuf};

use oberon_protocol::units as bounds;
use oberon_protocol::units::de as units;
use serde::Deserialize;

use crate::embedded::POOL_TRIAL;
use crate::machine::{check_machines, is_host_port, resolve_paths, MachineSpec};
use crate::overrides::{self, Override, SetArg};
use crate::process_spec::check_processes;
pub use crate::process_spec::ProcessSpec;
use oberon_app::mission::locate::{parse_path, path_at, span_of, Seg};
pub use oberon_app::mission::MissionError;
use oberon_app::mission::{lines, unknown_field};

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
    pub psd: PsdSettings,
    pub foxglove: FoxgloveSettings,
    /// `[[machine]]`: which machine runs which groups, and its hub.
    pub machines: Vec<MachineSpec>,
    /// The folder relative paths of the mission start from (absolute).
    pub base: PathBuf,
    /// The text as written, for errors found after parsing (lines).
    pub text: String,
    /// The text as it runs: `text` with the `--set` overrides written in.
    pub effective: String,
    pub overrides: Vec<Override>,
}

impl Mission {
    /// An error at `key` of this mission, with its line (or its `--set`).
    pub fn error_at(&self, key: &str, message: String) -> MissionError {
        Locator {
            text: &self.text,
            file: &self.origin.to_string(),
            overrides: &self.overrides,
        }
        .at(key, message)
    }
}

/// Names the place of an error: the `--set` that wrote the key, else the
/// key's line in the file as written.
struct Locator<'a> {
    text: &'a str,
    file: &'a str,
    overrides: &'a [Override],
}

impl Locator<'_> {
    fn at(&self, key: &str, message: String) -> MissionError {
        let path = parse_path(key);
        if let Some(o) = self.set_for(&path) {
            return self.set_error(o, key, message);
        }
        let span = span_of(self.text, &path);
        let (line, column) = span.map(|s| lines(self.text, s.start)).unzip();
        MissionError {
            file: self.file.to_owned(),
            line,
            column,
            key: Some(key.to_owned()),
            set: None,
            message,
        }
    }

    fn set_for(&self, path: &[Seg]) -> Option<&Override> {
        // The last override of a key is the one that counts.
        self.overrides.iter().rev().find(|o| o.covers(path))
    }

    fn set_error(&self, o: &Override, key: &str, message: String) -> MissionError {
        MissionError {
            file: self.file.to_owned(),
            line: None,
            column: None,
            key: Some(key.to_owned()),
            set: Some(o.key.clone()),
            message,
        }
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
    #[serde(default)]
    psd: PsdSettings,
    #[serde(default)]
    foxglove: FoxgloveSettings,
    /// Read by `oberon gpf` itself; parsed and checked here so that a bad
    /// key or value fails at launch.
    #[serde(default)]
    gpf: crate::gpf::MissionGpf,
    /// `[app.NAME]`: the section of a user's app started as `[[process]]`
    /// NAME; the app checks it itself when it starts (oberon-app).
    #[serde(default)]
    app: toml::Table,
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
    /// Where the hub listens (`--hub` and a `[[machine]]`'s `hub` win);
    /// port 0 takes a free one. Default 127.0.0.1:7500.
    pub hub: Option<String>,
    /// Seconds a `command` process has to join the hub (under its name)
    /// before the launcher warns that it never did; 0: no watch.
    pub join_timeout: f64,
    /// `[launch.tls]`: TLS on the hub's TCP link.
    pub tls: Option<crate::link_tls::LinkTls>,
    /// The mission clock every process is handed as OBERON_CLOCK:
    /// "mission" or "playback" (follow `oberon play --clock`); unset, a
    /// process inherits the launcher's OBERON_CLOCK, if any. A process's
    /// own `env` wins.
    pub clock: Option<oberon_app::args::ClockSource>,
}

impl Default for LaunchSettings {
    fn default() -> Self {
        LaunchSettings {
            stop_timeout: 3.0,
            start_interval: 0.05,
            log_dir: "logs".into(),
            hub: None,
            join_timeout: 10.0,
            tls: None,
            clock: None,
        }
    }
}

/// `[psd]`: the display's own settings (`oberon psd` reads them; its
/// `--listen` wins).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PsdSettings {
    /// Where the page is served, HOST:PORT; port 0 takes a free one (the
    /// URL it prints names the port it got).
    pub listen: String,
}

impl Default for PsdSettings {
    fn default() -> Self {
        PsdSettings {
            listen: oberon_psd::DEFAULT_LISTEN.into(),
        }
    }
}

/// `[foxglove]`: the Foxglove server's settings (`oberon foxglove` reads
/// them; its `--listen` wins).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FoxgloveSettings {
    /// Where Foxglove connects, HOST:PORT; port 0 takes a free one (the
    /// URL it prints names the port it got).
    pub listen: String,
}

impl Default for FoxgloveSettings {
    fn default() -> Self {
        FoxgloveSettings {
            listen: oberon_foxglove::DEFAULT_LISTEN.into(),
        }
    }
}

/// Loads the mission at `path`, or the embedded pool trial.
pub fn load(path: Option<&Path>) -> Result<Mission, MissionError> {
    load_with(path, &[])
}

/// Loads the mission at `path` (or the embedded one) with `--set` overrides.
pub fn load_with(path: Option<&Path>, sets: &[SetArg]) -> Result<Mission, MissionError> {
    match path {
        None => parse_with(POOL_TRIAL, Origin::Embedded, sets),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| MissionError {
                file: p.display().to_string(),
                line: None,
                column: None,
                key: None,
                set: None,
                message: format!("cannot read the mission file: {e}"),
            })?;
            parse_with(&text, Origin::File(p.to_owned()), sets)
        }
    }
}

/// Parses and checks a mission text.
pub fn parse(text: &str, origin: Origin) -> Result<Mission, MissionError> {
    parse_with(text, origin, &[])
}

/// Writes the overrides into `text`, then parses and checks the result.
pub fn parse_with(text: &str, origin: Origin, sets: &[SetArg]) -> Result<Mission, MissionError> {
    let file = origin.to_string();
    let (effective, overrides) = if sets.is_empty() {
        (text.to_owned(), Vec::new())
    } else {
        match overrides::apply(text, sets) {
            Ok(Some(applied)) => applied,
            // Not TOML: the plain parse below names the syntax error.
            Ok(None) => return parse_with(text, origin, &[]),
            Err(e) => {
                return Err(MissionError {
                    file,
                    line: None,
                    column: None,
                    key: None,
                    set: Some(e.raw),
                    message: e.message,
                })
            }
        }
    };
    let locator = Locator {
        text,
        file: &file,
        overrides: &overrides,
    };
    let doc: Document = toml::from_str(&effective).map_err(|e| {
        let span = e.span();
        let key = span
            .clone()
            .and_then(|s| path_at(&effective, s.start))
            .or_else(|| unknown_field(e.message()));
        let message = e.message().trim().to_owned();
        match key {
            // Overrides move lines: find the key in the text as written.
            Some(k) if !overrides.is_empty() => locator.at(&k, message),
            key => {
                let (line, column) = span.map(|s| lines(&effective, s.start)).unzip();
                MissionError {
                    file: file.clone(),
                    line,
                    column,
                    key,
                    set: None,
                    message,
                }
            }
        }
    })?;
    let at = |key: String, message: String| locator.at(&key, message);
    check_info(&doc.mission).map_err(|(k, m)| at(format!("mission.{k}"), m))?;
    check_launch(&doc.launch).map_err(|(k, m)| at(format!("launch.{k}"), m))?;
    if let Some(t) = &doc.launch.tls {
        t.check()
            .map_err(|(k, m)| at(format!("launch.tls.{k}"), m))?;
    }
    check_psd(&doc.psd).map_err(|(k, m)| at(format!("psd.{k}"), m))?;
    check_listen(&doc.foxglove.listen).map_err(|(k, m)| at(format!("foxglove.{k}"), m))?;
    check_processes(&doc.process).map_err(|(k, m)| at(k, m))?;
    check_machines(&doc.machine).map_err(|(k, m)| at(k, m))?;
    check_app_sections(&doc.app, &doc.process).map_err(|(k, m)| at(k, m))?;
    doc.gpf
        .check()
        .map_err(|(k, m)| at(format!("gpf.{k}"), m))?;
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
    let mut launch = doc.launch;
    if let Some(t) = launch.tls.as_mut() {
        t.resolve(&base);
    }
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
        launch,
        processes: doc.process,
        sim: doc.sim,
        sampler: doc.sampler,
        vsi: doc.vsi,
        pid: doc.pid,
        sonar: doc.sonar,
        psd: doc.psd,
        foxglove: doc.foxglove,
        machines,
        base,
        text: text.to_owned(),
        effective,
        overrides,
    })
}

/// Every `[app.NAME]` belongs to a `[[process]]` NAME: a misspelt name
/// would otherwise leave the app on its defaults without a word.
fn check_app_sections(
    app: &toml::Table,
    processes: &[ProcessSpec],
) -> Result<(), (String, String)> {
    for (name, value) in app {
        if !processes.iter().any(|p| p.name.get_ref() == name) {
            return Err((
                format!("app.{name}"),
                format!(
                    "no [[process]] is named {name:?}: an [app.NAME] section is NAME's settings"
                ),
            ));
        }
        if !value.is_table() {
            return Err((format!("app.{name}"), "must be a table".into()));
        }
    }
    Ok(())
}

fn check_info(m: &MissionInfo) -> Result<(), (&'static str, String)> {
    if m.name.trim().is_empty() {
        return Err(("name", "must not be empty".into()));
    }
    if let Some(d) = m.duration {
        bounds::check_seconds(d, false)
            .map_err(|e| ("duration", format!("must be a time: {e}")))?;
    }
    // Below 1e-3 a mission second lasts over a quarter of an hour of wall time,
    // and wall durations derived from it would overflow.
    if !(m.time_scale.is_finite() && m.time_scale >= 1e-3 && m.time_scale <= 100.0) {
        return Err((
            "time_scale",
            format!("must be in (0, 100] (at least 1e-3), not {}", m.time_scale),
        ));
    }
    Ok(())
}

fn check_launch(l: &LaunchSettings) -> Result<(), (&'static str, String)> {
    bounds::check_seconds(l.stop_timeout, false)
        .map_err(|e| ("stop_timeout", format!("must be a time: {e}")))?;
    bounds::check_seconds(l.start_interval, true)
        .map_err(|e| ("start_interval", format!("must be a time: {e}")))?;
    if l.log_dir.is_empty() {
        return Err(("log_dir", "must not be empty".into()));
    }
    if let Some(hub) = &l.hub {
        if !is_host_port(hub) {
            return Err(("hub", format!("{hub:?} is not HOST:PORT")));
        }
    }
    if bounds::check_seconds(l.join_timeout, true).is_err() {
        return Err((
            "join_timeout",
            format!(
                "must be a time in [0, {:e}] s (0: no watch)",
                bounds::MAX_SECONDS
            ),
        ));
    }
    Ok(())
}

fn check_psd(p: &PsdSettings) -> Result<(), (&'static str, String)> {
    check_listen(&p.listen)
}

fn check_listen(listen: &str) -> Result<(), (&'static str, String)> {
    if !is_host_port(listen) {
        return Err((
            "listen",
            format!("{listen:?} is not HOST:PORT (port 0: any free port)"),
        ));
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
    fn the_foxglove_section_is_checked() {
        let m = load(None).expect("the embedded mission is valid");
        assert_eq!(m.foxglove.listen, "127.0.0.1:8765");
        let fox = m.processes.iter().find(|p| p.name.get_ref() == "foxglove");
        assert_eq!(fox.map(|p| p.group.as_deref()), Some(Some("monitoring")));
        let e = err(&format!("{HEAD}\n[foxglove]\nlisten = \"nowhere\"\n"));
        assert_eq!(e.key.as_deref(), Some("foxglove.listen"), "{e}");
        assert_eq!(e.line, Some(5), "{e}");
        let e = err(&format!("{HEAD}\n[foxglove]\nlisen = \"127.0.0.1:0\"\n"));
        assert!(e.message.contains("lisen"), "{e}");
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

    fn with(text: &str, sets: &[&str]) -> Result<Mission, MissionError> {
        let sets: Vec<SetArg> = sets
            .iter()
            .map(|s| overrides::parse_arg(s).expect("KEY=VALUE"))
            .collect();
        parse_with(text, Origin::File("m.toml".into()), &sets)
    }

    #[test]
    fn overrides_are_checked_as_the_file_is() {
        let text = format!("{HEAD}time_scale = 1.0\n\n[sim]\ntruth_rate = 50.0\n");
        let m = with(&text, &["mission.time_scale=4", "sim.truth_rate=25"]).expect("valid");
        assert_eq!((m.info.time_scale, m.sim.truth_rate), (4.0, 25.0));
        assert_eq!(m.text, text, "the text as written is kept for lines");
        assert!(m.effective.contains("time_scale = 4\n"), "{}", m.effective);
        let e = with(&text, &["mission.time_scale=1000"]).expect_err("out of range");
        assert_eq!(e.set.as_deref(), Some("mission.time_scale"));
        assert!(
            e.to_string()
                .starts_with("m.toml: --set mission.time_scale: must be in (0, 100]"),
            "{e}"
        );
        let e = with(&text, &["sim.colour=1"]).expect_err("unknown key");
        assert!(
            e.to_string()
                .contains("--set sim.colour: unknown field `colour`"),
            "{e}"
        );
        // An override may mend the file.
        let bad = format!("{HEAD}time_scale = 0.0\n");
        assert!(with(&bad, &[]).is_err());
        assert_eq!(
            with(&bad, &["mission.time_scale=2"])
                .expect("mended")
                .info
                .time_scale,
            2.0
        );
    }

    #[test]
    fn errors_the_overrides_did_not_cause_keep_their_lines() {
        // A new key in [mission] moves every later line of the text down.
        let text = format!("{HEAD}\n[pid.helm]\nwaypoints = [[1, 1]]\nradius = -1.0\n");
        let e = with(&text, &["mission.duration=5"]).expect_err("bad radius");
        assert_eq!(
            (e.key.as_deref(), e.line, e.set),
            (Some("pid.helm.radius"), Some(6), None)
        );
        let text = format!("{HEAD}\n[sim]\ntruth_rate = \"fast\"\n");
        let e = with(&text, &["mission.duration=5"]).expect_err("bad type");
        assert_eq!(
            (e.key.as_deref(), e.line, e.set),
            (Some("sim.truth_rate"), Some(5), None)
        );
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
