//! `oberon sonar`: the scanning sonar (the mission's `[sonar]`), and
//! `oberon sonar decode`: a raw head capture, packet by packet.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use oberon_sonar::{decode_capture, report_json, Protocol};

use super::launch::VehicleArgs;

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SonarArgs {
    #[command(subcommand)]
    pub action: Option<SonarAction>,
    #[command(flatten)]
    pub common: VehicleArgs,
    /// Where pings come from: `sim` (from SIM_WORLD and SIM_TRUTH).
    #[arg(long, default_value = "sim")]
    pub backend: String,
    /// Seed of the synthesised echo noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Label observations with the true target within this many metres
    /// (a simulation can); 0 leaves them unlabelled.
    #[arg(long, default_value_t = 1.0)]
    pub label_radius: f64,
}

#[derive(Debug, Subcommand)]
pub enum SonarAction {
    /// Decode a raw capture of head data and print each packet.
    Decode(DecodeArgs),
}

#[derive(Debug, Args)]
pub struct DecodeArgs {
    pub file: PathBuf,
    /// seanet or imagenex881.
    #[arg(long)]
    pub protocol: String,
    /// Print one JSON document: {"packets": [...], "undecodable": [...]}.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: SonarArgs) -> anyhow::Result<()> {
    if let Some(SonarAction::Decode(d)) = args.action {
        return decode(d);
    }
    let name = args.common.name_or("sonar");
    let _log = crate::logging::init(&name);
    anyhow::ensure!(
        args.backend == "sim",
        "sonar: back end {:?} is not available yet; use --backend sim",
        args.backend
    );
    let mission = args.common.mission()?;
    let config = oberon_sonar::process::Config {
        comms: args.common.client.options(&name)?,
        time_scale: mission.info.time_scale,
        sonar: mission.sonar,
        seed: args.seed,
        label_radius_m: args.label_radius,
    };
    crate::runtime::block_on(oberon_sonar::process::run(
        config,
        crate::runtime::shutdown_signal(),
    ))??;
    Ok(())
}

fn decode(args: DecodeArgs) -> anyhow::Result<()> {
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
