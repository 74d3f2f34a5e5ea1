//! `[[machine]]` tables: which machine runs which groups of a mission,
//! where that machine's hub listens, and how the hub bridges to the other
//! machines over zenoh (endpoints, domain, lease, TLS, user/password).
//! `oberon launch MISSION --only MACHINE` runs one machine's share.
//!
//! ```toml
//! [[machine]]
//! name = "vehicle"             # --only vehicle
//! groups = ["vehicle"]         # [[process]] groups it runs (default: [name])
//! hub = "127.0.0.1:7500"       # its hub's listen address (--hub wins)
//! [machine.zenoh]              # bridge the hub to zenoh (omit: no bridge)
//! listen = ["tls/0.0.0.0:7447"]
//! domain = "pool"
//! [machine.zenoh.tls]          # paths relative to the mission file
//! ca = "certs/ca.pem"
//! cert = "certs/vehicle.pem"
//! key = "certs/vehicle.key"
//! [machine.tls]                # TLS on the hub's TCP link (see link_tls.rs)
//! cert = "certs/hub.pem"
//! key = "certs/hub.key"
//! ca = "certs/ca.pem"
//! [machine.zenoh.auth]
//! users_file = "secrets/users.txt"   # who may connect (user:password lines)
//! ```

use std::path::{Path, PathBuf};

use oberon_client::{ZenohAuth, ZenohTls};
use serde::Deserialize;

/// One `[[machine]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineSpec {
    pub name: String,
    /// The `[[process]]` groups this machine runs; default: its name.
    #[serde(default)]
    pub groups: Vec<String>,
    /// Where this machine's hub listens; its processes are given it.
    #[serde(default)]
    pub hub: Option<String>,
    /// The hub's token file (needed to listen off loopback).
    #[serde(default)]
    pub token_file: Option<PathBuf>,
    /// TLS on this machine's hub link (wins over `[launch.tls]`).
    #[serde(default)]
    pub tls: Option<crate::link_tls::LinkTls>,
    #[serde(default)]
    pub zenoh: Option<MachineZenoh>,
}

impl MachineSpec {
    /// The groups it runs (its name when none are listed).
    pub fn groups(&self) -> Vec<String> {
        if self.groups.is_empty() {
            vec![self.name.clone()]
        } else {
            self.groups.clone()
        }
    }
}

/// `[machine.zenoh]`: how the machine's hub joins zenoh.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineZenoh {
    #[serde(default = "peer")]
    pub mode: String,
    #[serde(default)]
    pub listen: Vec<String>,
    #[serde(default)]
    pub connect: Vec<String>,
    #[serde(default = "default_domain")]
    pub domain: String,
    #[serde(default)]
    pub multicast: bool,
    #[serde(default)]
    pub lease_ms: Option<u64>,
    #[serde(default)]
    pub tls: Option<MachineTls>,
    #[serde(default)]
    pub auth: Option<MachineAuth>,
}

/// `[machine.zenoh.tls]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineTls {
    #[serde(default)]
    pub ca: Option<PathBuf>,
    #[serde(default)]
    pub cert: Option<PathBuf>,
    #[serde(default)]
    pub key: Option<PathBuf>,
    #[serde(default)]
    pub mtls: bool,
    #[serde(default = "yes")]
    pub verify_name: bool,
}

/// `[machine.zenoh.auth]`: never a password, only files holding them.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MachineAuth {
    #[serde(default)]
    pub user: Option<String>,
    #[serde(default)]
    pub password_file: Option<PathBuf>,
    #[serde(default)]
    pub users_file: Option<PathBuf>,
}

fn peer() -> String {
    "peer".into()
}
fn default_domain() -> String {
    "default".into()
}
fn yes() -> bool {
    true
}

type Invalid = (String, String);

/// The endpoint protocols this build of zenoh has.
const PROTOCOLS: &[&str] = &["tcp", "tls"];

fn check_endpoint(key: String, e: &str) -> Result<(), Invalid> {
    let Some((proto, addr)) = e.split_once('/') else {
        return Err((
            key,
            format!("{e:?} is not an endpoint such as tls/10.0.0.2:7447"),
        ));
    };
    if !PROTOCOLS.contains(&proto) {
        return Err((
            key,
            format!("{e:?}: this build speaks tcp/ and tls/ only, not {proto}/"),
        ));
    }
    let hostport = addr.split('#').next().unwrap_or(addr);
    let port_ok = hostport
        .rsplit_once(':')
        .is_some_and(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok());
    if !port_ok {
        return Err((key, format!("{e:?} needs HOST:PORT after {proto}/")));
    }
    Ok(())
}

