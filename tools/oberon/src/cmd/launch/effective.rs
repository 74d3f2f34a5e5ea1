//! The mission as it runs: with `--set` overrides its text differs from the
//! file, so it is written to a file of this run that the processes are
//! handed (OBERON_MISSION, `--mission`), removed when the launcher ends;
//! and `--check` prints it with what each process will be started as.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::Context;

use super::mission::{Mission, Origin};
use super::program::{Context as Cx, Program};
use super::supervisor::fmt_secs;

/// The mission text with the overrides, in a folder of this run.
#[derive(Debug)]
pub struct File {
    dir: PathBuf,
    path: PathBuf,
}

impl File {
    /// Writes the mission as it runs; None when nothing was overridden
    /// (the processes read the file itself).
    pub fn write(mission: &Mission) -> anyhow::Result<Option<File>> {
        if mission.overrides.is_empty() {
            return Ok(None);
        }
        let dir = run_dir();
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        let path = dir.join(file_name(mission));
        std::fs::write(&path, with_note(mission))
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Some(File { dir, path }))
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for File {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn run_dir() -> PathBuf {
    std::env::temp_dir().join(format!("oberon-launch-{}", std::process::id()))
}

fn file_name(mission: &Mission) -> String {
    match &mission.origin {
        Origin::File(p) => p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "mission.toml".into()),
        Origin::Embedded => "pool-trial.toml".into(),
    }
}

/// The effective text behind a comment naming where it came from.
fn with_note(mission: &Mission) -> String {
    let mut out = format!("# {} as it runs", mission.origin);
    for o in &mission.overrides {
        let _ = write!(out, ", --set {}", o.raw);
    }
    out.push('\n');
    out.push_str(&mission.effective);
    out
}

/// What `--check` prints.
#[derive(Debug)]
pub struct Check<'a> {
    pub mission: &'a Mission,
    pub programs: &'a [Option<Program>],
    pub hub: &'a str,
    pub token_file: Option<&'a Path>,
    pub tls: Option<&'a super::link_tls::LinkTls>,
    pub log_dir: &'a Path,
    /// Mission seconds, after `--duration`.
    pub duration: Option<f64>,
}

impl Check<'_> {
    pub fn render(&self) -> String {
        let m = self.mission;
        let mut o = String::new();
        let _ = writeln!(o, "# oberon launch --check: the mission as it will run");
        let _ = writeln!(o, "# mission: {} ({})", m.info.name, m.origin);
        for ov in &m.overrides {
            let _ = writeln!(o, "# --set {}", ov.raw);
        }
        let _ = writeln!(o, "# hub: {}", self.hub);
        if let Some(clock) = m.launch.clock {
            let _ = writeln!(
                o,
                "# clock: {} (OBERON_CLOCK of every process)",
                clock.as_str()
            );
        }
        if let Some(t) = self.tls {
            let mtls = if t.client_ca.is_some() {
                ", mutual"
            } else {
                ""
            };
            let _ = writeln!(
                o,
                "# hub link: TLS{mtls} (certificate {}, CA {})",
                t.cert.display(),
                t.ca.display()
            );
        }
        let scale = m.info.time_scale;
        let _ = match self.duration {
            Some(d) => writeln!(
                o,
                "# ends after {} s of mission time ({} s wall at time scale {})",
                fmt_secs(d),
                fmt_secs(d / scale),
                fmt_secs(scale)
            ),
            None => writeln!(o, "# runs until Ctrl-C (no duration)"),
        };
        // The file a process with `mission = true` is given.
        let as_runs = run_dir().join(file_name(m));
        let mission_file = match (&m.origin, m.overrides.is_empty()) {
            (_, false) => Some(as_runs.as_path()),
            (Origin::File(p), true) => Some(p.as_path()),
            (Origin::Embedded, true) => None,
        };
        let cx = Cx {
            hub: self.hub,
            token_file: self.token_file,
            tls: self.tls,
            mission_path: mission_file,
            mission_file,
            log_dir: self.log_dir,
            clock: m.launch.clock,
        };
        let _ = writeln!(o, "# processes, in start order:");
        for (p, program) in m.processes.iter().zip(self.programs) {
            let name = p.name.get_ref();
            let Some(program) = program else {
                let _ = writeln!(o, "#   {name:<10} not started (enabled = false, or --only)");
                continue;
            };
            let mut line = if program.oberon {
                "oberon".to_owned()
            } else {
                program.path.display().to_string()
            };
            for a in program.argv(p, &cx) {
                line.push(' ');
                line.push_str(&a);
            }
            if let Some(dir) = &program.cwd {
                let _ = write!(line, "  (in {})", dir.display());
            }
            let _ = writeln!(o, "#   {name:<10} {line}");
        }
        let _ = writeln!(o);
        o.push_str(&m.effective);
        if !m.effective.ends_with('\n') {
            o.push('\n');
        }
        o
    }
}
