//! Options every client subcommand shares: where the hub is, its token,
//! and TLS to it.

use std::path::PathBuf;

use clap::Args;
use oberon_client::{Options, TlsOptions};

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
    pub fn options(&self, name: &str) -> anyhow::Result<Options> {
        Ok(Options::new(name, &self.hub)
            .token(super::read_token(self.token_file.as_ref())?)
            .tls(self.tls.options()))
    }
}
