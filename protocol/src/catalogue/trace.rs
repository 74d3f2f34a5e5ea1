//! Tracing one serde type's binary layout with serde-reflection: the
//! payload table keeps one such function per type (`PayloadCodec::trace`),
//! and `layout` runs them all into one registry.

use serde_reflection::{Format, Tracer};

/// Traces `T` into `tracer` and returns its format.
pub fn trace<T: serde::de::DeserializeOwned>(
    tracer: &mut Tracer,
) -> serde_reflection::Result<Format> {
    tracer.trace_simple_type::<T>().map(|(format, _)| format)
}
