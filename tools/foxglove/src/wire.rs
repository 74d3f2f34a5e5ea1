//! The Foxglove WebSocket protocol's messages (foxglove/ws-protocol
//! docs/spec.md), in both subprotocols the server speaks:
//! `foxglove.websocket.v1` and `foxglove.sdk.v1` (the Foxglove SDK's). Their
//! differences, as far as this server is concerned: under `sdk.v1` a
//! subscription may leave out its `id` (the server picks one) and the
//! server answers each `subscribe` with `subscriptionResponse`, which lists
//! the ids; under `websocket.v1` the id is required and there is no
//! answer. Everything else (JSON text ops, binary opcode 1 both ways, the
//! little-endian layouts) is the same.
//!
//! Parsing never panics: anything malformed is an `Err` naming what was
//! wrong, which the session sends back as an error status.

use serde_json::{json, Value};

use crate::channels::Channel;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subprotocol {
    WebsocketV1,
    SdkV1,
}

impl Subprotocol {
    pub const ALL: [Subprotocol; 2] = [Subprotocol::SdkV1, Subprotocol::WebsocketV1];

    pub fn name(self) -> &'static str {
        match self {
            Subprotocol::WebsocketV1 => "foxglove.websocket.v1",
            Subprotocol::SdkV1 => "foxglove.sdk.v1",
        }
    }

    /// The client's first offer that this server speaks.
    pub fn choose<'a>(offered: impl IntoIterator<Item = &'a str>) -> Option<Subprotocol> {
        offered
            .into_iter()
            .flat_map(|h| h.split(','))
            .map(str::trim)
            .find_map(|p| Subprotocol::ALL.into_iter().find(|s| s.name() == p))
    }
}

pub const STATUS_INFO: u8 = 0;
pub const STATUS_WARNING: u8 = 1;
pub const STATUS_ERROR: u8 = 2;

pub fn server_info(name: &str, session: &str) -> String {
    json!({
        "op": "serverInfo",
        "name": name,
        "capabilities": ["clientPublish"],
        "supportedEncodings": ["json"],
        "metadata": {},
        "sessionId": session,
    })
    .to_string()
}

pub fn advertise(channels: &[Channel]) -> String {
    let list: Vec<Value> = channels
        .iter()
        .map(|c| {
            json!({
                "id": c.id,
                "topic": c.topic,
                "encoding": "json",
                "schemaName": c.schema_name,
                "schema": &*c.schema,
                "schemaEncoding": "jsonschema",
            })
        })
        .collect();
    json!({ "op": "advertise", "channels": list }).to_string()
}

pub fn status(level: u8, message: &str) -> String {
    json!({ "op": "status", "level": level, "message": message }).to_string()
}

pub fn subscription_response(subs: &[(u32, u64)]) -> String {
    let list: Vec<Value> = subs
        .iter()
        .map(|(id, ch)| json!({ "id": id, "channelId": ch }))
        .collect();
    json!({ "op": "subscriptionResponse", "subscriptions": list }).to_string()
}

/// Binary opcode 1: u8 1, u32 subscription id, u64 log time (ns), payload.
pub fn message_data(subscription: u32, log_time: u64, payload: &[u8]) -> Vec<u8> {
    let mut b = Vec::with_capacity(13 + payload.len());
    b.push(1);
    b.extend_from_slice(&subscription.to_le_bytes());
    b.extend_from_slice(&log_time.to_le_bytes());
    b.extend_from_slice(payload);
    b
}

/// A channel a client advertises for publishing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ClientChannel {
    pub id: u32,
    pub topic: String,
    pub encoding: String,
    pub schema_name: String,
}

/// A client's text message.
#[derive(Debug, Clone, PartialEq)]
pub enum ClientOp {
    /// (subscription id, unless left out under sdk.v1; channel id).
    Subscribe(Vec<(Option<u32>, u64)>),
    Unsubscribe(Vec<u32>),
    Advertise(Vec<ClientChannel>),
    Unadvertise(Vec<u32>),
}

fn u32_field(v: &Value, key: &str, what: &str) -> Result<u32, String> {
    let n = v
        .get(key)
        .ok_or_else(|| format!("{what}: `{key}` is missing"))?;
    n.as_u64()
        .and_then(|n| u32::try_from(n).ok())
        .ok_or_else(|| format!("{what}: `{key}` must be an integer in [0, 2^32), not {n}"))
}

fn str_field(v: &Value, key: &str, what: &str) -> Result<String, String> {
    v.get(key)
        .and_then(Value::as_str)
        .map(str::to_owned)
        .ok_or_else(|| format!("{what}: `{key}` must be a string"))
}

fn array<'a>(v: &'a Value, key: &str, op: &str) -> Result<&'a Vec<Value>, String> {
    v.get(key)
        .and_then(Value::as_array)
        .ok_or_else(|| format!("{op}: `{key}` must be an array"))
}

