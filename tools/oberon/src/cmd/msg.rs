//! `oberon msg list|show|doc|gen`: the message catalogue for people and
//! programs (as `ros2 interface show`), and the message reference
//! docs/messages.md generated from it. Also the name look-up the other
//! tools share: a known name, or an error listing the nearest ones.

use std::fmt::Write as _;

use clap::{Args, Subcommand};
use oberon_protocol::catalogue::{self, schema};
use oberon_protocol::payloads::MessageInfo;

use super::msg_gen;
use serde_json::{json, Value};

#[derive(Debug, Args)]
pub struct MsgArgs {
    #[command(subcommand)]
    pub command: MsgCommand,
}

#[derive(Debug, Subcommand)]
pub enum MsgCommand {
    /// Every message: name, payload type, version, schema id, publishers, rate.
    List {
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
    /// One message: its fields with types, units and meaning, its rate,
    /// schema id and strict JSON Schema.
    Show {
        /// Message name, such as HEADING.
        name: String,
        /// Print one JSON document.
        #[arg(long)]
        json: bool,
    },
    /// The message reference as Markdown on stdout (docs/messages.md).
    Doc,
    /// Generated message types for another language, written under DIR:
    /// `gen python clients/python/oberon`, `gen cpp clients/cpp`.
    Gen {
        /// The language to write types for.
        language: Language,
        /// The folder to write into (the checked-in copies live in
        /// clients/python/oberon and clients/cpp).
        dir: std::path::PathBuf,
    },
}

/// A language `msg gen` writes.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum Language {
    Python,
    Cpp,
}

/// The message called `name`, or an error naming the nearest known ones.
pub fn find_message(name: &str) -> anyhow::Result<&'static MessageInfo> {
    catalogue::message(name).ok_or_else(|| {
        anyhow::anyhow!(
            "unknown message {name:?}; nearest known names: {} (`oberon msg list` has them all)",
            catalogue::nearest_names(name, 3).join(", ")
        )
    })
}

/// The fields of a message's payload, read from its strict schema.
pub fn fields_of(info: &MessageInfo) -> Vec<schema::FieldDoc> {
    schema::fields(&(info.codec.json_schema)())
}

fn schema_hex(id: u32) -> String {
    format!("{id:#010x}")
}

fn summary_json(m: &MessageInfo) -> Value {
    json!({
        "name": m.name,
        "type": m.codec.type_name,
        "version": m.codec.version,
        "schema_id": m.codec.schema,
        "schema_hex": schema_hex(m.codec.schema),
        "publishers": m.publishers,
        "rate": m.rate,
        "summary": m.summary,
    })
}

pub fn show_json(m: &MessageInfo) -> Value {
    let mut v = summary_json(m);
    v["fields"] = fields_of(m)
        .into_iter()
        .map(|f| {
            json!({
                "path": f.path,
                "type": f.ty,
                "unit": f.unit,
                "description": f.description,
            })
        })
        .collect();
    v["json_schema"] = (m.codec.json_schema)();
    v
}

/// Left-aligned columns, two spaces apart (the last one unpadded).
pub fn table(header: &[&str], rows: &[Vec<String>]) -> String {
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for row in rows {
        for (w, cell) in widths.iter_mut().zip(row) {
            *w = (*w).max(cell.chars().count());
        }
    }
    let mut out = String::new();
    let head: Vec<String> = header.iter().map(|h| h.to_string()).collect();
    for row in std::iter::once(&head).chain(rows) {
        let last = row.len().saturating_sub(1);
        for (i, cell) in row.iter().enumerate() {
            if i == last {
                out.push_str(cell);
            } else {
                let pad = widths[i] - cell.chars().count();
                let _ = write!(out, "{cell}{}  ", " ".repeat(pad));
            }
        }
        out.push('\n');
    }
    out
}

fn list_text() -> String {
    let rows: Vec<Vec<String>> = catalogue::messages()
        .iter()
        .map(|m| {
            vec![
                m.name.to_owned(),
                m.codec.type_name.to_owned(),
                m.codec.version.to_string(),
                schema_hex(m.codec.schema),
                m.publishers.join(","),
                m.rate.to_owned(),
            ]
        })
        .collect();
    table(
        &["NAME", "TYPE", "VERSION", "SCHEMA", "PUBLISHERS", "RATE"],
        &rows,
    )
}

pub fn show_text(m: &MessageInfo) -> anyhow::Result<String> {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} v{}, schema {}",
        m.name,
        m.codec.type_name,
        m.codec.version,
        schema_hex(m.codec.schema)
    );
    let _ = writeln!(out, "{}", m.summary);
    let _ = writeln!(
        out,
        "published by {}; rate {}\n",
        m.publishers.join(", "),
        m.rate
    );
    let rows: Vec<Vec<String>> = fields_of(m)
        .into_iter()
        .map(|f| {
            vec![
                f.path,
                f.ty,
                f.unit.unwrap_or_else(|| "-".into()),
                f.description,
            ]
        })
        .collect();
    out.push_str(&table(&["FIELD", "TYPE", "UNIT", "MEANING"], &rows));
    let _ = writeln!(
        out,
        "\nJSON Schema:\n{}",
        serde_json::to_string_pretty(&(m.codec.json_schema)())?
    );
    Ok(out)
}

