//! End to end: CommHubs bridged through zenoh over TLS, with certificates
//! made by the test (`openssl` command line tool), and zenoh's user/password
//! authentication: the right credentials bridge; a wrong password or a
//! certificate from another CA does not, nothing crosses, and the refused
//! hub says so in its log. `Comms` over zenoh joins with TLS and a user too.

mod common;
mod zenoh_support;

use std::path::Path;
use std::time::Duration;

use common::{free_port, within, Hub};
use oberon_client::{Comms, Options, ZenohAuth, ZenohOptions, ZenohTls};
use oberon_protocol::payloads::{Heading, HEADING};
use zenoh_support::{make_ca, make_leaf, Lines, TempDir};

fn heading(h: f64) -> Heading {
    Heading {
        heading: h,
        sigma: 0.0,
    }
}

fn s(p: &Path) -> String {
    p.display().to_string()
}

/// `oberon hub --zenoh --domain tls-test ARGS...` with its stderr collected.
fn hub(args: &[String]) -> (Hub, Lines) {
    let mut full = vec![
        "--listen".to_owned(),
        "127.0.0.1:0".into(),
        "--zenoh".into(),
        "--domain".into(),
        "tls-test".into(),
        "--zenoh-lease-ms".into(),
        "2000".into(),
    ];
    full.extend_from_slice(args);
    let refs: Vec<&str> = full.iter().map(String::as_str).collect();
    let mut hub = Hub::start_with(&refs);
    let err = Lines::collect(hub.proc.child.stderr.take().expect("stderr"));
    (hub, err)
}

/// A hub listening on zenoh TLS at `port` with `cert`/`key`, accepting the
/// users of `users` when given.
fn listener(port: u16, cert: &Path, key: &Path, users: Option<&Path>) -> (Hub, Lines) {
    let mut args = vec![
        "--zenoh-listen".to_owned(),
        format!("tls/127.0.0.1:{port}"),
        "--zenoh-tls-cert".into(),
        s(cert),
        "--zenoh-tls-key".into(),
        s(key),
    ];
    if let Some(u) = users {
        args.extend(["--zenoh-users-file".into(), s(u)]);
    }
    hub(&args)
}

/// A hub connecting to zenoh TLS at `port`, checking against `ca`, as
/// `user` with the password in `password` when given.
fn connector(port: u16, ca: &Path, user: Option<(&str, &Path)>) -> (Hub, Lines) {
    let mut args = vec![
        "--zenoh-connect".to_owned(),
        format!("tls/127.0.0.1:{port}"),
        "--zenoh-tls-ca".into(),
        s(ca),
    ];
    if let Some((u, p)) = user {
        args.extend([
            "--zenoh-user".into(),
            u.into(),
            "--zenoh-password-file".into(),
            s(p),
        ]);
    }
    hub(&args)
}

const REFUSED: &str = "no zenoh peer reached";

