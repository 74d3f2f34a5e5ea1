//! `oberon log info|cat|export|import|recover`: the log tools.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};
use oberon_logfile::{export, import, info, recover, Problem, Selection};

#[derive(Debug, Args)]
pub struct LogArgs {
    #[command(subcommand)]
    pub command: LogCommand,
}

#[derive(Debug, Clone, Args)]
pub struct Filters {
    /// Only message names matching this glob (repeatable).
    #[arg(long)]
    pub only: Vec<String>,
    /// Leave out message names matching this glob (repeatable).
    #[arg(long)]
    pub exclude: Vec<String>,
    /// Only sources matching this glob (repeatable).
    #[arg(long)]
    pub from: Vec<String>,
}

impl Filters {
    pub fn selection(&self) -> anyhow::Result<Selection> {
        Ok(Selection::new(
            self.only.clone(),
            self.exclude.clone(),
            self.from.clone(),
        )?)
    }
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum Format {
    /// One JSON object per line: t, name, source, dest, seq, stamp, schema, payload.
    Jsonl,
    /// MCAP with JSON messages and the catalogue's strict JSON Schemas
    /// (Foxglove, mcap Python); undecodable frames raw with their header.
    McapJson,
    /// MCAP for Foxglove with the 3D scene: the json channels (topics
    /// `/<NAME>`) plus the derived `foxglove.*` scene channels.
    Foxglove,
}

#[derive(Debug, Subcommand)]
pub enum LogCommand {
    /// Start, end, counts and rates per name and source, sizes, drops, metadata.
    Info {
        /// The log (.mcap).
        file: PathBuf,
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
        /// Read every chunk even when the file has its index.
        #[arg(long)]
        scan: bool,
    },
    /// One decoded line per message, values with their units.
    Cat {
        /// The log (.mcap).
        file: PathBuf,
        #[command(flatten)]
        filters: Filters,
    },
    /// Write the log as JSON Lines or as MCAP with JSON messages.
    Export {
        /// The log (.mcap).
        file: PathBuf,
        /// What to write.
        #[arg(long, value_enum, default_value = "jsonl")]
        format: Format,
        /// Output file (JSON Lines go to stdout without it).
        #[arg(short, long)]
        output: Option<PathBuf>,
        #[command(flatten)]
        filters: Filters,
    },
    /// Build a log from JSON Lines written by `export` (exact round trip).
    Import {
        /// JSON Lines written by `oberon log export`.
        input: PathBuf,
        /// The log (.mcap) to write.
        output: PathBuf,
    },
    /// Copy every complete chunk of a crashed or damaged log into a clean file.
    Recover {
        /// The damaged log (.mcap).
        file: PathBuf,
        /// Output file (default: FILE's stem + .recovered.mcap beside it).
        #[arg(short, long, conflicts_with = "in_place")]
        output: Option<PathBuf>,
        /// Replace FILE (via a temporary, renamed once complete).
        #[arg(long)]
        in_place: bool,
    },
}

fn warn_problems(file: &Path, problems: &[Problem]) {
    for p in problems {
        eprintln!("oberon log: {}: {p}", file.display());
    }
    if !problems.is_empty() {
        eprintln!(
            "oberon log: {}: {} damaged or incomplete part(s) skipped",
            file.display(),
            problems.len()
        );
    }
}

pub fn run(args: LogArgs) -> anyhow::Result<()> {
    match args.command {
        LogCommand::Info { file, json, scan } => {
            let info = info::log_info(&file, scan)?;
            let mut out = super::pipe::Out::stdout();
            if json {
                out.line(&serde_json::to_string_pretty(&info)?)?;
            } else {
                out.text(&info::info_text(&info))?;
            }
            out.flush()?;
        }
        LogCommand::Cat { file, filters } => {
            let sel = filters.selection()?;
            let stdout = std::io::stdout();
            let mut out = std::io::BufWriter::new(stdout.lock());
            let mut units = export::FieldUnits::default();
            let report = export::for_each(&file, &sel, |rec, h| {
                writeln!(out, "{}", export::cat_line(rec, h, &mut units))
                    .map_err(|source| oberon_logfile::LogError::Output { source })
            });
            // `log cat | head`: the reader left; main ends quietly.
            let report = report?;
            out.flush().map_err(super::pipe::write_error)?;
            warn_problems(&file, &report.problems);
        }
        LogCommand::Export {
            file,
            format,
            output,
            filters,
        } => {
            let sel = filters.selection()?;
            let report = match (format, &output) {
                (Format::Jsonl, None) => {
                    let stdout = std::io::stdout();
                    let mut out = std::io::BufWriter::new(stdout.lock());
                    let r = export::export_jsonl(&file, &sel, &mut out)?;
                    out.flush().map_err(super::pipe::write_error)?;
                    r
                }
                (Format::Jsonl, Some(o)) => {
                    let f = std::fs::File::create(o)
                        .with_context(|| format!("cannot create {}", o.display()))?;
                    let mut out = std::io::BufWriter::new(f);
                    let r = export::export_jsonl(&file, &sel, &mut out)?;
                    out.flush()
                        .with_context(|| format!("cannot write {}", o.display()))?;
                    r
                }
                (Format::McapJson, None) => {
                    anyhow::bail!("--format mcap-json needs an output file: -o OUT.mcap")
                }
                (Format::McapJson, Some(o)) => {
                    let f = std::fs::File::create(o)
                        .with_context(|| format!("cannot create {}", o.display()))?;
                    export::export_mcap_json(&file, &sel, std::io::BufWriter::new(f), o)?
                }
                (Format::Foxglove, None) => {
                    anyhow::bail!("--format foxglove needs an output file: -o OUT.mcap")
                }
                (Format::Foxglove, Some(o)) => {
                    let f = std::fs::File::create(o)
                        .with_context(|| format!("cannot create {}", o.display()))?;
                    let r = oberon_foxglove::export::export_mcap(
                        &file,
                        &sel,
                        std::io::BufWriter::new(f),
                        o,
                    )?;
                    eprintln!(
                        "oberon log: {} derived scene messages{}",
                        r.derived,
                        if r.undecodable > 0 {
                            format!(", {} undecodable frames left out", r.undecodable)
                        } else {
                            String::new()
                        }
                    );
                    r.log
                }
            };
            warn_problems(&file, &report.problems);
            if let Some(o) = output {
                eprintln!(
                    "oberon log: {} messages written to {}",
                    report.messages,
                    o.display()
                );
            }
        }
        LogCommand::Import { input, output } => {
            let stats = import::import_jsonl(&input, &output)?;
            eprintln!(
                "oberon log: {} messages written to {}",
                stats.messages,
                output.display()
            );
        }
        LogCommand::Recover {
            file,
            output,
            in_place,
        } => {
            let report = recover::recover(&file, output.as_deref(), in_place)?;
            warn_problems(&file, &report.problems);
            println!(
                "recovered {} messages from {} into {}{}",
                report.messages,
                file.display(),
                report.output.display(),
                if report.was_clean {
                    " (the file was closed cleanly)"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}
