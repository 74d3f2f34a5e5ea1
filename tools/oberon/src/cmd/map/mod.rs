//! `oberon map`: the mapper offline. `run` feeds a recorded event stream (JSONL, or an
//! MCAP log of the suite) through the GPF and the AMF side by side and prints (or
//! plots) both maps; `import-mrclam` turns the UTIAS MRCLAM dataset into that stream;
//! `plot` is `run` with figures only.

pub mod baseline;
pub mod import;
pub mod input;
pub mod log_input;
pub mod plot;
pub mod run;

use clap::{Args, Subcommand};

#[derive(Debug, Args)]
pub struct MapArgs {
    #[command(subcommand)]
    pub command: MapCommand,
}

#[derive(Debug, Subcommand)]
pub enum MapCommand {
    /// Run both filters over a JSONL event file or an MCAP log; print maps, Table 6.2, metrics.
    Run(run::RunArgs),
    /// Convert a UTIAS MRCLAM dataset directory to the JSONL event format.
    ImportMrclam(import::ImportArgs),
    /// Run both filters over a JSONL event file or an MCAP log; write the figures only.
    Plot(plot::PlotArgs),
}

pub fn run(args: MapArgs) -> anyhow::Result<()> {
    match args.command {
        MapCommand::Run(a) => run::run(a),
        MapCommand::ImportMrclam(a) => import::run(a),
        MapCommand::Plot(a) => plot::run(a),
    }
}
