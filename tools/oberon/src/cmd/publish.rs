//! `oberon pub NAME FIELD=VALUE...`: send one message from the shell.
//! A known name is encoded as its payload type, each value typed by the
//! catalogue's schema (numbers with a unit suffix, `heading=90deg`,
//! converted into the field's unit); an unknown field, a missing required
//! one or a wrong type is an error naming it. An unknown name is an error
//! unless `--raw` sends it as a KeyValues record. Any refusal, here or
//! reported back by the hub, exits non-zero.

use std::time::Duration;

use anyhow::{bail, Context};
use clap::Args;
use oberon_client::{Comms, CommsEvent};
use oberon_protocol::catalogue::{self, schema, schema::FieldDoc};
use oberon_protocol::payloads::KeyValues;
use oberon_protocol::{codec, names, units, Payload};
use serde_json::{json, Value};

use super::client_args::ClientArgs;

#[derive(Debug, Args)]
pub struct PubArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Message name, such as PID_SETPOINT.
    pub name: String,
    /// Fields as FIELD=VALUE, typed by the message's schema (`oberon msg
    /// show NAME`): a number takes a unit suffix (heading=90deg,
    /// depth=50cm), a bare one is in the field's unit; strings as given;
    /// arrays and records as JSON; `null` for an optional field. Dotted
    /// fields (output.port=0.5) build nested records.
    pub fields: Vec<String>,
    /// Send a name outside the catalogue as a generic KeyValues record.
    #[arg(long)]
    pub raw: bool,
    /// Send point to point to this process instead of broadcasting.
    #[arg(long)]
    pub to: Option<String>,
    /// Process name to send as (default pub-<pid>).
    #[arg(long = "as")]
    pub as_name: Option<String>,
}

/// Splits `FIELD=VALUE` pairs; errors name the bad argument.
pub fn parse_fields(fields: &[String]) -> anyhow::Result<Vec<(String, String)>> {
    fields
        .iter()
        .map(|f| match f.split_once('=') {
            Some((k, v)) if !k.is_empty() => Ok((k.to_owned(), v.to_owned())),
            _ => bail!("bad field {f:?}: expected FIELD=VALUE"),
        })
        .collect()
}

/// JSON types a schema field may have besides an enum's values.
const JSON_TYPES: &[&str] = &[
    "number", "integer", "string", "boolean", "array", "object", "any", "null",
];

/// One value typed by its field: a number in the field's unit (suffixes
/// converted), an integer, a boolean, one of an enum's values, a string
/// as given, JSON for arrays and records; `null` where the field is nullable.
fn field_value(name: &str, field: &FieldDoc, raw: &str) -> anyhow::Result<Value> {
    let alternatives: Vec<&str> = field.ty.split('|').collect();
    let key = &field.path;
    if raw == "null" && alternatives.contains(&"null") {
        return Ok(Value::Null);
    }
    let wrong = |what: &str| anyhow::anyhow!("{name}: field {key} takes {what}, not {raw:?}");
    if !alternatives.iter().all(|t| JSON_TYPES.contains(t)) {
        let values: Vec<&str> = alternatives.into_iter().filter(|t| *t != "null").collect();
        return if values.contains(&raw) {
            Ok(Value::String(raw.to_owned()))
        } else {
            Err(wrong(&format!("one of {}", values.join(", "))))
        };
    }
    match alternatives.iter().find(|t| **t != "null").copied() {
        Some("number") => {
            let unit = field.unit.as_deref().unwrap_or("1");
            let v = units::parse_quantity(raw, unit)
                .map_err(|e| anyhow::anyhow!("{name}: field {key} (in {unit}): {e}"))?;
            Ok(json!(v))
        }
        Some("integer") => raw
            .parse::<i64>()
            .map(|v| json!(v))
            .or_else(|_| raw.parse::<u64>().map(|v| json!(v)))
            .map_err(|_| wrong("an integer")),
        Some("boolean") => match raw {
            "true" => Ok(Value::Bool(true)),
            "false" => Ok(Value::Bool(false)),
            _ => Err(wrong("true or false")),
        },
        Some("string") => Ok(Value::String(raw.to_owned())),
        Some(other) => serde_json::from_str(raw).map_err(|_| wrong(&format!("JSON ({other})"))),
        None => Err(wrong("nothing")),
    }
}

/// Builds a JSON object from pairs, nesting dotted keys; each value is
/// made by `value_of(key, raw)`.
pub fn fields_to_json(
    pairs: &[(String, String)],
    value_of: impl Fn(&str, &str) -> anyhow::Result<Value>,
) -> anyhow::Result<Value> {
    let mut root = serde_json::Map::new();
    for (key, raw) in pairs {
        let value = value_of(key, raw)?;
        let mut parts: Vec<&str> = key.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        let mut node = &mut root;
        for part in parts {
            let entry = node
                .entry(part.to_owned())
                .or_insert_with(|| Value::Object(serde_json::Map::new()));
            node = entry.as_object_mut().with_context(|| {
                format!("field {key:?}: {part:?} is set both as a value and a record")
            })?;
        }
        if node.insert(last.to_owned(), value).is_some() {
            bail!("field {key:?} given twice");
        }
    }
    Ok(Value::Object(root))
}

