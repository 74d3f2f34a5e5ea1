//! Reading `map run`'s input: the JSONL event format (one object per line; see
//! docs/mapping.md), or an MCAP log of the suite (recognised by its magic;
//! see [`super::log_input`]).

use std::io::{BufRead, BufReader};
use std::path::Path;

use anyhow::Context;
use oberon_gpf::Event;

/// Whether `path` is an MCAP file (by its magic).
pub fn is_mcap(path: &Path) -> anyhow::Result<bool> {
    use std::io::Read;
    let mut file = std::fs::File::open(path)
        .with_context(|| format!("map run: cannot open {}", path.display()))?;
    let mut head = [0u8; 8];
    let n = file
        .read(&mut head)
        .with_context(|| format!("map run: cannot read {}", path.display()))?;
    Ok(n >= 5 && head[..5] == [0x89, b'M', b'C', b'A', b'P'])
}

/// Reads every event of the JSONL file `path`. Blank lines and lines starting with `#`
/// are skipped; any other bad line is an error naming the file and line.
pub fn read_events(path: &Path) -> anyhow::Result<Vec<Event>> {
    let file = std::fs::File::open(path)
        .with_context(|| format!("map run: cannot open {}", path.display()))?;
    parse_events(BufReader::new(file), path)
}

/// Parses JSONL from `reader`; `path` names it in errors.
pub fn parse_events<R: BufRead>(reader: R, path: &Path) -> anyhow::Result<Vec<Event>> {
    let mut events = Vec::new();
    for (k, line) in reader.lines().enumerate() {
        let line = line.with_context(|| format!("{}:{}: cannot read", path.display(), k + 1))?;
        let s = line.trim();
        if s.is_empty() || s.starts_with('#') {
            continue;
        }
        let e: Event = serde_json::from_str(s)
            .with_context(|| format!("{}:{}: bad event", path.display(), k + 1))?;
        if let Some(t) = e.time() {
            anyhow::ensure!(
                t.is_finite(),
                "{}:{}: time is not finite",
                path.display(),
                k + 1
            );
        }
        events.push(e);
    }
    anyhow::ensure!(!events.is_empty(), "{}: no events", path.display());
    Ok(events)
}

/// Writes `events` as JSONL.
pub fn write_events<W: std::io::Write>(mut w: W, events: &[Event]) -> anyhow::Result<()> {
    for e in events {
        serde_json::to_writer(&mut w, e)?;
        w.write_all(b"\n")?;
    }
    w.flush()?;
    Ok(())
}
