//! Several logs as one timeline: the parts a logger rotated (or a folder
//! of them), each checked to be an OberonSuite log, merged by log time.
//!
//! Parts are opened lazily, when the merge reaches their first message, so
//! a folder of many rotated files holds one or two readers at a time.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use oberon_logfile::format::PROFILE;
use oberon_logfile::index::read_index;
use oberon_logfile::reader::LogReader;
use oberon_logfile::{LogError, LogRecord, Problem};

/// What a log holds that playback needs before it starts.
#[derive(Debug, Clone, Default)]
pub struct LogExtent {
    pub start: u64,
    pub end: u64,
    /// (name, source) of every channel.
    pub channels: BTreeSet<(String, String)>,
    /// (chunk offset, chunk end time) from the index, for seeking.
    pub chunks: Vec<(u64, u64)>,
}

/// From the index when the file has one, else by one scan. A file that is
/// MCAP but not ours (another profile: an `mcap-json` export, a ROS bag)
/// is refused before anything is read from it.
pub fn extent(file: &Path) -> Result<LogExtent, LogError> {
    let mut reader = LogReader::open(file)?;
    let profile = reader.profile();
    if profile.as_deref() != Some(PROFILE) {
        let reason = match profile {
            Some(p) if p.is_empty() => "it is an MCAP file without a profile (an `oberon log export --format mcap-json` file, or another tool's)".to_owned(),
            Some(p) => format!("it is an MCAP file of profile {p:?}, not {PROFILE:?}"),
            None => "its MCAP header record is missing or damaged".to_owned(),
        };
        return Err(LogError::NotLog {
            path: file.display().to_string(),
            reason,
        });
    }
    let mut f = std::fs::File::open(file).map_err(|e| LogError::io(file, "cannot open", e))?;
    if let Some(index) = read_index(&mut f) {
        return Ok(LogExtent {
            start: index.start,
            end: index.end,
            channels: index
                .channels
                .iter()
                .map(|c| (c.name.clone(), c.source.clone()))
                .collect(),
            chunks: index.chunks.iter().map(|c| (c.offset, c.end)).collect(),
        });
    }
    let mut ext = LogExtent {
        start: u64::MAX,
        ..LogExtent::default()
    };
    for rec in reader.flatten() {
        if let Ok(h) = rec.frame.header() {
            ext.channels
                .insert((h.name.to_owned(), h.source.to_owned()));
        }
        ext.start = ext.start.min(rec.log_time);
        ext.end = ext.end.max(rec.log_time);
    }
    if ext.start == u64::MAX {
        ext.start = 0;
    }
    Ok(ext)
}

/// The files named: each file as given, each folder's `*.mcap` files.
pub fn expand(paths: &[PathBuf]) -> Result<Vec<PathBuf>, LogError> {
    let mut files = Vec::new();
    for path in paths {
        if path.is_dir() {
            let entries =
                std::fs::read_dir(path).map_err(|e| LogError::io(path, "cannot list", e))?;
            let mut inside: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "mcap"))
                .collect();
            if inside.is_empty() {
                return Err(LogError::Io {
                    path: path.display().to_string(),
                    what: "no .mcap file in folder",
                    reason: "nothing to play".into(),
                });
            }
            inside.sort();
            files.extend(inside);
        } else {
            files.push(path.clone());
        }
    }
    Ok(files)
}

/// One file of the timeline.
#[derive(Debug, Clone)]
pub struct Part {
    pub path: PathBuf,
    pub extent: LogExtent,
}

/// Logs played as one, in order of their first message.
#[derive(Debug, Clone)]
pub struct Timeline {
    pub parts: Vec<Part>,
}

impl Timeline {
    /// Expands folders and reads every part's extent; refuses any file
    /// that is not an OberonSuite log.
    pub fn open(paths: &[PathBuf]) -> Result<Timeline, LogError> {
        let mut parts = Vec::new();
        for path in expand(paths)? {
            let extent = extent(&path)?;
            parts.push(Part { path, extent });
        }
        parts.sort_by_key(|p| (p.extent.start, p.extent.end));
        Ok(Timeline { parts })
    }

