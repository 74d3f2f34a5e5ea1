//! End to end: the hub's bounds against hostile clients (issue 16): the
//! handshake's size and fields, subscriptions, status frames that always
//! fit, the whole-frame deadline, connection limits, the queue budget,
//! replay as a grant, and peer text escaped in logs and terminals. Each
//! test drives a real `oberon hub` over real sockets.

mod common;

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use bytes::BytesMut;
use common::{within, Hub, OBERON};
use oberon_client::{Comms, CommsEvent, ConnectError, Options};
use oberon_protocol::control::{Control, Hello, HelloReply};
use oberon_protocol::frame::{split_frame, Frame};
use oberon_protocol::payloads::{
    HubStatus, ThrusterCmd, HUB_PROCESS_LEFT, HUB_STATUS, THRUSTER_CMD,
};
use oberon_protocol::{HeaderRef, Overflow, Payload, RefuseReason};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

fn hello(name: &str) -> Hello {
    Hello {
        name: name.into(),
        version: "test".into(),
        token: None,
        replay: false,
        queue_frames: 1 << 20,
        queue_bytes: 1 << 20,
        overflow: Overflow::DropOldest,
    }
}

fn encoded_hello(hello: &Hello) -> BytesMut {
    let mut out = BytesMut::new();
    hello.encode(&mut out).expect("encode hello");
    out
}

fn encoded(control: &Control) -> BytesMut {
    let mut out = BytesMut::new();
    control.encode(&mut out).expect("encode control");
    out
}

/// Reads one frame (any size) from a raw stream; `None` once closed.
async fn read_frame(stream: &mut TcpStream, buf: &mut BytesMut) -> Option<Frame> {
    loop {
        if let Some(frame) = split_frame(buf, 1 << 30).expect("a valid frame from the hub") {
            return Some(frame);
        }
        match stream.read_buf(buf).await {
            Ok(0) | Err(_) => return None,
            Ok(_) => {}
        }
    }
}

/// Opens a raw connection and sends `bytes` as its hello; the hub's reply.
async fn raw_hello(addr: &str, bytes: &[u8]) -> (TcpStream, Option<HelloReply>) {
    let mut stream = TcpStream::connect(addr).await.expect("connect");
    // The hub may close before taking everything: that is the point.
    let _ = stream.write_all(bytes).await;
    let mut buf = BytesMut::new();
    let reply = within("the hello reply", read_frame(&mut stream, &mut buf))
        .await
        .map(|f| HelloReply::decode(&f).expect("reply decodes"));
    (stream, reply)
}

async fn welcomed(addr: &str, hello: &Hello) -> TcpStream {
    let (stream, reply) = raw_hello(addr, &encoded_hello(hello)).await;
    assert!(
        matches!(reply, Some(HelloReply::Welcome { .. })),
        "{}: {reply:?}",
        hello.name
    );
    stream
}

fn refusal(reply: Option<HelloReply>) -> (RefuseReason, String) {
    match reply {
        Some(HelloReply::Refused { reason, message }) => (reason, message),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

/// Peak resident memory of a process, MiB (VmHWM).
fn peak_rss_mib(pid: u32) -> f64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).expect("proc status");
    let kib: f64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .expect("VmHWM");
    kib / 1024.0
}

/// Everything the hub wrote to stderr, after stopping it.
fn stop_and_read_log(mut hub: Hub) -> String {
    let mut stderr = hub.proc.child.stderr.take().expect("stderr");
    hub.proc.kill9();
    let mut log = String::new();
    stderr.read_to_string(&mut log).expect("read hub stderr");
    log
}

async fn next_status(comms: &Comms) -> HubStatus {
    let mut sub = comms.subscribe(&HUB_STATUS).from("commhub");
    within("a HUB_STATUS", sub.recv())
        .await
        .expect("open")
        .expect("typed")
        .value
}

