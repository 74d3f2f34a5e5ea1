//! Logger and playback throughput: the writer with 100 B and 100 KB frames
//! (to a real file), the reader, and the playback engine at rate 0 into a
//! null sink. `cargo bench -p oberon-logger --bench log`.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use oberon_logfile::{Compression, LogReader, LogWriter, WriterOptions};
use oberon_logger::playback::{play, Controls, PlayOptions, Progress, RealClock, Sink};
use oberon_protocol::frame::message_frame;
use oberon_protocol::{Frame, HeaderRef, Payload};

fn frames(n: usize, payload: usize) -> Vec<Frame> {
    let mut lcg: u64 = 42;
    (0..n)
        .map(|i| {
            // Incompressible payloads: the worst case for zstd.
            let body: Vec<u8> = (0..payload)
                .map(|_| {
                    lcg = lcg
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    (lcg >> 56) as u8
                })
                .collect();
            let h = HeaderRef {
                name: "BLOB",
                source: "bench",
                dest: None,
                seq: i as u64,
                stamp: i as u64,
                schema: <Vec<u8> as Payload>::SCHEMA,
            };
            message_frame(&h, &body).expect("frame")
        })
        .collect()
}

fn scratch(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("oberon-bench-{name}-{}.mcap", std::process::id()))
}

fn write_all(path: &PathBuf, frames: &[Frame]) {
    write_with(path, frames, &WriterOptions::default())
}

fn write_with(path: &PathBuf, frames: &[Frame], opts: &WriterOptions) {
    let _ = std::fs::remove_file(path);
    let mut w = LogWriter::create(path, opts).expect("create");
    for (i, f) in frames.iter().enumerate() {
        w.write_frame(i as u64 * 1000, f).expect("write");
    }
    w.close().expect("close");
}

fn writer(c: &mut Criterion) {
    let mut g = c.benchmark_group("writer");
    g.sample_size(10);
    for (label, n, size) in [("100B", 200_000, 60), ("100KB", 1_000, 100_000)] {
        let fs = frames(n, size);
        let bytes: u64 = fs.iter().map(|f| f.wire_len() as u64).sum();
        let path = scratch(label);
        g.throughput(Throughput::Elements(n as u64));
        g.bench_function(format!("{label} msgs"), |b| {
            b.iter(|| write_all(&path, &fs))
        });
        g.throughput(Throughput::Bytes(bytes));
        g.bench_function(format!("{label} bytes"), |b| {
            b.iter(|| write_all(&path, &fs))
        });
        let _ = std::fs::remove_file(&path);
    }
    // The 100 B flood by compression setting (`oberon logger --compression
    // --zstd-level`): what the logger's writing thread can sustain.
    let fs = frames(200_000, 60);
    let path = scratch("settings");
    g.throughput(Throughput::Elements(fs.len() as u64));
    for (label, compression, level) in [
        ("none", Compression::None, 0),
        ("lz4", Compression::Lz4, 0),
        ("zstd-1", Compression::Zstd, 1),
        ("zstd-3", Compression::Zstd, 3),
    ] {
        let opts = WriterOptions {
            compression,
            compression_level: level,
            ..WriterOptions::default()
        };
        g.bench_function(format!("100B msgs {label}"), |b| {
            b.iter(|| write_with(&path, &fs, &opts))
        });
    }
    let _ = std::fs::remove_file(&path);
    g.finish();
}

struct Null(u64);

impl Sink for Null {
    async fn send(&mut self, frames: &[Frame], _: Option<u64>) -> Result<(), String> {
        self.0 += frames.iter().map(|f| f.wire_len() as u64).sum::<u64>();
        Ok(())
    }
}

fn reader_and_playback(c: &mut Criterion) {
    let n = 500_000;
    let fs = frames(n, 60);
    let path = scratch("read");
    write_all(&path, &fs);
    let mut g = c.benchmark_group("read");
    g.sample_size(10);
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("reader 100B", |b| {
        b.iter(|| {
            let count = LogReader::open(&path)
                .expect("open")
                .filter(|r| r.is_ok())
                .count();
            assert_eq!(count, n);
        })
    });
    let rt = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .expect("runtime");
    g.bench_function("playback rate 0, 100B", |b| {
        b.iter(|| {
            rt.block_on(async {
                let opts = PlayOptions {
                    rate: 0.0,
                    ..PlayOptions::default()
                };
                let mut sink = Null(0);
                let p = play(
                    &RealClock::default(),
                    &mut sink,
                    &opts,
                    (0, u64::MAX),
                    |_| LogReader::open(&path).map_err(|e| e.to_string()),
                    Controls::none(Arc::new(Mutex::new(Progress::default()))),
                    |_| {},
                )
                .await
                .expect("play");
                assert_eq!(p.sent, n as u64);
            })
        })
    });
    g.finish();
    let _ = std::fs::remove_file(&path);
}

criterion_group!(benches, writer, reader_and_playback);
criterion_main!(benches);
