//! End to end: TLS on the TCP link between processes and the CommHub, with
//! certificates made by the test (`openssl` command line tool). The right
//! CA connects (status, spy, sim and sampler through a TLS hub); a wrong CA
//! and a client of the other kind (plain to TLS, TLS to plain) are refused
//! in plain words; mutual TLS needs a client certificate; the token and the
//! messages never appear in a capture of the link (and do without TLS, the
//! control); a mission's `[launch.tls]` and `[machine.tls]` start the suite
//! with TLS and hand OBERON_TLS_* to `command` processes; a client that
//! never finishes the TLS handshake is closed at the handshake deadline
//! without holding up others.

mod common;
mod zenoh_support;

use std::io::{Read, Write};
use std::net::TcpStream as StdTcp;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use common::{within, Hub, Proc, OBERON};
use oberon_client::{Comms, Options, TlsOptions};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use zenoh_support::{make_ca, make_leaf, Lines, TempDir};

/// A CA, a hub certificate for 127.0.0.1/localhost and a client
/// certificate signed by it, and a second CA that signed nothing of these.
struct Certs {
    dir: TempDir,
    ca: PathBuf,
    other_ca: PathBuf,
    hub: (PathBuf, PathBuf),
    client: (PathBuf, PathBuf),
    /// A client certificate signed by the other CA.
    stranger: (PathBuf, PathBuf),
}