    pub fn start(&self) -> u64 {
        self.parts.iter().map(|p| p.extent.start).min().unwrap_or(0)
    }

    pub fn end(&self) -> u64 {
        self.parts.iter().map(|p| p.extent.end).max().unwrap_or(0)
    }

    /// (name, source) of every channel of every part.
    pub fn channels(&self) -> BTreeSet<(String, String)> {
        self.parts
            .iter()
            .flat_map(|p| p.extent.channels.iter().cloned())
            .collect()
    }

    /// The files, for messages: one name, or the first and a count.
    pub fn describe(&self) -> String {
        match self.parts.as_slice() {
            [] => "no file".to_owned(),
            [one] => one.path.display().to_string(),
            [first, rest @ ..] => format!("{} and {} more", first.path.display(), rest.len()),
        }
    }

    /// The records of every part from log time `from` on, in log-time order.
    pub fn records_from(&self, from: u64) -> Merged {
        Merged {
            pending: self
                .parts
                .iter()
                .filter(|p| p.extent.end >= from)
                .cloned()
                .collect(),
            open: Vec::new(),
            from,
        }
    }
}

type Reader = LogReader<std::io::BufReader<std::fs::File>>;

/// An open part and its next record.
struct Head {
    reader: Reader,
    next: Option<LogRecord>,
}

/// A k-way merge of the parts by log time. Rotated parts do not overlap,
/// so it is a plain concatenation for them; overlapping logs (two loggers)
/// interleave.
pub struct Merged {
    /// Parts not yet opened, in order of their start.
    pending: std::collections::VecDeque<Part>,
    open: Vec<Head>,
    from: u64,
}

impl std::fmt::Debug for Merged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Merged")
            .field("pending", &self.pending.len())
            .field("open", &self.open.len())
            .finish_non_exhaustive()
    }
}

impl Merged {
    /// Opens the next pending part, at the first chunk that can hold
    /// frames from `from` on. A part that cannot be opened now (deleted
    /// since) is a problem, not the end.
    fn open_next(&mut self) -> Option<Problem> {
        let part = self.pending.pop_front()?;
        match LogReader::open(&part.path) {
            Ok(mut reader) => {
                let chunk = part.extent.chunks.iter().find(|(_, end)| *end >= self.from);
                if let Some((offset, _)) = chunk {
                    reader.seek_to(*offset);
                }
                self.open.push(Head { reader, next: None });
                None
            }
            Err(e) => Some(Problem {
                offset: 0,
                what: e.to_string(),
            }),
        }
    }

    /// Fills each open head; a problem is passed on at once, a finished
    /// part closed.
    fn fill(&mut self) -> Option<Problem> {
        let mut i = 0;
        while i < self.open.len() {
            let head = &mut self.open[i];
            if head.next.is_none() {
                match head.reader.next() {
                    Some(Ok(rec)) => head.next = Some(rec),
                    Some(Err(p)) => return Some(p),
                    None => {
                        self.open.swap_remove(i);
                        continue;
                    }
                }
            }
            i += 1;
        }
        None
    }
}

impl Iterator for Merged {
    type Item = Result<LogRecord, Problem>;

    fn next(&mut self) -> Option<Self::Item> {
        // The last part (or the only one): its records as they come.
        if let ([head], true) = (self.open.as_mut_slice(), self.pending.is_empty()) {
            if let Some(rec) = head.next.take() {
                return Some(Ok(rec));
            }
            let item = head.reader.next();
            if item.is_none() {
                self.open.clear();
            }
            return item;
        }
        loop {
            if let Some(p) = self.fill() {
                return Some(Err(p));
            }
            let earliest = self
                .open
                .iter()
                .enumerate()
                .filter_map(|(i, h)| h.next.as_ref().map(|r| (r.log_time, i)))
                .min();
            // A pending part that starts before the earliest open record
            // must join the merge first.
            let starts_first = self
                .pending
                .front()
                .is_some_and(|p| earliest.is_none_or(|(t, _)| p.extent.start <= t));
            if starts_first {
                if let Some(p) = self.open_next() {
                    return Some(Err(p));
                }
                continue;
            }
            let (_, i) = earliest?;
            return self.open[i].next.take().map(Ok);
        }
    }
}
