//! `oberon foxglove`: the suite live in Foxglove (or Lichtblick). Prints
//! `foxglove: open ws://ADDR/?token=TOKEN ...` on stdout as its first line,
//! ADDR being the address it bound (with `:0`, the port it got); the
//! launcher shows it with the `foxglove |` prefix and tests read it.

use clap::Args;

use super::launch::{run_builtin, VehicleArgs};

#[derive(Debug, Args)]
pub struct FoxgloveArgs {
    /// The hub, the bus name (default foxglove) and the mission whose
    /// [foxglove] table to read (default: the embedded pool trial).
    #[command(flatten)]
    pub common: VehicleArgs,
    /// Where to serve (default: the mission's [foxglove].listen, else
    /// 127.0.0.1:8765; port 0 takes a free port). Any address but loopback
    /// needs --token-file.
    #[arg(long)]
    pub listen: Option<String>,
    /// Connected Foxglove clients at most; one more is refused.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub max_clients: u32,
    /// Subscriptions one client may hold.
    #[arg(long, default_value_t = 256, value_parser = clap::value_parser!(u32).range(1..=65_536))]
    pub max_subscriptions: u32,
    /// Messages queued to one client before it is dropped as too slow.
    #[arg(long, default_value_t = 4096, value_parser = clap::value_parser!(u32).range(16..=1_048_576))]
    pub queue_messages: u32,
    /// MiB queued to one client before it is dropped as too slow.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub queue_mib: u32,
}

pub fn run(args: FoxgloveArgs) -> anyhow::Result<()> {
    run_builtin::<oberon_foxglove::Foxglove>(&args.common, "foxglove", |mission| {
        // One token for the suite: the hub's, when it has one, also guards
        // publishing; without one (loopback only) a random one is made.
        let token = super::read_token(args.common.client.token_file.as_ref())?;
        let limits = oberon_foxglove::Limits {
            max_clients: args.max_clients as usize,
            max_subscriptions: args.max_subscriptions as usize,
            queue_messages: args.queue_messages as usize,
            queue_bytes: (args.queue_mib as usize) << 20,
            ..oberon_foxglove::Limits::default()
        };
        Ok(oberon_foxglove::Settings {
            listen: args
                .listen
                .clone()
                .unwrap_or_else(|| mission.foxglove.listen.clone()),
            token,
            limits,
        })
    })
}
