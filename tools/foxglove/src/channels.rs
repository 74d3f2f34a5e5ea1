//! The channel table: every bus message name (topic `/<NAME>`, the
//! catalogue's JSON Schema) and every derived scene channel, with the ids
//! clients subscribe by. Shared by the live server and the export, so
//! that both name topics the same way.
//!
//! A catalogue name is advertised before anything is heard, as `/<NAME>`;
//! the first source heard publishing it owns that topic, and each further
//! source gets `/<NAME>/<source>`. A name outside the catalogue is added
//! when first heard. A frame whose schema id this build does not know
//! goes, raw with its header, to `/<NAME>/<source>/raw` (schema
//! `RawFrame`), never decoded as something else.

use std::collections::HashMap;
use std::sync::Arc;

use oberon_logfile::export::{raw_frame_schema, RAW_FRAME};
use oberon_protocol::payloads::{payload_codec, MESSAGES};

use crate::scene::Derived;

/// What a channel carries.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Kind {
    /// Messages of `name` (from one source once one is heard), decoded
    /// to JSON; `raw` when the schema id is unknown.
    Bus {
        name: String,
        raw: bool,
    },
    Derived(Derived),
}

#[derive(Debug, Clone)]
pub struct Channel {
    pub id: u64,
    pub topic: String,
    pub schema_name: String,
    /// The JSON Schema, as text.
    pub schema: Arc<str>,
    pub kind: Kind,
}

/// Bus channels by (name, source, schema id).
type BusKey = (String, String, u32);

#[derive(Debug)]
pub struct Table {
    channels: Vec<Channel>,
    by_key: HashMap<BusKey, u64>,
    /// Catalogue names advertised but not yet owned by a source.
    unowned: HashMap<String, u64>,
    /// How many sources each name has.
    sources: HashMap<String, usize>,
    derived: HashMap<Derived, u64>,
}

impl Default for Table {
    fn default() -> Self {
        Table::new()
    }
}

impl Table {
    /// The derived channels and one channel per catalogue message.
    pub fn new() -> Table {
        let mut t = Table {
            channels: Vec::new(),
            by_key: HashMap::new(),
            unowned: HashMap::new(),
            sources: HashMap::new(),
            derived: HashMap::new(),
        };
        for d in Derived::ALL {
            let id = t.push(
                d.topic().to_owned(),
                d.schema_name(),
                d.schema().into(),
                Kind::Derived(d),
            );
            t.derived.insert(d, id);
        }
        for m in MESSAGES {
            let schema = (m.codec.json_schema)().to_string();
            let kind = Kind::Bus {
                name: m.name.to_owned(),
                raw: false,
            };
            let id = t.push(
                format!("/{}", m.name),
                m.codec.type_name,
                schema.into(),
                kind,
            );
            t.unowned.insert(m.name.to_owned(), id);
        }
        t
    }

    fn push(&mut self, topic: String, schema_name: &str, schema: Arc<str>, kind: Kind) -> u64 {
        // Ids from 1: some clients treat 0 as "none".
        let id = self.channels.len() as u64 + 1;
        self.channels.push(Channel {
            id,
            topic,
            schema_name: schema_name.to_owned(),
            schema,
            kind,
        });
        id
    }

    pub fn all(&self) -> &[Channel] {
        &self.channels
    }

    pub fn get(&self, id: u64) -> Option<&Channel> {
        let i = usize::try_from(id).ok()?.checked_sub(1)?;
        self.channels.get(i)
    }

    pub fn derived(&self, d: Derived) -> u64 {
        self.derived.get(&d).copied().unwrap_or(0)
    }

    /// The channel of a frame, and whether it is new (to advertise).
    pub fn bus(&mut self, name: &str, source: &str, schema: u32) -> (u64, bool) {
        let key = (name.to_owned(), source.to_owned(), schema);
        if let Some(&id) = self.by_key.get(&key) {
            return (id, false);
        }
        let codec = payload_codec(schema);
        let catalogue_schema = MESSAGES
            .iter()
            .find(|m| m.name == name)
            .map(|m| m.codec.schema);
        // The pre-advertised `/<NAME>` goes to the first source sending the
        // catalogue's type.
        if catalogue_schema == Some(schema) {
            if let Some(id) = self.unowned.remove(name) {
                self.by_key.insert(key, id);
                *self.sources.entry(name.to_owned()).or_default() += 1;
                return (id, false);
            }
        }
        let n = self.sources.entry(name.to_owned()).or_default();
        *n += 1;
        let first = *n == 1 && catalogue_schema.is_none();
        let (topic, type_name, text, raw) = match codec {
            Some(c) if first => (format!("/{name}"), c.type_name, (c.json_schema)(), false),
            Some(c) if catalogue_schema.is_none_or(|s| s == schema) => (
                format!("/{name}/{source}"),
                c.type_name,
                (c.json_schema)(),
                false,
            ),
            Some(c) => (
                format!("/{name}/{source}/{}", c.type_name),
                c.type_name,
                (c.json_schema)(),
                false,
            ),
            None => (
                format!("/{name}/{source}/raw"),
                RAW_FRAME,
                raw_frame_schema(),
                true,
            ),
        };
        let kind = Kind::Bus {
            name: name.to_owned(),
            raw,
        };
        let id = self.push(topic, type_name, text.to_string().into(), kind);
        self.by_key.insert(key, id);
        (id, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use oberon_protocol::payloads::{HEADING, VEHICLE_POSE};
    use oberon_protocol::Topic;

    fn schema_of<T: oberon_protocol::topic::Payload>(_: &Topic<T>) -> u32 {
        T::SCHEMA
    }

    #[test]
    fn topics_per_name_and_source() {
        let mut t = Table::new();
        let n = t.all().len();
        let h = schema_of(&HEADING);
        let (a, new) = t.bus("HEADING", "sampler", h);
        assert!(!new, "advertised up front");
        assert_eq!(t.get(a).map(|c| c.topic.as_str()), Some("/HEADING"));
        assert_eq!(t.bus("HEADING", "sampler", h), (a, false));
        let (b, new) = t.bus("HEADING", "replay", h);
        assert!(new);
        assert_eq!(t.get(b).map(|c| c.topic.as_str()), Some("/HEADING/replay"));
        let (c, _) = t.bus("HEADING", "x", 0xdead_beef);
        assert_eq!(t.get(c).map(|c| c.topic.as_str()), Some("/HEADING/x/raw"));
        let (d, new) = t.bus("HELM_NOTE", "helm", schema_of(&VEHICLE_POSE));
        assert!(new);
        assert_eq!(t.get(d).map(|c| c.topic.as_str()), Some("/HELM_NOTE"));
        assert_eq!(t.all().len(), n + 3);
        assert!(t.get(0).is_none() && t.get(u64::MAX).is_none());
        assert_eq!(
            t.get(t.derived(Derived::World)).map(|c| c.topic.as_str()),
            Some("/scene/world")
        );
    }
}
