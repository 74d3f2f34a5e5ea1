//! The launcher's mission loader: arbitrary bytes as a mission text, parsed
//! and checked by `oberon_mission` exactly as `oberon launch` does, alone
//! and with one `--set KEY=VALUE` override taken from the input's first
//! line. Nothing may panic; an error names the file it was given.
#![no_main]

use libfuzzer_sys::fuzz_target;
use oberon_mission::overrides::parse_arg;
use oberon_mission::{parse_with, Origin};

const FILE: &str = "fuzz.toml";

fn check(text: &str, sets: &[oberon_mission::overrides::SetArg]) {
    match parse_with(text, Origin::File(FILE.into()), sets) {
        Ok(m) => {
            // What is accepted obeys the rules the processes rely on.
            assert!(m.info.time_scale.is_finite() && m.info.time_scale > 0.0);
            assert!(m.info.duration.is_none_or(f64::is_finite));
            let _ = m.error_at("mission.name", "x".into()).to_string();
        }
        Err(e) => {
            assert_eq!(e.file, FILE);
            let _ = e.to_string();
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    check(text, &[]);
    // First line KEY=VALUE, the rest the mission: the override path.
    if let Some((set, rest)) = text.split_once('\n') {
        if let Ok(arg) = parse_arg(set) {
            check(rest, &[arg]);
        }
    }
});
