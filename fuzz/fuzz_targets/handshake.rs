//! The hub's handshake decoder: arbitrary bytes as the first frame a peer
//! sends, split under the hub's hello frame limit, decoded and checked by
//! `oberon_protocol::handshake` exactly as the hub does (with and without
//! a token, with and without replay granted). Nothing may panic; what is
//! accepted obeys the name and size rules; a refusal's message, which the
//! hub logs and sends back, carries no raw control characters.
#![no_main]

use bytes::BytesMut;
use libfuzzer_sys::fuzz_target;
use oberon_protocol::control::{Hello, MAX_HELLO_FRAME, MAX_TOKEN_LEN, MAX_VERSION_LEN};
use oberon_protocol::frame::split_frame;
use oberon_protocol::handshake::{check_hello, decode_hello, HelloPolicy};
use oberon_protocol::names::is_process_name;

fuzz_target!(|data: &[u8]| {
    let mut buf = BytesMut::from(data);
    let frame = match split_frame(&mut buf, MAX_HELLO_FRAME) {
        Ok(Some(frame)) => frame,
        Ok(None) | Err(_) => return,
    };
    let hello = match decode_hello(&frame) {
        Ok(hello) => hello,
        Err((_, message)) => {
            assert!(!message.chars().any(char::is_control), "{message:?}");
            return;
        }
    };
    // What decodes encodes back to the same hello.
    let mut again = BytesMut::new();
    hello.encode(&mut again).expect("a decoded hello encodes");
    let frame2 = split_frame(&mut again, usize::MAX)
        .expect("frame")
        .expect("whole");
    assert_eq!(Hello::decode(&frame2).expect("decodes again"), hello);

    for token in [None, Some("fuzz-token")] {
        for replay_granted in [false, true] {
            let policy = HelloPolicy {
                token,
                replay_granted,
            };
            match check_hello(&hello, &policy) {
                Ok(()) => {
                    assert!(is_process_name(&hello.name) && hello.name != "commhub");
                    assert!(hello.version.len() <= MAX_VERSION_LEN);
                    assert!(hello
                        .token
                        .as_ref()
                        .is_none_or(|t| t.len() <= MAX_TOKEN_LEN));
                    if let Some(t) = token {
                        assert_eq!(hello.token.as_deref(), Some(t));
                    }
                    assert!(replay_granted || !hello.replay);
                }
                Err((_, message)) => {
                    assert!(!message.chars().any(char::is_control), "{message:?}");
                }
            }
        }
    }
});
