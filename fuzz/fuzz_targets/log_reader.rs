//! Fuzz the log reader: any bytes, with or without the MCAP magic, must be
//! read to the end without a panic or an unbounded allocation; damage comes
//! back as `Err` items. Also the summary index reader used by `log info`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use oberon_logfile::index::read_index;
use oberon_logfile::LogReader;

fuzz_target!(|data: &[u8]| {
    let mut with_magic = mcap::MAGIC.to_vec();
    with_magic.extend_from_slice(data);
    for bytes in [data, &with_magic[..]] {
        if let Ok(reader) = LogReader::from_bytes(bytes) {
            for item in reader.take(1_000_000) {
                if let Ok(rec) = item {
                    let _ = rec.frame.header();
                }
            }
        }
        let _ = read_index(&mut std::io::Cursor::new(bytes));
    }
});
