//! Property tests on the reader: truncated files and random byte flips are
//! reported and skipped, never a panic, and never a frame that was not
//! written (chunks are CRC-checked).

mod support;

use oberon_logfile::LogReader;
use proptest::prelude::*;
use std::sync::OnceLock;
use support::{frames, log_bytes};

fn sample() -> &'static (Vec<Vec<u8>>, Vec<u8>) {
    static S: OnceLock<(Vec<Vec<u8>>, Vec<u8>)> = OnceLock::new();
    S.get_or_init(|| {
        let input = frames(400);
        let bytes = log_bytes(&input, 1500);
        (
            input.iter().map(|(_, f)| f.as_bytes().to_vec()).collect(),
            bytes,
        )
    })
}

/// Reads everything; returns the frames read and the problems reported.
fn read_all(bytes: &[u8]) -> Option<(Vec<Vec<u8>>, usize)> {
    let reader = LogReader::from_bytes(bytes).ok()?;
    let mut ok = Vec::new();
    let mut bad = 0;
    for item in reader {
        match item {
            Ok(r) => ok.push(r.frame.as_bytes().to_vec()),
            Err(_) => bad += 1,
        }
    }
    Some((ok, bad))
}

fn is_subsequence(got: &[Vec<u8>], of: &[Vec<u8>]) -> bool {
    let mut it = of.iter();
    got.iter().all(|g| it.any(|o| o == g))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn truncation_yields_a_prefix(cut in 0usize..100_000) {
        let (want, bytes) = sample();
        let cut = cut % (bytes.len() + 1);
        if let Some((got, bad)) = read_all(&bytes[..cut]) {
            prop_assert!(got.len() <= want.len());
            prop_assert_eq!(&got[..], &want[..got.len()]);
            // A cut inside the data section is reported.
            if got.len() < want.len() && cut < bytes.len() * 9 / 10 {
                prop_assert!(bad >= 1, "a cut at {} lost frames silently", cut);
            }
        }
    }

    #[test]
    fn flips_are_skipped_never_invented(flips in proptest::collection::vec((0usize..100_000, 1u8..=255), 1..8)) {
        let (want, bytes) = sample();
        let mut damaged = bytes.clone();
        for (at, x) in &flips {
            let i = at % damaged.len();
            damaged[i] ^= x;
        }
        if let Some((got, bad)) = read_all(&damaged) {
            prop_assert!(is_subsequence(&got, want), "a frame was invented or reordered");
            if got.len() < want.len() {
                prop_assert!(bad >= 1, "frames lost silently");
            }
        }
    }

    #[test]
    fn random_bytes_never_panic(junk in proptest::collection::vec(any::<u8>(), 0..4096)) {
        let mut bytes = mcap::MAGIC.to_vec();
        bytes.extend_from_slice(&junk);
        let _ = read_all(&bytes);
        let _ = read_all(&junk);
        let _ = oberon_logfile::index::read_index(&mut std::io::Cursor::new(&bytes));
    }

    #[test]
    fn a_damaged_summary_is_refused_or_consistent(flips in proptest::collection::vec((0usize..4096, 1u8..=255), 1..6)) {
        // Flips near the end hit the summary and footer that `log info` reads.
        let (want, bytes) = sample();
        let mut damaged = bytes.clone();
        for (at, x) in &flips {
            let i = damaged.len() - 1 - (at % damaged.len().min(4096));
            damaged[i] ^= x;
        }
        let good = oberon_logfile::index::read_index(&mut std::io::Cursor::new(bytes)).expect("index");
        prop_assert_eq!(good.messages, want.len() as u64);
        // The summary is CRC-checked: damage gives no index (then info
        // scans), never a wrong one.
        if let Some(index) = oberon_logfile::index::read_index(&mut std::io::Cursor::new(&damaged)) {
            prop_assert_eq!(index.messages, good.messages);
            prop_assert_eq!(&index.chunks, &good.chunks);
            prop_assert_eq!(&index.channels, &good.channels);
            prop_assert_eq!(&index.counts, &good.counts);
        }
    }
}

/// Found by `flips_are_skipped_never_invented`: a message index whose
/// opcode 0x07 is flipped to 0x02 (the footer's) ended the reading quietly.
#[test]
fn an_opcode_damaged_into_the_footers_is_reported() {
    let (want, bytes) = sample();
    let mut damaged = bytes.clone();
    let at = 43514 % damaged.len();
    damaged[at] ^= 5;
    let (got, bad) = read_all(&damaged).expect("opens");
    assert!(is_subsequence(&got, want));
    assert!(
        got.len() == want.len() || bad >= 1,
        "{} of {} read, no problem reported",
        got.len(),
        want.len()
    );
}
