//! Strict JSON Schemas of the payload types, made by schemars from the
//! types themselves (their doc comments become descriptions, their
//! `unit` extensions units), and the field list read back from a schema.
//!
//! Strict means: every property required (an `Option` is required and
//! nullable: JSON export always writes it, as `null` when absent),
//! `additionalProperties: false` on every struct, enums as `enum`/`oneOf`,
//! and the unit repeated at the end of each description.

use schemars::generate::SchemaSettings;
use schemars::transform::RecursiveTransform;
use schemars::{JsonSchema, Schema};
use serde_json::{Map, Value};

/// The strict JSON Schema (draft 2020-12) of a payload type.
pub fn json_schema<T: JsonSchema>() -> Value {
    SchemaSettings::draft2020_12()
        .with_transform(RecursiveTransform(strict as fn(&mut Schema)))
        .into_generator()
        .into_root_schema_for::<T>()
        .to_value()
}

fn strict(schema: &mut Schema) {
    let Some(object) = schema.as_object_mut() else {
        return;
    };
    if let Some(Value::Object(properties)) = object.get("properties") {
        let names = properties.keys().cloned().map(Value::String).collect();
        object.insert("required".into(), Value::Array(names));
        object.insert("additionalProperties".into(), Value::Bool(false));
    }
    if let Some(Value::String(unit)) = object.get("unit").cloned() {
        let text = match object.get("description") {
            Some(Value::String(d)) => format!("{d} Unit: {unit}."),
            _ => format!("Unit: {unit}."),
        };
        object.insert("description".into(), Value::String(text));
    }
}

/// One field of a payload, as `msg show` and `pub` see it.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct FieldDoc {
    /// Dotted path: `output.port`, `landmarks[].x`.
    pub path: String,
    /// JSON type(s): `number`, `integer`, `string`, `boolean`, `array`,
    /// `object`, an enum's values (`manual|helm|off`); `|null` when nullable.
    pub ty: String,
    /// SI unit (or `rad`, `1` for dimensionless), when the field has one.
    pub unit: Option<String>,
    /// What it means.
    pub description: String,
}

/// The fields of a schema made by [`json_schema`], nested ones flattened.
pub fn fields(schema: &Value) -> Vec<FieldDoc> {
    let defs = schema.get("$defs").and_then(Value::as_object);
    let mut out = Vec::new();
    walk(schema, defs, "", &mut out, 0);
    out
}

/// The field at a dotted path, if the schema has it.
pub fn field<'a>(fields: &'a [FieldDoc], path: &str) -> Option<&'a FieldDoc> {
    fields.iter().find(|f| f.path == path)
}

fn resolve<'a>(schema: &'a Value, defs: Option<&'a Map<String, Value>>) -> &'a Value {
    let reference = schema.get("$ref").and_then(Value::as_str);
    match reference.and_then(|r| r.strip_prefix("#/$defs/")) {
        Some(name) => defs.and_then(|d| d.get(name)).unwrap_or(schema),
        None => schema,
    }
}

fn walk(
    schema: &Value,
    defs: Option<&Map<String, Value>>,
    prefix: &str,
    out: &mut Vec<FieldDoc>,
    depth: usize,
) {
    // Payloads nest a few levels; a deeper schema is not ours.
    if depth > 8 {
        return;
    }
    let schema = resolve(schema, defs);
    let Some(properties) = schema.get("properties").and_then(Value::as_object) else {
        return;
    };
    for (name, property) in properties {
        let path = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        let (target, nullable) = unwrap_nullable(property, defs);
        let mut ty = type_of(target, defs);
        if nullable || type_list(property).contains(&"null") {
            ty.push_str("|null");
        }
        out.push(FieldDoc {
            path: path.clone(),
            ty,
            unit: property
                .get("unit")
                .or_else(|| target.get("unit"))
                .and_then(Value::as_str)
                .map(str::to_owned),
            description: plain_description(property, target),
        });
        walk(target, defs, &path, out, depth + 1);
        if let Some(items) = target.get("items") {
            walk(items, defs, &format!("{path}[]"), out, depth + 1);
        }
    }
}

