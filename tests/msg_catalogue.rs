//! `oberon msg list|show|doc` as a user runs them, and the checked-in
//! message reference (docs/messages.md) kept in step with the catalogue.

use std::process::{Command, Output};

use oberon_protocol::catalogue;
use serde_json::Value;

fn oberon(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_oberon"))
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run oberon")
}

fn ok_stdout(args: &[&str]) -> String {
    let out = oberon(args);
    assert!(
        out.status.success(),
        "oberon {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn msg_list_has_every_message() {
    let doc: Value =
        serde_json::from_str(&ok_stdout(&["msg", "list", "--json"])).expect("one JSON document");
    let rows = doc.as_array().expect("an array");
    let messages = catalogue::messages();
    assert_eq!(rows.len(), messages.len());
    for m in messages {
        let row = rows
            .iter()
            .find(|r| r["name"] == m.name)
            .unwrap_or_else(|| panic!("{} is not listed", m.name));
        assert_eq!(row["type"], m.codec.type_name);
        assert_eq!(row["schema_id"], m.codec.schema);
        assert_eq!(row["version"], m.codec.version);
        assert_eq!(row["rate"], m.rate);
        assert!(!row["publishers"].as_array().expect("publishers").is_empty());
    }
    for name in [
        "HEADING",
        "LANDMARK_OBS",
        "PID_SETPOINT",
        "HUB_STATUS",
        "MAP_ABSOLUTE",
    ] {
        assert!(rows.iter().any(|r| r["name"] == name), "{name}");
    }
    let text = ok_stdout(&["msg", "list"]);
    for m in messages {
        assert!(text.contains(m.name), "{} not in the table", m.name);
    }
}

#[test]
fn msg_show_heading_json_has_the_strict_schema_and_units() {
    let v: Value = serde_json::from_str(&ok_stdout(&["msg", "show", "HEADING", "--json"]))
        .expect("one JSON document");
    assert_eq!(v["name"], "HEADING");
    assert_eq!(v["type"], "Heading");
    assert!(v["schema_id"].as_u64().is_some());
    assert!(!v["rate"].as_str().unwrap_or("").is_empty());
    let fields = v["fields"].as_array().expect("fields");
    for name in ["heading", "sigma"] {
        let f = fields
            .iter()
            .find(|f| f["path"] == name)
            .unwrap_or_else(|| panic!("no field {name}"));
        assert_eq!(f["unit"], "rad", "{f}");
        assert_eq!(f["type"], "number");
        assert!(!f["description"].as_str().unwrap_or("").is_empty());
    }
    let schema = &v["json_schema"];
    assert_eq!(schema["type"], "object");
    assert_eq!(schema["additionalProperties"], false);
    let mut required: Vec<&str> = schema["required"]
        .as_array()
        .expect("required")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    required.sort();
    assert_eq!(required, ["heading", "sigma"]);
    assert_eq!(schema["properties"]["heading"]["unit"], "rad");

    let text = ok_stdout(&["msg", "show", "HEADING"]);
    assert!(text.contains("heading") && text.contains("rad"), "{text}");
    let bad = oberon(&["msg", "show", "HEDING"]);
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("HEADING"));
}

#[test]
fn docs_messages_md_is_up_to_date() {
    let generated = ok_stdout(&["msg", "doc"]);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/messages.md");
    let checked_in = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        generated == checked_in,
        "docs/messages.md is stale: regenerate it with `cargo run -- msg doc > docs/messages.md`"
    );
    for m in catalogue::messages() {
        assert!(generated.contains(&format!("## {}", m.name)), "{}", m.name);
    }
}
