//! Helpers for the tests of the clients in other languages: `python3` on a
//! script of tests/python with clients/python on its path (the source
//! tree, not an installed copy), its PyPI dependencies installed on first
//! use; a driven script; the staleness check of `oberon msg gen` output.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

pub const REPO: &str = env!("CARGO_MANIFEST_DIR");

fn read_tree(root: &Path) -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_owned()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).expect("list") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                if path.file_name().is_some_and(|n| n != "__pycache__") {
                    stack.push(path);
                }
            } else {
                let text = std::fs::read_to_string(&path).expect("read");
                out.push((path.strip_prefix(root).expect("under").to_owned(), text));
            }
        }
    }
    out.sort();
    out
}

/// Every file `oberon msg gen LANG` writes equals the checked-in one.
pub fn assert_generated_up_to_date(language: &str, checked_in: &str, command: &str) {
    let scratch = crate::common::Scratch::new(&format!("gen-{language}"));
    let out = Command::new(crate::common::OBERON)
        .args(["msg", "gen", language])
        .arg(&scratch.0)
        .output()
        .expect("run oberon msg gen");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let generated = read_tree(&scratch.0);
    assert!(generated.len() >= 4, "{generated:?}");
    for (relative, text) in &generated {
        let path = Path::new(REPO).join(checked_in).join(relative);
        let have = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            have == *text,
            "{} is stale: regenerate with `cargo run -- {command}`",
            path.display()
        );
    }
}

/// `python3 tests/python/SCRIPT ARGS...` with the package on its path.
pub fn python(script: &str, args: &[&str]) -> Command {
    crate::common::python_with("mcap.reader", "mcap");
    crate::common::python_with("zstandard", "zstandard");
    let mut cmd = Command::new("python3");
    cmd.arg(format!("{REPO}/tests/python/{script}"))
        .args(args)
        .env("PYTHONPATH", format!("{REPO}/clients/python"))
        .env("PYTHONUNBUFFERED", "1");
    cmd
}

/// A Python script driven line by line; killed on drop.
pub struct Driven {
    pub child: Child,
    stdin: ChildStdin,
    lines: Receiver<String>,
    errors: Receiver<String>,
}

impl Driven {
    pub fn spawn(script: &str, args: &[&str]) -> Driven {
        let mut child = python(script, args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("python3");
        let stdin = child.stdin.take().expect("stdin");
        let (tx, lines) = channel();
        let out = child.stdout.take().expect("stdout");
        std::thread::spawn(move || {
            for line in BufReader::new(out).lines().map_while(Result::ok) {
                let _ = tx.send(line);
            }
        });
        let (etx, errors) = channel();
        let err = child.stderr.take().expect("stderr");
        std::thread::spawn(move || {
            for line in BufReader::new(err).lines().map_while(Result::ok) {
                let _ = etx.send(line);
            }
        });
        Driven {
            child,
            stdin,
            lines,
            errors,
        }
    }

    /// What the script wrote to stderr so far.
    pub fn stderr(&self) -> String {
        std::thread::sleep(Duration::from_millis(200));
        self.errors.try_iter().collect::<Vec<_>>().join("\n")
    }

    /// The next stdout line starting with `prefix`; fails the test after `within`.
    pub fn expect_line(&mut self, prefix: &str, within: Duration) -> String {
        loop {
            match self.lines.recv_timeout(within) {
                Ok(line) if line.starts_with(prefix) => return line,
                Ok(_) => {}
                Err(_) => panic!(
                    "no line {prefix:?} from the Python script within {within:?}; stderr:\n{}",
                    self.stderr()
                ),
            }
        }
    }

    /// Polls for `prefix` for `within`: Some(line) or None.
    pub fn try_line(&mut self, prefix: &str, within: Duration) -> Option<String> {
        match self.lines.recv_timeout(within) {
            Ok(line) if line.starts_with(prefix) => Some(line),
            _ => None,
        }
    }

    pub fn send(&mut self, line: &str) {
        writeln!(self.stdin, "{line}").expect("python stdin");
    }

    pub fn wait_success(&mut self, within: Duration) {
        let deadline = std::time::Instant::now() + within;
        loop {
            if let Some(status) = self.child.try_wait().expect("wait") {
                assert!(
                    status.success(),
                    "the Python script failed ({status}):\n{}",
                    self.stderr()
                );
                return;
            }
            assert!(
                std::time::Instant::now() < deadline,
                "the Python script did not end"
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for Driven {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
