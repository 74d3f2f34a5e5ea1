//! The zenoh session configuration shared by `Comms` over zenoh and the
//! hub's bridge: mode, endpoints, scouting, lease, and the security of the
//! links between machines, TLS (`tls/HOST:PORT` endpoints) and user/password
//! authentication.
//!
//! The keys are zenoh 1.x's (zenoh 1.10.2, `DEFAULT_CONFIG.json5`):
//! `transport/link/tls/{root_ca_certificate, listen_certificate,
//! listen_private_key, connect_certificate, connect_private_key,
//! enable_mtls, verify_name_on_connect}` and
//! `transport/auth/usrpwd/{user, password, dictionary_file}`; the
//! dictionary holds one `user:password` per line (zenoh-transport
//! `unicast/establishment/ext/auth/usrpwd.rs`, `AuthUsrPwd::from_config`).
//!
//! zenoh reads certificate files when a link opens, which for a connecting
//! side may be long after start-up and only at debug level: so every file
//! is read and checked here first, and a bad one is an error naming it.
//! A password is only ever read from a file, never taken from a command line.

use std::path::{Path, PathBuf};

/// TLS for zenoh links: a listener presents `cert`/`key`; a connector checks
/// the other side's certificate against `ca`. With `mtls` both sides do both.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ZenohTls {
    /// The certificate authority that signed the other side's certificate.
    pub ca: Option<PathBuf>,
    /// This side's certificate chain (PEM).
    pub cert: Option<PathBuf>,
    /// This side's private key (PEM: PKCS#8, RSA or EC).
    pub key: Option<PathBuf>,
    /// Mutual TLS: a listener also requires a certificate signed by `ca`.
    pub mtls: bool,
    /// Check that the certificate names the host connected to (zenoh's
    /// default); turn off only for certificates without the right names.
    pub verify_name: bool,
}

impl ZenohTls {
    /// TLS with the CA, certificate and key given and name checks on.
    pub fn new() -> ZenohTls {
        ZenohTls {
            verify_name: true,
            ..ZenohTls::default()
        }
    }
}

/// zenoh's user/password authentication: a connecting side presents `user`
/// and the password in `password_file`; a listening side accepts the
/// `user:password` pairs of `users_file`. A machine may do both.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ZenohAuth {
    pub user: Option<String>,
    /// A file holding the password (trailing newline ignored).
    pub password_file: Option<PathBuf>,
    /// A file of `user:password` lines: who may connect to this side.
    pub users_file: Option<PathBuf>,
}

/// What a zenoh session is opened with.
#[derive(Debug, Clone, Copy)]
pub struct ZenohNet<'a> {
    /// `peer`, `client` or `router`.
    pub mode: &'a str,
    pub listen: &'a [String],
    pub connect: &'a [String],
    pub multicast: bool,
    /// How soon a silent peer counts as gone, ms (zenoh's default 10 s).
    pub lease_ms: Option<u64>,
    pub tls: Option<&'a ZenohTls>,
    pub auth: Option<&'a ZenohAuth>,
}

/// A zenoh setting that cannot work, naming the file or setting.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ZenohConfigError {
    #[error("zenoh {what} {path}: {reason}")]
    File {
        what: &'static str,
        path: String,
        reason: String,
    },
    #[error("zenoh: {0}")]
    Invalid(String),
}

fn file_err(what: &'static str, path: &Path, reason: impl Into<String>) -> ZenohConfigError {
    ZenohConfigError::File {
        what,
        path: path.display().to_string(),
        reason: reason.into(),
    }
}

fn read(what: &'static str, path: &Path) -> Result<String, ZenohConfigError> {
    std::fs::read_to_string(path).map_err(|e| file_err(what, path, format!("cannot read: {e}")))
}

/// Reads a PEM certificate file and checks that it holds a certificate.
fn check_cert(what: &'static str, path: &Path) -> Result<(), ZenohConfigError> {
    let text = read(what, path)?;
    if !text.contains("-----BEGIN CERTIFICATE-----") {
        return Err(file_err(
            what,
            path,
            "is not a PEM certificate (no -----BEGIN CERTIFICATE----- line)",
        ));
    }
    Ok(())
}

