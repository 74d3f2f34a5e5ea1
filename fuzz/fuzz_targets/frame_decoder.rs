//! Feeds arbitrary bytes to the frame reader, in arbitrary pieces, and
//! decodes whatever frames come out. Nothing may panic.
#![no_main]

use bytes::BytesMut;
use libfuzzer_sys::fuzz_target;
use oberon_protocol::control::{Control, Hello, HelloReply};
use oberon_protocol::frame::split_frame;
use oberon_protocol::payloads::PAYLOAD_TYPES;

fuzz_target!(|data: &[u8]| {
    let Some((&split, rest)) = data.split_first() else {
        return;
    };
    let cut = (split as usize).min(rest.len());
    let mut buf = BytesMut::from(&rest[..cut]);
    for piece in [&rest[cut..], &[][..]] {
        loop {
            match split_frame(&mut buf, 1 << 16) {
                Ok(Some(frame)) => {
                    if let Ok(h) = frame.header() {
                        let _ = h.validate();
                    }
                    let _ = Control::decode(&frame);
                    let _ = Hello::decode(&frame);
                    let _ = HelloReply::decode(&frame);
                    for codec in PAYLOAD_TYPES {
                        let _ = (codec.to_json)(frame.payload());
                    }
                }
                Ok(None) => break,
                Err(_) => return,
            }
        }
        buf.extend_from_slice(piece);
    }
});