/// The record at a dotted path of `root`, when it is one.
fn record_at<'a>(
    root: &'a mut Value,
    path: &str,
) -> Option<&'a mut serde_json::Map<String, Value>> {
    let mut node = root;
    if !path.is_empty() {
        for part in path.split('.') {
            node = node.get_mut(part)?;
        }
    }
    node.as_object_mut()
}

/// Fills every nullable field left out with `null` (absent means "no
/// value", as the strict schema spells it) and names the required ones
/// left out, in every record the fields reach.
fn complete(name: &str, fields: &[FieldDoc], json: &mut Value) -> anyhow::Result<()> {
    let mut missing = Vec::new();
    for f in fields.iter().filter(|f| !f.path.contains("[]")) {
        let (parent, key) = f.path.rsplit_once('.').unwrap_or(("", &f.path));
        let Some(record) = record_at(json, parent) else {
            continue;
        };
        if record.contains_key(key) {
            continue;
        }
        if f.ty.split('|').any(|t| t == "null") {
            record.insert(key.to_owned(), Value::Null);
        } else {
            missing.push(f.path.as_str());
        }
    }
    if !missing.is_empty() {
        bail!(
            "{name}: missing required field(s) {} (`oberon msg show {name}` lists them)",
            missing.join(", ")
        );
    }
    Ok(())
}

/// The payload bytes and schema id for NAME with these fields, typed by
/// the catalogue's schema. A name outside the catalogue needs `raw` (a
/// KeyValues record); a catalogue name refuses it.
pub fn encode_payload(
    name: &str,
    pairs: &[(String, String)],
    raw: bool,
) -> anyhow::Result<(u32, Vec<u8>)> {
    if raw {
        if catalogue::message(name).is_some() {
            bail!("{name} is a catalogue message: send it without --raw");
        }
        let record = KeyValues {
            fields: pairs.iter().cloned().collect(),
        };
        let bytes = codec::encode_to_vec(&record, "payload")?;
        return Ok((KeyValues::SCHEMA, bytes));
    }
    let info = super::msg::find_message(name)
        .map_err(|e| anyhow::anyhow!("{e}; --raw sends a generic KeyValues record"))?;
    let fields = super::msg::fields_of(info);
    let mut json = fields_to_json(pairs, |key, raw| {
        let field = schema::field(&fields, key).ok_or_else(|| {
            let known: Vec<&str> = fields
                .iter()
                .filter(|f| !f.path.contains("[]"))
                .map(|f| f.path.as_str())
                .collect();
            anyhow::anyhow!(
                "{name} has no field {key}; its fields: {}",
                known.join(", ")
            )
        })?;
        field_value(name, field, raw)
    })?;
    complete(name, &fields, &mut json)?;
    // serde, strict as the schema, has the last word: nothing it refuses
    // is sent.
    let bytes = (info.codec.from_json)(json)
        .map_err(|e| anyhow::anyhow!("{name} ({}): {e}", info.codec.type_name))?;
    Ok((info.codec.schema, bytes))
}