fn check_key(path: &Path) -> Result<(), ZenohConfigError> {
    const WHAT: &str = "TLS private key";
    let text = read(WHAT, path)?;
    let pem_key = text
        .lines()
        .any(|l| l.starts_with("-----BEGIN ") && l.ends_with("PRIVATE KEY-----"));
    if !pem_key {
        return Err(file_err(
            WHAT,
            path,
            "is not a PEM private key (no -----BEGIN ... PRIVATE KEY----- line)",
        ));
    }
    Ok(())
}

/// Reads a password file: the first line, surrounding blanks trimmed.
pub fn read_password(path: &Path) -> Result<String, ZenohConfigError> {
    const WHAT: &str = "password file";
    let text = read(WHAT, path)?;
    let password = text.lines().next().unwrap_or("").trim().to_owned();
    if password.is_empty() {
        return Err(file_err(WHAT, path, "is empty"));
    }
    if password.contains(':') {
        // zenoh's dictionary splits at the first ':' (user:password).
        return Err(file_err(WHAT, path, "a password may not contain ':'"));
    }
    Ok(password)
}

/// Checks a users file as zenoh will read it: `user:password` per line.
pub fn check_users_file(path: &Path) -> Result<usize, ZenohConfigError> {
    const WHAT: &str = "users file";
    let text = read(WHAT, path)?;
    let mut users = 0;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let where_ = |reason: &str| file_err(WHAT, path, format!("line {}: {reason}", i + 1));
        let Some((user, password)) = line.split_once(':') else {
            return Err(where_("expected user:password"));
        };
        if user.trim().is_empty() {
            return Err(where_("empty user"));
        }
        if password.trim().is_empty() {
            return Err(where_("empty password"));
        }
        users += 1;
    }
    if users == 0 {
        return Err(file_err(WHAT, path, "lists no user:password line"));
    }
    Ok(users)
}

fn is_tls(endpoint: &str) -> bool {
    endpoint.starts_with("tls/")
}

fn json(value: &str) -> String {
    serde_json::Value::String(value.to_owned()).to_string()
}

fn json_list(items: &[String]) -> String {
    serde_json::Value::from(items.to_vec()).to_string()
}

fn path_str(path: &Path) -> Result<&str, ZenohConfigError> {
    path.to_str()
        .ok_or_else(|| ZenohConfigError::Invalid(format!("{} is not UTF-8", path.display())))
}

