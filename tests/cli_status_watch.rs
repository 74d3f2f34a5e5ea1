//! `oberon status --watch`: live in a real terminal (tmux gives it one, and
//! its capture-pane reads the screen as a user sees it) and as plain tables
//! when the output is a pipe.

mod common;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{Hub, Proc, OBERON};

/// A tmux server of the test's own, killed on drop.
struct Tmux {
    socket: String,
}

impl Tmux {
    fn start(command: &str) -> Tmux {
        common::debian_tool("tmux", &["tmux"]);
        let socket = format!("oberon-test-{}", std::process::id());
        let status = Command::new("tmux")
            .args(["-L", &socket, "new-session", "-d", "-x", "200", "-y", "40"])
            .arg(command)
            .status()
            .expect("tmux must be installed (.ci/run installs it)");
        assert!(status.success(), "tmux new-session failed");
        Tmux { socket }
    }

    fn screen(&self) -> String {
        let out = Command::new("tmux")
            .args(["-L", &self.socket, "capture-pane", "-p"])
            .output()
            .expect("tmux capture-pane");
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    fn keys(&self, keys: &str) {
        let status = Command::new("tmux")
            .args(["-L", &self.socket, "send-keys", keys])
            .status()
            .expect("tmux send-keys");
        assert!(status.success());
    }

    fn alive(&self) -> bool {
        Command::new("tmux")
            .args(["-L", &self.socket, "has-session"])
            .stderr(Stdio::null())
            .status()
            .map(|s| s.success())
            .unwrap_or(false)
    }

    /// Polls the screen until `pred` holds; panics with the last screen.
    fn wait_for(&self, what: &str, pred: impl Fn(&str) -> bool) {
        let deadline = Instant::now() + common::WAIT;
        loop {
            let screen = self.screen();
            if pred(&screen) {
                return;
            }
            assert!(
                Instant::now() < deadline,
                "timed out waiting for {what}; the screen:\n{screen}"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["-L", &self.socket, "kill-server"])
            .stderr(Stdio::null())
            .status();
    }
}

#[tokio::test]
async fn watch_in_a_terminal_shows_processes_and_joins_and_quits_on_q() {
    let hub = Hub::start();
    let _alpha = hub.client("alpha").await;
    // `exec` so that the session ends when oberon does; `; sleep` would hide it.
    let tmux = Tmux::start(&format!("exec {OBERON} status --watch --hub {}", hub.addr));
    tmux.wait_for("the process table with alpha", |s| {
        s.contains("CommHub") && s.contains("alpha") && s.contains("sent/s")
    });
    let _beta = hub.client("beta").await;
    tmux.wait_for("beta's join in the event log and table", |s| {
        s.contains("joined beta") && s.lines().filter(|l| l.contains("beta")).count() >= 2
    });
    tmux.keys("q");
    let deadline = Instant::now() + common::WAIT;
    while tmux.alive() {
        assert!(Instant::now() < deadline, "q did not quit status --watch");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[tokio::test]
async fn watch_into_a_pipe_prints_tables_and_events() {
    let hub = Hub::start();
    let _alpha = hub.client("alpha").await;
    let mut watch = Proc::spawn(&["status", "--watch", "--hub", &hub.addr]);
    let stdout = watch.child.stdout.take().expect("stdout");
    let (tx, rx) = std::sync::mpsc::channel::<String>();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let wait_line = |what: &str, pred: &dyn Fn(&str) -> bool| {
        let deadline = Instant::now() + common::WAIT;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match rx.recv_timeout(left) {
                Ok(line) if pred(&line) => return line,
                Ok(_) => {}
                Err(_) => panic!("timed out waiting for {what}"),
            }
        }
    };
    wait_line("the table header", &|l| l.starts_with("CommHub"));
    wait_line("alpha's row", &|l| l.starts_with("alpha "));
    let _beta = hub.client("beta").await;
    wait_line("beta's join", &|l| l.contains("joined beta from 127.0.0.1"));
    wait_line("beta's row", &|l| l.starts_with("beta "));
    drop(_beta);
    wait_line("beta's leave", &|l| l.contains("left beta"));
}

/// The screen above the event log with every number as `#`: what must be
/// the same before the hub went away and after it came back.
fn shape_above_events(screen: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in screen.lines() {
        if line.contains("joins, leaves and incidents") {
            break;
        }
        let mut shaped = String::new();
        let mut in_number = false;
        for c in line.trim_end().chars() {
            if c.is_ascii_digit() || (in_number && c == '.') {
                if !in_number {
                    shaped.push('#');
                }
                in_number = true;
            } else {
                in_number = false;
                shaped.push(c);
            }
        }
        // Column widths follow the numbers: compare words, not spacing.
        out.push(shaped.split_whitespace().collect::<Vec<_>>().join(" "));
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn watch_stays_whole_across_a_hub_restart() {
    let addr = format!("127.0.0.1:{}", common::free_port());
    let hub = Hub::start_with(&["--listen", &addr]);
    let alpha = oberon_client::Comms::connect(hub.opts("alpha"))
        .await
        .expect("alpha");
    // RUST_LOG=info: the client's reconnect warnings are there to be kept off the screen.
    let tmux = Tmux::start(&format!(
        "RUST_LOG=info exec {OBERON} status --watch --hub {addr}"
    ));
    tmux.wait_for("the table with alpha", |s| {
        s.contains("alpha") && s.contains("frames routed")
    });
    std::thread::sleep(Duration::from_millis(1500));
    let before = tmux.screen();

    drop(hub);
    tmux.wait_for("the lost hub as a state", |s| s.contains("HUB LOST"));
    let lost = tmux.screen();
    assert!(
        !lost.contains("WARN") && !lost.contains("INFO"),
        "no log line crosses the view:\n{lost}"
    );

    let _hub = Hub::start_with(&["--listen", &addr]);
    assert!(alpha.wait_connected(common::WAIT).await, "alpha is back");
    tmux.wait_for("the view back, whole", |s| {
        !s.contains("HUB LOST") && s.contains("alpha") && s.contains("connected to")
    });
    std::thread::sleep(Duration::from_millis(1500));
    let after = tmux.screen();
    assert!(
        !after.contains("WARN") && !after.contains("INFO"),
        "{after}"
    );
    assert_eq!(
        shape_above_events(&before),
        shape_above_events(&after),
        "the view after reconnection is the view before it\nbefore:\n{before}\nafter:\n{after}"
    );
    assert!(
        after.contains("lost the hub") && after.contains("log lines go to"),
        "{after}"
    );
}
