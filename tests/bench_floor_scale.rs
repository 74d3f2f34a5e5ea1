//! `oberon bench latency --floor` and `oberon bench scale`: the documents
//! they print and the figure, on tiny runs (the figures themselves are
//! never asserted: this machine is shared).

mod common;

use std::process::Command;

use common::OBERON;

fn oberon(args: &[&str]) -> serde_json::Value {
    let out = Command::new(OBERON)
        .args(args)
        .output()
        .expect("run oberon");
    assert!(
        out.status.success(),
        "oberon {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON document")
}

fn has_cc() -> bool {
    Command::new("cc")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn floor_runs_the_same_ping_pong_through_both_relays_and_prints_the_ratios() {
    let doc = oberon(&[
        "bench",
        "latency",
        "--transport",
        "hub",
        "--floor",
        "--json",
        "--iterations",
        "50",
        "--sizes",
        "100,10000",
    ]);
    let results = doc["results"].as_array().expect("results");
    let mut floors = vec!["hub", "floor"];
    if has_cc() {
        floors.push("floor-c");
    }
    for transport in &floors {
        let rows: Vec<_> = results
            .iter()
            .filter(|r| r["transport"] == *transport)
            .collect();
        assert_eq!(rows.len(), 2, "{transport}: {results:?}");
        for r in rows {
            let (p50, p99) = (
                r["p50_us"].as_f64().expect("a number"),
                r["p99_us"].as_f64().expect("a number"),
            );
            assert!(p50 > 0.0 && p99 >= p50, "{r}");
        }
    }
    let ratios = doc["floor_ratios"].as_array().expect("floor_ratios");
    for transport in &floors[..1] {
        for size in [100, 10000] {
            let r = ratios
                .iter()
                .find(|r| r["transport"] == *transport && r["size_bytes"] == size)
                .unwrap_or_else(|| panic!("no {transport} {size} ratio in {ratios:?}"));
            let p50 = r["p50_over_floor"].as_f64().expect("a number");
            assert!(p50.is_finite() && p50 > 0.0, "{r}");
        }
    }
    if has_cc() {
        assert!(ratios.iter().any(|r| r["transport"] == "floor-c"));
    }
}

#[test]
fn scale_sweeps_each_factor_loses_nothing_and_draws_the_figure() {
    let dir = std::env::temp_dir().join(format!("oberon-scale-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let svg = dir.join("scale.svg");
    let doc = oberon(&[
        "bench",
        "scale",
        "--json",
        "--processes",
        "0,3",
        "--names",
        "10,200",
        "--filters",
        "1,4",
        "--iterations",
        "50",
        "--count",
        "5000",
        "--plot",
        svg.to_str().expect("utf-8 path"),
    ]);
    let rows = doc["scale"].as_array().expect("scale");
    // Two points per sweep; the base point (N=3, K=10, F=1) in each.
    assert_eq!(rows.len(), 6, "{rows:?}");
    for (sweep, key, values) in [
        ("processes", "processes", [0, 3]),
        ("names", "names", [10, 200]),
        ("filters", "filters", [1, 4]),
    ] {
        let got: Vec<u64> = rows
            .iter()
            .filter(|r| r["sweep"] == sweep)
            .map(|r| r[key].as_u64().expect("a count"))
            .collect();
        assert_eq!(got, values, "{sweep}");
    }
    for r in rows {
        assert_eq!(r["lost"], 0, "lossless through one hub: {r}");
        assert!(r["msgs_per_s"].as_f64().expect("a number") > 0.0);
        assert!(r["p99_us"].as_f64().expect("a number") >= r["p50_us"].as_f64().expect("a number"));
    }
    let figure = std::fs::read_to_string(&svg).expect("the figure");
    assert!(figure.contains("<svg") && figure.contains("throughput vs"));
    let _ = std::fs::remove_dir_all(&dir);
}
