//! `oberon topic list|hz|echo|info`: what flows on the hub, as ros2 topic
//! does. Nothing here costs the hub anything per message: subscribers and
//! schemas come from the hub's status reply and the catalogue, rates and
//! payloads from ordinary subscriptions of this tool.

mod echo;
mod hz;
mod info;
mod list;

use std::time::Duration;

use clap::{Args, Subcommand};
use oberon_protocol::glob::glob_match;
use oberon_protocol::payloads::HubStatus;

use super::client_args::ClientArgs;

#[derive(Debug, Args)]
pub struct TopicArgs {
    #[command(subcommand)]
    pub command: TopicCommand,
}

#[derive(Debug, Subcommand)]
pub enum TopicCommand {
    /// Every name flowing on the hub: publishers, subscribers, rate, bandwidth.
    List(list::ListArgs),
    /// Rate of names matching globs, with min/max/std of the interval (from message stamps).
    Hz(hz::HzArgs),
    /// Whole payloads of one name, or one field of them.
    Echo(echo::EchoArgs),
    /// A name's schema from the catalogue, who publishes and who subscribes.
    Info(info::InfoArgs),
}

/// Options of every topic command.
#[derive(Debug, Clone, Args)]
pub struct Common {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Print JSON (one document, or one object per line).
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: TopicArgs) -> anyhow::Result<()> {
    let name = super::tool_name("topic");
    let _log = crate::logging::init(&name);
    match args.command {
        TopicCommand::List(a) => list::run(a, &name),
        TopicCommand::Hz(a) => hz::run(a, &name),
        TopicCommand::Echo(a) => echo::run(a, &name),
        TopicCommand::Info(a) => info::run(a, &name),
    }
}

/// Seconds from a flag, checked.
fn seconds(flag: &str, s: f64) -> anyhow::Result<Duration> {
    let s = oberon_protocol::units::check_seconds(s, false)
        .map_err(|e| anyhow::anyhow!("--{flag} must be a time: {e}"))?;
    Ok(Duration::from_secs_f64(s))
}

/// The processes (other than `me`) whose filters take `name`.
fn subscribers_of<'a>(status: &'a HubStatus, name: &str, me: &str) -> Vec<&'a str> {
    status
        .processes
        .iter()
        .filter(|p| p.name != me)
        .filter(|p| p.subscriptions.iter().any(|s| glob_match(&s.name, name)))
        .map(|p| p.name.as_str())
        .collect()
}
