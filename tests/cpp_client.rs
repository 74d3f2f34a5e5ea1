//! The generated C++ types (clients/cpp) are not stale, and the example
//! client built from them with the system compiler exchanges one message
//! each way with the real hub: a Rust HEADING in, a PID_SETPOINT out.

mod common;
mod python_support;

use std::process::{Command, Stdio};
use std::time::Duration;

use common::{within, Hub, Scratch};
use oberon_protocol::payloads::{Heading, PidMode, HEADING, PID_SETPOINT};
use python_support::{assert_generated_up_to_date, REPO};

const GXX: &str = "/usr/bin/g++";

#[test]
fn the_generated_cpp_is_up_to_date() {
    assert_generated_up_to_date("cpp", "clients/cpp", "msg gen cpp clients/cpp");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_cpp_example_exchanges_one_message_each_way_with_the_hub() {
    let scratch = Scratch::new("cpp-client");
    let binary = scratch.path("example_client");
    let build = Command::new(GXX)
        .args(["-std=c++17", "-O0", "-Wall", "-Werror=return-type", "-o"])
        .arg(&binary)
        .arg(format!("{REPO}/clients/cpp/example_client.cpp"))
        .output()
        .expect("run /usr/bin/g++ (apt-get install g++)");
    assert!(
        build.status.success(),
        "g++: {}",
        String::from_utf8_lossy(&build.stderr)
    );

    let hub = Hub::start();
    let rust = hub.client("rust-side").await;
    let mut setpoints = rust.subscribe(&PID_SETPOINT).from("cpp-helm");
    setpoints.ready().await;
    let child = Command::new(&binary)
        .args([hub.addr.as_str(), "cpp-helm", "1"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the example client");
    let heading = Heading {
        heading: 0.625,
        sigma: 0.01,
    };
    // Publish until the C++ side has subscribed and answered.
    let setpoint = within("the C++ PID_SETPOINT", async {
        loop {
            rust.publish(&HEADING, &heading).await.expect("publish");
            let got = tokio::time::timeout(Duration::from_millis(200), setpoints.recv()).await;
            if let Ok(Some(m)) = got {
                return m.expect("a PID_SETPOINT that decodes in Rust");
            }
        }
    })
    .await;
    assert_eq!(setpoint.value.heading, Some(0.625));
    assert_eq!(setpoint.value.mode, Some(PidMode::Manual));
    assert_eq!((setpoint.value.depth, setpoint.value.surge), (None, None));
    let out = tokio::task::block_in_place(|| child.wait_with_output()).expect("wait");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("HEADING 0.625000 rad from rust-side"),
        "{stdout}"
    );
    rust.close().await;
}
