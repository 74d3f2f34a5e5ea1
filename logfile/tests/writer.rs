//! Writer and reader round trips, flush-then-crash, and a full device.

mod support;

use std::io::Cursor;
use std::path::Path;

use oberon_logfile::{Compression, LogReader, LogWriter, WriterOptions};
use support::{frames, log_bytes};

#[test]
fn every_frame_comes_back_exactly() {
    let input = frames(1000);
    let bytes = log_bytes(&input, 2048);
    let out: Vec<(u64, Vec<u8>)> = LogReader::from_bytes(&bytes)
        .expect("reader")
        .map(|r| r.expect("undamaged"))
        .map(|r| (r.log_time, r.frame.as_bytes().to_vec()))
        .collect();
    let want: Vec<(u64, Vec<u8>)> = input
        .iter()
        .map(|(t, f)| (*t, f.as_bytes().to_vec()))
        .collect();
    assert_eq!(out, want);
}

#[test]
fn every_compression_reads_back_exactly() {
    let input = frames(1000);
    for compression in [Compression::None, Compression::Zstd, Compression::Lz4] {
        let opts = WriterOptions {
            chunk_size: 4096,
            compression,
            ..WriterOptions::default()
        };
        let mut w =
            LogWriter::new(Cursor::new(Vec::new()), Path::new("mem.mcap"), &opts).expect("writer");
        for (t, f) in &input {
            w.write_frame(*t, f).expect("write");
        }
        let (_, out) = w.finish().expect("finish");
        let bytes = out.into_inner();
        let back: Vec<Vec<u8>> = LogReader::from_bytes(&bytes)
            .expect("reader")
            .map(|r| r.expect("undamaged").frame.as_bytes().to_vec())
            .collect();
        assert_eq!(back.len(), input.len(), "{compression:?}");
        for (b, (_, f)) in back.iter().zip(&input) {
            assert_eq!(b.as_slice(), f.as_bytes(), "{compression:?}");
        }
    }
}

#[test]
fn after_a_flush_the_file_is_readable_without_its_summary() {
    // The bytes on "disk" right after a flush are what a SIGKILL leaves.
    let input = frames(300);
    let opts = WriterOptions {
        chunk_size: 1 << 20,
        ..WriterOptions::default()
    };
    let mut w =
        LogWriter::new(Cursor::new(Vec::new()), Path::new("mem.mcap"), &opts).expect("writer");
    for (t, f) in &input[..200] {
        w.write_frame(*t, f).expect("write");
    }
    w.flush().expect("flush");
    for (t, f) in &input[200..] {
        w.write_frame(*t, f).expect("write");
    }
    // Nothing flushed after frame 200: the crash copy is taken now.
    let (_, out) = w.finish().expect("finish");
    let full = out.into_inner();
    // Find where the first flush ended: read the full file's chunk list
    // would need the index; instead cut at every length and check that the
    // reader never yields a frame beyond what was complete at that point.
    let complete = LogReader::from_bytes(&full)
        .expect("reader")
        .filter_map(Result::ok)
        .count();
    assert_eq!(complete, 300);
    let mut saw_200 = false;
    for cut in (8..full.len()).step_by(97) {
        let got: Vec<_> = LogReader::from_bytes(&full[..cut])
            .expect("reader")
            .filter_map(Result::ok)
            .collect();
        assert!(
            got.is_empty() || got.len() == 200 || got.len() == 300,
            "cut at {cut}: {} frames",
            got.len()
        );
        saw_200 |= got.len() == 200;
        for (g, (t, f)) in got.iter().zip(&input) {
            assert_eq!((g.log_time, g.frame.as_bytes()), (*t, f.as_bytes()));
        }
    }
    assert!(saw_200, "the flushed chunk alone is readable");
}

#[test]
fn writer_reports_a_full_device() {
    // /dev/full: every write fails with ENOSPC, as a full disk does.
    let Ok(file) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        panic!("/dev/full is needed for this test");
    };
    let mut w = LogWriter::new(
        std::io::BufWriter::new(file),
        Path::new("/dev/full"),
        &WriterOptions::default(),
    )
    .expect("the header is buffered");
    for (t, f) in frames(100) {
        // Buffered writes may succeed; the flush must not.
        if let Err(e) = w.write_frame(t, &f) {
            assert!(e.to_string().contains("No space left on device"), "{e}");
            return;
        }
    }
    let err = w.flush().expect_err("flushing to a full device fails");
    let msg = err.to_string();
    assert!(
        msg.contains("No space left on device") && msg.contains("/dev/full"),
        "unclear: {msg}"
    );
    // And the writer stays failed rather than writing a broken file.
    let again = w.write_frame(0, &frames(1)[0].1).expect_err("stays failed");
    assert!(again.to_string().contains("/dev/full"));
}
