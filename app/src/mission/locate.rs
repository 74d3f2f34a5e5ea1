//! Where a key is in a TOML text: line numbers and dotted key paths, for
//! error messages that name the file, line and key.

use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Seg {
    Key(String),
    Index(usize),
}

/// Parses `pid.helm.waypoints[3]` or `process[2].name` into segments.
pub fn parse_path(path: &str) -> Vec<Seg> {
    let mut segs = Vec::new();
    for part in path.split('.') {
        let mut rest = part;
        if let Some(i) = rest.find('[') {
            if i > 0 {
                segs.push(Seg::Key(rest[..i].to_owned()));
            }
            rest = &rest[i..];
            while let Some(stripped) = rest.strip_prefix('[') {
                let Some(end) = stripped.find(']') else { break };
                if let Ok(n) = stripped[..end].parse() {
                    segs.push(Seg::Index(n));
                }
                rest = &stripped[end + 1..];
            }
        } else if !rest.is_empty() {
            segs.push(Seg::Key(rest.to_owned()));
        }
    }
    segs
}

/// Formats segments back as a dotted path.
pub fn format_path(segs: &[Seg]) -> String {
    let mut out = String::new();
    for s in segs {
        match s {
            Seg::Key(k) => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(k);
            }
            Seg::Index(i) => out.push_str(&format!("[{i}]")),
        }
    }
    out
}

/// 1-based line and column of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text.as_bytes()[..offset];
    let line = before.iter().filter(|b| **b == b'\n').count() + 1;
    let col = offset
        - before
            .iter()
            .rposition(|b| *b == b'\n')
            .map_or(0, |p| p + 1)
        + 1;
    (line, col)
}

/// The span of the key (or array element) at `path`, as precisely as the
/// document allows; falls back to the deepest part of the path that exists.
pub fn span_of(text: &str, path: &[Seg]) -> Option<Range<usize>> {
    let doc = DeTable::parse(text).ok()?;
    let mut best = None;
    let mut table: Option<&DeTable<'_>> = Some(doc.get_ref());
    let mut value: Option<&Spanned<DeValue<'_>>> = None;
    for seg in path {
        let next = match (seg, table, value) {
            (Seg::Key(k), Some(t), _) => {
                t.iter()
                    .find(|(key, _)| key.get_ref() == k)
                    .map(|(key, v)| {
                        best = Some(key.span());
                        v
                    })
            }
            (Seg::Index(i), _, Some(v)) => match v.get_ref() {
                DeValue::Array(a) => a.get(*i).inspect(|e| best = Some(e.span())),
                _ => None,
            },
            _ => None,
        };
        let Some(v) = next else { break };
        value = Some(v);
        table = match v.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    best
}

/// The dotted path of the innermost key whose key or value span holds `offset`.
pub fn path_at(text: &str, offset: usize) -> Option<String> {
    let doc = DeTable::parse(text).ok()?;
    let mut segs = Vec::new();
    walk_table(doc.get_ref(), offset, &mut segs);
    (!segs.is_empty()).then(|| format_path(&segs))
}

fn holds(span: &Range<usize>, offset: usize) -> bool {
    span.start <= offset && offset < span.end.max(span.start + 1)
}

fn walk_table(t: &DeTable<'_>, offset: usize, segs: &mut Vec<Seg>) -> bool {
    for (key, v) in t.iter() {
        if holds(&key.span(), offset) || holds(&v.span(), offset) {
            segs.push(Seg::Key(key.get_ref().to_string()));
            walk_value(v, offset, segs);
            return true;
        }
        // Tables under a [header] span their header only: look inside too.
        let mut inner = vec![Seg::Key(key.get_ref().to_string())];
        if walk_value(v, offset, &mut inner) && inner.len() > 1 {
            segs.extend(inner);
            return true;
        }
    }
    false
}

fn walk_value(v: &Spanned<DeValue<'_>>, offset: usize, segs: &mut Vec<Seg>) -> bool {
    match v.get_ref() {
        DeValue::Table(t) => walk_table(t, offset, segs),
        DeValue::Array(a) => {
            for (i, e) in a.iter().enumerate() {
                let mut inner = vec![Seg::Index(i)];
                let found_inside = walk_value(e, offset, &mut inner);
                if found_inside || holds(&e.span(), offset) {
                    segs.extend(inner);
                    return true;
                }
            }
            false
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "[mission]\nname = \"x\"\n\n[pid.helm]\nwaypoints = [[1, 2], [3, 4]]\nradius = 1\n\n[[process]]\nname = \"a\"\n[[process]]\nname = \"b\"\n";

    #[test]
    fn paths_round_trip() {
        let p = parse_path("pid.helm.waypoints[1]");
        assert_eq!(p.len(), 4);
        assert_eq!(format_path(&p), "pid.helm.waypoints[1]");
        assert_eq!(
            format_path(&parse_path("process[1].name")),
            "process[1].name"
        );
    }

    #[test]
    fn spans_find_lines() {
        let span = span_of(DOC, &parse_path("pid.helm.radius")).expect("found");
        assert_eq!(line_col(DOC, span.start).0, 6);
        let span = span_of(DOC, &parse_path("process[1].name")).expect("found");
        assert_eq!(line_col(DOC, span.start).0, 11);
        let span = span_of(DOC, &parse_path("pid.helm.waypoints[1]")).expect("found");
        assert_eq!(line_col(DOC, span.start), (5, 22));
    }

    #[test]
    fn offsets_find_keys() {
        let at = DOC.find("radius = 1").expect("in doc") + 9;
        assert_eq!(path_at(DOC, at).as_deref(), Some("pid.helm.radius"));
        let at = DOC.rfind("\"b\"").expect("in doc");
        assert_eq!(path_at(DOC, at).as_deref(), Some("process[1].name"));
    }
}
