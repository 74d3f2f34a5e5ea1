//! The client's side of TLS on the TCP link: its settings, its rustls
//! configuration, and plain words for why a TLS exchange failed. TLS wraps
//! the stream from its first byte, before the hello; the hub's certificate
//! must carry the server name (default: the host part of the hub address,
//! an IP SAN for an IP address).

use std::io;
use std::path::PathBuf;
use std::sync::Arc;

use rustls::pki_types::ServerName;
use rustls::{AlertDescription, CertificateError, ClientConfig};
use tokio::net::TcpStream;

use crate::pem::{load_certs, load_key, load_roots, provider, TlsError};

/// How a client checks the hub and, for mutual TLS, proves who it is.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TlsOptions {
    /// CA certificate(s), PEM, that signed the hub's certificate.
    pub ca: PathBuf,
    /// Mutual TLS: this client's certificate chain (PEM) ...
    pub cert: Option<PathBuf>,
    /// ... and its private key (PEM).
    pub key: Option<PathBuf>,
    /// The name the hub's certificate must carry; default: the host part
    /// of the hub address.
    pub server_name: Option<String>,
}

impl TlsOptions {
    pub fn new(ca: impl Into<PathBuf>) -> TlsOptions {
        TlsOptions {
            ca: ca.into(),
            cert: None,
            key: None,
            server_name: None,
        }
    }

    /// Mutual TLS: present this certificate and key.
    pub fn client_cert(mut self, cert: impl Into<PathBuf>, key: impl Into<PathBuf>) -> Self {
        self.cert = Some(cert.into());
        self.key = Some(key.into());
        self
    }

    pub fn server_name(mut self, name: impl Into<String>) -> Self {
        self.server_name = Some(name.into());
        self
    }
}

/// A loaded client configuration, ready for every (re)connect.
#[derive(Clone)]
pub(crate) struct Connector {
    connector: tokio_rustls::TlsConnector,
    server_name: ServerName<'static>,
    options: TlsOptions,
}

impl std::fmt::Debug for Connector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Connector")
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

/// The host of `host:port`, `[v6]:port` or a bare host.
pub fn host_of(address: &str) -> &str {
    if let Some(rest) = address.strip_prefix('[') {
        return rest.split(']').next().unwrap_or(rest);
    }
    match address.rsplit_once(':') {
        Some((host, port)) if !host.contains(':') && port.bytes().all(|b| b.is_ascii_digit()) => {
            host
        }
        _ => address,
    }
}

impl Connector {
    pub(crate) fn new(options: &TlsOptions, hub: &str) -> Result<Connector, TlsError> {
        let roots = load_roots(&options.ca)?;
        let builder = ClientConfig::builder_with_provider(provider())
            .with_safe_default_protocol_versions()
            .map_err(|e| TlsError::Config(format!("TLS: {e}")))?
            .with_root_certificates(roots);
        let config = match (&options.cert, &options.key) {
            (Some(cert), Some(key)) => {
                let chain = load_certs("certificate file", cert)?;
                let key_der = load_key(key)?;
                builder.with_client_auth_cert(chain, key_der).map_err(|e| {
                    TlsError::Config(format!(
                        "the key {} does not fit the certificate {}: {e}",
                        key.display(),
                        cert.display()
                    ))
                })?
            }
            (None, None) => builder.with_no_client_auth(),
            _ => {
                return Err(TlsError::Config(
                    "mutual TLS needs both a client certificate and its key \
                     (--tls-cert and --tls-key)"
                        .into(),
                ))
            }
        };
        let name = options
            .server_name
            .clone()
            .unwrap_or_else(|| host_of(hub).to_owned());
        let server_name = ServerName::try_from(name.clone()).map_err(|e| {
            TlsError::Config(format!(
                "{name:?} (from the hub address {hub}) is not a TLS server name: {e}"
            ))
        })?;
        Ok(Connector {
            connector: tokio_rustls::TlsConnector::from(Arc::new(config)),
            server_name,
            options: options.clone(),
        })
    }

    pub(crate) async fn connect(&self, tcp: TcpStream) -> io::Result<crate::stream::TlsTcp> {
        let stream = self
            .connector
            .connect(self.server_name.clone(), tcp)
            .await?;
        Ok(tokio_rustls::TlsStream::Client(stream))
    }

    /// What a failed TLS read, write or handshake means, in plain words.
    pub(crate) fn explain(&self, e: &io::Error) -> String {
        let ca = self.options.ca.display();
        let name = self.server_name.to_str();
        let Some(tls) = e.get_ref().and_then(|i| i.downcast_ref::<rustls::Error>()) else {
            return match e.kind() {
                io::ErrorKind::UnexpectedEof | io::ErrorKind::ConnectionReset => format!(
                    "the hub closed the connection during the TLS handshake ({e}); \
                     is it a TLS hub, and does it take this client's certificate?"
                ),
                _ => e.to_string(),
            };
        };
        match tls {
            rustls::Error::InvalidCertificate(CertificateError::UnknownIssuer) => {
                format!("the hub's certificate is not signed by CA {ca}")
            }
            rustls::Error::InvalidCertificate(
                c @ (CertificateError::NotValidForName
                | CertificateError::NotValidForNameContext { .. }),
            ) => format!(
                "the hub's certificate is not valid for the name {name:?} ({c}): \
                 give the name it carries, or a certificate with this name in its SAN"
            ),
            rustls::Error::InvalidCertificate(c) => {
                format!("the hub's certificate was refused: {c}")
            }
            rustls::Error::InvalidMessage(_)
            | rustls::Error::InappropriateMessage { .. }
            | rustls::Error::InappropriateHandshakeMessage { .. } => format!(
                "the hub does not speak TLS ({tls}): it is a plaintext hub; start it with \
                 --tls-cert/--tls-key, or connect without --tls-ca (CA {ca})"
            ),
            rustls::Error::AlertReceived(AlertDescription::CertificateRequired) => {
                "the hub requires a client certificate (mutual TLS): give --tls-cert and \
                 --tls-key (OBERON_TLS_CERT, OBERON_TLS_KEY)"
                    .into()
            }
            rustls::Error::AlertReceived(
                a @ (AlertDescription::UnknownCA
                | AlertDescription::BadCertificate
                | AlertDescription::CertificateUnknown
                | AlertDescription::DecryptError),
            ) => match &self.options.cert {
                Some(cert) => format!(
                    "the hub refused this client's certificate {} ({a:?}): is it signed by \
                     the hub's --tls-client-ca?",
                    cert.display()
                ),
                None => format!("the hub refused the TLS handshake ({a:?})"),
            },
            other => format!("TLS: {other}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::host_of;

    #[test]
    fn host_of_addresses() {
        assert_eq!(host_of("127.0.0.1:7500"), "127.0.0.1");
        assert_eq!(host_of("hub.local:7500"), "hub.local");
        assert_eq!(host_of("[::1]:7500"), "::1");
        assert_eq!(host_of("hub.local"), "hub.local");
        assert_eq!(host_of("::1"), "::1");
    }
}
