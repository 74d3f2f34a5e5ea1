//! Shared by the crate's tests: frames and logs in memory.
#![allow(dead_code)]

use std::io::Cursor;
use std::path::Path;

use oberon_logfile::{LogWriter, WriterOptions};
use oberon_protocol::frame::message_frame;
use oberon_protocol::payloads::Heading;
use oberon_protocol::{Frame, HeaderRef, Payload};

pub fn frame(name: &str, source: &str, seq: u64, stamp: u64, value: f64) -> Frame {
    let header = HeaderRef {
        name,
        source,
        dest: None,
        seq,
        stamp,
        schema: Heading::SCHEMA,
    };
    message_frame(
        &header,
        &Heading {
            heading: value,
            sigma: 0.5,
        },
    )
    .expect("frame")
}

/// `(log_time, frame)` pairs: `n` frames 10 ms apart from two sources.
pub fn frames(n: u64) -> Vec<(u64, Frame)> {
    (0..n)
        .map(|i| {
            let src = if i % 2 == 0 { "sampler" } else { "sonar" };
            (
                1_000_000_000 + i * 10_000_000,
                frame("HEADING", src, i / 2, 5 + i, i as f64),
            )
        })
        .collect()
}

/// A whole log in memory, small chunks so that there are many.
pub fn log_bytes(frames: &[(u64, Frame)], chunk_size: u64) -> Vec<u8> {
    let opts = WriterOptions {
        chunk_size,
        ..WriterOptions::default()
    };
    log_bytes_with(frames, &opts)
}

/// A whole log in memory, written with `opts`.
pub fn log_bytes_with(frames: &[(u64, Frame)], opts: &WriterOptions) -> Vec<u8> {
    let mut w =
        LogWriter::new(Cursor::new(Vec::new()), Path::new("mem.mcap"), opts).expect("writer");
    for (t, f) in frames {
        w.write_frame(*t, f).expect("write");
    }
    let (_, out) = w.finish().expect("finish");
    out.into_inner()
}
