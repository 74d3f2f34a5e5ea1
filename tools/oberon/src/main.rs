//! `oberon`: the one binary of OberonSuite. Every process of the suite is a
//! subcommand, so the launcher and the tests start each as a separate OS
//! process by re-executing this binary.

mod bench;
mod cmd;
#[cfg(test)]
mod help_check;
mod runtime;

use clap::{Parser, Subcommand};
use oberon_app::logging;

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
    /// What flows on the hub: list, hz, echo, info (as ros2 topic).
    Topic(cmd::topic::TopicArgs),
    /// Send one message: NAME FIELD=VALUE...
    Pub(cmd::publish::PubArgs),
    /// The message catalogue: list, show NAME (fields, units, schema), doc.
    Msg(cmd::msg::MsgArgs),
    /// Measure latency, throughput and fan-out against a zenoh baseline.
    Bench(bench::BenchArgs),
    /// Run the mapper (GPF and AMF side by side) on the bus.
    Gpf(cmd::gpf::GpfArgs),
    /// The mapper offline: run over a JSONL event file, import MRCLAM, plot.
    Map(cmd::map::MapArgs),
    #[command(hide = true)]
    BenchRole(bench::RoleArgs),
    /// Run the DataLogger: every message to an MCAP file in --log-dir.
    Logger(cmd::logger::LoggerArgs),
    /// Log tools: info, cat, export, import, recover.
    Log(cmd::log::LogArgs),
    /// Play a log back through the hub as if live.
    Play(cmd::play::PlayArgs),
    /// Run a mission: the hub and every process of the mission file.
    Launch(cmd::launch::LaunchArgs),
    /// The simulated world and vehicle (the pool trial by default).
    Sim(cmd::sim::SimArgs),
    /// Gyro and pressure sensor: HEADING, YAW_RATE, DEPTH.
    Sampler(cmd::sampler::SamplerArgs),
    /// The VSI blackboard: latest values, answered by VSI_QUERY.
    Vsi(cmd::vsi::VsiArgs),
    /// Yaw and depth PID with the waypoint helm.
    Pid(cmd::pid::PidArgs),
    /// The scanning sonar: pings, principal returns, point landmarks; `decode` reads captures.
    Sonar(cmd::sonar::SonarArgs),
    /// The Principal Systems Display: the suite live in a browser.
    Psd(cmd::psd::PsdArgs),
    /// The suite live in Foxglove: a Foxglove WebSocket server with the 3D scene.
    Foxglove(cmd::foxglove::FoxgloveArgs),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Hub(args) => cmd::hub::run(args),
        Command::Status(args) => cmd::status::run(args),
        Command::Spy(args) => cmd::spy::run(args),
        Command::Topic(args) => cmd::topic::run(args),
        Command::Pub(args) => cmd::publish::run(args),
        Command::Msg(args) => cmd::msg::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Gpf(args) => cmd::gpf::run(args),
        Command::Map(args) => cmd::map::run(args),
        Command::BenchRole(args) => bench::run_role(args),
        Command::Logger(args) => cmd::logger::run(args),
        Command::Log(args) => cmd::log::run(args),
        Command::Play(args) => cmd::play::run(args),
        Command::Launch(args) => cmd::launch::run(args),
        Command::Sim(args) => cmd::sim::run(args),
        Command::Sampler(args) => cmd::sampler::run(args),
        Command::Vsi(args) => cmd::vsi::run(args),
        Command::Pid(args) => cmd::pid::run(args),
        Command::Sonar(args) => cmd::sonar::run(args),
        Command::Psd(args) => cmd::psd::run(args),
        Command::Foxglove(args) => cmd::foxglove::run(args),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // `oberon log cat | head`: the reader left; that is not a failure.
        Err(e) if cmd::pipe::is_closed_pipe(&e) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            let e = cmd::connect_hint::explain(e);
            eprintln!("oberon: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
