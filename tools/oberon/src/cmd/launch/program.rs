//! What each process of a mission executes on this machine: this binary
//! for `args`; for `command` the program, found relative to the mission's
//! folder or on PATH; and its working directory. Resolved when the mission
//! loads, before anything starts, so that a program that does not exist or
//! cannot be executed is an error naming file, line and key.

use std::ffi::OsString;
use std::os::unix::fs::PermissionsExt;
use std::path::{Component, Path, PathBuf};

use super::mission::{Mission, MissionError};
use super::process_spec::{ProcessSpec, Run};

/// One process, ready to start.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Program {
    /// The executable.
    pub path: PathBuf,
    /// Its arguments (for `oberon`, before the ones the launcher appends).
    pub args: Vec<String>,
    /// Working directory; None: the launcher's.
    pub cwd: Option<PathBuf>,
    /// `oberon ARGS...`: the launcher appends `--hub ADDR` and the like.
    pub oberon: bool,
    /// The program as the start line shows it: `oberon` or as written.
    pub shown: String,
}

/// What the launcher hands every process: where the hub is and the files
/// of this run.
#[derive(Debug, Clone, Copy)]
pub struct Context<'a> {
    pub hub: &'a str,
    /// The hub's token file (absolute).
    pub token_file: Option<&'a Path>,
    /// TLS of the hub link: every process gets its CA (and client files).
    pub tls: Option<&'a super::link_tls::LinkTls>,
    /// OBERON_MISSION for `oberon` processes: None for the embedded mission
    /// (they have it built in).
    pub mission_path: Option<&'a Path>,
    /// A file holding the mission as it runs (`--mission FILE`).
    pub mission_file: Option<&'a Path>,
    pub log_dir: &'a Path,
    /// `[launch] clock`, handed down as OBERON_CLOCK.
    pub clock: Option<oberon_app::args::ClockSource>,
}

/// Environment variables a process gets, and those it must not inherit.
pub type Env = (Vec<(String, String)>, Vec<&'static str>);

impl Program {
    /// The arguments it is started with: an `oberon` process also gets
    /// `--hub ADDR`, and `--log-dir DIR` and `--mission FILE` when asked.
    pub fn argv(&self, spec: &ProcessSpec, cx: &Context<'_>) -> Vec<String> {
        let mut args = self.args.clone();
        if !self.oberon {
            return args;
        }
        if !args.iter().any(|a| a == "--hub" || a.starts_with("--hub=")) {
            args.extend(["--hub".into(), cx.hub.to_owned()]);
        }
        if spec.log_dir && !args.iter().any(|a| a == "--log-dir") {
            args.extend(["--log-dir".into(), cx.log_dir.display().to_string()]);
        }
        if spec.mission && !args.iter().any(|a| a == "--mission") {
            if let Some(path) = cx.mission_file {
                args.extend(["--mission".into(), path.display().to_string()]);
            }
        }
        args
    }

    /// OBERON_HUB, OBERON_NAME, OBERON_MISSION, OBERON_TOKEN_FILE, the
    /// OBERON_TLS_* files (and OBERON_LOG_DIR for a `command` with
    /// `log_dir = true`), OBERON_CLOCK with `[launch] clock`, then the
    /// process's own `env`.
    pub fn env(&self, spec: &ProcessSpec, cx: &Context<'_>) -> Env {
        let mut env = vec![
            ("OBERON_HUB".to_owned(), cx.hub.to_owned()),
            ("OBERON_NAME".to_owned(), spec.name.get_ref().clone()),
        ];
        let mut remove = Vec::new();
        let mut path = |key: &'static str, value: Option<&Path>| match value {
            Some(p) => env.push((key.to_owned(), p.display().to_string())),
            None => remove.push(key),
        };
        path("OBERON_TOKEN_FILE", cx.token_file);
        for (key, file) in super::link_tls::LinkTls::env(cx.tls) {
            path(key, file);
        }
        // Another program cannot read the built-in mission: it gets the file.
        let mission = if self.oberon {
            cx.mission_path
        } else {
            cx.mission_file.or(cx.mission_path)
        };
        path("OBERON_MISSION", mission);
        if !self.oberon && spec.log_dir {
            path("OBERON_LOG_DIR", Some(cx.log_dir));
        }
        if let Some(clock) = cx.clock {
            env.push(("OBERON_CLOCK".to_owned(), clock.as_str().to_owned()));
        }
        env.extend(spec.env.iter().map(|(k, v)| (k.clone(), v.clone())));
        (env, remove)
    }
}

/// Resolves every enabled process, in file order (None: disabled).
pub fn resolve_all(mission: &Mission, exe: &Path) -> Result<Vec<Option<Program>>, MissionError> {
    let path_var = std::env::var_os("PATH");
    mission
        .processes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if !p.enabled {
                return Ok(None);
            }
            resolve(p, &mission.base, exe, path_var.clone())
                .map(Some)
                .map_err(|(k, m)| mission.error_at(&format!("process[{i}].{k}"), m))
        })
        .collect()
}

