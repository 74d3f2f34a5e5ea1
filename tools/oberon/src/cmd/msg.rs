//! The message names of the suite as the tools look them up: a known name,
//! or an error listing the nearest known names.

use oberon_protocol::payloads::{message_info, MessageInfo, MESSAGES};

/// Levenshtein distance between two names (bytes: names are ASCII).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b = b.as_bytes();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.bytes().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitute = diagonal + usize::from(ca != *cb);
            diagonal = row[j + 1];
            row[j + 1] = substitute.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

/// The known names nearest to `name`, nearest first (at most `n`).
pub fn nearest_names(name: &str, n: usize) -> Vec<&'static str> {
    let mut scored: Vec<(usize, &'static str)> = MESSAGES
        .iter()
        .map(|m| (edit_distance(name, m.name), m.name))
        .collect();
    scored.sort();
    scored.into_iter().take(n).map(|(_, m)| m).collect()
}

/// The message called `name`, or an error naming the nearest known ones.
pub fn find_message(name: &str) -> anyhow::Result<&'static MessageInfo> {
    message_info(name).ok_or_else(|| {
        anyhow::anyhow!(
            "unknown message {name:?}; nearest known names: {} (`oberon msg list` has them all)",
            nearest_names(name, 3).join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_edits() {
        assert_eq!(edit_distance("HEADING", "HEADING"), 0);
        assert_eq!(edit_distance("HEADNIG", "HEADING"), 2);
        assert_eq!(edit_distance("HEADIN", "HEADING"), 1);
        assert_eq!(edit_distance("", "DEPTH"), 5);
        assert_eq!(edit_distance("PID_SETPIONT", "PID_SETPOINT"), 2);
    }

    #[test]
    fn a_misspelt_name_lists_the_intended_one_first() {
        assert_eq!(nearest_names("HEADNG", 3)[0], "HEADING");
        assert_eq!(nearest_names("PID_SETPONT", 3)[0], "PID_SETPOINT");
        let e = find_message("THRUSTER_CMND")
            .expect_err("unknown")
            .to_string();
        assert!(
            e.contains("THRUSTER_CMND") && e.contains("THRUSTER_CMD"),
            "{e}"
        );
        assert!(find_message("DEPTH").is_ok());
    }
}
