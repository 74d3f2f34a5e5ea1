//! `oberon psd`: the Principal Systems Display in a browser. Prints
//! `psd: open http://ADDR/?token=TOKEN` on stdout as its first line, ADDR
//! being the address it bound (with `:0`, the port it got); the launcher
//! shows it with the `psd |` prefix and tests read the address.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use super::client_args::ClientArgs;

#[derive(Debug, Args)]
pub struct PsdArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Where to serve the page (default: the mission's [psd].listen, else
    /// 127.0.0.1:8080; port 0 takes a free port). Any address but loopback
    /// needs --token-file.
    #[arg(long)]
    pub listen: Option<String>,
    /// Mission file whose [psd] table to read; default: the embedded pool trial.
    #[arg(long, env = "OBERON_MISSION")]
    pub mission: Option<PathBuf>,
    /// Name on the bus.
    #[arg(long, default_value = "psd")]
    pub name: String,
    /// A page origin allowed to open the WebSocket besides the listen
    /// address's own (e.g. `http://psd.vehicle:8080`); repeatable.
    #[arg(long = "allow-origin", value_name = "ORIGIN")]
    pub allow_origins: Vec<String>,
    /// Open web connections at most; further ones are closed at once.
    #[arg(long, default_value_t = oberon_psd::DEFAULT_MAX_CONNECTIONS as u32,
          value_parser = clap::value_parser!(u32).range(1..=65_536))]
    pub max_connections: u32,
    /// Seconds a request (headers and body) may take from its first byte.
    #[arg(long, default_value_t = oberon_psd::DEFAULT_REQUEST_TIMEOUT.as_secs_f64(),
          value_parser = request_timeout)]
    pub request_timeout: f64,
}

/// 0.1 to 3600 s: finite, and short enough that a drip cannot hold a slot.
fn request_timeout(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .parse()
        .map_err(|e| format!("{s:?} is not a number of seconds: {e}"))?;
    if !(0.1..=3600.0).contains(&v) {
        return Err(format!("{s} must be between 0.1 and 3600 seconds"));
    }
    Ok(v)
}

pub fn run(args: PsdArgs) -> anyhow::Result<()> {
    let _log = crate::logging::init(&args.name);
    // One token for the suite: the hub's, when it has one, also guards the
    // page; without one (loopback only) the display makes one up.
    let token = super::read_token(args.client.token_file.as_ref())?;
    let listen = match args.listen {
        Some(l) => l,
        None => {
            super::launch::mission::load(args.mission.as_deref())?
                .psd
                .listen
        }
    };
    let config = oberon_psd::Config {
        comms: args.client.options(&args.name)?,
        listen,
        token,
        allow_origins: args.allow_origins,
        limits: oberon_psd::Limits {
            max_connections: args.max_connections as usize,
            request_timeout: std::time::Duration::from_secs_f64(args.request_timeout),
        },
    };
    crate::runtime::block_on(async move {
        let psd = oberon_psd::Psd::bind(config).await?;
        let mut out = std::io::stdout().lock();
        let _ = writeln!(out, "psd: open {}", psd.url());
        let _ = out.flush();
        drop(out);
        psd.run(crate::runtime::shutdown_signal()).await
    })??;
    Ok(())
}
