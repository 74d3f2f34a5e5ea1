//! The Python package on the live bus against the real hub and Rust
//! peers, blocking and asyncio alike: typed receive through name and source
//! globs, publish, point to point, DeliveryError, an unknown schema raw with
//! its header, Dropped while it is stopped, reconnection after the hub's
//! restart; a malformed frame from a hub closes the link with an error
//! naming it; TLS with the right CA and not with a wrong one.

mod common;
mod python_support;

use std::process::Command;
use std::time::Duration;

use common::{free_port, within, Hub, Scratch};
use oberon_protocol::payloads::{Heading, PidAxis, SonarPing, HEADING, PID_GAINS, SONAR_PING};
use oberon_protocol::Topic;
use python_support::{python, Driven};

const PY_NOTE: Topic<String> = Topic::new("PY_NOTE");

/// `kill -SIG PID` (no unsafe code for libc::kill).
fn signal(pid: u32, sig: &str) {
    let status = Command::new("kill")
        .arg(format!("-{sig}"))
        .arg(pid.to_string())
        .status()
        .expect("kill");
    assert!(status.success(), "kill -{sig} {pid}");
}

async fn the_python_client_on_a_live_hub(mode: &str) {
    let port = free_port();
    let addr = format!("127.0.0.1:{port}");
    // A long ping timeout: a stopped process must lose frames, not its link.
    let hub_args = ["--listen", &addr, "--ping-timeout", "30"];
    let mut hub = Hub::start_with(&hub_args);
    let rust = hub.client("rust-pub").await;
    let other = hub.client("other").await;
    let mut gains = rust.subscribe(&PID_GAINS).from("py-bus");
    let mut notes = rust.subscribe(&PY_NOTE).from("py-bus");
    gains.ready().await;
    notes.ready().await;

    let mut py = Driven::spawn("client_bus.py", &[mode, &addr]);
    tokio::task::block_in_place(|| py.expect_line("READY", Duration::from_secs(20)));
    let filtered = Heading {
        heading: 9.0,
        sigma: 9.0,
    };
    other.publish(&HEADING, &filtered).await.expect("publish");
    let wanted = Heading {
        heading: 0.25,
        sigma: 0.01,
    };
    rust.publish(&HEADING, &wanted).await.expect("publish");

    // What Python sent decodes in Rust, typed.
    let g = within("PID_GAINS from Python", gains.recv())
        .await
        .expect("stream")
        .expect("typed");
    assert_eq!(g.value.axis, PidAxis::Depth);
    assert_eq!((g.value.kp, g.value.ki, g.value.kd), (1.5, 0.25, 0.125));
    let n = within("PY_NOTE from Python", notes.recv())
        .await
        .expect("stream")
        .expect("typed");
    assert_eq!(n.value, "hello from python");
    assert_eq!(n.header.dest.as_deref(), Some("rust-pub"));
    tokio::task::block_in_place(|| py.expect_line("SENT", Duration::from_secs(20)));

    // Stop the Python process, flood it past its 16-frame queue, resume.
    let pid = py.child.id();
    signal(pid, "STOP");
    // 8 MB: more than the socket buffers hold (Python asks for a 64 KiB
    // receive buffer; the hub's send buffer is at most 4 MiB).
    for i in 0..2_000u32 {
        let ping = SonarPing {
            bearing: f64::from(i),
            max_range: 30.0,
            bins: vec![7; 4000],
        };
        rust.publish(&SONAR_PING, &ping).await.expect("flood");
    }
    assert!(rust.barrier(Duration::from_secs(10)).await, "barrier");
    signal(pid, "CONT");
    py.send("GO");
    let dropped =
        tokio::task::block_in_place(|| py.expect_line("DROPPED", Duration::from_secs(30)));
    let count: u64 = dropped[8..].trim().parse().expect("count");
    assert!(count > 0, "{dropped}");

    // Restart the hub on the same address; Python comes back by itself.
    rust.close().await;
    other.close().await;
    hub.proc.kill9();
    let hub = Hub::start_with(&hub_args);
    let again = hub.client("rust-pub2").await;
    let after = Heading {
        heading: 0.5,
        sigma: 0.0,
    };
    let mut reconnected = None;
    // 60 s, as long as the script waits: a loaded machine is slow to restart a hub
    for _ in 0..600 {
        again.publish(&HEADING, &after).await.expect("publish");
        reconnected =
            tokio::task::block_in_place(|| py.try_line("RECONNECTED", Duration::from_millis(100)));
        if reconnected.is_some() {
            break;
        }
    }
    assert!(
        reconnected.is_some(),
        "Python did not reconnect; its stderr:\n{}",
        py.stderr()
    );
    tokio::task::block_in_place(|| py.wait_success(Duration::from_secs(10)));
    again.close().await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_blocking_python_client_on_a_live_hub() {
    the_python_client_on_a_live_hub("blocking").await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_asyncio_python_client_on_a_live_hub() {
    the_python_client_on_a_live_hub("asyncio").await;
}

/// The stdout of a script that must succeed.
fn python_output(cmd: &mut Command) -> String {
    let out = cmd.output().expect("python3");
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

#[test]
fn a_malformed_frame_from_the_hub_closes_the_link_with_an_error_naming_it() {
    let text = python_output(&mut python("client_bad_hub.py", &[]));
    for case in [
        "length",
        "overrun",
        "header",
        "control",
        "refused",
        "mid-frame",
    ] {
        assert!(
            text.contains(&format!("ok {case}:")),
            "{case} missing: {text}"
        );
    }
}

/// A CA, a hub certificate for 127.0.0.1 and a client certificate (CN
/// py-tls), their files named PREFIX{ca,hub,client}.{pem,key}, made with
/// the openssl CLI.
fn certificates(dir: &Scratch, prefix: &str) {
    common::debian_tool("openssl", &["openssl"]);
    let run = |args: &[&str]| {
        let out = Command::new("openssl")
            .args(args)
            .current_dir(&dir.0)
            .output()
            .expect("openssl");
        assert!(
            out.status.success(),
            "openssl {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let ca_key = format!("{prefix}ca.key");
    let ca = format!("{prefix}ca.pem");
    run(&[
        "req",
        "-x509",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-days",
        "2",
        "-subj",
        "/CN=oberon test CA",
        "-keyout",
        &ca_key,
        "-out",
        &ca,
    ]);
    let (hub_key, hub_csr, hub) = (
        format!("{prefix}hub.key"),
        format!("{prefix}hub.csr"),
        format!("{prefix}hub.pem"),
    );
    std::fs::write(dir.path("ext.cnf"), "subjectAltName=IP:127.0.0.1\n").expect("ext");
    run(&[
        "req",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-subj",
        "/CN=127.0.0.1",
        "-keyout",
        &hub_key,
        "-out",
        &hub_csr,
    ]);
    run(&[
        "x509",
        "-req",
        "-in",
        &hub_csr,
        "-CA",
        &ca,
        "-CAkey",
        &ca_key,
        "-CAcreateserial",
        "-days",
        "2",
        "-extfile",
        "ext.cnf",
        "-out",
        &hub,
    ]);
    let client_key = format!("{prefix}client.key");
    let client_csr = format!("{prefix}client.csr");
    let client = format!("{prefix}client.pem");
    run(&[
        "req",
        "-newkey",
        "rsa:2048",
        "-nodes",
        "-subj",
        "/CN=py-tls",
        "-keyout",
        &client_key,
        "-out",
        &client_csr,
    ]);
    run(&[
        "x509",
        "-req",
        "-in",
        &client_csr,
        "-CA",
        &ca,
        "-CAkey",
        &ca_key,
        "-CAcreateserial",
        "-days",
        "2",
        "-out",
        &client,
    ]);
}

#[test]
fn the_python_tls_client_against_a_mutual_tls_listener() {
    let dir = Scratch::new("python-tls-listener");
    certificates(&dir, "");
    certificates(&dir, "wrong-");
    let text = python_output(&mut python(
        "client_tls_listener.py",
        &[dir.0.to_str().expect("utf-8")],
    ));
    assert!(text.contains("mutual: joined (hub tls listener)"), "{text}");
    assert!(
        text.contains("wrong-ca: refused") && text.contains("CERTIFICATE_VERIFY_FAILED"),
        "{text}"
    );
    assert!(text.contains("no-client-cert: refused"), "{text}");
    assert!(
        text.contains("'commonName', 'py-tls'"),
        "the listener saw the client's certificate: {text}"
    );
}

#[test]
fn the_python_client_over_tls_connects_with_the_right_ca_only() {
    let dir = Scratch::new("python-tls");
    certificates(&dir, "");
    certificates(&dir, "wrong-");
    let path = |n: &str| dir.path(n).to_str().expect("utf-8").to_owned();
    let hub = Hub::start_with(&[
        "--listen",
        "127.0.0.1:0",
        "--tls-cert",
        &path("hub.pem"),
        "--tls-key",
        &path("hub.key"),
    ]);
    let text = python_output(&mut python(
        "client_tls.py",
        &[&hub.addr, &path("ca.pem"), &path("wrong-ca.pem")],
    ));
    assert!(text.contains("right CA: joined"), "{text}");
    assert!(text.contains("wrong CA: refused"), "{text}");
    drop(hub);
}