fn ids(v: &Value, key: &str, op: &str) -> Result<Vec<u32>, String> {
    array(v, key, op)?
        .iter()
        .map(|n| {
            n.as_u64()
                .and_then(|n| u32::try_from(n).ok())
                .ok_or_else(|| format!("{op}: `{key}` holds {n}, not an id"))
        })
        .collect()
}

/// Parses one text message; `Err` names the op and field that is wrong.
pub fn parse(text: &str, proto: Subprotocol) -> Result<ClientOp, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    let op = v
        .get("op")
        .and_then(Value::as_str)
        .ok_or("a JSON object with a string `op` is expected")?;
    match op {
        "subscribe" => {
            let subs = array(&v, "subscriptions", op)?;
            subs.iter()
                .map(|s| {
                    let ch = s
                        .get("channelId")
                        .and_then(Value::as_u64)
                        .ok_or("subscribe: `channelId` must be an integer")?;
                    let id = match (s.get("id"), proto) {
                        (None, Subprotocol::SdkV1) => None,
                        _ => Some(u32_field(s, "id", "subscribe")?),
                    };
                    Ok((id, ch))
                })
                .collect::<Result<_, String>>()
                .map(ClientOp::Subscribe)
        }
        "unsubscribe" => ids(&v, "subscriptionIds", op).map(ClientOp::Unsubscribe),
        "advertise" => array(&v, "channels", op)?
            .iter()
            .map(|c| {
                Ok(ClientChannel {
                    id: u32_field(c, "id", "advertise")?,
                    topic: str_field(c, "topic", "advertise")?,
                    encoding: str_field(c, "encoding", "advertise")?,
                    schema_name: str_field(c, "schemaName", "advertise").unwrap_or_default(),
                })
            })
            .collect::<Result<_, String>>()
            .map(ClientOp::Advertise),
        "unadvertise" => ids(&v, "channelIds", op).map(ClientOp::Unadvertise),
        other => Err(format!(
            "unknown or unsupported op {other:?} (this server takes subscribe, unsubscribe, advertise, unadvertise)"
        )),
    }
}

/// A client's binary message: opcode 1, u32 channel id, payload.
pub fn parse_binary(bytes: &[u8]) -> Result<(u32, &[u8]), String> {
    match bytes.split_first() {
        None => Err("empty binary message".into()),
        Some((1, rest)) if rest.len() >= 4 => {
            let (id, payload) = rest.split_at(4);
            let id = u32::from_le_bytes([id[0], id[1], id[2], id[3]]);
            Ok((id, payload))
        }
        Some((1, _)) => Err("client message data shorter than its 5-byte header".into()),
        Some((op, _)) => Err(format!(
            "unsupported binary opcode {op} (only 1, client message data)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subscribe_ids_per_subprotocol() {
        let text = r#"{"op":"subscribe","subscriptions":[{"id":3,"channelId":9},{"channelId":4}]}"#;
        assert_eq!(
            parse(text, Subprotocol::SdkV1),
            Ok(ClientOp::Subscribe(vec![(Some(3), 9), (None, 4)]))
        );
        let e = parse(text, Subprotocol::WebsocketV1).expect_err("id is required");
        assert!(e.contains("`id` is missing"), "{e}");
    }

    #[test]
    fn hostile_text_is_an_error_naming_it() {
        for (text, want) in [
            ("{", "not JSON"),
            ("[1,2]", "`op`"),
            (r#"{"op":"warp"}"#, "unknown"),
            (r#"{"op":"subscribe","subscriptions":7}"#, "array"),
            (
                r#"{"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]}"#,
                "id",
            ),
            (
                r#"{"op":"unsubscribe","subscriptionIds":["a"]}"#,
                "not an id",
            ),
            (r#"{"op":"advertise","channels":[{"id":1}]}"#, "topic"),
        ] {
            let e = parse(text, Subprotocol::WebsocketV1).expect_err(text);
            assert!(e.contains(want), "{text}: {e}");
        }
        assert!(parse_binary(&[]).is_err());
        assert!(parse_binary(&[1, 0, 0]).is_err());
        assert!(parse_binary(&[2, 0, 0, 0, 0]).is_err());
        assert_eq!(parse_binary(&[1, 7, 0, 0, 0, b'x']), Ok((7, &b"x"[..])));
    }

    #[test]
    fn subprotocol_choice_follows_the_client() {
        assert_eq!(
            Subprotocol::choose(["foxglove.websocket.v1, foxglove.sdk.v1"]),
            Some(Subprotocol::WebsocketV1)
        );
        assert_eq!(
            Subprotocol::choose(["x", "foxglove.sdk.v1"]),
            Some(Subprotocol::SdkV1)
        );
        assert_eq!(Subprotocol::choose(["x"]), None);
        let m = message_data(5, 1 << 40, b"{}");
        assert_eq!(m[0], 1);
        assert_eq!(&m[1..5], &5u32.to_le_bytes());
        assert_eq!(&m[5..13], &(1u64 << 40).to_le_bytes());
    }
}