#[tokio::test]
async fn hello_frames_over_4_kib_are_refused_at_once_and_hold_no_memory() {
    let hub = Hub::start();
    // A length prefix promising 16 MiB, then nothing: refused on the prefix.
    let started = Instant::now();
    let (_s, reply) = raw_hello(&hub.addr, &(16u32 << 20).to_le_bytes()).await;
    let (reason, message) = refusal(reply);
    assert_eq!(reason, RefuseReason::BadHello);
    assert!(message.contains("4096"), "{message}");
    assert!(
        started.elapsed() < Duration::from_secs(2),
        "refused only after {:?}",
        started.elapsed()
    );
    // Twenty hellos of just under the 16 MiB data frame limit each (a
    // version that long) at once: a hub that read them whole held 420 MiB.
    let mut big = hello("bloat");
    big.version = "v".repeat((16 << 20) - 200);
    let bytes = encoded_hello(&big);
    let mut tasks = Vec::new();
    for _ in 0..20 {
        let (addr, bytes) = (hub.addr.clone(), bytes.clone());
        tasks.push(tokio::spawn(async move {
            let mut stream = TcpStream::connect(&addr).await.expect("connect");
            let _ = stream.write_all(&bytes).await;
            let mut rest = Vec::new();
            let _ = stream.read_to_end(&mut rest).await;
        }));
    }
    for t in tasks {
        within("a bloated hello to end", t).await.expect("task");
    }
    let peak = peak_rss_mib(hub.proc.pid());
    eprintln!("hub peak after 20 hellos of 16 MiB: {peak:.1} MiB");
    assert!(peak < 64.0, "the hub peaked at {peak:.0} MiB");
    // And the hub still serves.
    let _ok = hub.client("after").await;
}

#[tokio::test]
async fn versions_too_long_or_with_control_characters_are_refused_and_never_shown() {
    let hub = Hub::start();
    let watch = Command::new(OBERON)
        .args(["status", "--watch", "--hub", &hub.addr])
        .env("RUST_LOG", "warn")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn status --watch");
    let mut watch = common::Proc { child: watch };
    let mut long = hello("longversion");
    long.version = "1".repeat(65);
    let (_s, reply) = raw_hello(&hub.addr, &encoded_hello(&long)).await;
    let (reason, message) = refusal(reply);
    assert_eq!(reason, RefuseReason::BadHello);
    assert!(message.contains("version"), "{message}");

    // Set the window title, clear the screen.
    let mut hostile = hello("hostile");
    hostile.version = "1.0\x1b]0;pwned\x07\x1b[2J".into();
    let (_s, reply) = raw_hello(&hub.addr, &encoded_hello(&hostile)).await;
    assert_eq!(refusal(reply).0, RefuseReason::BadHello);
    // A plain version is still welcome, and shown.
    let mut plain = hello("plain");
    plain.version = "1.0-rc.1+build".into();
    let _plain = welcomed(&hub.addr, &plain).await;

    tokio::time::sleep(Duration::from_millis(2500)).await;
    let mut stdout = watch.child.stdout.take().expect("stdout");
    watch.kill9();
    let mut shown = Vec::new();
    stdout.read_to_end(&mut shown).expect("read watch");
    let shown = String::from_utf8_lossy(&shown);
    assert!(shown.contains("plain"), "the watch saw nothing: {shown}");
    assert!(
        !shown.contains('\x1b'),
        "an escape reached the terminal: {shown:?}"
    );
    assert!(!shown.contains("hostile"), "{shown}");
}

