//! The PSD web server's bounds, against a real hub and a real `oberon psd`
//! over plain sockets: a request that drips bytes is cut off by the request
//! deadline (it does not restart on each byte), connections over the limit
//! are closed at once, and the WebSocket's origin check follows the listen
//! address, not the request's own Host header (DNS rebinding).

mod common;
mod psd_support;

use std::io::{ErrorKind, Read, Write};
use std::net::TcpStream;
use std::time::{Duration, Instant};

use common::Hub;
use psd_support::{http_get, PsdProc};
use tokio_tungstenite::tungstenite::client::IntoClientRequest;
use tokio_tungstenite::tungstenite::http::HeaderValue;

/// Whether the server closed `s` within `wait` (EOF or reset), writing one
/// byte every `drip` meanwhile when asked.
fn closed_within(s: &mut TcpStream, wait: Duration, drip: Option<Duration>) -> Option<Duration> {
    let start = Instant::now();
    s.set_read_timeout(Some(drip.unwrap_or(Duration::from_millis(200))))
        .expect("timeout");
    let mut buf = [0u8; 4096];
    while start.elapsed() < wait {
        if drip.is_some() && s.write_all(b"X").is_err() {
            return Some(start.elapsed());
        }
        match s.read(&mut buf) {
            Ok(0) => return Some(start.elapsed()),
            Ok(_) => {} // an error response before the close
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(_) => return Some(start.elapsed()),
        }
    }
    None
}

#[test]
fn a_dripping_request_is_closed_by_the_deadline() {
    let hub = Hub::start();
    let psd = PsdProc::spawn(&[
        "--hub",
        &hub.addr,
        "--listen",
        "127.0.0.1:0",
        "--request-timeout",
        "2",
    ]);
    let mut s = TcpStream::connect(&psd.url.addr).expect("connect");
    write!(s, "GET / HTTP/1.1\r\nHost: {}\r\nX-Drip: ", psd.url.addr).expect("send");
    // One byte each 300 ms: every read makes progress, the request never ends.
    let took = closed_within(
        &mut s,
        Duration::from_secs(12),
        Some(Duration::from_millis(300)),
    )
    .expect("a dripping request still open after 12 s");
    assert!(
        took >= Duration::from_millis(1500) && took < Duration::from_secs(6),
        "closed after {took:?}, want about the 2 s deadline"
    );
    // The display still serves.
    assert_eq!(http_get(&psd.url.addr, "/").0, 200);
}

#[test]
fn connections_over_the_limit_are_refused_and_a_request_still_works() {
    let hub = Hub::start();
    let psd = PsdProc::spawn(&[
        "--hub",
        &hub.addr,
        "--listen",
        "127.0.0.1:0",
        "--max-connections",
        "8",
        "--request-timeout",
        "60",
    ]);
    let mut held: Vec<TcpStream> = (0..8)
        .map(|_| TcpStream::connect(&psd.url.addr).expect("connect"))
        .collect();
    for s in &mut held {
        s.write_all(b"GET / HTTP/1.1\r\n").expect("send");
    }
    std::thread::sleep(Duration::from_millis(500));
    for k in 0..20 {
        let mut s = TcpStream::connect(&psd.url.addr).expect("connect");
        let took = closed_within(&mut s, Duration::from_secs(3), None)
            .unwrap_or_else(|| panic!("connection {} over the limit of 8 was kept open", k + 1));
        assert!(took < Duration::from_secs(2), "closed only after {took:?}");
    }
    // The held ones are still served.
    let mut first = held.remove(0);
    write!(first, "Host: {}\r\nConnection: close\r\n\r\n", psd.url.addr).expect("send");
    let mut text = String::new();
    first
        .set_read_timeout(Some(Duration::from_secs(10)))
        .expect("timeout");
    first.read_to_string(&mut text).expect("response");
    assert!(text.starts_with("HTTP/1.1 200"), "{text:?}");
    drop(first);
    // A place is free again: a normal request works.
    let deadline = Instant::now() + Duration::from_secs(5);
    loop {
        let ok =
            std::panic::catch_unwind(|| http_get(&psd.url.addr, "/").0 == 200).unwrap_or(false);
        if ok {
            break;
        }
        assert!(
            Instant::now() < deadline,
            "no request served after a place was freed"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    drop(held);
}

/// Opens `/ws` with these Origin and Host headers: Ok, or the HTTP status.
async fn ws_with(addr: &str, origin: &str, host: &str) -> Result<(), u16> {
    let mut req = format!("ws://{addr}/ws")
        .into_client_request()
        .expect("request");
    let h = req.headers_mut();
    h.insert("Origin", HeaderValue::from_str(origin).expect("origin"));
    h.insert("Host", HeaderValue::from_str(host).expect("host"));
    match tokio_tungstenite::connect_async(req).await {
        Ok(_) => Ok(()),
        Err(tokio_tungstenite::tungstenite::Error::Http(r)) => Err(r.status().as_u16()),
        Err(e) => panic!("websocket {addr} ({origin}): {e}"),
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_rebinding_origin_is_refused_and_the_listen_origins_accepted() {
    let hub = Hub::start();
    let psd = PsdProc::spawn(&[
        "--hub",
        &hub.addr,
        "--listen",
        "127.0.0.1:0",
        "--allow-origin",
        "http://shore.example:8080",
    ]);
    let addr = psd.url.addr.clone();
    let port = addr.rsplit_once(':').expect("a port").1;
    // DNS rebinding: the page's Origin and the Host header agree, both evil.
    let evil = format!("evil.example:{port}");
    assert_eq!(
        ws_with(&addr, &format!("http://{evil}"), &evil).await,
        Err(403)
    );
    // Right name, wrong port: another local site.
    assert_eq!(
        ws_with(&addr, "http://127.0.0.1:1", "127.0.0.1:1").await,
        Err(403)
    );
    for host in ["127.0.0.1", "localhost", "[::1]"] {
        let origin = format!("http://{host}:{port}");
        assert_eq!(ws_with(&addr, &origin, &addr).await, Ok(()), "{origin}");
    }
    assert_eq!(
        ws_with(&addr, "http://shore.example:8080", &addr).await,
        Ok(()),
        "the allow-list"
    );
}

#[test]
fn bad_limit_flags_are_refused_by_name() {
    for (flag, value) in [
        ("--request-timeout", "inf"),
        ("--request-timeout", "1e300"),
        ("--request-timeout", "0"),
        ("--max-connections", "0"),
    ] {
        let out = std::process::Command::new(common::OBERON)
            .args(["psd", "--listen", "127.0.0.1:0", flag, value])
            .output()
            .expect("run oberon psd");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{flag} {value} was accepted");
        assert!(err.contains(flag), "{flag} {value}: {err}");
    }
}