fn certs(tag: &str) -> Certs {
    let dir = TempDir::new(&format!("tls-link-{tag}"));
    let ca = make_ca(&dir.0, "ca");
    let other_ca = make_ca(&dir.0, "other");
    let hub = make_leaf(&dir.0, "ca", "hub");
    let client = make_leaf(&dir.0, "ca", "client");
    let stranger = make_leaf(&dir.0, "other", "stranger");
    Certs {
        dir,
        ca,
        other_ca,
        hub,
        client,
        stranger,
    }
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

/// A hub on a free loopback port with TLS (and `extra` flags), its stderr
/// collected.
fn tls_hub(c: &Certs, extra: &[&str]) -> (Hub, Lines) {
    let (cert, key) = (s(&c.hub.0), s(&c.hub.1));
    let mut args = vec![
        "--listen",
        "127.0.0.1:0",
        "--tls-cert",
        &cert,
        "--tls-key",
        &key,
    ];
    args.extend_from_slice(extra);
    let mut hub = Hub::start_with(&args);
    let err = Lines::collect(hub.proc.child.stderr.take().expect("stderr"));
    (hub, err)
}

/// `oberon ARGS...` run to its end, without TLS settings from the caller's
/// environment.
fn oberon(args: &[&str]) -> Output {
    let mut child = Command::new(OBERON)
        .args(args)
        .env("RUST_LOG", "warn")
        .env_remove("OBERON_TLS_CA")
        .env_remove("OBERON_TLS_CERT")
        .env_remove("OBERON_TLS_KEY")
        .env_remove("OBERON_TOKEN_FILE")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run oberon");
    // Never hang the test on a tool that does not end.
    let deadline = Instant::now() + Duration::from_secs(30);
    while child.try_wait().expect("wait").is_none() {
        if Instant::now() > deadline {
            let _ = child.kill();
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// `oberon status --hub ADDR ARGS...`: (succeeded, stdout + stderr).
fn status(addr: &str, args: &[&str]) -> (bool, String) {
    let mut full = vec!["status", "--hub", addr];
    full.extend_from_slice(args);
    let out = oberon(&full);
    (
        out.status.success(),
        format!("{}{}", text(&out.stdout), text(&out.stderr)),
    )
}

#[test]
fn the_right_ca_connects_and_processes_exchange_messages() {
    let c = certs("right");
    let (hub, _err) = tls_hub(&c, &[]);
    let ca = s(&c.ca);
    let (ok, out) = status(&hub.addr, &["--tls-ca", &ca]);
    assert!(ok && out.contains("CommHub"), "{out}");
    // The name `localhost` is in the certificate too.
    let port = hub.addr.rsplit(':').next().expect("port");
    let (ok, out) = status(&format!("localhost:{port}"), &["--tls-ca", &ca]);
    assert!(ok, "{out}");
    // The sampler turns the sim's truth into HEADING, all over TLS; a spy
    // over TLS sees it. The CA comes by the environment, as the launcher
    // hands it.
    let spawn = |args: &[&str]| {
        let child = Command::new(OBERON)
            .args(args)
            .args(["--hub", &hub.addr])
            .env("OBERON_TLS_CA", &ca)
            .env("RUST_LOG", "warn")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("spawn");
        Proc { child }
    };
    let _sim = spawn(&["sim"]);
    let _sampler = spawn(&["sampler"]);
    let spy = oberon(&[
        "spy",
        "--hub",
        &hub.addr,
        "--tls-ca",
        &ca,
        "--json",
        "--count",
        "3",
        "--duration",
        "20",
        "HEADING",
    ]);
    let lines = text(&spy.stdout);
    assert!(spy.status.success(), "{lines}{}", text(&spy.stderr));
    let headings = lines
        .lines()
        .filter(|l| l.contains("HEADING") && l.contains("sampler"))
        .count();
    assert_eq!(headings, 3, "three HEADINGs from the sampler:\n{lines}");
}

#[test]
fn a_wrong_ca_and_a_client_of_the_other_kind_are_refused_clearly() {
    let c = certs("wrong");
    let (hub, err) = tls_hub(&c, &[]);
    let (ok, out) = status(&hub.addr, &["--tls-ca", &s(&c.other_ca)]);
    assert!(!ok, "{out}");
    assert!(
        out.contains(&format!(
            "the hub's certificate is not signed by CA {}",
            s(&c.other_ca)
        )),
        "{out}"
    );
    // Plain TCP to a TLS hub: the hub says what it wants.
    let (ok, out) = status(&hub.addr, &[]);
    assert!(!ok, "{out}");
    assert!(
        out.contains("this hub speaks TLS only") && out.contains("--tls-ca"),
        "{out}"
    );
    // Files that are not what they should be are named.
    let (ok, out) = status(&hub.addr, &["--tls-ca", &s(&c.hub.1)]);
    assert!(
        !ok && out.contains("holds no certificate") && out.contains("hub.key"),
        "{out}"
    );
    let junk = c.dir.write("junk.pem", "not a certificate\n");
    let (ok, out) = status(&hub.addr, &["--tls-ca", &s(&junk)]);
    assert!(
        !ok && out.contains("is not PEM") && out.contains("junk.pem"),
        "{out}"
    );
    let missing = c.dir.path("missing.pem");
    let (ok, out) = status(&hub.addr, &["--tls-ca", &s(&missing)]);
    assert!(
        !ok && out.contains("cannot read CA file") && out.contains("missing.pem"),
        "{out}"
    );
    within_secs(5, || err.contains("this hub speaks TLS only"));

    // TLS to a plain hub: the client says the hub is a plaintext one.
    let plain = Hub::start();
    let (ok, out) = status(&plain.addr, &["--tls-ca", &s(&c.ca)]);
    assert!(!ok, "{out}");
    assert!(
        out.contains("the hub does not speak TLS") && out.contains("plaintext hub"),
        "{out}"
    );
    assert!(!out.contains("frame"), "no frame-length talk: {out}");

    // A hub given a key that is not one refuses to start, naming the file.
    let out = oberon(&[
        "hub",
        "--listen",
        "127.0.0.1:0",
        "--tls-cert",
        &s(&c.hub.0),
        "--tls-key",
        &s(&c.hub.0),
    ]);
    assert!(!out.status.success());
    let e = text(&out.stderr);
    assert!(
        e.contains("holds no private key") && e.contains("hub.pem"),
        "{e}"
    );
}

fn within_secs(secs: u64, mut f: impl FnMut() -> bool) {
    let deadline = Instant::now() + Duration::from_secs(secs);
    while !f() {
        assert!(Instant::now() < deadline, "condition not met in {secs} s");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn mutual_tls_needs_a_client_certificate_signed_by_the_client_ca() {
    let c = certs("mtls");
    let client_ca = s(&c.ca);
    let (hub, err) = tls_hub(&c, &["--tls-client-ca", &client_ca]);
    let ca = s(&c.ca);
    let (ok, out) = status(&hub.addr, &["--tls-ca", &ca]);
    assert!(!ok, "{out}");
    assert!(
        out.contains("the hub requires a client certificate") && out.contains("--tls-cert"),
        "{out}"
    );
    let (cert, key) = (s(&c.client.0), s(&c.client.1));
    let (ok, out) = status(
        &hub.addr,
        &["--tls-ca", &ca, "--tls-cert", &cert, "--tls-key", &key],
    );
    assert!(ok && out.contains("CommHub"), "{out}");
    let (cert, key) = (s(&c.stranger.0), s(&c.stranger.1));
    let (ok, out) = status(
        &hub.addr,
        &["--tls-ca", &ca, "--tls-cert", &cert, "--tls-key", &key],
    );
    assert!(!ok, "{out}");
    assert!(
        out.contains("the hub refused this client's certificate") && out.contains("stranger.pem"),
        "{out}"
    );
    within_secs(5, || {
        err.contains("the client presented no certificate")
            && err.contains("the client's certificate is not signed by the client CA")
    });
}

/// A TCP forwarder that records every byte both ways.
async fn recorder(target: String) -> (String, Arc<Mutex<Vec<u8>>>) {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0")
        .await
        .expect("bind");
    let addr = listener.local_addr().expect("addr").to_string();
    let seen = Arc::new(Mutex::new(Vec::new()));
    let store = seen.clone();
    tokio::spawn(async move {
        while let Ok((client, _)) = listener.accept().await {
            let Ok(hub) = tokio::net::TcpStream::connect(&target).await else {
                return;
            };
            let (cr, cw) = client.into_split();
            let (hr, hw) = hub.into_split();
            tokio::spawn(pump(cr, hw, store.clone()));
            tokio::spawn(pump(hr, cw, store.clone()));
        }
    });
    (addr, seen)
}

async fn pump(
    mut from: tokio::net::tcp::OwnedReadHalf,
    mut to: tokio::net::tcp::OwnedWriteHalf,
    seen: Arc<Mutex<Vec<u8>>>,
) {
    let mut buf = vec![0u8; 64 * 1024];
    loop {
        let n = match from.read(&mut buf).await {
            Ok(0) | Err(_) => break,
            Ok(n) => n,
        };
        seen.lock().expect("capture").extend_from_slice(&buf[..n]);
        if to.write_all(&buf[..n]).await.is_err() {
            break;
        }
    }
    let _ = to.shutdown().await;
}

const TOKEN: &str = "tok-5f3a9c-only-the-hub-knows";
const PAYLOAD: &[u8] = b"payload-7d1e-a-known-string";

/// Runs a publisher and a subscriber through the recorder to a hub with a
/// token (TLS or not) and returns every byte of their links.
async fn capture(c: &Certs, tls: bool) -> Vec<u8> {
    let token_file = c.dir.write("token", TOKEN);
    let token_arg = s(&token_file);
    let (cert, key) = (s(&c.hub.0), s(&c.hub.1));
    let mut args = vec!["--listen", "127.0.0.1:0", "--token-file", &token_arg];
    if tls {
        args.extend(["--tls-cert", &cert, "--tls-key", &key]);
    }
    let hub = Hub::start_with(&args);
    let (through, seen) = recorder(hub.addr.clone()).await;
    let opts = |name: &str| {
        Options::new(name, &through)
            .token(Some(TOKEN.into()))
            .tls(tls.then(|| TlsOptions::new(&c.ca)))
    };
    let publisher = Comms::connect(opts("capture-pub"))
        .await
        .expect("publisher");
    let subscriber = Comms::connect(opts("capture-sub"))
        .await
        .expect("subscriber");
    let mut sub = subscriber.subscribe_raw("CAPTURE_TEST");
    sub.ready().await;
    within("the payload through the hub", async {
        loop {
            publisher
                .publish_raw("CAPTURE_TEST", None, 7, PAYLOAD)
                .await
                .expect("publish");
            if let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(200), sub.recv()).await
            {
                assert_eq!(m.expect("raw").payload(), PAYLOAD);
                return;
            }
        }
    })
    .await;
    publisher.close().await;
    subscriber.close().await;
    let bytes = seen.lock().expect("capture").clone();
    bytes
}

fn has(hay: &[u8], needle: &[u8]) -> bool {
    hay.windows(needle.len()).any(|w| w == needle)
}

#[tokio::test]
async fn the_token_and_the_messages_never_appear_in_a_capture_of_a_tls_link() {
    let c = certs("capture");
    // The control: without TLS the capture holds both, so it does see.
    let plain = capture(&c, false).await;
    assert!(
        has(&plain, TOKEN.as_bytes()),
        "the plain capture shows the token"
    );
    assert!(has(&plain, PAYLOAD), "the plain capture shows the payload");
    assert!(has(&plain, b"CAPTURE_TEST"));
    let secret = capture(&c, true).await;
    assert!(
        secret.len() > 1000,
        "the TLS capture holds the link ({} bytes)",
        secret.len()
    );
    assert!(!has(&secret, TOKEN.as_bytes()), "the token is not in clear");
    assert!(!has(&secret, PAYLOAD), "the payload is not in clear");
    assert!(!has(&secret, b"CAPTURE_TEST"), "the name is not in clear");
    assert!(
        !has(&secret, b"capture-pub"),
        "the process name is not in clear"
    );
}

/// A mission of one `command` probe that prints what TLS files it was
/// handed, and sim and sampler, which must join the TLS hub to work.
fn tls_mission(dir: &TempDir, tls_table: &str, tls: &str, extra: &str) -> PathBuf {
    let text = format!(
        "[mission]\nname = \"tls\"\nduration = 3.0\n\n[launch]\nhub = \"127.0.0.1:0\"\nstop_timeout = 1.0\nstart_interval = 0.0\njoin_timeout = 0.0\n\n{extra}\n[{tls_table}]\n{tls}\n\n\
         [[process]]\nname = \"sim\"\nargs = [\"sim\"]\n\n\
         [[process]]\nname = \"sampler\"\nargs = [\"sampler\"]\n\n\
         [[process]]\nname = \"probe\"\ncommand = [\"sh\", \"-c\", \"echo ca=$OBERON_TLS_CA cert=$OBERON_TLS_CERT key=$OBERON_TLS_KEY\"]\nrestart = \"never\"\n"
    );
    dir.write("mission.toml", &text)
}

fn launch(args: &[&str]) -> (bool, String) {
    let mut full = vec!["launch"];
    full.extend_from_slice(args);
    let out = oberon(&full);
    (
        out.status.success(),
        format!("{}{}", text(&out.stdout), text(&out.stderr)),
    )
}

fn routed(out: &str) -> u64 {
    out.lines()
        .find_map(|l| l.strip_prefix("messages routed: "))
        .and_then(|r| r.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0)
}

#[test]
fn a_mission_with_tls_launches_the_suite_and_hands_the_files_to_every_process() {
    let c = certs("mission");
    // Mutual TLS from [launch.tls], paths relative to the mission file.
    let tls = "cert = \"hub.pem\"\nkey = \"hub.key\"\nca = \"ca.pem\"\nclient_ca = \"ca.pem\"\nclient_cert = \"client.pem\"\nclient_key = \"client.key\"";
    let mission = tls_mission(&c.dir, "launch.tls", tls, "");
    let (ok, out) = launch(&[&s(&mission)]);
    assert!(ok, "{out}");
    let dir = std::fs::canonicalize(&c.dir.0).expect("canonical");
    let want = format!(
        "ca={} cert={} key={}",
        s(&dir.join("ca.pem")),
        s(&dir.join("client.pem")),
        s(&dir.join("client.key"))
    );
    assert!(out.contains(&want), "the probe got the files: {out}");
    // sim and sampler talked through the hub, and the launcher's own
    // summary client reached it over mutual TLS.
    assert!(routed(&out) > 20, "messages routed: {out}");

    // The same from a [[machine]] table, run with --only.
    let machine = "[[machine]]\nname = \"vehicle\"\ngroups = [\"vehicle\"]\n";
    let tls = "cert = \"hub.pem\"\nkey = \"hub.key\"\nca = \"ca.pem\"";
    let text = std::fs::read_to_string(tls_mission(&c.dir, "machine.tls", tls, machine))
        .expect("mission")
        .replace("args = [\"sim\"]", "args = [\"sim\"]\ngroup = \"vehicle\"")
        .replace(
            "args = [\"sampler\"]",
            "args = [\"sampler\"]\ngroup = \"vehicle\"",
        )
        .replace(
            "restart = \"never\"",
            "restart = \"never\"\ngroup = \"vehicle\"",
        );
    let mission = c.dir.write("machine.toml", &text);
    let (ok, out) = launch(&[&s(&mission), "--only", "vehicle"]);
    assert!(ok, "{out}");
    assert!(
        out.contains(&format!("ca={} cert= key=", s(&dir.join("ca.pem")))),
        "{out}"
    );
    assert!(routed(&out) > 20, "messages routed: {out}");

    // A bad file is refused at load, naming the mission key.
    let bad = c.dir.write(
        "bad.toml",
        &std::fs::read_to_string(&mission)
            .expect("mission")
            .replace("ca = \"ca.pem\"", "ca = \"hub.key\""),
    );
    let (ok, out) = launch(&[&s(&bad), "--only", "vehicle"]);
    assert!(!ok, "{out}");
    assert!(
        out.contains("machine[0].tls.ca") && out.contains("holds no certificate"),
        "{out}"
    );
}

#[test]
fn a_client_that_never_finishes_the_tls_handshake_is_closed_at_the_deadline() {
    let c = certs("stall");
    let (hub, err) = tls_hub(&c, &[]);
    let opened = Instant::now();
    // Half of them send the start of a TLS record and stop; half nothing.
    let mut stalled: Vec<StdTcp> = (0..20)
        .map(|i| {
            let mut s = StdTcp::connect(&hub.addr).expect("connect");
            if i % 2 == 0 {
                s.write_all(&[0x16, 0x03, 0x01, 0x00]).expect("write");
            }
            s
        })
        .collect();
    // Others are served meanwhile.
    let (ok, out) = status(&hub.addr, &["--tls-ca", &s(&c.ca)]);
    assert!(ok, "{out}");
    assert!(
        opened.elapsed() < Duration::from_secs(4),
        "status was served at once, not after the stalled ones: {:?}",
        opened.elapsed()
    );
    for s in &mut stalled {
        s.set_read_timeout(Some(Duration::from_secs(15)))
            .expect("timeout");
        let mut b = [0u8; 64];
        // Closed: end of stream, or a reset.
        let closed = matches!(s.read(&mut b), Ok(0) | Err(_));
        let at = opened.elapsed();
        assert!(closed, "the stalled connection is closed");
        assert!(
            at >= Duration::from_secs(4) && at < Duration::from_secs(9),
            "closed at the 5 s handshake deadline, not at {at:?}"
        );
    }
    within_secs(5, || err.contains("no TLS handshake within 5 s"));
}

#[test]
fn a_hub_off_loopback_without_tls_warns_that_the_token_travels_in_clear() {
    let c = certs("warn");
    let token = s(&c.dir.write("token", TOKEN));
    let start = |extra: &[&str]| {
        let mut args = vec!["--listen", "0.0.0.0:0", "--token-file", &token];
        args.extend_from_slice(extra);
        let mut hub = Hub::start_with(&args);
        let err = Lines::collect(hub.proc.child.stderr.take().expect("stderr"));
        // A status round trip: the hub is past its start-up logging.
        let port = hub.addr.rsplit(':').next().expect("port").to_owned();
        (hub, err, format!("127.0.0.1:{port}"))
    };
    let (_plain, err, addr) = start(&[]);
    let token_args = ["--token-file", token.as_str()];
    let (ok, out) = status(&addr, &token_args);
    assert!(ok, "{out}");
    within_secs(5, || {
        err.contains("the token and every message travel in clear")
    });
    let (cert, key) = (s(&c.hub.0), s(&c.hub.1));
    let (_tls, err, addr) = start(&["--tls-cert", &cert, "--tls-key", &key]);
    let ca = s(&c.ca);
    let (ok, out) = status(&addr, &["--token-file", &token, "--tls-ca", &ca]);
    assert!(ok, "{out}");
    assert!(!err.contains("travel in clear"), "{}", err.text());
}