/// A table cell: pipes escaped, lines joined.
fn cell(text: &str) -> String {
    text.replace('|', "\\|").replace('\n', " ")
}

/// docs/messages.md: deterministic, so a test can tell when it is stale.
pub fn reference_markdown() -> anyhow::Result<String> {
    let mut out = String::new();
    out.push_str(
        "# Message reference\n\n\
         Generated from the message catalogue (`oberon_protocol::catalogue`) by\n\
         `oberon msg doc > docs/messages.md`; do not edit by hand (a test fails\n\
         when this file is stale). `oberon msg show NAME --json` gives the same\n\
         for one message.\n\n\
         Values are in SI units and radians on the wire; `oberon pub` and mission\n\
         files take unit suffixes (`heading=90deg`, `depth=50cm`). Each payload's\n\
         JSON Schema is strict: every field required (an optional one nullable),\n\
         no other field allowed.\n\n\
         | Message | Payload type | Version | Schema id | Publishers | Rate |\n\
         |---|---|---|---|---|---|\n",
    );
    let messages = catalogue::messages();
    for m in messages {
        let _ = writeln!(
            out,
            "| [{}](#{}) | `{}` | {} | `{}` | {} | {} |",
            m.name,
            m.name.to_ascii_lowercase(),
            m.codec.type_name,
            m.codec.version,
            schema_hex(m.codec.schema),
            cell(&m.publishers.join(", ")),
            cell(m.rate)
        );
    }
    for m in messages {
        let _ = write!(
            out,
            "\n## {}\n\n{}\n\n\
             - Payload type: `{}` version {}, schema id `{}` ({})\n\
             - Published by: {}\n\
             - Rate: {}\n\n\
             | Field | Type | Unit | Meaning |\n|---|---|---|---|\n",
            m.name,
            m.summary,
            m.codec.type_name,
            m.codec.version,
            schema_hex(m.codec.schema),
            m.codec.schema,
            m.publishers.join(", "),
            m.rate
        );
        for f in fields_of(m) {
            let _ = writeln!(
                out,
                "| `{}` | {} | {} | {} |",
                f.path,
                cell(&f.ty),
                f.unit.as_deref().map_or("", |u| u),
                cell(&f.description)
            );
        }
        let _ = write!(
            out,
            "\n<details><summary>JSON Schema</summary>\n\n```json\n{}\n```\n\n</details>\n",
            serde_json::to_string_pretty(&(m.codec.json_schema)())?
        );
    }
    let generic: Vec<String> = catalogue::payload_types()
        .iter()
        .filter(|c| !messages.iter().any(|m| m.codec.schema == c.schema))
        .map(|c| {
            format!(
                "| `{}` | {} | `{}` |",
                c.type_name,
                c.version,
                schema_hex(c.schema)
            )
        })
        .collect();
    if !generic.is_empty() {
        out.push_str(
            "\n## Generic payloads\n\n\
             Payload types not bound to a message name: any name may carry them\n\
             (`oberon pub --raw NAME FIELD=VALUE...` sends a `KeyValues`).\n\n\
             | Payload type | Version | Schema id |\n|---|---|---|\n",
        );
        for line in generic {
            let _ = writeln!(out, "{line}");
        }
    }
    Ok(out)
}

pub fn run(args: MsgArgs) -> anyhow::Result<()> {
    match args.command {
        MsgCommand::List { json } => {
            if json {
                let all: Vec<Value> = catalogue::messages().iter().map(summary_json).collect();
                println!("{}", serde_json::to_string_pretty(&all)?);
            } else {
                print!("{}", list_text());
            }
        }
        MsgCommand::Show { name, json } => {
            let m = find_message(&name)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&show_json(m))?);
            } else {
                print!("{}", show_text(m)?);
            }
        }
        MsgCommand::Doc => print!("{}", reference_markdown()?),
        MsgCommand::Gen { language, dir } => {
            let files = match language {
                Language::Python => msg_gen::python_files()?,
                Language::Cpp => msg_gen::cpp_files()?,
            };
            msg_gen::write_files(&dir, &files)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_misspelt_name_lists_the_intended_one_first() {
        let e = find_message("THRUSTER_CMND")
            .expect_err("unknown")
            .to_string();
        assert!(
            e.contains("THRUSTER_CMND") && e.contains("THRUSTER_CMD"),
            "{e}"
        );
        assert!(find_message("DEPTH").is_ok());
    }

    #[test]
    fn the_list_has_a_row_per_message() {
        let text = list_text();
        assert_eq!(text.lines().count(), catalogue::messages().len() + 1);
        for m in catalogue::messages() {
            assert!(text.contains(m.name), "{} missing", m.name);
        }
    }

    #[test]
    fn show_json_has_units_and_the_strict_schema() {
        let v = show_json(find_message("HEADING").expect("known"));
        assert_eq!(v["type"], "Heading");
        let heading = v["fields"]
            .as_array()
            .and_then(|f| f.iter().find(|f| f["path"] == "heading"))
            .expect("heading field");
        assert_eq!(heading["unit"], "rad");
        assert_eq!(v["json_schema"]["additionalProperties"], false);
    }
}