/// Publishes from `publisher` until the refused hub's log says it reached
/// no peer; checks meanwhile that nothing of `source` reached `sub`.
async fn nothing_crosses(
    publisher: &Comms,
    sub: &mut oberon_client::Subscription<Heading>,
    refused_log: &Lines,
) {
    let source = publisher.name().to_owned();
    within("the refused hub to report it reached no peer", async {
        let mut i = 0.0;
        while !refused_log.contains(REFUSED) {
            publisher.publish(&HEADING, &heading(i)).await.expect("pub");
            i += 1.0;
            if let Ok(Some(m)) = tokio::time::timeout(Duration::from_millis(100), sub.recv()).await
            {
                let m = m.expect("typed");
                assert_ne!(
                    m.header.source, source,
                    "a message crossed from a refused hub"
                );
            }
        }
    })
    .await;
    // And a little after the report, still nothing.
    let late = async {
        loop {
            let m = sub.recv().await.expect("open").expect("typed");
            if m.header.source == source {
                return m;
            }
        }
    };
    let got = tokio::time::timeout(Duration::from_millis(500), late).await;
    assert!(
        got.is_err(),
        "a message crossed from a refused hub: {got:?}"
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_hubs_bridge_over_tls_and_another_cas_certificate_is_refused() {
    let dir = TempDir::new("zenoh-tls");
    let ca = make_ca(&dir.0, "ca");
    let (cert, key) = make_leaf(&dir.0, "ca", "a");
    let other_ca = make_ca(&dir.path("other"), "other");
    let port = free_port();
    let (a, _a_log) = listener(port, &cert, &key, None);
    let (b, b_log) = connector(port, &ca, None);
    let pid = a.client("pid").await;
    let mut sub = pid.subscribe(&HEADING);
    sub.ready().await;
    let sampler = b.client("sampler").await;
    let mut from_sampler = pid.subscribe(&HEADING).from("sampler");
    from_sampler.ready().await;
    common::until_heard(&sampler, &mut from_sampler).await;
    for i in 0..20 {
        sampler
            .publish(&HEADING, &heading(i as f64))
            .await
            .expect("pub");
    }
    for i in 0..20 {
        let m = within("a heading over TLS", from_sampler.recv())
            .await
            .expect("open")
            .expect("typed");
        assert_eq!(m.value.heading, i as f64, "FIFO over TLS");
    }
    assert!(!b_log.contains(REFUSED), "{}", b_log.text());

    // A hub that trusts another CA does not accept A's certificate.
    let (c, c_log) = connector(port, &other_ca, None);
    let intruder = c.client("intruder").await;
    while let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(50), sub.recv()).await {}
    nothing_crosses(&intruder, &mut sub, &c_log).await;
    assert!(c_log.contains("tls/127.0.0.1"), "{}", c_log.text());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_right_password_bridges_and_a_wrong_one_does_not() {
    let dir = TempDir::new("zenoh-auth");
    let ca = make_ca(&dir.0, "ca");
    let (cert, key) = make_leaf(&dir.0, "ca", "base");
    let users = dir.write("secrets/users.txt", "vehicle:right-one\nother:x\n");
    let good = dir.write("secrets/good.pwd", "right-one\n");
    let bad = dir.write("secrets/bad.pwd", "wrong-one\n");
    let port = free_port();
    let (base, _base_log) = listener(port, &cert, &key, Some(&users));
    let (vehicle, vehicle_log) = connector(port, &ca, Some(("vehicle", &good)));
    let observer = base.client("observer").await;
    let mut sub = observer.subscribe(&HEADING);
    sub.ready().await;
    let mut from_sampler = observer.subscribe(&HEADING).from("sampler");
    from_sampler.ready().await;
    let sampler = vehicle.client("sampler").await;
    common::until_heard(&sampler, &mut from_sampler).await;
    sampler.publish(&HEADING, &heading(7.0)).await.expect("pub");
    let m = within("a heading with the right password", from_sampler.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(m.value.heading, 7.0);
    assert!(!vehicle_log.contains(REFUSED), "{}", vehicle_log.text());

    // The same user with a wrong password: refused, and nothing crosses.
    let (impostor, impostor_log) = connector(port, &ca, Some(("vehicle", &bad)));
    let intruder = impostor.client("intruder").await;
    while let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(50), sub.recv()).await {}
    nothing_crosses(&intruder, &mut sub, &impostor_log).await;
    assert!(
        impostor_log.contains("user \"vehicle\""),
        "{}",
        impostor_log.text()
    );
    // No password at all: refused as well.
    let (anonymous, anonymous_log) = connector(port, &ca, None);
    let stranger = anonymous.client("stranger").await;
    nothing_crosses(&stranger, &mut sub, &anonymous_log).await;
    // The vehicle's bridge still carries.
    sampler.publish(&HEADING, &heading(8.0)).await.expect("pub");
    let m = within("the vehicle after the refusals", from_sampler.recv())
        .await
        .expect("open")
        .expect("typed");
    assert_eq!(m.value.heading, 8.0);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn comms_over_zenoh_joins_with_tls_and_a_user() {
    let dir = TempDir::new("zenoh-comms-tls");
    let ca = make_ca(&dir.0, "ca");
    let (cert, key) = make_leaf(&dir.0, "ca", "base");
    let users = dir.write("users.txt", "sonar:pw\n");
    let pwd = dir.write("sonar.pwd", "pw\n");
    let port = free_port();
    let (base, _log) = listener(port, &cert, &key, Some(&users));
    let observer = base.client("observer").await;
    let mut sub = observer.subscribe(&HEADING).from("sonar");
    sub.ready().await;
    let mut z = ZenohOptions::new("tls-test");
    z.connect = vec![format!("tls/127.0.0.1:{port}")];
    z.tls = Some(ZenohTls {
        ca: Some(ca.clone()),
        ..ZenohTls::new()
    });
    z.auth = Some(ZenohAuth {
        user: Some("sonar".into()),
        password_file: Some(pwd),
        users_file: None,
    });
    let sonar = Comms::connect(Options::new("sonar", "unused").zenoh(z))
        .await
        .expect("join zenoh over TLS");
    common::until_heard(&sonar, &mut sub).await;

    // A missing file is an error naming it, before anything is opened.
    let mut z = ZenohOptions::new("tls-test");
    z.connect = vec![format!("tls/127.0.0.1:{port}")];
    z.tls = Some(ZenohTls {
        ca: Some(dir.path("nowhere/ca.pem")),
        ..ZenohTls::new()
    });
    let e = Comms::connect(Options::new("sonar2", "unused").zenoh(z))
        .await
        .expect_err("no CA file");
    let e = e.to_string();
    assert!(
        e.contains("nowhere/ca.pem") && e.contains("CA certificate"),
        "{e}"
    );
}

#[test]
fn bad_security_files_stop_the_hub_with_the_file_named() {
    let dir = TempDir::new("zenoh-bad-files");
    let junk = dir.write("junk.pem", "not a certificate\n");
    let users = dir.write("users.txt", "vehicle:ok\nbroken line\n");
    let cases: Vec<(Vec<String>, String)> = vec![
        (
            vec!["--zenoh-tls-ca".into(), s(&dir.path("missing-ca.pem"))],
            "missing-ca.pem: cannot read".into(),
        ),
        (
            vec![
                "--zenoh-listen".into(),
                format!("tls/127.0.0.1:{}", free_port()),
                "--zenoh-tls-cert".into(),
                s(&junk),
                "--zenoh-tls-key".into(),
                s(&junk),
            ],
            "junk.pem: is not a PEM certificate".into(),
        ),
        (
            vec!["--zenoh-users-file".into(), s(&users)],
            "users.txt: line 2: expected user:password".into(),
        ),
        (
            vec![
                "--zenoh-listen".into(),
                format!("tls/127.0.0.1:{}", free_port()),
            ],
            "needs a TLS certificate and key".into(),
        ),
    ];
    for (args, want) in cases {
        let out = std::process::Command::new(common::OBERON)
            .args(["hub", "--listen", "127.0.0.1:0", "--zenoh"])
            .args(&args)
            .output()
            .expect("run oberon hub");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} should fail");
        assert!(err.contains(&want), "{args:?}: want {want:?} in {err}");
    }
    // A password is never taken on the command line.
    let out = std::process::Command::new(common::OBERON)
        .args(["hub", "--zenoh", "--zenoh-password", "x"])
        .output()
        .expect("run oberon hub");
    assert!(!out.status.success());
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn mutual_tls_admits_a_certified_hub_and_refuses_one_without_a_certificate() {
    let dir = TempDir::new("zenoh-mtls");
    let ca = make_ca(&dir.0, "ca");
    let (a_cert, a_key) = make_leaf(&dir.0, "ca", "a");
    let (b_cert, b_key) = make_leaf(&dir.0, "ca", "b");
    let port = free_port();
    let tls = |cert: &Path, key: &Path| {
        vec![
            "--zenoh-tls-ca".to_owned(),
            s(&ca),
            "--zenoh-tls-cert".into(),
            s(cert),
            "--zenoh-tls-key".into(),
            s(key),
            "--zenoh-tls-mtls".into(),
        ]
    };
    let mut a_args = vec!["--zenoh-listen".to_owned(), format!("tls/127.0.0.1:{port}")];
    a_args.extend(tls(&a_cert, &a_key));
    let (a, _a_log) = hub(&a_args);
    let mut b_args = vec![
        "--zenoh-connect".to_owned(),
        format!("tls/127.0.0.1:{port}"),
    ];
    b_args.extend(tls(&b_cert, &b_key));
    let (b, _b_log) = hub(&b_args);
    let observer = a.client("observer").await;
    let mut sub = observer.subscribe(&HEADING);
    sub.ready().await;
    let mut from_sampler = observer.subscribe(&HEADING).from("sampler");
    from_sampler.ready().await;
    let sampler = b.client("sampler").await;
    common::until_heard(&sampler, &mut from_sampler).await;

    // Server-side TLS only: A asks for a client certificate and gets none.
    let (c, c_log) = connector(port, &ca, None);
    let intruder = c.client("intruder").await;
    while let Ok(Some(_)) = tokio::time::timeout(Duration::from_millis(50), sub.recv()).await {}
    nothing_crosses(&intruder, &mut sub, &c_log).await;
}
