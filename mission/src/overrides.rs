//! `oberon launch --set KEY=VALUE`: launch-time overrides (as `ros2 launch
//! ... key:=value`). Each is written into the mission's TOML text before the
//! mission is checked, so an override is checked exactly as the file is; the
//! rest of the text (comments, layout) is kept as it was.
//!
//! KEY is a dotted path: `psd.listen`, `mission.time_scale`,
//! `pid.helm.waypoints[0]`, and `process[2].enabled` or, by name,
//! `process.sim.enabled`. VALUE is read as a TOML value (`4`, `true`,
//! `[1, 2]`, `"text"`), and as a plain string when it is not one
//! (`127.0.0.1:0`).

use std::fmt;

use toml_edit::{DocumentMut, InlineTable, Item, Table, TableLike, Value};

use oberon_app::mission::locate::{format_path, Seg};

/// One `--set KEY=VALUE` as given.
#[derive(Debug, Clone)]
pub struct SetArg {
    /// The argument as typed, for messages.
    pub raw: String,
    /// KEY as typed.
    pub key: String,
    segs: Vec<Seg>,
    value: Value,
}

/// An override written into the mission: where it landed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Override {
    /// The argument as typed (`psd.listen=127.0.0.1:0`).
    pub raw: String,
    /// KEY as typed.
    pub key: String,
    /// KEY with process names replaced by indexes (`process[2].enabled`).
    pub path: Vec<Seg>,
}

impl Override {
    /// True when `key` (a dotted path) is this override's key or inside it.
    pub fn covers(&self, key: &[Seg]) -> bool {
        key.starts_with(&self.path)
    }
}

/// Why an override cannot be applied.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SetError {
    pub raw: String,
    pub message: String,
}

impl fmt::Display for SetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "--set {}: {}", self.raw, self.message)
    }
}

impl std::error::Error for SetError {}

/// Parses `KEY=VALUE` (the clap value parser of `--set`).
pub fn parse_arg(raw: &str) -> Result<SetArg, String> {
    let Some((key, text)) = raw.split_once('=') else {
        return Err(format!("{raw:?} is not KEY=VALUE"));
    };
    let key = key.trim();
    let segs = parse_key(key).ok_or_else(|| {
        format!("{key:?} is not a key such as psd.listen, process[2].enabled or process.sim.env.RUST_LOG")
    })?;
    // A TOML value when it is one, else the text itself (an address, a path).
    let value = text
        .trim()
        .parse::<Value>()
        .unwrap_or_else(|_| Value::from(text));
    Ok(SetArg {
        raw: raw.to_owned(),
        key: key.to_owned(),
        segs,
        value,
    })
}

/// Strict form of `locate::parse_path`: bare keys and `[N]` indexes only.
fn parse_key(key: &str) -> Option<Vec<Seg>> {
    let bare = |k: &str| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    };
    let mut segs = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !bare(name) {
            return None;
        }
        segs.push(Seg::Key(name.to_owned()));
        while !rest.is_empty() {
            let inner = rest.strip_prefix('[')?;
            let end = inner.find(']')?;
            segs.push(Seg::Index(inner[..end].parse().ok()?));
            rest = &inner[end + 1..];
        }
    }
    Some(segs)
}

/// Writes every override into `text`, in order; returns the new text and
/// where each landed. `Ok(None)` when `text` is not TOML at all (the
/// caller reports that as it reports any syntax error).
pub fn apply(text: &str, sets: &[SetArg]) -> Result<Option<(String, Vec<Override>)>, SetError> {
    let Ok(mut doc) = text.parse::<DocumentMut>() else {
        return Ok(None);
    };
    let mut applied = Vec::new();
    for set in sets {
        let path =
            set_one(doc.as_item_mut(), &set.segs, &set.value).map_err(|message| SetError {
                raw: set.raw.clone(),
                message,
            })?;
        applied.push(Override {
            raw: set.raw.clone(),
            key: set.key.clone(),
            path,
        });
    }
    Ok(Some((doc.to_string(), applied)))
}

/// A place in the document: an item, or a table of an array of tables
/// (which toml_edit keeps as tables, not items).
enum Node<'a> {
    Item(&'a mut Item),
    Table(&'a mut Table),
}

impl<'a> Node<'a> {
    fn is_inline(&self) -> bool {
        matches!(self, Node::Item(i) if i.is_inline_table())
    }

    fn into_table_like(self) -> Option<&'a mut dyn TableLike> {
        match self {
            Node::Item(i) => i.as_table_like_mut(),
            Node::Table(t) => Some(t),
        }
    }
}

/// Walks to the parent of the last segment, creating missing tables, and
/// sets the value there. Returns the path with names resolved to indexes.
fn set_one(root: &mut Item, segs: &[Seg], value: &Value) -> Result<Vec<Seg>, String> {
    let Some((last, parents)) = segs.split_last() else {
        return Err("empty key".into());
    };
    let mut path = Vec::new();
    let mut node = Node::Item(root);
    for seg in parents {
        node = step(node, seg, &mut path)?;
    }
    let here = format_path(&path);
    match (last, node) {
        (Seg::Index(i), Node::Item(Item::Value(Value::Array(a)))) => {
            let len = a.len();
            let Some(slot) = a.get_mut(*i) else {
                return Err(format!("`{here}` has {len} elements: there is no [{i}]"));
            };
            let mut new = value.clone();
            *new.decor_mut() = slot.decor().clone();
            *slot = new;
        }
        (Seg::Index(i), _) => return Err(format!("`{here}` is not an array: [{i}] cannot be set")),
        (Seg::Key(k), node) => {
            let Some(table) = node.into_table_like() else {
                return Err(format!("`{here}` is a value, not a table"));
            };
            let mut new = value.clone();
            // Keep the old value's spacing and trailing comment.
            if let Some(Item::Value(old)) = table.get(k) {
                *new.decor_mut() = old.decor().clone();
            }
            table.insert(k, Item::Value(new));
        }
    }
    path.push(last.clone());
    Ok(path)
}

