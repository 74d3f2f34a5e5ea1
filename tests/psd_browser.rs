//! The PSD in a real browser: `oberon launch missions/test-psd.toml` runs
//! the hub, the vehicle processes, the sonar, the mapper and the PSD; the
//! launcher's output shows the PSD's URL; headless Chromium (Debian's
//! package) opens it and is driven through the DevTools Protocol.
//! CDP over a WebSocket rather than chromedriver: one WebSocket client
//! (the same tungstenite the PSD's axum uses) does both this and the
//! PSD's own socket tests, and no second server process or version
//! pairing with chromedriver is needed.

mod common;
mod psd_support;
mod suite_support;

use std::f64::consts::FRAC_PI_2;
use std::time::Duration;

use oberon_client::{Comms, Options};
use oberon_protocol::payloads::{PidMode, PID_SETPOINT, PID_STATUS};
use psd_support::{base64_decode, Cdp, Chromium, PsdUrl};
use suite_support::{mission, Launch};

const WIDTH: u32 = 1600;
const HEIGHT: u32 = 1900;
const PAGE_WAIT: Duration = Duration::from_secs(90);

fn png_size(png: &[u8]) -> (u32, u32) {
    assert!(
        png.len() > 33 && png.starts_with(b"\x89PNG\r\n\x1a\n") && &png[12..16] == b"IHDR",
        "not a PNG"
    );
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&png[16..20]), be(&png[20..24]))
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_page_shows_the_suite_and_steers_the_vehicle() {
    common::debian_tool("chromium", &["chromium", "chromium-driver"]);
    let browser = Chromium::start(WIDTH, HEIGHT);
    let mut l = Launch::start(&[&mission("test-psd.toml"), "--duration", "300"]);
    l.wait_hub();
    // Item 2: the launcher's output carries the PSD's URL.
    let line = l.wait_line("the PSD's URL", Duration::from_secs(60), |l| {
        l.contains("psd | psd: open http://127.0.0.1:")
    });
    let psd = PsdUrl::parse(&line);

    // A process of our own watches what the page makes the PSD send.
    let watcher = Comms::connect(Options::new("psd-test-watch", &l.hub))
        .await
        .expect("connect the watcher");
    let mut setpoints = watcher.subscribe(&PID_SETPOINT);
    setpoints.ready().await;
    let mut status = watcher.subscribe(&PID_STATUS).from("pid");
    status.ready().await;

    let mut cdp = Cdp::connect(&browser.endpoint).await;
    cdp.open(&psd.url, WIDTH, HEIGHT).await;

    // The hub's window lists the processes.
    let listed = cdp
        .wait_for(
            "the status table to list sim, sampler, vsi, pid",
            PAGE_WAIT,
            "document.getElementById('hub-table').dataset.processes",
            |v| {
                let names: Vec<&str> = v.as_str().unwrap_or("").split(',').collect();
                ["sim", "sampler", "vsi", "pid", "psd"]
                    .iter()
                    .all(|p| names.contains(p))
            },
        )
        .await;
    let rows = cdp
        .eval("document.querySelectorAll('#hub-table tbody tr').length")
        .await;
    assert!(rows.as_u64().unwrap_or(0) >= 5, "{listed} / {rows} rows");

    // The heading plot has points, and the sonar image bearings.
    cdp.wait_for(
        "heading points in the plot",
        PAGE_WAIT,
        "Number(document.getElementById('plot-heading').dataset.points)",
        |v| v.as_f64().unwrap_or(0.0) > 10.0,
    )
    .await;
    cdp.wait_for(
        "sonar bearings in the image",
        PAGE_WAIT,
        "Number(document.getElementById('sonar').dataset.rows)",
        |v| v.as_f64().unwrap_or(0.0) > 0.0,
    )
    .await;
    assert_eq!(
        cdp.eval("document.getElementById('auth').textContent")
            .await
            .as_str(),
        Some("controls enabled"),
        "the URL's token enables the controls"
    );

    // Set the heading to 90 degrees as an operator would: click into the
    // field, type, click the button.
    cdp.type_into("sp-heading", "90").await;
    cdp.click("sp-heading-send").await;
    let sent = within("a PID_SETPOINT from the psd", async {
        loop {
            let m = setpoints
                .recv()
                .await
                .expect("subscription open")
                .expect("typed");
            if m.header.source == "psd" {
                return m.value;
            }
        }
    })
    .await;
    let heading = sent.heading.expect("a heading set point");
    assert!(
        (heading - FRAC_PI_2).abs() < 1e-9,
        "heading {heading} rad, want pi/2"
    );
    assert_eq!(sent.depth, None, "only the heading was set");
    let msg = cdp
        .wait_for(
            "the page to confirm",
            PAGE_WAIT,
            "[document.getElementById('control-msg').dataset.ok, document.getElementById('control-msg').textContent]",
            |v| v[0] == "true",
        )
        .await;
    assert!(
        msg[1].as_str().unwrap_or("").contains("heading 90.0 deg"),
        "{msg}"
    );
    // And the pid took it: manual mode, heading set point pi/2.
    within("the pid to apply the set point", async {
        loop {
            let s = status.recv().await.expect("open").expect("typed").value;
            if s.mode == PidMode::Manual && (s.heading_setpoint - FRAC_PI_2).abs() < 1e-9 {
                return;
            }
        }
    })
    .await;

    // Let the sweep fill some more of the image, then keep a screenshot.
    cdp.wait_for(
        "the set point in the heading plot",
        PAGE_WAIT,
        "(() => { const s = document.getElementById('now-heading').textContent; return s; })()",
        |v| v.as_str().unwrap_or("").contains("now 90.0"),
    )
    .await;
    // A full sweep in the sonar image makes a more telling picture.
    cdp.wait_for(
        "a full sonar sweep",
        PAGE_WAIT,
        "Number(document.getElementById('sonar').dataset.rows)",
        |v| v.as_f64().unwrap_or(0.0) >= 390.0,
    )
    .await;
    let shot = cdp
        .call(
            "Page.captureScreenshot",
            serde_json::json!({ "format": "png" }),
        )
        .await;
    let png = base64_decode(shot["data"].as_str().expect("screenshot data"));
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("psd-screenshot.png");
    std::fs::write(&path, &png).expect("write the screenshot");
    let (w, h) = png_size(&png);
    assert_eq!((w, h), (WIDTH, HEIGHT), "{}", path.display());
    // A blank or error page compresses to a few kB; the display is busy.
    assert!(
        png.len() > 100_000,
        "screenshot {} is only {} bytes",
        path.display(),
        png.len()
    );
    eprintln!("screenshot: {} ({} bytes)", path.display(), png.len());

    let errors = cdp
        .eval("[document.body.dataset.errors, document.body.dataset.lastError || '']")
        .await;
    assert_eq!(errors[0], "0", "the page's scripts failed: {errors}");

    // Without the token the page is a viewer: a control is refused by the
    // display and the page says why.
    let bare = format!("http://{}/", psd.addr);
    cdp.call("Page.navigate", serde_json::json!({ "url": bare }))
        .await;
    cdp.wait_for(
        "the page to say it is view only",
        PAGE_WAIT,
        "document.readyState === 'complete' && document.getElementById('auth').textContent",
        |v| v.as_str().is_some_and(|s| s.starts_with("view only")),
    )
    .await;
    cdp.type_into("sp-heading", "45").await;
    cdp.click("sp-heading-send").await;
    let refused = cdp
        .wait_for(
            "the refusal on the page",
            PAGE_WAIT,
            "[document.getElementById('control-msg').dataset.ok, document.getElementById('control-msg').textContent]",
            |v| v[0] == "false",
        )
        .await;
    assert!(
        refused[1]
            .as_str()
            .unwrap_or("")
            .contains("control refused: wrong or missing token"),
        "{refused}"
    );
    // Nothing reached the bus: a barrier later, no PID_SETPOINT of 45 deg.
    assert!(watcher.barrier(Duration::from_secs(10)).await);
    while let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(500), setpoints.recv()).await
    {
        let m = m.expect("typed");
        assert!(
            m.value.heading.is_none_or(|h| (h - FRAC_PI_2).abs() < 1e-9),
            "a refused control went out: {m:?}"
        );
    }
}

async fn within<F: std::future::Future>(what: &str, f: F) -> F::Output {
    tokio::time::timeout(Duration::from_secs(30), f)
        .await
        .unwrap_or_else(|_| panic!("timed out waiting for {what}"))
}
