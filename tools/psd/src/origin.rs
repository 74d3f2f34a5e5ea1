//! Which pages may open the WebSocket: the origins that name the address
//! the display was told to listen on, plus an operator's allow-list. Never
//! derived from the request's own Host header, which a DNS-rebinding page
//! controls (its Origin and Host both say `evil.example:PORT`).

use std::net::{IpAddr, SocketAddr};

#[derive(Debug, Clone)]
pub struct Origins {
    allowed: Vec<String>,
}

/// `http://HOST:PORT`, IPv6 in brackets, lower case.
fn http(host: &str, port: u16) -> String {
    let host = host.trim_start_matches('[').trim_end_matches(']');
    if host.contains(':') {
        format!("http://[{host}]:{port}").to_ascii_lowercase()
    } else {
        format!("http://{host}:{port}").to_ascii_lowercase()
    }
}

impl Origins {
    /// `listen` as configured (`HOST:PORT`), `bound` the address got (the
    /// port when `:0` was asked), `extra` the allow-list (full origins such
    /// as `http://psd.vehicle:8080`).
    pub fn new(listen: &str, bound: SocketAddr, extra: &[String]) -> Origins {
        let port = bound.port();
        let mut allowed: Vec<String> = extra
            .iter()
            .map(|o| o.trim_end_matches('/').to_ascii_lowercase())
            .collect();
        let ip = bound.ip();
        if ip.is_loopback() || ip.is_unspecified() {
            // Every interface includes loopback; other names for such a
            // listen come from the allow-list.
            for host in ["127.0.0.1", "localhost", "::1"] {
                allowed.push(http(host, port));
            }
        } else {
            allowed.push(http(&ip.to_string(), port));
        }
        // A listen given by name (`psd.vehicle:8080`) is also its origin.
        let host = listen.rsplit_once(':').map_or(listen, |(h, _)| h);
        let bare = host.trim_start_matches('[').trim_end_matches(']');
        if !host.is_empty() && bare.parse::<IpAddr>().is_err() {
            allowed.push(http(host, port));
        }
        allowed.sort();
        allowed.dedup();
        Origins { allowed }
    }

    /// A request without an Origin is not from a browser page (a script or
    /// a tool) and is let through; the token rules still apply.
    pub fn allows(&self, origin: Option<&str>) -> bool {
        match origin {
            None => true,
            Some(o) => {
                let o = o.trim_end_matches('/').to_ascii_lowercase();
                self.allowed.contains(&o)
            }
        }
    }

    pub fn list(&self) -> &[String] {
        &self.allowed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_accepts_its_names_only() {
        let o = Origins::new(
            "127.0.0.1:0",
            "127.0.0.1:8123".parse().expect("an address"),
            &[],
        );
        assert!(o.allows(Some("http://127.0.0.1:8123")));
        assert!(o.allows(Some("http://LOCALHOST:8123")));
        assert!(o.allows(Some("http://[::1]:8123")));
        assert!(!o.allows(Some("http://evil.example:8123")));
        assert!(!o.allows(Some("http://127.0.0.1:9999")));
        assert!(o.allows(None));
    }

    #[test]
    fn a_named_address_and_the_allow_list() {
        let extra = vec!["http://shore.example:80/".to_owned()];
        let o = Origins::new(
            "psd.vehicle:8080",
            "10.0.0.5:8080".parse().expect("an address"),
            &extra,
        );
        assert!(o.allows(Some("http://psd.vehicle:8080")));
        assert!(o.allows(Some("http://10.0.0.5:8080")));
        assert!(o.allows(Some("http://shore.example:80")));
        assert!(!o.allows(Some("http://127.0.0.1:8080")));
        assert!(!o.allows(Some("http://evil.example:8080")));
    }
}