#[tokio::test]
async fn a_newline_in_a_refused_name_cannot_forge_a_log_line() {
    let dir = std::env::temp_dir().join(format!("oberon-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let token_file = dir.join("token");
    std::fs::write(&token_file, "s3cret\n").expect("token");
    let hub = Hub::start_with(&[
        "--listen",
        "127.0.0.1:0",
        "--token-file",
        token_file.to_str().expect("utf-8"),
    ]);
    // Refused for the token before the name is even checked.
    let forged = "x\n2026-12-16T00:00:00.000000Z  INFO commhub: FORGED joined\x1b[2J";
    let (_s, reply) = raw_hello(&hub.addr, &encoded_hello(&hello(forged))).await;
    assert_eq!(refusal(reply).0, RefuseReason::AuthFailed);
    let mut bad = hello(forged);
    bad.token = Some("s3cret".into());
    let (_s, reply) = raw_hello(&hub.addr, &encoded_hello(&bad)).await;
    let (reason, message) = refusal(reply);
    assert_eq!(reason, RefuseReason::BadName);
    assert!(!message.contains('\n'), "{message:?}");
    tokio::time::sleep(Duration::from_millis(200)).await;
    let log = stop_and_read_log(hub);
    let _ = std::fs::remove_dir_all(&dir);
    let refusals: Vec<&str> = log.lines().filter(|l| l.contains("refused")).collect();
    assert_eq!(refusals.len(), 2, "{log}");
    assert!(refusals.iter().all(|l| l.contains("x\\n2026")), "{log}");
    for line in log.lines() {
        assert!(
            !line.starts_with("2026-12-16T00:00:00"),
            "a forged line: {line:?}\n{log}"
        );
    }
    assert!(!log.contains('\x1b'), "{log:?}");
}

/// Subscribes a raw link to `n` distinct 64-character filters; counts the
/// delivery errors the hub answers with.
async fn flood_subscriptions(stream: &mut TcpStream, n: u32) -> usize {
    let mut out = BytesMut::new();
    for id in 0..n {
        let name = format!("{:A<64}", format!("S{id}_"));
        Control::Subscribe {
            id,
            name,
            source: "x".repeat(64),
        }
        .encode(&mut out)
        .expect("encode");
    }
    stream.write_all(&out).await.expect("subscribe");
    let mut buf = BytesMut::new();
    let mut refused = 0;
    let _ = tokio::time::timeout(Duration::from_secs(2), async {
        while let Some(frame) = read_frame(stream, &mut buf).await {
            if let Ok(Control::DeliveryError { reason, .. }) = Control::decode(&frame) {
                assert!(reason.contains("limit of 1024"), "{reason}");
                refused += 1;
            }
        }
    })
    .await;
    refused
}

#[tokio::test]
async fn subscriptions_over_the_limit_are_refused_counted_and_the_status_still_fits() {
    // 1024 filters of 64+64 characters are about 150 KB: over this frame limit.
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--max-frame", "65536"]);
    let viewer = hub.client("viewer").await;
    let mut greedy = welcomed(&hub.addr, &hello("greedy")).await;
    let refused = flood_subscriptions(&mut greedy, 1100).await;
    assert_eq!(refused, 76, "filters past the default 1024 are refused");

    let status = next_status(&viewer).await;
    let row = status
        .processes
        .iter()
        .find(|p| p.name == "greedy")
        .expect("greedy's row");
    assert!(row.subscriptions.len() <= 66, "{}", row.subscriptions.len());
    let sources: Vec<&str> = row
        .subscriptions
        .iter()
        .filter(|s| s.name == "...")
        .map(|s| s.source.as_str())
        .collect();
    assert_eq!(sources, ["960 more not listed", "76 refused (limit)"]);
    assert!(
        status
            .recent_incidents
            .iter()
            .any(|i| i.process == "greedy" && i.reason.contains("refused")),
        "{:?}",
        status.recent_incidents
    );
    // The command-line status reads it too.
    let out = Command::new(OBERON)
        .args(["status", "--json", "--hub", &hub.addr])
        .output()
        .expect("status");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[tokio::test]
async fn a_status_with_more_processes_than_a_frame_holds_says_how_many_it_left_out() {
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--max-frame", "65536"]);
    let viewer = hub.client("viewer").await;
    // Rows of about 300 bytes: 400 of them do not fit in 64 KiB.
    let mut links = Vec::new();
    for i in 0..400 {
        let mut h = hello(&format!("crowd-{i:03}"));
        h.version = "v".repeat(64);
        links.push(welcomed(&hub.addr, &h).await);
    }
    let status = within("a status listing the crowd", async {
        loop {
            let s = next_status(&viewer).await;
            if s.processes.iter().any(|p| p.name == "...") {
                return s;
            }
        }
    })
    .await;
    let marker = status
        .processes
        .iter()
        .find(|p| p.name == "...")
        .expect("marker");
    let listed = status.processes.len() - 1;
    let left_out: usize = marker
        .address
        .split(' ')
        .next()
        .and_then(|n| n.parse().ok())
        .expect("a count");
    // The viewer and the crowd, each listed or counted.
    assert_eq!(listed + left_out, 401, "{}", marker.address);
    assert!(listed > 100, "only {listed} listed");
}

#[tokio::test]
async fn a_frame_dripped_byte_by_byte_is_cut_at_the_frame_deadline() {
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--frame-deadline", "1"]);
    let watcher = hub.client("watcher").await;
    let mut left = watcher.subscribe(&HUB_PROCESS_LEFT);
    left.ready().await;
    let mut dripper = welcomed(&hub.addr, &hello("dripper")).await;
    // A frame of 1 MiB, begun, then a byte every 200 ms: never idle for
    // the 5 s ping timeout, never done.
    dripper
        .write_all(&(1u32 << 20).to_le_bytes())
        .await
        .expect("prefix");
    let started = Instant::now();
    let drip = tokio::spawn(async move {
        while dripper.write_all(&[0]).await.is_ok() {
            tokio::time::sleep(Duration::from_millis(200)).await;
        }
    });
    let gone = within("the dripper to be cut off", async {
        loop {
            let m = left.recv().await.expect("open").expect("typed").value;
            if m.name == "dripper" {
                return m;
            }
        }
    })
    .await;
    assert!(gone.reason.contains("incomplete"), "{:?}", gone.reason);
    assert!(
        started.elapsed() < Duration::from_secs(4),
        "{:?}",
        started.elapsed()
    );
    drip.abort();
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_thousand_idle_clients_are_admitted_and_the_limits_turn_away_the_rest() {
    let hub = Hub::start();
    let mut idle = Vec::new();
    for i in 0..2000 {
        idle.push(welcomed(&hub.addr, &hello(&format!("idle-{i}"))).await);
    }
    let _last = hub.client("one-more").await;
    drop(idle);

    let small = Hub::start_with(&[
        "--listen",
        "127.0.0.1:0",
        "--max-connections",
        "6",
        "--max-handshakes",
        "3",
    ]);
    // Three silent connections fill the handshake places.
    let mut silent = Vec::new();
    for _ in 0..3 {
        silent.push(TcpStream::connect(&small.addr).await.expect("connect"));
    }
    tokio::time::sleep(Duration::from_millis(200)).await;
    let (_s, reply) = raw_hello(&small.addr, &encoded_hello(&hello("fourth"))).await;
    let (_, message) = refusal(reply);
    assert!(message.contains("too many"), "{message}");
    // They time out of the handshake; the places come back.
    drop(silent);
    tokio::time::sleep(Duration::from_millis(300)).await;
    let mut joined = Vec::new();
    for i in 0..6 {
        joined.push(welcomed(&small.addr, &hello(&format!("member-{i}"))).await);
    }
    let (_s, reply) = raw_hello(&small.addr, &encoded_hello(&hello("seventh"))).await;
    assert!(refusal(reply).1.contains("too many"));
    drop(joined);
    tokio::time::sleep(Duration::from_millis(300)).await;
    let _back = welcomed(&small.addr, &hello("back")).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_queue_budget_bounds_memory_across_receivers_and_comes_back() {
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--queue-budget", "67108864"]);
    let publisher = hub.client("sonar").await;
    // Two receivers that ask for 1 GiB queues and never read.
    let mut hogs = Vec::new();
    for name in ["hog-a", "hog-b"] {
        let mut h = hello(name);
        h.queue_bytes = 1 << 30;
        let mut stream = welcomed(&hub.addr, &h).await;
        let subscribe = Control::Subscribe {
            id: 1,
            name: "SONAR_DATA".into(),
            source: "*".into(),
        };
        stream
            .write_all(&encoded(&subscribe))
            .await
            .expect("subscribe");
        hogs.push(stream);
    }
    tokio::time::sleep(Duration::from_millis(300)).await;
    let blob = vec![7u8; 1 << 20];
    for _ in 0..400 {
        publisher
            .publish_raw("SONAR_DATA", None, 1, &blob)
            .await
            .expect("publish");
    }
    let viewer = hub.client("viewer").await;
    let drops = within("the hogs' drops", async {
        loop {
            let s = next_status(&viewer).await;
            let d: u64 = s
                .processes
                .iter()
                .filter(|p| p.name.starts_with("hog"))
                .map(|p| p.drops)
                .sum();
            if d > 0 {
                return d;
            }
        }
    })
    .await;
    assert!(drops > 400, "drops {drops}");
    let peak = peak_rss_mib(hub.proc.pid());
    eprintln!("hub peak with two 1 GiB non-readers, 400 MiB sent, 64 MiB budget: {peak:.1} MiB");
    // 64 MiB of queues, 2 x 16 MiB reader buffers, the runtime: not 800.
    assert!(peak < 200.0, "the hub peaked at {peak:.0} MiB");

    // Once the hogs leave, their share of the budget is back: a reader
    // gets every frame.
    drop(hogs);
    tokio::time::sleep(Duration::from_millis(500)).await;
    let reader = Comms::connect(hub.opts("reader").queue(1 << 20, 1 << 30))
        .await
        .expect("connect");
    let mut sub = reader.subscribe_raw("SONAR_DATA");
    sub.ready().await;
    for _ in 0..60 {
        publisher
            .publish_raw("SONAR_DATA", None, 1, &blob)
            .await
            .expect("publish");
    }
    for i in 0..60 {
        within("a frame for the reader", sub.recv())
            .await
            .expect("open")
            .unwrap_or_else(|e| panic!("frame {i}: {e}"));
    }
    assert_eq!(reader.dropped(), 0);
}

#[tokio::test]
async fn with_a_token_replay_is_refused_unless_the_hub_grants_it() {
    let dir = std::env::temp_dir().join(format!("oberon-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let token_file = dir.join("token");
    std::fs::write(&token_file, "s3cret\n").expect("token");
    let token = token_file.to_str().expect("utf-8");
    let opts = |hub: &Hub, name: &str| {
        Options::new(name, &hub.addr)
            .token(Some("s3cret".into()))
            .reconnect(false)
    };

    let strict = Hub::start_with(&["--listen", "127.0.0.1:0", "--token-file", token]);
    match Comms::connect(opts(&strict, "player").replay(true)).await {
        Err(ConnectError::Refused {
            reason, message, ..
        }) => {
            assert_eq!(reason, RefuseReason::AuthFailed);
            assert!(message.contains("--replay"), "{message}");
        }
        other => panic!("replay must be refused: {other:?}"),
    }
    assert!(Comms::connect(opts(&strict, "plain")).await.is_ok());

    let granted = Hub::start_with(&[
        "--listen",
        "127.0.0.1:0",
        "--token-file",
        token,
        "--replay",
        "on",
    ]);
    let player = Comms::connect(opts(&granted, "player").replay(true)).await;
    assert!(player.is_ok(), "{player:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Sends a THRUSTER_CMD as `source` from `from`; `Ok` if `to` got it.
async fn forge(
    from: &Comms,
    to: &mut oberon_client::Subscription<ThrusterCmd>,
    source: &str,
    seq: u64,
) -> Result<(), String> {
    let cmd = ThrusterCmd::default();
    let payload = oberon_protocol::codec::encode_to_vec(&cmd, "test").expect("encode");
    let header = HeaderRef {
        name: "THRUSTER_CMD",
        source,
        dest: None,
        seq,
        stamp: 1,
        schema: ThrusterCmd::SCHEMA,
    };
    let mut events = from.events();
    from.send_with_header(&header, &payload)
        .await
        .expect("queued");
    tokio::select! {
        m = to.recv() => {
            let m = m.expect("open").expect("typed");
            assert_eq!(m.header.source, source);
            Ok(())
        }
        e = async {
            loop {
                if let Ok(CommsEvent::DeliveryError { seq: s, reason, .. }) = events.recv().await {
                    if s == seq {
                        return reason;
                    }
                }
            }
        } => Err(e),
        _ = tokio::time::sleep(common::WAIT) => panic!("neither delivered nor refused"),
    }
}

#[tokio::test]
async fn a_replaying_client_may_not_publish_as_a_live_process_unless_the_hub_allows_it() {
    let hub = Hub::start_with(&["--listen", "127.0.0.1:0", "--replay", "on"]);
    let _pid = hub.client("pid").await;
    let thrusters = hub.client("thrusters").await;
    let mut sub = thrusters.subscribe(&THRUSTER_CMD);
    sub.ready().await;
    let player = Comms::connect(hub.opts("player").replay(true))
        .await
        .expect("replay granted");
    match forge(&player, &mut sub, "pid", 7).await {
        Err(reason) => assert!(reason.contains("live"), "{reason}"),
        Ok(()) => panic!("a frame as the live pid was delivered"),
    }
    forge(&player, &mut sub, "pid-replayed", 8)
        .await
        .expect("a source not live is replayed");

    // The default on loopback without a token keeps `oberon play --force`.
    let open = Hub::start();
    let _pid = open.client("pid").await;
    let thrusters = open.client("thrusters").await;
    let mut sub = thrusters.subscribe(&THRUSTER_CMD);
    sub.ready().await;
    let player = Comms::connect(open.opts("player").replay(true))
        .await
        .expect("replay granted");
    forge(&player, &mut sub, "pid", 9)
        .await
        .expect("--replay live by default on an open loopback hub");
}

/// A hub bridged to zenoh on loopback with `--replay on`.
fn bridged_strict_hub(listen: Option<u16>, connect: Option<u16>) -> Hub {
    let mut args: Vec<String> = [
        "--listen",
        "127.0.0.1:0",
        "--replay",
        "on",
        "--zenoh",
        "--domain",
        "limits",
    ]
    .map(String::from)
    .to_vec();
    if let Some(port) = listen {
        args.extend(["--zenoh-listen".into(), format!("tcp/127.0.0.1:{port}")]);
    }
    if let Some(port) = connect {
        args.extend(["--zenoh-connect".into(), format!("tcp/127.0.0.1:{port}")]);
    }
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    Hub::start_with(&refs)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_zenoh_bridge_is_no_replay_and_carries_the_other_sides_processes() {
    let port = common::free_port();
    let a = bridged_strict_hub(Some(port), None);
    let b = bridged_strict_hub(None, Some(port));
    let pid = a.client("pid").await;
    let thrusters = b.client("thrusters").await;
    let mut sub = thrusters.subscribe(&THRUSTER_CMD).from("pid");
    sub.ready().await;
    // "pid" is live on B's zenoh side, and its frames come through once
    // the bridge has declared it.
    let m = within("a bridged THRUSTER_CMD", async {
        loop {
            pid.publish(&THRUSTER_CMD, &ThrusterCmd::default())
                .await
                .expect("publish");
            if let Ok(m) = tokio::time::timeout(Duration::from_millis(200), sub.recv()).await {
                return m.expect("open").expect("typed");
            }
        }
    })
    .await;
    assert_eq!(m.header.source, "pid");
}
