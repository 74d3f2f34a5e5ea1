//! The standard flags of every process and client tool, each also taken
//! from the launcher's environment: the hub, the token, TLS to it, the
//! name, the mission file, the mission clock.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use oberon_client::{Options, TlsOptions};

/// How to reach the hub.
#[derive(Debug, Clone, Args)]
pub struct ClientArgs {
    /// CommHub address.
    #[arg(long, env = "OBERON_HUB", default_value = oberon_client::DEFAULT_HUB)]
    pub hub: String,
    /// File holding the hub's token, when it has one.
    #[arg(long, env = "OBERON_TOKEN_FILE")]
    pub token_file: Option<PathBuf>,
    #[command(flatten)]
    pub tls: TlsArgs,
}

/// TLS to the hub: its CA, and a client certificate for mutual TLS.
#[derive(Debug, Clone, Default, Args)]
pub struct TlsArgs {
    /// CA certificate (PEM) that signed the hub's certificate: connect with
    /// TLS (the hub's certificate must name the host of --hub).
    #[arg(long, env = "OBERON_TLS_CA")]
    pub tls_ca: Option<PathBuf>,
    /// Mutual TLS: this client's certificate (PEM), signed by the hub's
    /// --tls-client-ca.
    #[arg(long, env = "OBERON_TLS_CERT", requires_all = ["tls_key", "tls_ca"])]
    pub tls_cert: Option<PathBuf>,
    /// The private key (PEM) of --tls-cert.
    #[arg(long, env = "OBERON_TLS_KEY", requires_all = ["tls_cert", "tls_ca"])]
    pub tls_key: Option<PathBuf>,
}

impl TlsArgs {
    /// The TLS settings, None for plain TCP.
    pub fn options(&self) -> Option<TlsOptions> {
        let ca = self.tls_ca.as_ref()?;
        let mut tls = TlsOptions::new(ca);
        if let (Some(cert), Some(key)) = (&self.tls_cert, &self.tls_key) {
            tls = tls.client_cert(cert, key);
        }
        Some(tls)
    }
}

impl ClientArgs {
    /// Connection options for a process called `name`.
    pub fn options(&self, name: &str) -> Result<Options, ArgError> {
        let token = read_token(self.token_file.as_deref()).map_err(ArgError)?;
        Ok(Options::new(name, &self.hub)
            .token(token)
            .tls(self.tls.options()))
    }
}

/// A standard flag's value is unusable (the message names the flag's file).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ArgError(pub String);

/// What every app takes: the hub, its name and its mission file.
#[derive(Debug, Clone, Args)]
pub struct StandardArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Mission file to take settings from.
    #[arg(long, env = "OBERON_MISSION")]
    pub mission: Option<PathBuf>,
    /// Name on the bus (default: the program's own).
    #[arg(long, env = "OBERON_NAME")]
    pub name: Option<String>,
    /// Mission clock: `mission` (wall time x the mission's time_scale) or
    /// `playback` (the log time of `oberon play --clock`; waits for it).
    #[arg(long, env = "OBERON_CLOCK", value_enum, default_value_t = ClockSource::Mission)]
    pub clock: ClockSource,
}

/// Where an app's mission time comes from (`--clock`, OBERON_CLOCK, the
/// launcher's `[launch] clock`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClockSource {
    /// Wall time x `[mission] time_scale`.
    #[default]
    Mission,
    /// PLAYBACK_CLOCK from `oberon play --clock`: ticks follow the replay's
    /// rate, stop while it pauses, and wait for its first message.
    Playback,
}

impl ClockSource {
    /// The flag's (and OBERON_CLOCK's) spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            ClockSource::Mission => "mission",
            ClockSource::Playback => "playback",
        }
    }
}

impl StandardArgs {
    pub fn name_or(&self, default: &str) -> String {
        self.name.clone().unwrap_or_else(|| default.to_owned())
    }
}

/// The token in `path` (trimmed); an unreadable or empty file is an error
/// naming it.
pub fn read_token(path: Option<&Path>) -> Result<Option<String>, String> {
    let Some(path) = path else {
        return Ok(None);
    };
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read token file {}: {e}", path.display()))?;
    let token = text.trim().to_owned();
    if token.is_empty() {
        return Err(format!("token file {} is empty", path.display()));
    }
    Ok(Some(token))
}
