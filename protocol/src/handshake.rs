//! What a hub accepts as a client's opening: the hello frame decoded and
//! checked against the hub's policy (token, name rules, bounded fields,
//! replay grant). Pure functions, no I/O, so that the hub and the
//! `handshake` fuzz target run the very same code.

use crate::control::{HandshakeError, Hello, RefuseReason, MAX_TOKEN_LEN, MAX_VERSION_LEN};
use crate::frame::Frame;
use crate::names::{is_process_name, printable, HUB_SOURCE, MAX_PROCESS_NAME};

/// Why a hello is refused, and the message for the client.
pub type Refusal = (RefuseReason, String);

/// The hub's side of the check.
#[derive(Debug, Clone, Copy)]
pub struct HelloPolicy<'a> {
    /// Required of every client when set.
    pub token: Option<&'a str>,
    /// Whether the hub grants replay at all.
    pub replay_granted: bool,
}

/// Decodes a hello frame; a version mismatch says which side to upgrade.
pub fn decode_hello(frame: &Frame) -> Result<Hello, Refusal> {
    Hello::decode(frame).map_err(|e| match e {
        HandshakeError::Version { peer, ours } => (
            RefuseReason::ProtocolMismatch {
                client: peer,
                hub: ours,
            },
            if peer > ours {
                format!("the client speaks protocol {peer}, this hub {ours}: upgrade the hub")
            } else {
                format!("the client speaks protocol {peer}, this hub {ours}: upgrade the client")
            },
        ),
        other => (RefuseReason::BadHello, format!("bad hello: {other}")),
    })
}

/// Checks a decoded hello: token first (in constant time), then the
/// name, the version string and the replay request. Every message quotes
/// peer text escaped and bounded.
pub fn check_hello(hello: &Hello, policy: &HelloPolicy<'_>) -> Result<(), Refusal> {
    if hello
        .token
        .as_ref()
        .is_some_and(|t| t.len() > MAX_TOKEN_LEN)
    {
        return Err((
            RefuseReason::BadHello,
            format!("the token is longer than {MAX_TOKEN_LEN} bytes"),
        ));
    }
    if let Some(expected) = policy.token {
        let given = hello.token.as_deref().unwrap_or("");
        if !constant_time_eq(given.as_bytes(), expected.as_bytes()) {
            return Err((
                RefuseReason::AuthFailed,
                "authentication failed: wrong or missing token".into(),
            ));
        }
    }
    if !is_process_name(&hello.name) || hello.name == HUB_SOURCE {
        return Err((
            RefuseReason::BadName,
            format!(
                "bad process name \"{}\": must be [a-z0-9_-]{{1,32}} and not {HUB_SOURCE:?}",
                printable(&hello.name, MAX_PROCESS_NAME + 8)
            ),
        ));
    }
    if hello.version.len() > MAX_VERSION_LEN || hello.version.chars().any(char::is_control) {
        return Err((
            RefuseReason::BadHello,
            format!(
                "{}: the version string must be at most {MAX_VERSION_LEN} bytes without control characters",
                hello.name
            ),
        ));
    }
    if hello.replay && !policy.replay_granted {
        return Err((
            RefuseReason::AuthFailed,
            format!(
                "{}: this hub does not grant replay (start it with --replay on, or --replay live)",
                hello.name
            ),
        ));
    }
    Ok(())
}

/// Equal without leaking where they differ through the time taken.
pub fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::Overflow;

    fn hello(name: &str) -> Hello {
        Hello {
            name: name.into(),
            version: "1".into(),
            token: Some("secret".into()),
            replay: false,
            queue_frames: 1,
            queue_bytes: 1,
            overflow: Overflow::DropOldest,
        }
    }

    #[test]
    fn the_policy_is_applied_in_order() {
        let open = HelloPolicy {
            token: None,
            replay_granted: false,
        };
        let locked = HelloPolicy {
            token: Some("other"),
            ..open
        };
        assert!(check_hello(&hello("sim"), &open).is_ok());
        assert_eq!(
            check_hello(&hello("Bad\nName"), &locked).map_err(|e| e.0),
            Err(RefuseReason::AuthFailed),
            "the token is checked before anything else"
        );
        let bad = check_hello(&hello("Bad\nName"), &open).expect_err("bad name");
        assert_eq!(bad.0, RefuseReason::BadName);
        assert!(!bad.1.contains('\n'), "escaped: {}", bad.1);
        let mut replay = hello("play");
        replay.replay = true;
        assert_eq!(
            check_hello(&replay, &open).map_err(|e| e.0),
            Err(RefuseReason::AuthFailed)
        );
    }
}