/// Builds the session's configuration, having read and checked every file
/// it names.
pub fn zenoh_config(net: ZenohNet<'_>) -> Result<zenoh::Config, ZenohConfigError> {
    if !matches!(net.mode, "peer" | "client" | "router") {
        return Err(ZenohConfigError::Invalid(format!(
            "bad mode {:?}: peer, client or router",
            net.mode
        )));
    }
    let mut entries: Vec<(&str, String)> = vec![
        ("mode", json(net.mode)),
        ("scouting/multicast/enabled", net.multicast.to_string()),
        ("listen/endpoints", json_list(net.listen)),
        ("connect/endpoints", json_list(net.connect)),
    ];
    if let Some(lease) = net.lease_ms {
        entries.push(("transport/link/tx/lease", lease.to_string()));
    }
    let tls_listen = net.listen.iter().find(|e| is_tls(e));
    let tls_connect = net.connect.iter().find(|e| is_tls(e));
    match net.tls {
        None => {
            if let Some(e) = tls_listen {
                return Err(ZenohConfigError::Invalid(format!(
                    "listening on {e} needs a TLS certificate and key"
                )));
            }
        }
        Some(tls) => {
            if let Some(ca) = &tls.ca {
                check_cert("TLS CA certificate", ca)?;
                entries.push((
                    "transport/link/tls/root_ca_certificate",
                    json(path_str(ca)?),
                ));
            }
            match (&tls.cert, &tls.key) {
                (Some(cert), Some(key)) => {
                    check_cert("TLS certificate", cert)?;
                    check_key(key)?;
                    let (cert, key) = (json(path_str(cert)?), json(path_str(key)?));
                    entries.push(("transport/link/tls/listen_certificate", cert.clone()));
                    entries.push(("transport/link/tls/listen_private_key", key.clone()));
                    if tls.mtls {
                        entries.push(("transport/link/tls/connect_certificate", cert));
                        entries.push(("transport/link/tls/connect_private_key", key));
                    }
                }
                (None, None) => {
                    if let Some(e) = tls_listen {
                        return Err(ZenohConfigError::Invalid(format!(
                            "listening on {e} needs a TLS certificate and key"
                        )));
                    }
                    if tls.mtls {
                        return Err(ZenohConfigError::Invalid(
                            "mutual TLS needs this side's certificate and key".into(),
                        ));
                    }
                }
                (Some(_), None) => {
                    return Err(ZenohConfigError::Invalid(
                        "a TLS certificate needs its private key".into(),
                    ))
                }
                (None, Some(_)) => {
                    return Err(ZenohConfigError::Invalid(
                        "a TLS private key needs its certificate".into(),
                    ))
                }
            }
            if tls.mtls && tls.ca.is_none() {
                return Err(ZenohConfigError::Invalid(
                    "mutual TLS needs the CA certificate that signed the other side".into(),
                ));
            }
            if tls_connect.is_some() && tls.ca.is_none() {
                tracing::warn!(
                    "zenoh: no TLS CA certificate given: the peers' certificates are checked against the public web CAs only"
                );
            }
            entries.push(("transport/link/tls/enable_mtls", tls.mtls.to_string()));
            entries.push((
                "transport/link/tls/verify_name_on_connect",
                tls.verify_name.to_string(),
            ));
        }
    }
    if let Some(auth) = net.auth {
        match (&auth.user, &auth.password_file) {
            (Some(user), Some(file)) => {
                if user.is_empty() || user.contains(':') {
                    return Err(ZenohConfigError::Invalid(format!(
                        "bad user name {user:?}: not empty, no ':'"
                    )));
                }
                let password = read_password(file)?;
                entries.push(("transport/auth/usrpwd/user", json(user)));
                entries.push(("transport/auth/usrpwd/password", json(&password)));
            }
            (Some(user), None) => {
                return Err(ZenohConfigError::Invalid(format!(
                    "user {user:?} needs a password file"
                )))
            }
            (None, Some(file)) => {
                return Err(ZenohConfigError::Invalid(format!(
                    "the password file {} needs a user name",
                    file.display()
                )))
            }
            (None, None) => {}
        }
        if let Some(users) = &auth.users_file {
            check_users_file(users)?;
            entries.push((
                "transport/auth/usrpwd/dictionary_file",
                json(path_str(users)?),
            ));
        }
        if auth.user.is_none() && auth.users_file.is_none() {
            return Err(ZenohConfigError::Invalid(
                "authentication needs a user and password file, a users file, or both".into(),
            ));
        }
    }
    let mut config = zenoh::Config::default();
    for (key, value) in entries {
        config.insert_json5(key, &value).map_err(|e| {
            // Never echo a password into a log.
            let shown = if key.ends_with("password") {
                "***"
            } else {
                &value
            };
            ZenohConfigError::Invalid(format!("config {key} = {shown}: {e}"))
        })?;
    }
    Ok(config)
}

