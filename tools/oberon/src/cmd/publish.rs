//! `oberon pub NAME FIELD=VALUE...`: send one message from the shell.
//! A known name is encoded as its payload type, values with a unit suffix
//! (`heading=90deg`) converted into the field's unit; an unknown name is
//! an error unless `--raw` sends it as a KeyValues record. Any refusal,
//! here or reported back by the hub, exits non-zero.

use std::time::Duration;

use anyhow::{bail, Context};
use clap::Args;
use oberon_client::{Comms, CommsEvent};
use oberon_protocol::payloads::{message_info, KeyValues};
use oberon_protocol::{codec, names, units, Payload};

use super::client_args::ClientArgs;

#[derive(Debug, Args)]
pub struct PubArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Message name, such as PID_SETPOINT.
    pub name: String,
    /// Fields as FIELD=VALUE; VALUE is JSON when it parses, else a string.
    /// A field with a unit takes a suffix (heading=90deg, depth=50cm); a
    /// bare number is in the field's unit. Dotted fields (output.port=0.5)
    /// build nested records.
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

/// Units of the fields that have one, per message (SI and radians, as on
/// the wire). Temporary: the message catalogue replaces it.
const FIELD_UNITS: &[(&str, &str, &str)] = &[
    ("SIM_TRUTH", "x", "m"),
    ("SIM_TRUTH", "y", "m"),
    ("SIM_TRUTH", "depth", "m"),
    ("SIM_TRUTH", "psi", "rad"),
    ("SIM_TRUTH", "surge", "m/s"),
    ("SIM_TRUTH", "yaw_rate", "rad/s"),
    ("YAW_RATE", "rate", "rad/s"),
    ("HEADING", "heading", "rad"),
    ("HEADING", "sigma", "rad"),
    ("DEPTH", "depth", "m"),
    ("DEPTH", "sigma", "m"),
    ("SONAR_PING", "bearing", "rad"),
    ("SONAR_PING", "max_range", "m"),
    ("PRINCIPAL_RETURN", "bearing", "rad"),
    ("PRINCIPAL_RETURN", "range", "m"),
    ("LANDMARK_OBS", "range", "m"),
    ("LANDMARK_OBS", "bearing", "rad"),
    ("LANDMARK_OBS", "sigma_range", "m"),
    ("LANDMARK_OBS", "sigma_bearing", "rad"),
    ("LANDMARK_OBS", "heading", "rad"),
    ("LANDMARK_OBS", "sigma_heading", "rad"),
    ("PID_SETPOINT", "heading", "rad"),
    ("PID_SETPOINT", "depth", "m"),
    ("VEHICLE_POSE", "x", "m"),
    ("VEHICLE_POSE", "y", "m"),
];

/// The unit of `field` (dotted path) of message `name`, when it has one.
fn field_unit(name: &str, field: &str) -> Option<&'static str> {
    FIELD_UNITS
        .iter()
        .find(|(m, f, _)| *m == name && *f == field)
        .map(|(_, _, u)| *u)
}

/// One value: a quantity in the field's unit when the field has one,
/// else JSON when it parses, else the string itself.
fn field_value(key: &str, raw: &str, unit: Option<&str>) -> anyhow::Result<serde_json::Value> {
    if let Some(unit) = unit {
        let v =
            units::parse_quantity(raw, unit).map_err(|e| anyhow::anyhow!("field {key}: {e}"))?;
        return Ok(serde_json::json!(v));
    }
    Ok(serde_json::from_str(raw).unwrap_or_else(|_| serde_json::Value::String(raw.to_owned())))
}

/// Builds a JSON object from pairs, nesting dotted keys; `unit_of` gives a
/// field's unit.
pub fn fields_to_json(
    pairs: &[(String, String)],
    unit_of: impl Fn(&str) -> Option<&'static str>,
) -> anyhow::Result<serde_json::Value> {
    let mut root = serde_json::Map::new();
    for (key, raw) in pairs {
        let value = field_value(key, raw, unit_of(key))?;
        let mut parts: Vec<&str> = key.split('.').collect();
        let last = parts.pop().unwrap_or_default();
        let mut node = &mut root;
        for part in parts {
            let entry = node
                .entry(part.to_owned())
                .or_insert_with(|| serde_json::Value::Object(serde_json::Map::new()));
            node = entry.as_object_mut().with_context(|| {
                format!("field {key:?}: {part:?} is set both as a value and a record")
            })?;
        }
        if node.insert(last.to_owned(), value).is_some() {
            bail!("field {key:?} given twice");
        }
    }
    Ok(serde_json::Value::Object(root))
}

/// The payload bytes and schema id for NAME with these fields. A name
/// outside the catalogue needs `raw` (a KeyValues record); a catalogue
/// name refuses it.
pub fn encode_payload(
    name: &str,
    pairs: &[(String, String)],
    raw: bool,
) -> anyhow::Result<(u32, Vec<u8>)> {
    if raw {
        if message_info(name).is_some() {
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
    let json = fields_to_json(pairs, |field| field_unit(name, field))
        .map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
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
        let info = message_info(name).expect("known");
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
        let json = fields_to_json(&pairs(&["output.port=0.5", "output.vertical=1"]), |_| None)
            .expect("ok");
        assert_eq!(json["output"]["port"], 0.5);
    }
}
