//! `oberon`: the one binary of OberonSuite. Every process of the suite is a
//! subcommand, so the launcher and the tests start each as a separate OS
//! process by re-executing this binary.

mod bench;
mod cmd;
mod logging;
mod runtime;

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(
    name = "oberon",
    version,
    about = "OberonSuite: the CommHub and the vehicle's processes"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the CommHub router.
    Hub(cmd::hub::HubArgs),
    /// Show the CommHub window: processes, rates, drops, subscriptions.
    Status(cmd::status::StatusArgs),
    /// Print live messages, decoded where the type is known.
    Spy(cmd::spy::SpyArgs),
    /// Send one message: NAME FIELD=VALUE...
    Pub(cmd::publish::PubArgs),
    /// Measure latency, throughput and fan-out against a zenoh baseline.
    Bench(bench::BenchArgs),
    #[command(hide = true)]
    BenchRole(bench::RoleArgs),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Hub(args) => cmd::hub::run(args),
        Command::Status(args) => cmd::status::run(args),
        Command::Spy(args) => cmd::spy::run(args),
        Command::Pub(args) => cmd::publish::run(args),
        Command::Bench(args) => bench::run(args),
        Command::BenchRole(args) => bench::run_role(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("oberon: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
