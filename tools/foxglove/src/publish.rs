//! Client publishing: a Foxglove "Publish" panel may send PID_SETPOINT and
//! PID_GAINS (as the PSD may), JSON checked field by field against the
//! catalogue, and only over a connection that showed the token at the
//! upgrade. Everything else is refused with a reason.

use oberon_protocol::payloads::{message_info, MessageInfo};

use crate::wire::ClientChannel;

/// The messages a client may publish.
pub const PUBLISHABLE: [&str; 2] = ["PID_SETPOINT", "PID_GAINS"];

pub const TOKEN_HELP: &str =
    "publishing needs the token: connect with the URL `oberon foxglove` printed (?token=...)";

/// The catalogue message a client channel publishes, or why it may not.
pub fn check(c: &ClientChannel, has_token: bool) -> Result<&'static MessageInfo, String> {
    if !has_token {
        return Err(format!("advertise {:?}: refused, {TOKEN_HELP}", c.topic));
    }
    let name = c.topic.strip_prefix('/').unwrap_or(&c.topic);
    let Some(info) = message_info(name).filter(|m| PUBLISHABLE.contains(&m.name)) else {
        return Err(format!(
            "advertise {:?}: only /{} and /{} may be published",
            c.topic, PUBLISHABLE[0], PUBLISHABLE[1]
        ));
    };
    if c.encoding != "json" {
        return Err(format!(
            "advertise {:?}: encoding {:?} is not supported, only json",
            c.topic, c.encoding
        ));
    }
    Ok(info)
}

/// The payload bytes of one published JSON message.
pub fn encode(info: &MessageInfo, data: &[u8]) -> Result<Vec<u8>, String> {
    let value: serde_json::Value =
        serde_json::from_slice(data).map_err(|e| format!("{}: not JSON: {e}", info.name))?;
    (info.codec.from_json)(value).map_err(|e| format!("{}: {e}", info.name))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chan(topic: &str, encoding: &str) -> ClientChannel {
        ClientChannel {
            id: 1,
            topic: topic.into(),
            encoding: encoding.into(),
            schema_name: String::new(),
        }
    }

    #[test]
    fn only_the_controls_with_the_token() {
        assert!(check(&chan("/PID_SETPOINT", "json"), false)
            .expect_err("no token")
            .contains("token"));
        let info = check(&chan("/PID_SETPOINT", "json"), true).expect("allowed");
        assert!(check(&chan("/THRUSTER_CMD", "json"), true).is_err());
        assert!(check(&chan("/PID_GAINS", "protobuf"), true).is_err());
        assert!(encode(
            info,
            br#"{"heading":1.0,"depth":null,"surge":null,"mode":"manual"}"#
        )
        .is_ok());
        let e = encode(info, br#"{"heading":"north"}"#).expect_err("typed");
        assert!(e.contains("PID_SETPOINT"), "{e}");
        assert!(encode(info, b"\xff").is_err());
    }
}
