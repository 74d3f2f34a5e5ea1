//! Errors that help (issue 19, item 4): a peer that is not a hub is named
//! for what it is, and a refused connection says where the address came
//! from and how to start a hub.

mod common;

use std::io::{Read, Write};
use std::net::TcpListener;
use std::process::{Command, Stdio};

use common::text;

/// A listener that answers every connection with `reply` once it has
/// read the client's first bytes, as a web server does with a bad request.
fn answering(reply: &'static [u8]) -> String {
    let l = TcpListener::bind("127.0.0.1:0").expect("bind");
    let addr = l.local_addr().expect("addr").to_string();
    std::thread::spawn(move || {
        for conn in l.incoming() {
            let Ok(mut c) = conn else { return };
            let mut buf = [0u8; 512];
            let _ = c.read(&mut buf);
            let _ = c.write_all(reply);
        }
    });
    addr
}

fn status(hub: Option<&str>, env: Option<&str>) -> (bool, String) {
    let mut cmd = Command::new(common::OBERON);
    cmd.arg("status")
        .env_remove("OBERON_HUB")
        .stdin(Stdio::null());
    if let Some(h) = hub {
        cmd.args(["--hub", h]);
    }
    if let Some(e) = env {
        cmd.env("OBERON_HUB", e);
    }
    let out = cmd.output().expect("run");
    (out.status.success(), text(&out.stderr))
}

#[test]
fn a_peer_that_is_not_a_hub_is_named() {
    let http =
        answering(b"HTTP/1.1 400 Bad Request\r\ncontent-length: 0\r\nconnection: close\r\n\r\n");
    let (ok, err) = status(Some(&http), None);
    assert!(!ok);
    assert!(
        err.contains(&format!(
            "{http} is not an OberonSuite hub: it answered like an HTTP server"
        )),
        "{err}"
    );
    assert!(
        !err.contains("exceeds"),
        "not a frame length read out of \"HTTP\": {err}"
    );

    // A TLS alert (what a TLS server sends to a plain client).
    let tls = answering(&[0x15, 0x03, 0x03, 0x00, 0x02, 0x02, 0x46]);
    let (_, err) = status(Some(&tls), None);
    assert!(
        err.contains("is not an OberonSuite hub: it answered like a TLS server"),
        "{err}"
    );

    let junk = answering(&[0xde, 0xad, 0xbe, 0xef, 0xde, 0xad, 0xbe, 0xef, 1, 2, 3]);
    let (_, err) = status(Some(&junk), None);
    assert!(
        err.contains("unknown binary data (first bytes de ad be ef"),
        "{err}"
    );
}

#[test]
fn connection_refused_names_the_address_its_origin_and_the_fix() {
    let port = common::free_port();
    let hub = format!("127.0.0.1:{port}");
    let (ok, err) = status(Some(&hub), None);
    assert!(!ok);
    assert!(
        err.contains(&format!("no hub listens on {hub} (from --hub)")),
        "{err}"
    );
    assert!(
        err.contains("oberon hub --listen") && err.contains("oberon launch"),
        "{err}"
    );
    let (_, err) = status(None, Some(&hub));
    assert!(
        err.contains(&format!("no hub listens on {hub} (from OBERON_HUB)")),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
}
