//! `oberon pub NAME FIELD=VALUE...`: send one message from the shell.
//! A known name is encoded as its payload type; an unknown one as a
//! KeyValues record.

use std::time::Duration;

use anyhow::{bail, Context};
use clap::Args;
use oberon_client::{Comms, CommsEvent};
use oberon_protocol::payloads::{message_info, KeyValues};
use oberon_protocol::{codec, names, Payload};

use super::client_args::ClientArgs;

#[derive(Debug, Args)]
pub struct PubArgs {
    #[command(flatten)]
    pub client: ClientArgs,
    /// Message name, such as PID_SETPOINT.
    pub name: String,
    /// Fields as FIELD=VALUE; VALUE is JSON when it parses, else a string.
    /// Dotted fields (output.port=0.5) build nested records.
    pub fields: Vec<String>,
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

/// Builds a JSON object from pairs, nesting dotted keys.
pub fn fields_to_json(pairs: &[(String, String)]) -> anyhow::Result<serde_json::Value> {
    let mut root = serde_json::Map::new();
    for (key, raw) in pairs {
        let value =
            serde_json::from_str(raw).unwrap_or_else(|_| serde_json::Value::String(raw.clone()));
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

/// The payload bytes and schema id for NAME with these fields.
pub fn encode_payload(name: &str, pairs: &[(String, String)]) -> anyhow::Result<(u32, Vec<u8>)> {
    match message_info(name) {
        Some(info) => {
            let json = fields_to_json(pairs)?;
            let bytes = (info.codec.from_json)(json)
                .map_err(|e| anyhow::anyhow!("{name} ({}): {e}", info.codec.type_name))?;
            Ok((info.codec.schema, bytes))
        }
        None => {
            let record = KeyValues {
                fields: pairs.iter().cloned().collect(),
            };
            let bytes = codec::encode_to_vec(&record, "payload")?;
            Ok((KeyValues::SCHEMA, bytes))
        }
    }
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
    let (schema, payload) = encode_payload(&args.name, &pairs)?;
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

    #[test]
    fn known_name_encodes_its_type() {
        let (schema, _) =
            encode_payload("PID_SETPOINT", &pairs(&["heading=1.57", "mode=helm"])).expect("ok");
        assert_eq!(schema, oberon_protocol::payloads::PidSetpoint::SCHEMA);
    }

    #[test]
    fn missing_or_malformed_field_is_named() {
        let e = encode_payload("HEADING", &pairs(&["heading=1"]))
            .expect_err("must fail")
            .to_string();
        assert!(e.contains("sigma"), "{e}");
        let e = encode_payload("HEADING", &pairs(&["heading=abc", "sigma=0"]))
            .expect_err("must fail")
            .to_string();
        assert!(e.contains("HEADING"), "{e}");
        assert!(parse_fields(&["novalue".into()]).is_err());
    }

    #[test]
    fn unknown_name_is_key_values_and_dotted_fields_nest() {
        let (schema, _) = encode_payload("MY_THING", &pairs(&["a=1", "b=x"])).expect("ok");
        assert_eq!(schema, KeyValues::SCHEMA);
        let json = fields_to_json(&pairs(&["output.port=0.5", "output.vertical=1"])).expect("ok");
        assert_eq!(json["output"]["port"], 0.5);
    }
}
