//! The exact binary layout of everything on the wire, traced from the
//! serde types by serde-reflection: field order, integer widths, options,
//! sequences, enum variants. With the codec's rules (docs/wire-protocol.md:
//! fixed-width little-endian integers, u64 lengths, u32 variant indices)
//! it is enough to encode and decode every payload in another language;
//! serde-generate reads this registry as it is.
//!
//! [`golden`] is the contract checked into `protocol/catalogue.json`: a
//! payload's layout may change only together with its type's version.

use std::collections::BTreeMap;

use serde_json::{json, Value};
use serde_reflection::{
    ContainerFormat, Format, Named, Registry, Tracer, TracerConfig, VariantFormat,
};

use crate::catalogue::trace::trace;
use crate::control::{Control, Hello, HelloReply, Overflow, RefuseReason, PROTOCOL_VERSION};
use crate::header::Header;
use crate::payloads::{AlarmLevel, MapFilter, PidAxis, PidMode, PlaybackCommand, PAYLOAD_TYPES};

/// Why the layouts could not be traced (a payload type serde-reflection
/// cannot follow: a bug of this build, never of input).
#[derive(Debug, thiserror::Error)]
#[error("cannot trace the layout of {what}: {reason}")]
pub struct LayoutError {
    what: String,
    reason: String,
}

fn traced<T>(what: &str, result: serde_reflection::Result<T>) -> Result<T, LayoutError> {
    result.map_err(|e| LayoutError {
        what: what.to_owned(),
        reason: e.to_string(),
    })
}

/// The whole wire: every payload type, the header, the handshake and the
/// control frames, with the formats of the payload types themselves.
/// The formats are keyed by schema id: two versions of a type share its name.
pub fn registry() -> Result<(Registry, BTreeMap<u32, Format>), LayoutError> {
    let mut tracer = Tracer::new(TracerConfig::default());
    let mut tops = BTreeMap::new();
    for codec in PAYLOAD_TYPES {
        let format = traced(codec.type_name, (codec.trace)(&mut tracer))?;
        tops.insert(codec.schema, format);
    }
    // Enums nested in other types are traced on their own so that every
    // variant is seen, not only the first.
    traced("PidMode", trace::<PidMode>(&mut tracer))?;
    traced("PidAxis", trace::<PidAxis>(&mut tracer))?;
    traced("MapFilter", trace::<MapFilter>(&mut tracer))?;
    traced("AlarmLevel", trace::<AlarmLevel>(&mut tracer))?;
    traced("PlaybackCommand", trace::<PlaybackCommand>(&mut tracer))?;
    traced("Overflow", trace::<Overflow>(&mut tracer))?;
    traced("RefuseReason", trace::<RefuseReason>(&mut tracer))?;
    traced("Header", trace::<Header>(&mut tracer))?;
    traced("Hello", trace::<Hello>(&mut tracer))?;
    traced("HelloReply", trace::<HelloReply>(&mut tracer))?;
    traced("Control", trace::<Control>(&mut tracer))?;
    let registry = traced("the registry", tracer.registry())?;
    Ok((registry, tops))
}

/// A type's format with every container it refers to, as JSON.
pub fn closure(top: &Format, registry: &Registry) -> Value {
    let mut seen = BTreeMap::new();
    let mut pending = Vec::new();
    names_in_format(top, &mut pending);
    while let Some(name) = pending.pop() {
        if seen.contains_key(&name) {
            continue;
        }
        if let Some(container) = registry.get(&name) {
            names_in_container(container, &mut pending);
            seen.insert(name, container.clone());
        }
    }
    json!({ "format": top, "containers": seen })
}

fn names_in_format(format: &Format, out: &mut Vec<String>) {
    match format {
        Format::TypeName(name) => out.push(name.clone()),
        Format::Option(inner) | Format::Seq(inner) => names_in_format(inner, out),
        Format::TupleArray { content, .. } => names_in_format(content, out),
        Format::Map { key, value } => {
            names_in_format(key, out);
            names_in_format(value, out);
        }
        Format::Tuple(items) => items.iter().for_each(|f| names_in_format(f, out)),
        _ => {}
    }
}

fn names_in_named(fields: &[Named<Format>], out: &mut Vec<String>) {
    fields.iter().for_each(|f| names_in_format(&f.value, out));
}

fn names_in_container(container: &ContainerFormat, out: &mut Vec<String>) {
    match container {
        ContainerFormat::UnitStruct => {}
        ContainerFormat::NewTypeStruct(f) => names_in_format(f, out),
        ContainerFormat::TupleStruct(fs) => fs.iter().for_each(|f| names_in_format(f, out)),
        ContainerFormat::Struct(fields) => names_in_named(fields, out),
        ContainerFormat::Enum(variants) => {
            for variant in variants.values() {
                match &variant.value {
                    VariantFormat::NewType(f) => names_in_format(f, out),
                    VariantFormat::Tuple(fs) => fs.iter().for_each(|f| names_in_format(f, out)),
                    VariantFormat::Struct(fields) => names_in_named(fields, out),
                    _ => {}
                }
            }
        }
    }
}

/// The contract: per payload type its version, schema id and layout; the
/// header and control frames under the protocol version.
pub fn golden() -> Result<Value, LayoutError> {
    let (registry, tops) = registry()?;
    let mut types = serde_json::Map::new();
    for codec in PAYLOAD_TYPES {
        let top = &tops[&codec.schema];
        types.insert(
            format!("{}/v{}", codec.type_name, codec.version),
            json!({
                "version": codec.version,
                "schema": codec.schema,
                "layout": closure(top, &registry),
            }),
        );
    }
    let mut wire = serde_json::Map::new();
    for name in ["Header", "Hello", "HelloReply", "Control"] {
        wire.insert(
            name.to_owned(),
            closure(&Format::TypeName(name.to_owned()), &registry),
        );
    }
    Ok(json!({
        "protocol": PROTOCOL_VERSION,
        "types": types,
        "wire": wire,
    }))
}