pub fn run(args: PubArgs) -> anyhow::Result<()> {
    let name = args
        .as_name
        .clone()
        .unwrap_or_else(|| super::tool_name("pub"));
    let _log = crate::logging::init(&name);
    if !names::is_message_name(&args.name) {
        bail!(
            "bad message name {:?}: must be [A-Z0-9_]{{1,64}}",
            args.name
        );
    }
    let pairs = parse_fields(&args.fields)?;
    let (schema, payload) = encode_payload(&args.name, &pairs, args.raw)?;
    let opts = args.client.options(&name)?.reconnect(false);
    crate::runtime::block_on(async move {
        let comms = Comms::connect(opts).await?;
        let mut events = comms.events();
        comms
            .publish_raw(&args.name, args.to.as_deref(), schema, &payload)
            .await?;
        // Everything before the barrier's answer has been routed, so a
        // delivery error, if any, has already arrived.
        anyhow::ensure!(
            comms.barrier(Duration::from_secs(5)).await,
            "{name}: the hub did not confirm {} within 5 s",
            args.name
        );
        while let Ok(event) = events.try_recv() {
            if let CommsEvent::DeliveryError { dest, reason, .. } = event {
                bail!("{name}: {} to {dest} not delivered: {reason}", args.name);
            }
        }
        comms.close().await;
        Ok(())
    })?
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pairs(list: &[&str]) -> Vec<(String, String)> {
        parse_fields(&list.iter().map(|s| s.to_string()).collect::<Vec<_>>()).expect("valid")
    }

    fn decode(name: &str, bytes: &[u8]) -> serde_json::Value {
        let info = catalogue::message(name).expect("known");
        (info.codec.to_json)(bytes).expect("decodes")
    }

    #[test]
    fn known_name_encodes_its_type() {
        let (schema, _) = encode_payload(
            "PID_SETPOINT",
            &pairs(&["heading=1.57", "mode=helm"]),
            false,
        )
        .expect("ok");
        assert_eq!(schema, oberon_protocol::payloads::PidSetpoint::SCHEMA);
    }

    #[test]
    fn unit_suffixes_convert_into_the_field_unit() {
        let (_, bytes) =
            encode_payload("HEADING", &pairs(&["heading=90deg", "sigma=0.01"]), false).expect("ok");
        let v = decode("HEADING", &bytes);
        assert_eq!(v["heading"], std::f64::consts::FRAC_PI_2);
        assert_eq!(v["sigma"], 0.01);
        let (_, bytes) = encode_payload(
            "PID_SETPOINT",
            &pairs(&["depth=50cm", "heading=-30°"]),
            false,
        )
        .expect("ok");
        let v = decode("PID_SETPOINT", &bytes);
        assert_eq!(v["depth"], 0.5);
        assert!((v["heading"].as_f64().expect("number") + 30f64.to_radians()).abs() < 1e-12);
        let e = encode_payload("HEADING", &pairs(&["heading=2m", "sigma=0"]), false)
            .expect_err("a length for an angle")
            .to_string();
        assert!(
            e.contains("heading") && e.contains("rad") && e.contains('m'),
            "{e}"
        );
    }

    #[test]
    fn missing_or_malformed_field_is_named() {
        let e = encode_payload("HEADING", &pairs(&["heading=1"]), false)
            .expect_err("must fail")
            .to_string();
        assert!(e.contains("sigma"), "{e}");
        let e = encode_payload("HEADING", &pairs(&["heading=abc", "sigma=0"]), false)
            .expect_err("must fail")
            .to_string();
        assert!(e.contains("HEADING") && e.contains("heading"), "{e}");
        assert!(parse_fields(&["novalue".into()]).is_err());
    }

    #[test]
    fn unknown_fields_and_wrong_types_are_named() {
        let e = encode_payload(
            "HEADING",
            &pairs(&["heading=1", "sigma=0", "colour=red"]),
            false,
        )
        .expect_err("unknown field")
        .to_string();
        assert!(e.contains("colour") && e.contains("sigma"), "{e}");
        let e = encode_payload("PID_SETPOINT", &pairs(&["mode=sideways"]), false)
            .expect_err("not a mode")
            .to_string();
        assert!(e.contains("mode") && e.contains("helm"), "{e}");
        let e = encode_payload("VSI_QUERY", &pairs(&["variable=HEADING", "x=1"]), false)
            .expect_err("unknown field")
            .to_string();
        assert!(e.contains(" x"), "{e}");
        let e = encode_payload("PID_STATUS", &pairs(&["waypoint=two"]), false)
            .expect_err("not an integer")
            .to_string();
        assert!(e.contains("waypoint") && e.contains("integer"), "{e}");
        let e = encode_payload("PID_GAINS", &pairs(&["axis=depth", "kp=1"]), false)
            .expect_err("ki, kd missing")
            .to_string();
        assert!(e.contains("ki") && e.contains("kd"), "{e}");
    }

    #[test]
    fn unknown_name_needs_raw_and_lists_the_nearest() {
        let e = encode_payload("HEADNG", &pairs(&["heading=1"]), false)
            .expect_err("unknown")
            .to_string();
        assert!(
            e.contains("HEADNG") && e.contains("HEADING") && e.contains("--raw"),
            "{e}"
        );
        let (schema, _) = encode_payload("MY_THING", &pairs(&["a=1", "b=x"]), true).expect("ok");
        assert_eq!(schema, KeyValues::SCHEMA);
        assert!(encode_payload("HEADING", &pairs(&["a=1"]), true).is_err());
        let (_, bytes) = encode_payload(
            "PID_STATUS",
            &pairs(&[
                "mode=off",
                "heading_setpoint=0",
                "depth_setpoint=1m",
                "surge_setpoint=0",
                "heading_error=0",
                "depth_error=0",
                "output.port=0.5",
                "output.starboard=0",
                "output.vertical=1",
            ]),
            false,
        )
        .expect("dotted fields nest; optional fields may be left out");
        let v = decode("PID_STATUS", &bytes);
        assert_eq!(v["output"]["port"], 0.5);
        assert_eq!(v["waypoint"], serde_json::Value::Null);
    }
}
