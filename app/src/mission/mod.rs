//! Mission files as processes read them: one section, strictly, with
//! errors that name the file, line and key. The launcher's whole-mission
//! check (tools/oberon) is built on the same pieces.

mod error;
pub mod locate;
mod section;

pub use error::{lines, unknown_field, MissionError};
pub use section::{section, time_scale};

/// Reads the mission file at `path`: its text, for `section`.
pub fn read(path: &std::path::Path) -> Result<String, MissionError> {
    std::fs::read_to_string(path).map_err(|e| {
        MissionError::file(
            path.display().to_string(),
            format!("cannot read the mission file: {e}"),
        )
    })
}
