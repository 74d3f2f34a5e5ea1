//! TLS on the hub's listener: the server configuration (optionally
//! requiring client certificates), and opening each accepted connection
//! as TLS or plain TCP. The client's first bytes say what it speaks, so a
//! client of the wrong kind is told so in plain words rather than meeting
//! a cryptic frame length.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use oberon_client::pem::{load_certs, load_key, load_roots, provider, TlsError};
use oberon_client::stream::Stream;
use rustls::server::WebPkiClientVerifier;
use rustls::{AlertDescription, CertificateError, ServerConfig};
use tokio::net::TcpStream;
use tokio_rustls::TlsAcceptor;

/// The hub's certificate and key, and the CA of client certificates when
/// they are required (mutual TLS).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HubTls {
    pub cert: PathBuf,
    pub key: PathBuf,
    pub client_ca: Option<PathBuf>,
}

/// The loaded server side.
#[derive(Clone)]
pub(crate) struct Acceptor {
    acceptor: TlsAcceptor,
    settings: HubTls,
}

impl std::fmt::Debug for Acceptor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Acceptor")
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

impl Acceptor {
    pub(crate) fn new(settings: &HubTls) -> Result<Acceptor, TlsError> {
        let chain = load_certs("certificate file", &settings.cert)?;
        let key = load_key(&settings.key)?;
        let builder = ServerConfig::builder_with_provider(provider())
            .with_safe_default_protocol_versions()
            .map_err(|e| TlsError::Config(format!("TLS: {e}")))?;
        let builder = match &settings.client_ca {
            Some(ca) => {
                let roots = load_roots(ca)?;
                let verifier =
                    WebPkiClientVerifier::builder_with_provider(roots.into(), provider())
                        .build()
                        .map_err(|e| TlsError::BadCa {
                            path: ca.clone(),
                            reason: e.to_string(),
                        })?;
                builder.with_client_cert_verifier(verifier)
            }
            None => builder.with_no_client_auth(),
        };
        let config = builder.with_single_cert(chain, key).map_err(|e| {
            TlsError::Config(format!(
                "the key {} does not fit the certificate {}: {e}",
                settings.key.display(),
                settings.cert.display()
            ))
        })?;
        Ok(Acceptor {
            acceptor: TlsAcceptor::from(Arc::new(config)),
            settings: settings.clone(),
        })
    }

    /// What a failed server handshake means, for the hub's log.
    fn explain(&self, e: &std::io::Error) -> String {
        let Some(tls) = e.get_ref().and_then(|i| i.downcast_ref::<rustls::Error>()) else {
            return format!("TLS handshake failed: {e}");
        };
        let client_ca = || {
            self.settings
                .client_ca
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default()
        };
        match tls {
            rustls::Error::NoCertificatesPresented => format!(
                "the client presented no certificate (this hub requires one signed by {})",
                client_ca()
            ),
            rustls::Error::InvalidCertificate(CertificateError::UnknownIssuer) => format!(
                "the client's certificate is not signed by the client CA {}",
                client_ca()
            ),
            rustls::Error::InvalidCertificate(c) => {
                format!("the client's certificate was refused: {c:?}")
            }
            rustls::Error::AlertReceived(
                a @ (AlertDescription::UnknownCA
                | AlertDescription::BadCertificate
                | AlertDescription::CertificateUnknown),
            ) => format!(
                "the client does not accept this hub's certificate {} ({a:?}): its --tls-ca is \
                 not the CA that signed it, or the name it connects to is not in it",
                self.settings.cert.display()
            ),
            other => format!("TLS handshake failed: {other}"),
        }
    }
}

/// Why a connection could not be opened.
pub(crate) enum Refusal {
    /// Tell the client this, in plain TCP, then close.
    Tell { stream: Stream, message: String },
    /// Log this and close.
    Close(String),
}

/// A TLS handshake record starts 0x16 0x03 0x0{1..4}; a hello frame's
/// length prefix never does (a hello is far smaller than 64 KiB, so its
/// third byte is 0).
fn looks_like_tls(first: &[u8]) -> bool {
    matches!(first, [0x16, 0x03, 1..=4, ..])
}

/// Reads (without taking) the first bytes the client sent: enough to tell
/// TLS from a hello. None: closed before a byte.
async fn first_bytes(tcp: &TcpStream) -> std::io::Result<Option<bool>> {
    let mut first = [0u8; 3];
    loop {
        let n = tcp.peek(&mut first).await?;
        if n == 0 {
            return Ok(None);
        }
        if n >= first.len() || first[0] != 0x16 {
            return Ok(Some(looks_like_tls(&first[..n])));
        }
        // A record header split over segments: rare; the caller's deadline
        // bounds the wait.
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
}

/// Opens an accepted connection as this hub speaks (TLS when `acceptor`),
/// refusing a client that speaks the other. The caller bounds it by the
/// handshake deadline.
pub(crate) async fn open(tcp: TcpStream, acceptor: Option<&Acceptor>) -> Result<Stream, Refusal> {
    let tls = match first_bytes(&tcp).await {
        Ok(Some(tls)) => tls,
        Ok(None) => return Err(Refusal::Close("closed before hello".into())),
        Err(e) => return Err(Refusal::Close(format!("before hello: {e}"))),
    };
    match (acceptor, tls) {
        (None, false) => Ok(Stream::Plain(tcp)),
        (None, true) => Err(Refusal::Tell {
            stream: Stream::Plain(tcp),
            message: "a TLS client reached this hub, which does not speak TLS: connect without \
                      --tls-ca, or start the hub with --tls-cert and --tls-key"
                .into(),
        }),
        (Some(_), false) => Err(Refusal::Tell {
            stream: Stream::Plain(tcp),
            message: "this hub speaks TLS only: connect with --tls-ca FILE (OBERON_TLS_CA), \
                      the CA that signed the hub's certificate"
                .into(),
        }),
        (Some(a), true) => match a.acceptor.accept(tcp).await {
            Ok(s) => Ok(Stream::Tls(Box::new(tokio_rustls::TlsStream::Server(s)))),
            Err(e) => Err(Refusal::Close(a.explain(&e))),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::looks_like_tls;

    #[test]
    fn tls_records_and_hellos_told_apart() {
        assert!(looks_like_tls(&[0x16, 0x03, 0x01]));
        assert!(looks_like_tls(&[0x16, 0x03, 0x03]));
        // A hello of 0x316 bytes: its length prefix starts 16 03 00.
        assert!(!looks_like_tls(&[0x16, 0x03, 0x00]));
        assert!(!looks_like_tls(&[0x40, 0x00, 0x00]));
        assert!(!looks_like_tls(&[0x16]));
    }
}