/// One step down from `node`; missing tables are created.
fn step<'a>(node: Node<'a>, seg: &Seg, path: &mut Vec<Seg>) -> Result<Node<'a>, String> {
    let here = format_path(path);
    match (seg, node) {
        (Seg::Key(name), Node::Item(Item::ArrayOfTables(tables))) => {
            // `process.sim`: the [[process]] whose name is "sim".
            let count = tables.len();
            let i = tables
                .iter()
                .position(|t| t.get("name").and_then(Item::as_str) == Some(name))
                .ok_or_else(|| {
                    format!("none of the {count} [[{here}]] tables has name = {name:?}")
                })?;
            path.push(Seg::Index(i));
            tables
                .get_mut(i)
                .map(Node::Table)
                .ok_or_else(|| "internal: table vanished".into())
        }
        (Seg::Index(i), Node::Item(Item::ArrayOfTables(tables))) => {
            let count = tables.len();
            path.push(Seg::Index(*i));
            tables.get_mut(*i).map(Node::Table).ok_or_else(|| {
                format!("the mission has {count} [[{here}]] tables: there is no [{i}]")
            })
        }
        // Array elements are values: only a whole element can be set.
        (Seg::Index(i), Node::Item(Item::Value(Value::Array(_)))) => Err(format!(
            "`{here}[{i}]` is an array element: set it whole (--set {here}[{i}]=...)"
        )),
        (Seg::Index(i), _) => Err(format!("`{here}` is not an array: there is no [{i}]")),
        (Seg::Key(k), node) => {
            let inline = node.is_inline();
            let Some(table) = node.into_table_like() else {
                return Err(format!("`{here}` is a value, not a table"));
            };
            if table.get(k).is_none() {
                let new = if inline {
                    Item::Value(Value::InlineTable(InlineTable::new()))
                } else {
                    Item::Table(Table::new())
                };
                table.insert(k, new);
            }
            path.push(seg.clone());
            table
                .get_mut(k)
                .map(Node::Item)
                .ok_or_else(|| "internal: table vanished".into())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "[mission]\nname = \"m\"\ntime_scale = 1.0  # wall\n\n[[process]]\nname = \"sim\"\nargs = [\"sim\"]\nenv = { A = \"1\" }\n\n[[process]]\nname = \"psd\"\nargs = [\"psd\"]\n";

    fn run(sets: &[&str]) -> Result<(String, Vec<Override>), SetError> {
        let sets: Vec<SetArg> = sets.iter().map(|s| parse_arg(s).expect("parses")).collect();
        apply(DOC, &sets).map(|o| o.expect("DOC is TOML"))
    }

    #[test]
    fn values_are_toml_or_else_strings() {
        let (text, _) = run(&["mission.time_scale=4", "psd.listen=127.0.0.1:0"]).expect("applies");
        assert!(text.contains("time_scale = 4  # wall\n"), "{text}");
        assert!(text.contains("[psd]\nlisten = \"127.0.0.1:0\""), "{text}");
        let (text, _) = run(&["mission.name=\"x y\"", "mission.tags=[1, 2]"]).expect("applies");
        assert!(text.contains("name = \"x y\""), "{text}");
        assert!(text.contains("tags = [1, 2]"), "{text}");
        // Everything else is untouched.
        assert!(
            text.ends_with("name = \"psd\"\nargs = [\"psd\"]\n"),
            "{text}"
        );
    }

    #[test]
    fn processes_by_name_or_index_resolve_to_indexes() {
        let (text, applied) =
            run(&["process.psd.enabled=false", "process[0].env.B=2"]).expect("applies");
        assert_eq!(format_path(&applied[0].path), "process[1].enabled");
        assert_eq!(format_path(&applied[1].path), "process[0].env.B");
        assert!(text.contains("B = 2 }"), "{text}");
        assert!(text.contains("args = [\"psd\"]\nenabled = false"), "{text}");
        assert!(applied[0].covers(&oberon_app::mission::locate::parse_path(
            "process[1].enabled"
        )));
        assert!(!applied[0].covers(&oberon_app::mission::locate::parse_path("process[1].name")));
    }

    #[test]
    fn impossible_keys_are_refused_naming_the_argument() {
        let e = run(&["process.gpf.enabled=false"]).expect_err("no such process");
        assert!(
            e.to_string()
                .starts_with("--set process.gpf.enabled=false: "),
            "{e}"
        );
        assert!(e.message.contains("\"gpf\""), "{e}");
        let e = run(&["process[5].enabled=false"]).expect_err("out of range");
        assert!(e.message.contains("has 2"), "{e}");
        let e = run(&["mission.name.x=1"]).expect_err("a value");
        assert!(e.message.contains("`mission.name` is a value"), "{e}");
        for bad in ["=1", "a..b=1", "a[x]=1", "nothing"] {
            assert!(parse_arg(bad).is_err(), "{bad}");
        }
    }
}
