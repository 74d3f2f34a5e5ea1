//! `oberon sonar`: the scanning sonar (the mission's `[sonar]`) with its
//! back ends (`sim`, `serial`, `file`); `oberon sonar decode`: a raw head
//! capture, packet by packet; and the hidden `oberon sonar fake-head`: a
//! simulated SeaNet head on a pseudo-terminal for bench tests.

mod decode;
mod fake_head;

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use oberon_sonar::{Backend, FilePlayback, Protocol, Settings, SonarConfig};

use super::launch::{run_builtin, VehicleArgs};

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SonarArgs {
    #[command(subcommand)]
    pub action: Option<SonarAction>,
    #[command(flatten)]
    pub common: VehicleArgs,
    /// Where pings come from: `sim` (from SIM_WORLD and SIM_TRUTH),
    /// `serial` (a SeaNet head on --device), `file` (a raw capture, --file).
    #[arg(long, default_value = "sim")]
    pub backend: String,
    /// Seed of the synthesised echo noise (sim).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Label observations with the true target within this many metres
    /// (sim; a simulation can); 0 leaves them unlabelled.
    #[arg(long, default_value_t = 1.0)]
    pub label_radius: f64,
    /// The head's serial device (serial; default: sonar.serial.device).
    #[arg(long)]
    pub device: Option<String>,
    /// Line speed (serial; default: sonar.serial.baud, 115200).
    #[arg(long)]
    pub baud: Option<u32>,
    /// Raw capture to play (file).
    #[arg(long)]
    pub file: Option<PathBuf>,
    /// The capture's protocol, seanet or imagenex881 (file).
    #[arg(long)]
    pub protocol: Option<String>,
    /// Pings per second (file; default: the recorded spacing, or the
    /// mission's scan rate when the capture has no time stamps).
    #[arg(long)]
    pub rate: Option<f64>,
    /// Start the capture again at its end (file).
    #[arg(long = "loop")]
    pub repeat: bool,
}

#[derive(Debug, Subcommand)]
pub enum SonarAction {
    /// Decode a raw capture of head data and print each packet.
    Decode(decode::DecodeArgs),
    /// A simulated SeaNet head on a pseudo-terminal (prints its path).
    #[command(hide = true)]
    FakeHead(fake_head::FakeHeadArgs),
}

pub fn run(args: SonarArgs) -> anyhow::Result<()> {
    match args.action {
        Some(SonarAction::Decode(d)) => return decode::run(d),
        Some(SonarAction::FakeHead(f)) => return fake_head::run(f),
        None => {}
    }
    run_builtin::<oberon_sonar::Sonar>(&args.common, "sonar", |mission| {
        Ok(Settings {
            backend: backend(&args, &mission.sonar)?,
            sonar: mission.sonar.clone(),
        })
    })
}

/// The back end the flags name, with the mission's defaults.
fn backend(args: &SonarArgs, sonar: &SonarConfig) -> anyhow::Result<Backend> {
    Ok(match args.backend.as_str() {
        "sim" => Backend::Sim {
            seed: args.seed,
            label_radius_m: args.label_radius,
        },
        "serial" => {
            let device = args
                .device
                .clone()
                .unwrap_or_else(|| sonar.serial.device.clone());
            anyhow::ensure!(
                !device.is_empty(),
                "sonar: the serial back end needs a device: --device PATH or sonar.serial.device in the mission"
            );
            Backend::Serial {
                device,
                baud: args.baud.unwrap_or(sonar.serial.baud),
            }
        }
        "file" => {
            let path = args
                .file
                .clone()
                .ok_or_else(|| anyhow::anyhow!("sonar: the file back end needs --file CAPTURE"))?;
            let protocol: Protocol = args
                .protocol
                .as_deref()
                .ok_or_else(|| {
                    anyhow::anyhow!("sonar: the file back end needs --protocol seanet|imagenex881")
                })?
                .parse()
                .map_err(|e| anyhow::anyhow!("sonar: --protocol: {e}"))?;
            // Say so now rather than after joining the bus.
            std::fs::File::open(&path)
                .with_context(|| format!("sonar: cannot open the capture {}", path.display()))?;
            Backend::File {
                path,
                playback: FilePlayback {
                    protocol,
                    rate: args.rate,
                    repeat: args.repeat,
                },
            }
        }
        other => anyhow::bail!("sonar: unknown back end {other:?}; use sim, serial or file"),
    })
}