fn resolve(
    p: &ProcessSpec,
    base: &Path,
    exe: &Path,
    launcher_path: Option<OsString>,
) -> Result<Program, (String, String)> {
    let cwd = match &p.cwd {
        Some(c) => {
            let dir = base.join(c);
            if !dir.is_dir() {
                return Err((
                    "cwd".into(),
                    format!("{} is not a directory", dir.display()),
                ));
            }
            Some(dir)
        }
        None => None,
    };
    match p.run() {
        Run::Oberon(args) => Ok(Program {
            path: exe.to_owned(),
            args: args.to_vec(),
            cwd,
            oberon: true,
            shown: "oberon".into(),
        }),
        Run::Command(command) => {
            let (program, args) = command
                .split_first()
                .ok_or_else(|| ("command".to_owned(), "must name a program".to_owned()))?;
            // The child's PATH: its own `env` entry, else the launcher's.
            let path_var = p.env.get("PATH").map(OsString::from).or(launcher_path);
            let path = find(program, base, path_var.as_deref())
                .map_err(|m| ("command[0]".to_owned(), m))?;
            Ok(Program {
                path,
                args: args.to_vec(),
                // A command runs in the mission's folder, so that paths in
                // its arguments are relative to the mission like all others.
                cwd: Some(cwd.unwrap_or_else(|| base.to_owned())),
                oberon: false,
                shown: program.clone(),
            })
        }
    }
}

/// A path with a `/` is relative to `base`; a bare name is looked up on
/// `path_var` as a shell would.
fn find(program: &str, base: &Path, path_var: Option<&std::ffi::OsStr>) -> Result<PathBuf, String> {
    if program.contains('/') {
        // `./x` is `x`: keep the `.` out of the path shown and run.
        let rel: PathBuf = Path::new(program)
            .components()
            .filter(|c| *c != Component::CurDir)
            .collect();
        let path = base.join(rel);
        return executable(&path).map(|()| path);
    }
    // An empty entry would mean the launcher's own folder: skip it.
    let dirs: Vec<PathBuf> = path_var
        .map(|v| {
            std::env::split_paths(v)
                .filter(|d| !d.as_os_str().is_empty())
                .collect()
        })
        .unwrap_or_default();
    for dir in &dirs {
        let candidate = dir.join(program);
        if executable(&candidate).is_ok() {
            return Ok(candidate);
        }
    }
    Err(format!(
        "`{program}` is not an executable in any of the {} PATH directories (a program path with a `/` is relative to the mission's folder)",
        dirs.len()
    ))
}

fn executable(path: &Path) -> Result<(), String> {
    let meta = std::fs::metadata(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !meta.is_file() {
        return Err(format!("{} is not a file", path.display()));
    }
    let mode = meta.permissions().mode();
    if mode & 0o111 == 0 {
        return Err(format!(
            "{} is not executable (mode {:o}; chmod +x it, or run it through its interpreter: command = [\"python3\", ...])",
            path.display(),
            mode & 0o7777
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::mission::{parse, Origin};
    use super::*;

    fn mission(dir: &Path, process: &str) -> Mission {
        let text = format!("[mission]\nname = \"t\"\n\n[[process]]\nname = \"a\"\n{process}\n");
        parse(&text, Origin::File(dir.join("m.toml"))).expect("parses")
    }

    #[test]
    fn commands_resolve_against_the_mission_folder_and_path() {
        let dir = std::env::temp_dir().join(format!("oberon-program-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("bin")).expect("dir");
        let script = dir.join("bin/run.sh");
        std::fs::write(&script, "#!/bin/sh\n").expect("write");
        let exe = Path::new("/x/oberon");

        std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o755)).expect("chmod");
        let m = mission(&dir, "command = [\"bin/run.sh\", \"x\"]");
        let p = resolve_all(&m, exe).expect("resolves")[0]
            .clone()
            .expect("enabled");
        assert_eq!(p.path, dir.join("bin/run.sh"));
        assert_eq!(
            (p.args, p.cwd, p.oberon),
            (vec!["x".to_owned()], Some(dir.clone()), false)
        );

        let m = mission(&dir, "command = [\"sh\", \"-c\", \"true\"]");
        let p = resolve_all(&m, exe).expect("sh is on PATH")[0]
            .clone()
            .expect("enabled");
        assert!(p.path.is_absolute() && p.path.ends_with("sh"), "{p:?}");

        let m = mission(&dir, "args = [\"sim\"]\ncwd = \"bin\"");
        let p = resolve_all(&m, exe).expect("resolves")[0]
            .clone()
            .expect("enabled");
        assert_eq!((p.path.as_path(), p.cwd), (exe, Some(dir.join("bin"))));

        std::fs::set_permissions(&script, std::fs::Permissions::from_mode(0o644)).expect("chmod");
        let e = resolve_all(&mission(&dir, "command = [\"bin/run.sh\"]"), exe)
            .expect_err("not executable");
        assert_eq!(e.key.as_deref(), Some("process[0].command[0]"));
        assert_eq!((e.line, e.column), (Some(6), Some(12)), "{e}");
        assert!(e.message.contains("not executable (mode 644"), "{e}");

        let e = resolve_all(&mission(&dir, "command = [\"no-such-program-x\"]"), exe)
            .expect_err("missing");
        assert!(
            e.message
                .contains("`no-such-program-x` is not an executable"),
            "{e}"
        );
        let e = resolve_all(
            &mission(&dir, "command = [\"bin\"]\nenv = { PATH = \"\" }"),
            exe,
        )
        .expect_err("no PATH");
        assert!(e.message.contains("any of the 0 PATH"), "{e}");
        let e = resolve_all(&mission(&dir, "command = [\"./bin\"]"), exe).expect_err("a directory");
        assert!(e.message.contains("is not a file"), "{e}");
        let e = resolve_all(&mission(&dir, "command = [\"sh\"]\ncwd = \"nowhere\""), exe)
            .expect_err("no cwd");
        assert_eq!(e.key.as_deref(), Some("process[0].cwd"));

        let m = mission(&dir, "command = [\"no-such-program-x\"]\nenabled = false");
        assert_eq!(
            resolve_all(&m, exe).expect("disabled: not checked"),
            vec![None]
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
