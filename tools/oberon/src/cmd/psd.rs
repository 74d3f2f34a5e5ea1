//! `oberon psd`: the Principal Systems Display in a browser. Prints
//! `psd: open http://ADDR/?token=TOKEN` on stdout as its first line, ADDR
//! being the address it bound (with `:0`, the port it got); the launcher
//! shows it with the `psd |` prefix and tests read the address.

use clap::Args;

use super::launch::{run_builtin, VehicleArgs};

#[derive(Debug, Args)]
pub struct PsdArgs {
    #[command(flatten)]
    pub common: VehicleArgs,
    /// Where to serve the page (default: the mission's [psd].listen, else
    /// 127.0.0.1:8080; port 0 takes a free port). Any address but loopback
    /// needs --token-file.
    #[arg(long)]
    pub listen: Option<String>,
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
    run_builtin::<oberon_psd::Psd>(&args.common, "psd", |mission| {
        // One token for the suite: the hub's, when it has one, also guards
        // the page; without one (loopback only) the display makes one up.
        let token = super::read_token(args.common.client.token_file.as_ref())?;
        let settings = oberon_psd::Settings {
            hub: args.common.client.hub.clone(),
            listen: args
                .listen
                .clone()
                .unwrap_or_else(|| mission.psd.listen.clone()),
            token,
            allow_origins: args.allow_origins.clone(),
            limits: oberon_psd::Limits {
                max_connections: args.max_connections as usize,
                request_timeout: std::time::Duration::from_secs_f64(args.request_timeout),
            },
        };
        Ok(settings.check()?)
    })
}
