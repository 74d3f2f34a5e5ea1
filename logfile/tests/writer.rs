//! Writer and reader round trips, flush-then-crash, and a full device.

mod support;

use std::io::Cursor;
use std::path::Path;

use oberon_logfile::{Compression, LogReader, LogWriter, WriterOptions};
use support::{frames, log_bytes, log_bytes_with};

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
        let bytes = log_bytes_with(&input, &opts);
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

/// The summary, chunk indexes and message indexes of our own chunk path,
/// as the mcap crate's reader follows them: every message index entry
/// must lead to its message.
#[test]
fn the_summary_and_message_indexes_lead_the_mcap_crate_to_every_message() {
    let all = frames(500);
    for compression in [Compression::Lz4, Compression::Zstd, Compression::None] {
        let opts = WriterOptions {
            chunk_size: 2048,
            compression,
            ..WriterOptions::default()
        };
        let mut w =
            LogWriter::new(Cursor::new(Vec::new()), Path::new("mem.mcap"), &opts).expect("writer");
        for (i, (t, f)) in all.iter().enumerate() {
            w.write_frame(*t, f).expect("write");
            if i == 250 {
                let mut meta = std::collections::BTreeMap::new();
                meta.insert("k".to_owned(), "v".to_owned());
                w.write_metadata("mid", meta).expect("metadata");
            }
        }
        let (_, out) = w.finish().expect("finish");
        let bytes = out.into_inner();
        let summary = mcap::Summary::read(&bytes)
            .expect("summary")
            .expect("a summary");
        let stats = summary.stats.as_ref().expect("statistics");
        assert_eq!(stats.message_count, 500, "{compression:?}");
        assert_eq!(stats.metadata_count, 1);
        assert_eq!(summary.channels.len(), 2, "one channel per source");
        assert!(summary.chunk_indexes.len() > 10, "small chunks: many");
        let mut found = 0;
        for chunk in &summary.chunk_indexes {
            let indexes = summary
                .read_message_indexes(&bytes, chunk)
                .expect("message indexes");
            for (channel, entries) in indexes {
                for e in entries {
                    let m = summary
                        .seek_message(&bytes, chunk, &e)
                        .expect("the entry leads to a message");
                    assert_eq!(m.channel.id, channel.id);
                    assert_eq!(m.log_time, e.log_time);
                    found += 1;
                }
            }
        }
        assert_eq!(found, 500, "{compression:?}");
        // And the stream, record by record, with its CRCs.
        let mut n = 0;
        for m in mcap::MessageStream::new(&bytes).expect("stream") {
            m.expect("message");
            n += 1;
        }
        assert_eq!(n, 500);
    }
}

/// A writer dropped without `finish` still ends its file with a summary.
#[test]
fn a_dropped_writer_still_writes_its_summary() {
    let dir = std::env::temp_dir().join(format!("logfile-drop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("a.mcap");
    let _ = std::fs::remove_file(&path);
    {
        let mut w = LogWriter::create(&path, &WriterOptions::default()).expect("create");
        for (t, f) in frames(20) {
            w.write_frame(t, &f).expect("write");
        }
    }
    let bytes = std::fs::read(&path).expect("read");
    let summary = mcap::Summary::read(&bytes)
        .expect("summary")
        .expect("a summary");
    assert_eq!(summary.stats.expect("statistics").message_count, 20);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The reader decodes one header per run of frames with the same names:
/// a frame among them whose names differ, even by one letter and at the
/// same length, is still checked and skipped when it breaks the grammar.
#[test]
fn a_bad_header_between_good_ones_of_its_channel_is_skipped_and_reported() {
    use support::frame;
    for compression in [Compression::Lz4, Compression::None] {
        let input = [
            (0, frame("HEADING", "sampler", 0, 1, 0.0)),
            (1, frame("HEADINg", "sampler", 1, 2, 1.0)),
            (2, frame("HEADING", "sampler", 2, 3, 2.0)),
            (3, frame("HEADING", "Sampler", 3, 4, 3.0)),
            (4, frame("HEADING", "sampler", 4, 5, 4.0)),
        ];
        let opts = WriterOptions {
            compression,
            ..WriterOptions::default()
        };
        let bytes = log_bytes_with(&input, &opts);
        let mut reader = LogReader::from_bytes(&bytes).expect("reader");
        let items: Vec<_> = reader.by_ref().collect();
        let seqs: Vec<u64> = items
            .iter()
            .flatten()
            .map(|r| r.frame.header().expect("header").seq)
            .collect();
        assert_eq!(seqs, [0, 2, 4], "{compression:?}");
        let problems: Vec<String> = items
            .iter()
            .filter_map(|r| r.as_ref().err())
            .map(|p| p.what.clone())
            .collect();
        assert_eq!(problems.len(), 2, "{compression:?}: {problems:?}");
        assert!(problems[0].contains("message 2 of the chunk") && problems[0].contains("HEADINg"));
        assert!(problems[1].contains("message 4 of the chunk") && problems[1].contains("Sampler"));
        assert_eq!(reader.state().bad_messages, 2);
    }
}

/// An lz4 chunk that decompresses to more or fewer bytes than its header
/// claims is skipped as a whole, with the reason.
#[test]
fn an_lz4_chunk_of_the_wrong_size_is_skipped_with_the_reason() {
    let opts = WriterOptions {
        compression: Compression::Lz4,
        ..WriterOptions::default()
    };
    let bytes = log_bytes_with(&frames(50), &opts);
    // The chunk's compression string; the uncompressed size and CRC precede it.
    let tag = b"\x03\x00\x00\x00lz4";
    let at = bytes
        .windows(tag.len())
        .position(|w| w == tag)
        .expect("an lz4 chunk")
        - 12;
    let size = u64::from_le_bytes(bytes[at..at + 8].try_into().expect("8 bytes"));
    for (claim, reason) in [(size - 1, "more than"), (size + 1, "decompresses to")] {
        let mut damaged = bytes.clone();
        damaged[at..at + 8].copy_from_slice(&claim.to_le_bytes());
        let mut reader = LogReader::from_bytes(&damaged).expect("reader");
        let items: Vec<_> = reader.by_ref().collect();
        assert_eq!(items.iter().flatten().count(), 0, "claim {claim} of {size}");
        let problem = items
            .iter()
            .find_map(|r| r.as_ref().err())
            .expect("a problem");
        assert!(
            problem.what.contains("chunk of") && problem.what.contains(reason),
            "claim {claim} of {size}: {}",
            problem.what
        );
        assert_eq!(reader.state().bad_chunks, 1);
    }
}