/// `anyOf: [{$ref}, {type: null}]` (an optional struct or enum) is the
/// referenced schema, nullable.
fn unwrap_nullable<'a>(
    property: &'a Value,
    defs: Option<&'a Map<String, Value>>,
) -> (&'a Value, bool) {
    if let Some(Value::Array(options)) = property.get("anyOf") {
        let non_null: Vec<&Value> = options
            .iter()
            .filter(|o| o.get("type").and_then(Value::as_str) != Some("null"))
            .collect();
        if non_null.len() == 1 && options.len() == 2 {
            return (resolve(non_null[0], defs), true);
        }
    }
    (resolve(property, defs), false)
}

fn type_list(schema: &Value) -> Vec<&str> {
    match schema.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(ts)) => ts.iter().filter_map(Value::as_str).collect(),
        _ => Vec::new(),
    }
}

fn type_of(schema: &Value, defs: Option<&Map<String, Value>>) -> String {
    let values = enum_values(schema, defs);
    if !values.is_empty() {
        return values.join("|");
    }
    let types: Vec<&str> = type_list(schema)
        .into_iter()
        .filter(|t| *t != "null")
        .collect();
    if types.is_empty() {
        "any".into()
    } else {
        types.join("|")
    }
}

/// The values of a string enum (`enum` or a `oneOf` of `const`s).
fn enum_values(schema: &Value, defs: Option<&Map<String, Value>>) -> Vec<String> {
    let schema = resolve(schema, defs);
    if let Some(Value::Array(values)) = schema.get("enum") {
        return values
            .iter()
            .filter_map(Value::as_str)
            .map(str::to_owned)
            .collect();
    }
    if let Some(Value::Array(variants)) = schema.get("oneOf") {
        return variants
            .iter()
            .filter_map(|v| v.get("const").and_then(Value::as_str).map(str::to_owned))
            .collect();
    }
    Vec::new()
}

/// The description without the unit sentence `strict` appended.
fn plain_description(property: &Value, target: &Value) -> String {
    let text = property
        .get("description")
        .or_else(|| target.get("description"))
        .and_then(Value::as_str)
        .unwrap_or("");
    match text.rfind(" Unit: ") {
        Some(at) => text[..at].to_owned(),
        None => text.strip_prefix("Unit: ").map_or(text, |_| "").to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::payloads::{Heading, LandmarkObs, PidSetpoint, PidStatus};

    #[test]
    fn schemas_are_strict_and_carry_units() {
        let heading = json_schema::<Heading>();
        assert_eq!(heading["additionalProperties"], false);
        assert_eq!(heading["required"], serde_json::json!(["heading", "sigma"]));
        assert_eq!(heading["properties"]["heading"]["unit"], "rad");
        let description = heading["properties"]["heading"]["description"].as_str();
        assert!(
            description.is_some_and(|d| d.ends_with("Unit: rad.")),
            "{description:?}"
        );

        let obs = fields(&json_schema::<LandmarkObs>());
        let label = field(&obs, "label").expect("label");
        assert_eq!(label.ty, "integer|null");
        assert_eq!(
            field(&obs, "range").and_then(|f| f.unit.as_deref()),
            Some("m")
        );
    }

    #[test]
    fn options_are_required_and_nullable_and_enums_list_their_values() {
        let setpoint = json_schema::<PidSetpoint>();
        let required = setpoint["required"].as_array().map(Vec::len);
        assert_eq!(required, Some(4), "{setpoint}");
        let list = fields(&setpoint);
        assert_eq!(
            field(&list, "mode").map(|f| f.ty.as_str()),
            Some("manual|helm|off|null")
        );
        assert_eq!(
            field(&list, "heading").map(|f| f.ty.as_str()),
            Some("number|null")
        );

        let status = fields(&json_schema::<PidStatus>());
        assert_eq!(
            field(&status, "stopped").map(|f| f.ty.as_str()),
            Some("string|null")
        );
        assert_eq!(
            field(&status, "output.port").and_then(|f| f.unit.as_deref()),
            Some("1")
        );
        // Nested structs are strict too.
        let schema = json_schema::<PidStatus>();
        assert_eq!(
            schema["$defs"]["ThrusterCmd"]["additionalProperties"],
            false
        );
    }
}