/// HOST:PORT with a port in 0..=65535 (0: any free port).
pub fn is_host_port(s: &str) -> bool {
    s.rsplit_once(':')
        .is_some_and(|(h, p)| !h.is_empty() && p.parse::<u16>().is_ok())
}

/// Checks every `[[machine]]` (not its files: those live on the machine
/// that runs it, and are checked by `check_files` there).
pub fn check_machines(ms: &[MachineSpec]) -> Result<(), Invalid> {
    let is_name = oberon_protocol::names::is_process_name;
    for (i, m) in ms.iter().enumerate() {
        let key = |k: &str| format!("machine[{i}].{k}");
        if let Some(t) = &m.tls {
            t.check().map_err(|(k, e)| (key(&format!("tls.{k}")), e))?;
        }
        if !is_name(&m.name) {
            return Err((
                key("name"),
                format!("{:?} is not a name ([a-z0-9_-]{{1,32}})", m.name),
            ));
        }
        if let Some(j) = ms[..i].iter().position(|o| o.name == m.name) {
            return Err((
                key("name"),
                format!("{:?} is already the name of machine[{j}]", m.name),
            ));
        }
        for (g, group) in m.groups.iter().enumerate() {
            if !is_name(group) {
                return Err((
                    format!("machine[{i}].groups[{g}]"),
                    format!("{group:?} is not a group name ([a-z0-9_-]{{1,32}})"),
                ));
            }
        }
        for group in m.groups() {
            if let Some(j) = ms[..i].iter().position(|o| o.groups().contains(&group)) {
                return Err((
                    key("groups"),
                    format!(
                        "group {group:?} already runs on machine[{j}] ({:?})",
                        ms[j].name
                    ),
                ));
            }
        }
        if let Some(hub) = &m.hub {
            if !is_host_port(hub) {
                return Err((key("hub"), format!("{hub:?} is not HOST:PORT")));
            }
        }
        if let Some(z) = &m.zenoh {
            let zkey = |k: &str| format!("machine[{i}].zenoh.{k}");
            if !matches!(z.mode.as_str(), "peer" | "client" | "router") {
                return Err((
                    zkey("mode"),
                    format!("{:?}: peer, client or router", z.mode),
                ));
            }
            if !oberon_protocol::zenoh_keys::is_valid_domain(&z.domain) {
                return Err((
                    zkey("domain"),
                    format!(
                        "{:?} is not a domain ([A-Za-z0-9_-], one key chunk)",
                        z.domain
                    ),
                ));
            }
            for (list, name) in [(&z.listen, "listen"), (&z.connect, "connect")] {
                for (j, e) in list.iter().enumerate() {
                    check_endpoint(format!("machine[{i}].zenoh.{name}[{j}]"), e)?;
                }
            }
            if let Some(lease) = z.lease_ms {
                if lease < 100 {
                    return Err((zkey("lease_ms"), format!("{lease} ms: at least 100")));
                }
            }
            let tls_listen = z.listen.iter().position(|e| e.starts_with("tls/"));
            match (&z.tls, tls_listen) {
                (None, Some(j)) => {
                    return Err((
                        format!("machine[{i}].zenoh.listen[{j}]"),
                        "a tls/ endpoint needs [machine.zenoh.tls] with cert and key".into(),
                    ))
                }
                (Some(t), Some(j)) if t.cert.is_none() || t.key.is_none() => {
                    return Err((
                        format!("machine[{i}].zenoh.listen[{j}]"),
                        "listening on tls/ needs tls.cert and tls.key".into(),
                    ))
                }
                _ => {}
            }
            if let Some(t) = &z.tls {
                if t.cert.is_some() != t.key.is_some() {
                    return Err((zkey("tls"), "cert and key go together".into()));
                }
                if t.mtls && (t.ca.is_none() || t.cert.is_none()) {
                    return Err((zkey("tls.mtls"), "mutual TLS needs ca, cert and key".into()));
                }
            }
            if let Some(a) = &z.auth {
                if a.user.is_some() != a.password_file.is_some() {
                    return Err((
                        zkey("auth"),
                        "user and password_file go together (the password lives in the file)"
                            .into(),
                    ));
                }
                if let Some(u) = &a.user {
                    if u.is_empty() || u.contains(':') {
                        return Err((zkey("auth.user"), format!("{u:?}: not empty, no ':'")));
                    }
                }
                if a.user.is_none() && a.users_file.is_none() {
                    return Err((
                        zkey("auth"),
                        "needs user and password_file (to connect), users_file (to accept), or both"
                            .into(),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Makes every path of the machines absolute, relative to `base` (the
/// mission file's directory).
pub fn resolve_paths(ms: &mut [MachineSpec], base: &Path) {
    let fix = |p: &mut PathBuf| {
        if p.is_relative() {
            *p = base.join(&*p);
        }
    };
    for m in ms {
        if let Some(t) = m.token_file.as_mut() {
            fix(t);
        }
        if let Some(t) = m.tls.as_mut() {
            t.resolve(base);
        }
        let Some(z) = m.zenoh.as_mut() else { continue };
        if let Some(t) = z.tls.as_mut() {
            for p in [t.ca.as_mut(), t.cert.as_mut(), t.key.as_mut()]
                .into_iter()
                .flatten()
            {
                fix(p);
            }
        }
        if let Some(a) = z.auth.as_mut() {
            for p in [a.password_file.as_mut(), a.users_file.as_mut()]
                .into_iter()
                .flatten()
            {
                fix(p);
            }
        }
    }
}

impl MachineZenoh {
    pub fn tls(&self) -> Option<ZenohTls> {
        self.tls.as_ref().map(|t| ZenohTls {
            ca: t.ca.clone(),
            cert: t.cert.clone(),
            key: t.key.clone(),
            mtls: t.mtls,
            verify_name: t.verify_name,
        })
    }

    pub fn auth(&self) -> Option<ZenohAuth> {
        self.auth.as_ref().map(|a| ZenohAuth {
            user: a.user.clone(),
            password_file: a.password_file.clone(),
            users_file: a.users_file.clone(),
        })
    }

    /// The files this machine needs, with their mission keys, checked on
    /// the machine that runs it (a missing file names its key and line).
    pub fn check_files(&self) -> Result<(), Invalid> {
        let net = oberon_client::ZenohNet {
            mode: &self.mode,
            listen: &self.listen,
            connect: &self.connect,
            multicast: self.multicast,
            lease_ms: self.lease_ms,
            tls: None,
            auth: None,
        };
        let tls = self.tls();
        let auth = self.auth();
        let check = |key: &str, tls: Option<&ZenohTls>, auth: Option<&ZenohAuth>| {
            oberon_client::zenoh_config(oberon_client::ZenohNet {
                tls,
                auth,
                // Endpoints are checked with the mission; files here.
                listen: &[],
                connect: &[],
                ..net
            })
            .map(drop)
            .map_err(|e| {
                let e = e.to_string();
                let key = if e.contains("TLS private key") {
                    "tls.key"
                } else {
                    key
                };
                (key.to_owned(), e)
            })
        };
        if let Some(t) = &tls {
            let only = |ca, cert, key| ZenohTls {
                ca,
                cert,
                key,
                mtls: false,
                verify_name: true,
            };
            check("tls.ca", Some(&only(t.ca.clone(), None, None)), None)?;
            check(
                "tls.cert",
                Some(&only(None, t.cert.clone(), t.key.clone())),
                None,
            )?;
        }
        if let Some(a) = &auth {
            if a.user.is_some() {
                let only = ZenohAuth {
                    users_file: None,
                    ..a.clone()
                };
                check("auth.password_file", None, Some(&only))?;
            }
            if a.users_file.is_some() {
                let only = ZenohAuth {
                    user: None,
                    password_file: None,
                    ..a.clone()
                };
                check("auth.users_file", None, Some(&only))?;
            }
        }
        Ok(())
    }

    /// `oberon hub` arguments that set this bridge up.
    pub fn hub_args(&self) -> Vec<String> {
        let mut args = vec![
            "--zenoh".to_owned(),
            "--zenoh-mode".into(),
            self.mode.clone(),
            "--domain".into(),
            self.domain.clone(),
        ];
        for e in &self.listen {
            args.extend(["--zenoh-listen".into(), e.clone()]);
        }
        for e in &self.connect {
            args.extend(["--zenoh-connect".into(), e.clone()]);
        }
        if self.multicast {
            args.push("--zenoh-multicast".into());
        }
        if let Some(l) = self.lease_ms {
            args.extend(["--zenoh-lease-ms".into(), l.to_string()]);
        }
        let path = |flag: &str, p: &Option<PathBuf>| {
            p.as_ref()
                .map(|p| vec![flag.to_owned(), p.display().to_string()])
                .unwrap_or_default()
        };
        if let Some(t) = &self.tls {
            args.extend(path("--zenoh-tls-ca", &t.ca));
            args.extend(path("--zenoh-tls-cert", &t.cert));
            args.extend(path("--zenoh-tls-key", &t.key));
            if t.mtls {
                args.push("--zenoh-tls-mtls".into());
            }
            if !t.verify_name {
                args.push("--zenoh-tls-no-verify-name".into());
            }
        }
        if let Some(a) = &self.auth {
            if let Some(u) = &a.user {
                args.extend(["--zenoh-user".into(), u.clone()]);
            }
            args.extend(path("--zenoh-password-file", &a.password_file));
            args.extend(path("--zenoh-users-file", &a.users_file));
        }
        args
    }
}

#[cfg(test)]
mod tests {
    use crate::mission::{load, parse, Origin};
    use std::path::Path;

    const HEAD: &str = "[mission]\nname = \"t\"\n";

    fn err(text: &str) -> String {
        parse(text, Origin::File("/m/x.toml".into()))
            .expect_err("should be refused")
            .to_string()
    }

    #[test]
    fn the_vehicle_base_layout_parses_with_paths_next_to_the_mission() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../missions/vehicle-base.toml"
        ));
        let m = load(Some(path)).expect("vehicle-base.toml is valid");
        let names: Vec<&str> = m.machines.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(names, ["vehicle", "base"]);
        let base = &m.machines[1];
        let z = base.zenoh.as_ref().expect("the base bridges");
        let cert = z.tls.as_ref().and_then(|t| t.cert.clone()).expect("cert");
        assert!(cert.is_absolute(), "{cert:?}");
        assert!(
            cert.ends_with("missions/vehicle-base/certs/base.pem"),
            "{cert:?}"
        );
        let args = m.machines[0].zenoh.as_ref().expect("zenoh").hub_args();
        assert!(
            args.windows(2).any(|w| w == ["--zenoh-user", "vehicle"]),
            "{args:?}"
        );
        let vehicle: Vec<&str> = m
            .processes
            .iter()
            .filter(|p| p.group.as_deref() == Some("vehicle"))
            .map(|p| p.name.get_ref().as_str())
            .collect();
        for p in ["sim", "sampler", "vsi", "pid", "sonar", "gpf", "logger"] {
            assert!(vehicle.contains(&p), "{p} runs on the vehicle");
        }
    }

    #[test]
    fn bad_machine_keys_name_the_line_and_key() {
        let e = err(&format!("{HEAD}[[machine]]\nname = \"v\"\ncolour = 1\n"));
        assert!(e.starts_with("/m/x.toml:5:"), "{e}");
        let e = err(&format!(
            "{HEAD}[[machine]]\nname = \"v\"\n[machine.zenoh]\nlisten = [\"udp/1.2.3.4:1\"]\n"
        ));
        assert!(
            e.contains("/m/x.toml:6:") && e.contains("machine[0].zenoh.listen[0]"),
            "{e}"
        );
        let e = err(&format!(
            "{HEAD}[[machine]]\nname = \"v\"\n[machine.zenoh]\nlisten = [\"tls/0.0.0.0:7447\"]\n"
        ));
        assert!(e.contains("needs [machine.zenoh.tls]"), "{e}");
        let e = err(&format!(
            "{HEAD}[[machine]]\nname = \"v\"\n[machine.zenoh.auth]\npassword = \"x\"\n"
        ));
        assert!(e.contains("password") && e.contains("/m/x.toml:6:"), "{e}");
        let two = "[[machine]]\nname = \"v\"\n";
        let e = err(&format!("{HEAD}{two}{two}"));
        assert!(e.contains("machine[1].name") && e.contains(":6:"), "{e}");
        let e = err(&format!(
            "{HEAD}[[machine]]\nname = \"v\"\nhub = \"nowhere\"\n"
        ));
        assert!(e.contains("machine[0].hub"), "{e}");
    }
}
