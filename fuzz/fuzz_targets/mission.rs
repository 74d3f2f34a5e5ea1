//! The mission loader: arbitrary text as a mission file, with up to three
//! `--set KEY=VALUE` overrides taken from its first lines, parsed and
//! checked by the launcher's own `parse_with`. Nothing may panic; an
//! error names a line (or the --set) and a key.
//!
//! The loader lives in the `oberon` binary crate. Rather than move it, this
//! target compiles the real files (`mission_src/cmd` is a link to
//! tools/oberon/src/cmd) in a module tree of the same shape; the three
//! items those files reach outside it (`cmd::read_token`, `crate::logging`,
//! `crate::runtime`) are stubs here, used only by `oberon gpf`'s run path,
//! which parsing never takes.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "mission_src/cmd"]
mod cmd {
    pub mod client_args;
    pub mod gpf;
    pub mod launch {
        pub mod embedded;
        pub mod locate;
        pub mod machine;
        pub mod mission;
        pub mod overrides;
        pub mod process_spec;
    }

    pub fn read_token(_path: Option<&std::path::PathBuf>) -> anyhow::Result<Option<String>> {
        Ok(None)
    }
}

mod logging {
    pub fn init(_process: &str) {}
}

mod runtime {
    pub fn block_on<F: std::future::Future>(_future: F) -> anyhow::Result<F::Output> {
        anyhow::bail!("the fuzzer runs no process")
    }

    pub async fn shutdown_signal() {}
}

use cmd::launch::mission::{parse_with, Origin};
use cmd::launch::overrides::parse_arg;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // Lines starting `#set ` are overrides, as `--set` would give them.
    let sets: Vec<_> = text
        .lines()
        .take(3)
        .filter_map(|l| l.strip_prefix("#set "))
        .filter_map(|raw| parse_arg(raw).ok())
        .collect();
    let origin = Origin::File("fuzz.toml".into());
    if let Err(e) = parse_with(text, origin, &sets) {
        let shown = e.to_string();
        assert!(!shown.is_empty());
    }
});