/// One line about how this side is secured, for logs (no secrets).
pub fn describe_security(tls: Option<&ZenohTls>, auth: Option<&ZenohAuth>) -> String {
    let tls = match tls {
        None => "no TLS".to_owned(),
        Some(t) => {
            let mut parts = Vec::new();
            if let Some(cert) = &t.cert {
                parts.push(format!("presenting {}", cert.display()));
            }
            match &t.ca {
                Some(ca) => parts.push(format!("checking peers against {}", ca.display())),
                None if t.cert.is_none() => parts.push("checking peers against web PKI".into()),
                None => {}
            }
            if t.mtls {
                parts.push("mutual".into());
            }
            format!("TLS ({})", parts.join(", "))
        }
    };
    let auth = match auth {
        None => "no user/password".to_owned(),
        Some(a) => match (&a.user, &a.users_file) {
            (Some(u), Some(f)) => format!("user {u:?}, accepting the users of {}", f.display()),
            (Some(u), None) => format!("user {u:?}"),
            (None, Some(f)) => format!("accepting the users of {}", f.display()),
            (None, None) => "no user/password".to_owned(),
        },
    };
    format!("{tls}, {auth}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A temporary directory, removed on drop.
    struct Dir(PathBuf);

    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    impl std::ops::Deref for Dir {
        type Target = Path;
        fn deref(&self) -> &Path {
            &self.0
        }
    }

    fn dir(tag: &str) -> Dir {
        let d = std::env::temp_dir().join(format!("oberon-zcfg-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("temp dir");
        Dir(d)
    }

    fn net<'a>(
        listen: &'a [String],
        connect: &'a [String],
        tls: Option<&'a ZenohTls>,
        auth: Option<&'a ZenohAuth>,
    ) -> ZenohNet<'a> {
        ZenohNet {
            mode: "peer",
            listen,
            connect,
            multicast: false,
            lease_ms: Some(2000),
            tls,
            auth,
        }
    }

    fn err(n: ZenohNet<'_>) -> String {
        zenoh_config(n).expect_err("should be refused").to_string()
    }

    #[test]
    fn files_are_checked_and_named() {
        let d = dir("files");
        let listen = vec!["tls/127.0.0.1:7447".to_owned()];
        assert!(err(net(&listen, &[], None, None)).contains("needs a TLS certificate"));
        let mut tls = ZenohTls::new();
        tls.cert = Some(d.join("missing.pem"));
        tls.key = Some(d.join("missing.key"));
        let e = err(net(&listen, &[], Some(&tls), None));
        assert!(
            e.contains("TLS certificate") && e.contains("missing.pem") && e.contains("cannot read"),
            "{e}"
        );
        let junk = d.join("junk.pem");
        std::fs::write(&junk, "hello\n").expect("write");
        tls.cert = Some(junk.clone());
        let e = err(net(&listen, &[], Some(&tls), None));
        assert!(
            e.contains("junk.pem") && e.contains("not a PEM certificate"),
            "{e}"
        );
        let cert = d.join("c.pem");
        std::fs::write(
            &cert,
            "-----BEGIN CERTIFICATE-----\nAA==\n-----END CERTIFICATE-----\n",
        )
        .expect("write");
        tls.cert = Some(cert);
        tls.key = Some(junk);
        let e = err(net(&listen, &[], Some(&tls), None));
        assert!(e.contains("private key") && e.contains("junk.pem"), "{e}");
    }

    #[test]
    fn passwords_come_from_files_and_users_files_are_checked_by_line() {
        let d = dir("auth");
        let pwd = d.join("pwd");
        std::fs::write(&pwd, "s3cret\n").expect("write");
        assert_eq!(read_password(&pwd).expect("read"), "s3cret");
        std::fs::write(&pwd, "\n").expect("write");
        assert!(read_password(&pwd)
            .expect_err("empty")
            .to_string()
            .contains("is empty"));
        let users = d.join("users");
        std::fs::write(&users, "vehicle:a\n\nbase:b\n").expect("write");
        assert_eq!(check_users_file(&users).expect("valid"), 2);
        std::fs::write(&users, "vehicle:a\nbase\n").expect("write");
        let e = check_users_file(&users).expect_err("bad line").to_string();
        assert!(e.contains("users file") && e.contains("line 2"), "{e}");
        let auth = ZenohAuth {
            user: Some("vehicle".into()),
            password_file: None,
            users_file: None,
        };
        assert!(err(net(&[], &[], None, Some(&auth))).contains("needs a password file"));
    }

    #[test]
    fn a_good_configuration_builds() {
        let d = dir("good");
        let pwd = d.join("pwd");
        std::fs::write(&pwd, "s3cret\n").expect("write");
        let users = d.join("users");
        std::fs::write(&users, "vehicle:s3cret\n").expect("write");
        let auth = ZenohAuth {
            user: Some("base".into()),
            password_file: Some(pwd),
            users_file: Some(users),
        };
        let connect = vec!["tcp/127.0.0.1:7447".to_owned()];
        zenoh_config(net(&[], &connect, None, Some(&auth))).expect("builds");
        assert!(describe_security(None, Some(&auth)).contains("user \"base\""));
        assert!(!describe_security(None, Some(&auth)).contains("s3cret"));
    }
}
