//! Printing into a pipe that may close (`oberon log cat | head -1`): the
//! write fails with EPIPE (Rust ignores SIGPIPE), the command stops, and
//! `main` exits 0 without a word, as `cat` does.

use std::io::{BufWriter, Stdout, Write};

/// The reader of our output went away.
#[derive(Debug)]
pub struct ClosedPipe;

impl std::fmt::Display for ClosedPipe {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the output pipe was closed")
    }
}

impl std::error::Error for ClosedPipe {}

/// True when `e` (or a cause of it) is a closed output pipe.
pub fn is_closed_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<ClosedPipe>()
            || c.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// An io error as the command's error: a closed pipe becomes [`ClosedPipe`].
pub fn write_error(e: std::io::Error) -> anyhow::Error {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        ClosedPipe.into()
    } else {
        anyhow::Error::new(e).context("cannot write stdout")
    }
}

/// Buffered stdout whose errors are [`write_error`]s.
#[derive(Debug)]
pub struct Out {
    w: BufWriter<Stdout>,
}

impl Out {
    pub fn stdout() -> Out {
        Out {
            w: BufWriter::new(std::io::stdout()),
        }
    }

    pub fn line(&mut self, s: &str) -> anyhow::Result<()> {
        writeln!(self.w, "{s}").map_err(write_error)
    }

    pub fn text(&mut self, s: &str) -> anyhow::Result<()> {
        self.w.write_all(s.as_bytes()).map_err(write_error)
    }

    pub fn flush(&mut self) -> anyhow::Result<()> {
        self.w.flush().map_err(write_error)
    }
}
