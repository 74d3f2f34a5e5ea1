//! Helpers for the tests of the Python package: `python3` on a script of
//! tests/python with clients/python on its path (the source tree, not an
//! installed copy), its PyPI dependencies installed on first use.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

pub const REPO: &str = env!("CARGO_MANIFEST_DIR");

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

    fn stderr(&self) -> String {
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
