//! The contract: `protocol/catalogue.json` holds, per payload type, its
//! version, schema id and exact binary layout, and the layouts of the
//! header and control frames under the protocol version. A layout that
//! changes without its type's version changing fails here, because every
//! peer and every log that knows the old schema id would misread it.
//!
//! After a deliberate change (a bumped `Payload::VERSION`, or a new type):
//! `OBERON_BLESS=1 cargo test -p oberon-protocol --test catalogue_golden`.

use serde_json::Value;

const GOLDEN_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/catalogue.json");

fn current() -> Value {
    oberon_protocol::catalogue::layout::golden().expect("every type traces")
}

/// What differs between the golden copy and this build, as sentences.
fn differences(golden: &Value, now: &Value) -> Vec<String> {
    let mut out = Vec::new();
    if golden["protocol"] != now["protocol"] {
        out.push(format!(
            "protocol version {} -> {}: regenerate the golden copy",
            golden["protocol"], now["protocol"]
        ));
    } else if golden["wire"] != now["wire"] {
        out.push(
            "the header or control frame layout changed without a protocol version change"
                .to_owned(),
        );
    }
    let empty = serde_json::Map::new();
    let old = golden["types"].as_object().unwrap_or(&empty);
    let new = now["types"].as_object().unwrap_or(&empty);
    for (name, was) in old {
        match new.get(name) {
            None => out.push(format!("{name} was removed: old logs still carry it")),
            Some(is) if is["version"] == was["version"] && is["layout"] != was["layout"] => out
                .push(format!(
                    "{name}: its layout changed but its version is still {}; bump \
                     Payload::VERSION (a new schema id) and bless",
                    is["version"]
                )),
            Some(is) if is != was => out.push(format!(
                "{name}: version {} -> {}: bless the golden copy",
                was["version"], is["version"]
            )),
            Some(_) => {}
        }
    }
    for name in new.keys().filter(|n| !old.contains_key(*n)) {
        out.push(format!("{name} is new: bless the golden copy"));
    }
    out
}

#[test]
fn the_catalogue_matches_its_golden_copy() {
    let now = current();
    if std::env::var_os("OBERON_BLESS").is_some() {
        let text = serde_json::to_string_pretty(&now).expect("json") + "\n";
        std::fs::write(GOLDEN_PATH, text).expect("write the golden copy");
        return;
    }
    let text = std::fs::read_to_string(GOLDEN_PATH).expect("protocol/catalogue.json is checked in");
    let golden: Value = serde_json::from_str(&text).expect("golden copy is JSON");
    let found = differences(&golden, &now);
    assert!(
        found.is_empty(),
        "the message contract changed:\n  {}\n(see the top of this file)",
        found.join("\n  ")
    );
}

/// The check itself can fail: a layout edited under an unchanged version
/// is caught, a version bump is not called an unversioned change.
#[test]
fn an_unversioned_layout_change_is_caught() {
    let golden = current();
    let mut edited = golden.clone();
    let fields = &mut edited["types"]["Heading/v1"]["layout"]["containers"]["Heading"]["STRUCT"];
    fields
        .as_array_mut()
        .expect("Heading is a struct")
        .push(serde_json::json!({"stamp": "U64"}));
    let found = differences(&golden, &edited);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].contains("Heading/v1: its layout changed"),
        "{found:?}"
    );

    edited["types"]["Heading/v1"]["version"] = 2.into();
    let found = differences(&golden, &edited);
    assert!(found[0].contains("version 1 -> 2"), "{found:?}");
}
