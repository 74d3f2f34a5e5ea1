//! Recovery: copy every complete chunk of a damaged or unclosed log into a
//! new, cleanly closed file with its summary and index.
//!
//! By default the copy is `<stem>.recovered.mcap` beside the input and the
//! input is left untouched; in place, the copy is written to
//! `<file>.recovering` and renamed over the input only once it is closed
//! and synced, so a crash during recovery never loses the original.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use oberon_protocol::PROTOCOL_VERSION;

use crate::reader::{LogReader, Problem};
use crate::writer::{LogWriter, WriterOptions};
use crate::LogError;

#[derive(Debug, Clone)]
pub struct RecoverReport {
    pub output: PathBuf,
    pub messages: u64,
    pub problems: Vec<Problem>,
    pub was_clean: bool,
}

/// The default output of `log recover FILE`.
pub fn default_output(input: &Path) -> PathBuf {
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "log".into());
    input.with_file_name(format!("{stem}.recovered.mcap"))
}

/// Recovers `input` into `output` (None: the default), or in place.
pub fn recover(
    input: &Path,
    output: Option<&Path>,
    in_place: bool,
) -> Result<RecoverReport, LogError> {
    let target = match (in_place, output) {
        (true, _) => {
            let mut s = input.as_os_str().to_owned();
            s.push(".recovering");
            PathBuf::from(s)
        }
        (false, Some(o)) => o.to_owned(),
        (false, None) => default_output(input),
    };
    if in_place {
        // A stale temporary from an earlier, interrupted attempt.
        let _ = std::fs::remove_file(&target);
    }
    let mut reader = LogReader::open(input)?;
    let mut writer = LogWriter::create(&target, &WriterOptions::default())?;
    let mut problems = Vec::new();
    let mut messages = 0;
    for item in reader.by_ref() {
        match item {
            Ok(rec) => {
                writer.write_frame(rec.log_time, &rec.frame)?;
                messages += 1;
            }
            Err(p) => problems.push(p),
        }
    }
    let state = reader.state().clone();
    for (name, mut pairs) in state.metadata {
        if name == crate::format::META_LOG && pairs.contains_key("protocol") {
            // The reader gave every frame in this build's protocol.
            pairs.insert("protocol".to_owned(), PROTOCOL_VERSION.to_string());
        }
        writer.write_metadata(&name, pairs)?;
    }
    let mut note = BTreeMap::new();
    note.insert("from".to_owned(), input.display().to_string());
    note.insert("messages".to_owned(), messages.to_string());
    note.insert("problems".to_owned(), problems.len().to_string());
    note.insert("skipped_bytes".to_owned(), state.skipped_bytes.to_string());
    writer.write_metadata("oberon.recovered", note)?;
    writer.close()?;
    let output = if in_place {
        std::fs::rename(&target, input).map_err(|e| LogError::io(input, "cannot replace", e))?;
        input.to_owned()
    } else {
        target
    };
    Ok(RecoverReport {
        output,
        messages,
        problems,
        was_clean: state.clean_end,
    })
}
