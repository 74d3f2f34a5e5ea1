//! The blackboard: latest value and reception time of each variable.

use std::collections::HashMap;

use oberon_protocol::payloads::{payload_codec, VsiReply};
use oberon_protocol::HeaderRef;
use serde::{Deserialize, Serialize};
use tokio::time::Instant;

/// `[vsi]` in a mission file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settings {
    /// Name globs of the broadcasts the VSI stores.
    pub variables: Vec<String>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            variables: vec!["HEADING".into(), "YAW_RATE".into(), "DEPTH".into()],
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key}: {message}")]
pub struct SettingsError {
    pub key: String,
    pub message: String,
}

impl Settings {
    pub fn validate(&self) -> Result<(), SettingsError> {
        for (i, g) in self.variables.iter().enumerate() {
            if !oberon_protocol::glob::is_valid_glob(g) {
                return Err(SettingsError {
                    key: format!("variables[{i}]"),
                    message: format!("{g:?} is not a name glob (1-64 of A-Z 0-9 _ - * ?)"),
                });
            }
        }
        Ok(())
    }
}

#[derive(Debug, Clone)]
struct Entry {
    source: String,
    stamp: u64,
    schema: u32,
    payload: Vec<u8>,
    received: Instant,
}

/// Latest value of every variable, keyed by message name.
#[derive(Debug)]
pub struct Blackboard {
    time_scale: f64,
    entries: HashMap<String, Entry>,
}

impl Blackboard {
    pub fn new(time_scale: f64) -> Blackboard {
        Blackboard {
            time_scale,
            entries: HashMap::new(),
        }
    }

    /// Deposits a message; the newest reception wins.
    pub fn store(&mut self, header: &HeaderRef<'_>, payload: &[u8], now: Instant) {
        let entry = Entry {
            source: header.source.to_owned(),
            stamp: header.stamp,
            schema: header.schema,
            payload: payload.to_vec(),
            received: now,
        };
        match self.entries.get_mut(header.name) {
            Some(e) => *e = entry,
            None => {
                self.entries.insert(header.name.to_owned(), entry);
            }
        }
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The answer to a query for `variable` at `now`.
    pub fn reply(&self, variable: &str, now: Instant) -> VsiReply {
        let Some(e) = self.entries.get(variable) else {
            return VsiReply {
                variable: variable.to_owned(),
                found: false,
                value: f64::NAN,
                sigma: f64::NAN,
                ..VsiReply::default()
            };
        };
        let (value, sigma) = principal(e.schema, &e.payload);
        VsiReply {
            variable: variable.to_owned(),
            found: true,
            value,
            sigma,
            stamp: e.stamp,
            age: (now - e.received).as_secs_f64() * self.time_scale,
            source: e.source.clone(),
            schema: e.schema,
            payload: e.payload.clone(),
        }
    }
}

/// The principal scalar of a payload and its sigma (NaN when there is none):
/// a bare number, or the first of `value`, `heading`, `depth`, `rate`, or
/// else the first numeric field of a record.
pub fn principal(schema: u32, payload: &[u8]) -> (f64, f64) {
    let Some(codec) = payload_codec(schema) else {
        return (f64::NAN, f64::NAN);
    };
    let Ok(json) = (codec.to_json)(payload) else {
        return (f64::NAN, f64::NAN);
    };
    match json {
        serde_json::Value::Number(n) => (n.as_f64().unwrap_or(f64::NAN), f64::NAN),
        serde_json::Value::Object(map) => {
            let num = |k: &str| map.get(k).and_then(|v| v.as_f64());
            let value = ["value", "heading", "depth", "rate"]
                .iter()
                .find_map(|k| num(k))
                .or_else(|| {
                    map.iter()
                        .find(|(k, _)| *k != "sigma")
                        .and_then(|(_, v)| v.as_f64())
                })
                .unwrap_or(f64::NAN);
            (value, num("sigma").unwrap_or(f64::NAN))
        }
        _ => (f64::NAN, f64::NAN),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use oberon_protocol::codec::encode_to_vec;
    use oberon_protocol::payloads::{Depth, Heading, YawRate};
    use oberon_protocol::Payload;
    use std::time::Duration;

    fn header<'a>(name: &'a str, schema: u32, stamp: u64) -> HeaderRef<'a> {
        HeaderRef {
            name,
            source: "sampler",
            dest: None,
            seq: 1,
            stamp,
            schema,
        }
    }

    #[tokio::test(start_paused = true)]
    async fn keeps_the_latest_value_and_its_age() {
        let mut b = Blackboard::new(1.0);
        let t0 = Instant::now();
        let h1 = encode_to_vec(
            &Heading {
                heading: 0.1,
                sigma: 0.01,
            },
            "t",
        )
        .expect("encodes");
        let h2 = encode_to_vec(
            &Heading {
                heading: 0.2,
                sigma: 0.02,
            },
            "t",
        )
        .expect("encodes");
        b.store(&header("HEADING", Heading::SCHEMA, 7), &h1, t0);
        tokio::time::advance(Duration::from_millis(100)).await;
        b.store(&header("HEADING", Heading::SCHEMA, 8), &h2, Instant::now());
        tokio::time::advance(Duration::from_millis(250)).await;
        let r = b.reply("HEADING", Instant::now());
        assert!(r.found);
        assert_eq!((r.value, r.sigma, r.stamp), (0.2, 0.02, 8));
        assert!((r.age - 0.25).abs() < 1e-9);
        assert_eq!(r.source, "sampler");
        assert_eq!(r.payload, h2);
    }

    #[tokio::test(start_paused = true)]
    async fn ages_are_in_mission_time() {
        let mut b = Blackboard::new(4.0);
        let d = encode_to_vec(
            &Depth {
                depth: 1.0,
                sigma: 0.1,
            },
            "t",
        )
        .expect("encodes");
        b.store(&header("DEPTH", Depth::SCHEMA, 1), &d, Instant::now());
        tokio::time::advance(Duration::from_millis(100)).await;
        assert!((b.reply("DEPTH", Instant::now()).age - 0.4).abs() < 1e-9);
    }

    #[test]
    fn unknown_variables_are_not_found() {
        let b = Blackboard::new(1.0);
        let r = b.reply("NOPE", Instant::now());
        assert!(!r.found && r.value.is_nan());
        assert_eq!(r.variable, "NOPE");
    }

    #[test]
    fn principal_scalars() {
        let rate = encode_to_vec(&YawRate { rate: -0.5 }, "t").expect("encodes");
        assert_eq!(principal(YawRate::SCHEMA, &rate).0, -0.5);
        let x = encode_to_vec(&3.25f64, "t").expect("encodes");
        assert_eq!(principal(f64::SCHEMA, &x).0, 3.25);
        let (v, s) = principal(0xdead_beef, &[1, 2, 3]);
        assert!(v.is_nan() && s.is_nan());
    }

    #[test]
    fn bad_globs_are_rejected() {
        let s = Settings {
            variables: vec!["HEADING".into(), "bad glob!".into()],
        };
        assert_eq!(s.validate().expect_err("invalid").key, "variables[1]");
    }
}
