//! `oberon sonar decode`: a raw head capture, packet by packet.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use oberon_sonar::{decode_capture, report_json, Protocol};

#[derive(Debug, Args)]
pub struct DecodeArgs {
    /// The raw capture of the head's serial bytes.
    pub file: PathBuf,
    /// seanet or imagenex881.
    #[arg(long)]
    pub protocol: String,
    /// Print one JSON document: {"packets": [...], "undecodable": [...]}.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: DecodeArgs) -> anyhow::Result<()> {
    let protocol: Protocol = args
        .protocol
        .parse()
        .map_err(|e| anyhow::anyhow!("sonar decode: {e}"))?;
    let bytes = std::fs::read(&args.file)
        .with_context(|| format!("sonar decode: cannot read {}", args.file.display()))?;
    let report = decode_capture(protocol, &bytes);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report_json(protocol, &report))?
        );
        return Ok(());
    }
    let json = report_json(protocol, &report);
    for p in json["packets"].as_array().into_iter().flatten() {
        println!(
            "{:>8} {:<14} head {:>3} status {:>3} bearing {:>8} deg range {:>6} m bins {}",
            p["offset"],
            p["kind"].as_str().unwrap_or("?"),
            p["head"],
            p["status"],
            p["bearing_deg"],
            p["range_m"],
            p["bins"]
        );
    }
    for u in json["undecodable"].as_array().into_iter().flatten() {
        println!(
            "{:>8} undecodable {} bytes: {}",
            u["offset"],
            u["len"],
            u["reason"].as_str().unwrap_or("?")
        );
    }
    Ok(())
}
