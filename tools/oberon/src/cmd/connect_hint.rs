//! A refused connection explained: where the address came from (--hub,
//! OBERON_HUB or the default) and how to start a hub there.

use oberon_client::{ConnectError, DEFAULT_HUB};

/// Where `hub` came from, as far as the environment tells.
fn origin(hub: &str) -> &'static str {
    match std::env::var("OBERON_HUB") {
        Ok(env) if env == hub => "from OBERON_HUB",
        _ if hub == DEFAULT_HUB => "the default: no --hub, no OBERON_HUB",
        _ => "from --hub",
    }
}

/// `e` with a hint added when a hub address refused the connection.
pub fn explain(e: anyhow::Error) -> anyhow::Error {
    let refused = e
        .chain()
        .find_map(|c| match c.downcast_ref::<ConnectError>() {
            Some(ConnectError::Io { hub, source, .. })
                if source.kind() == std::io::ErrorKind::ConnectionRefused =>
            {
                Some(hub.clone())
            }
            _ => None,
        });
    match refused {
        Some(hub) => anyhow::anyhow!(
            "{e:#}: no hub listens on {hub} ({}); start one with `oberon hub --listen {hub}` or a whole mission with `oberon launch`",
            origin(&hub)
        ),
        None => e,
    }
}
