//! `[launch.tls]` and `[machine.tls]`: TLS on the hub's TCP link. The
//! launcher starts the hub with the certificate and key, and hands every
//! process the CA (OBERON_TLS_CA) and, for mutual TLS, the client
//! certificate and key (OBERON_TLS_CERT, OBERON_TLS_KEY), as it hands the
//! token file. A `[[machine]]`'s table wins over `[launch]`'s.
//!
//! ```toml
//! [launch.tls]                  # paths relative to the mission file
//! cert = "certs/hub.pem"        # the hub's certificate chain (its SAN names the hub's host)
//! key = "certs/hub.key"
//! ca = "certs/ca.pem"           # what signed cert: every process checks the hub with it
//! client_ca = "certs/ca.pem"    # mutual TLS: the hub requires client certificates signed by it
//! client_cert = "certs/client.pem"
//! client_key = "certs/client.key"
//! ```

use std::path::{Path, PathBuf};

use oberon_client::pem::{load_certs, load_key};
use oberon_client::TlsOptions;
use serde::Deserialize;

/// One `tls` table.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkTls {
    pub cert: PathBuf,
    pub key: PathBuf,
    pub ca: PathBuf,
    #[serde(default)]
    pub client_ca: Option<PathBuf>,
    #[serde(default)]
    pub client_cert: Option<PathBuf>,
    #[serde(default)]
    pub client_key: Option<PathBuf>,
}

type Invalid = (&'static str, String);

impl LinkTls {
    /// Makes every path absolute, relative to `base` (the mission's folder).
    pub fn resolve(&mut self, base: &Path) {
        for p in [
            Some(&mut self.cert),
            Some(&mut self.key),
            Some(&mut self.ca),
            self.client_ca.as_mut(),
            self.client_cert.as_mut(),
            self.client_key.as_mut(),
        ]
        .into_iter()
        .flatten()
        {
            if p.is_relative() {
                *p = base.join(&*p);
            }
        }
    }

    /// The keys that must come together; checked when the mission loads.
    pub fn check(&self) -> Result<(), Invalid> {
        match (&self.client_cert, &self.client_key) {
            (Some(_), None) => return Err(("client_key", "client_cert needs client_key".into())),
            (None, Some(_)) => return Err(("client_cert", "client_key needs client_cert".into())),
            _ => {}
        }
        if self.client_ca.is_some() && self.client_cert.is_none() {
            return Err((
                "client_cert",
                "client_ca makes the hub require client certificates: the processes need \
                 client_cert and client_key"
                    .into(),
            ));
        }
        Ok(())
    }

    /// Reads every file once, so that a bad one fails before anything starts.
    pub fn check_files(&self) -> Result<(), Invalid> {
        let certs = [
            ("cert", Some(&self.cert), "certificate file"),
            ("ca", Some(&self.ca), "CA file"),
            ("client_ca", self.client_ca.as_ref(), "CA file"),
            ("client_cert", self.client_cert.as_ref(), "certificate file"),
        ];
        for (key, path, what) in certs {
            if let Some(p) = path {
                load_certs(what, p).map_err(|e| (key, e.to_string()))?;
            }
        }
        for (key, path) in [
            ("key", Some(&self.key)),
            ("client_key", self.client_key.as_ref()),
        ] {
            if let Some(p) = path {
                load_key(p).map_err(|e| (key, e.to_string()))?;
            }
        }
        Ok(())
    }

    /// `oberon hub` arguments.
    pub fn hub_args(&self) -> Vec<String> {
        let mut args = vec![
            "--tls-cert".into(),
            self.cert.display().to_string(),
            "--tls-key".into(),
            self.key.display().to_string(),
        ];
        if let Some(ca) = &self.client_ca {
            args.extend(["--tls-client-ca".into(), ca.display().to_string()]);
        }
        args
    }

    /// What a client of the launcher's own uses.
    pub fn client(&self) -> TlsOptions {
        let tls = TlsOptions::new(&self.ca);
        match (&self.client_cert, &self.client_key) {
            (Some(c), Some(k)) => tls.client_cert(c, k),
            _ => tls,
        }
    }

    /// The environment every process gets: (OBERON_TLS_CA, _CERT, _KEY).
    pub fn env(tls: Option<&LinkTls>) -> [(&'static str, Option<&Path>); 3] {
        [
            ("OBERON_TLS_CA", tls.map(|t| t.ca.as_path())),
            (
                "OBERON_TLS_CERT",
                tls.and_then(|t| t.client_cert.as_deref()),
            ),
            ("OBERON_TLS_KEY", tls.and_then(|t| t.client_key.as_deref())),
        ]
    }
}
