//! One section of a mission file, deserialised strictly where it stands in
//! the whole text, so that an error carries the file's line, column and the
//! full key (`app.watchdog.max_depth`).

use std::fmt;
use std::marker::PhantomData;

use serde::de::{DeserializeOwned, DeserializeSeed, IgnoredAny, MapAccess, Visitor};
use serde::Deserialize;

use super::error::{lines, unknown_field, MissionError};
use super::locate::path_at;

/// Deserialises the table at `path` (`["app", "watchdog"]`) of the TOML
/// `text` read from `file`. A missing table reads as an empty one, so a
/// section whose fields all have defaults may be left out.
pub fn section<T: DeserializeOwned>(
    text: &str,
    file: &str,
    path: &[&str],
) -> Result<T, MissionError> {
    let de = toml::Deserializer::parse(text).map_err(|e| at(text, file, path, e))?;
    let seed = Descend::<T> {
        path,
        _target: PhantomData,
    };
    seed.deserialize(de).map_err(|e| at(text, file, path, e))
}

/// `[mission] time_scale` (1 when absent): mission seconds per wall second.
pub fn time_scale(text: &str, file: &str) -> Result<f64, MissionError> {
    #[derive(Deserialize)]
    struct Info {
        #[serde(default = "one")]
        time_scale: f64,
    }
    fn one() -> f64 {
        1.0
    }
    let info: Info = section(text, file, &["mission"])?;
    if !(info.time_scale.is_finite() && (1e-3..=100.0).contains(&info.time_scale)) {
        return Err(MissionError {
            key: Some("mission.time_scale".into()),
            ..MissionError::file(
                file,
                format!("must be in [1e-3, 100], not {}", info.time_scale),
            )
        });
    }
    Ok(info.time_scale)
}

fn at(text: &str, file: &str, path: &[&str], e: toml::de::Error) -> MissionError {
    let span = e.span();
    let message = e.message().trim().to_owned();
    let key = span
        .as_ref()
        .and_then(|s| path_at(text, s.start))
        .or_else(|| unknown_field(&message).map(|k| format!("{}.{k}", path.join("."))))
        .or_else(|| Some(path.join(".")));
    let (line, column) = span.map(|s| lines(text, s.start)).unzip();
    MissionError {
        file: file.to_owned(),
        line,
        column,
        key,
        set: None,
        message,
    }
}

/// Walks down `path` and deserialises a `T` there; everything else is
/// skipped unread.
struct Descend<'p, T> {
    path: &'p [&'p str],
    _target: PhantomData<fn() -> T>,
}

impl<'de, T: DeserializeOwned> DeserializeSeed<'de> for Descend<'_, T> {
    type Value = T;

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<T, D::Error> {
        match self.path.split_first() {
            None => T::deserialize(d),
            Some(_) => d.deserialize_map(self),
        }
    }
}

impl<'de, T: DeserializeOwned> Visitor<'de> for Descend<'_, T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a table holding `{}`", self.path.join("."))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        let (first, rest) = self.path.split_first().expect("visited with a path");
        let mut found = None;
        while let Some(key) = map.next_key::<String>()? {
            if key == *first && found.is_none() {
                found = Some(map.next_value_seed(Descend::<T> {
                    path: rest,
                    _target: PhantomData,
                })?);
            } else {
                map.next_value::<IgnoredAny>()?;
            }
        }
        match found {
            Some(value) => Ok(value),
            None => T::deserialize(serde::de::value::MapDeserializer::<
                '_,
                std::iter::Empty<((), ())>,
                A::Error,
            >::new(std::iter::empty())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize, PartialEq)]
    #[serde(deny_unknown_fields)]
    struct Watchdog {
        max_depth: f64,
        #[serde(default)]
        quiet: bool,
    }

    const TEXT: &str =
        "[mission]\nname = \"t\"\ntime_scale = 4\n\n[app.watchdog]\nmax_depth = 3.5\n";

    #[test]
    fn reads_a_nested_section_and_the_time_scale() {
        let w: Watchdog = section(TEXT, "m.toml", &["app", "watchdog"]).expect("valid");
        assert_eq!(
            w,
            Watchdog {
                max_depth: 3.5,
                quiet: false
            }
        );
        assert_eq!(time_scale(TEXT, "m.toml").expect("valid"), 4.0);
    }

    #[test]
    fn an_unknown_key_names_file_line_and_full_key() {
        let text = format!("{TEXT}depth_max = 2\n");
        let e = section::<Watchdog>(&text, "m.toml", &["app", "watchdog"]).expect_err("unknown");
        assert_eq!(e.line, Some(7), "{e}");
        assert_eq!(e.key.as_deref(), Some("app.watchdog.depth_max"), "{e}");
        assert!(e.to_string().starts_with("m.toml:7:"), "{e}");
    }

    #[test]
    fn a_wrong_type_names_the_key() {
        let text = TEXT.replace("3.5", "\"deep\"");
        let e = section::<Watchdog>(&text, "m.toml", &["app", "watchdog"]).expect_err("a string");
        assert_eq!(e.key.as_deref(), Some("app.watchdog.max_depth"), "{e}");
        assert_eq!(e.line, Some(6));
    }

    #[test]
    fn a_missing_section_reads_as_empty() {
        let e =
            section::<Watchdog>(TEXT, "m.toml", &["app", "other"]).expect_err("max_depth needed");
        assert!(e.message.contains("max_depth"), "{e}");
        #[derive(Debug, Deserialize, Default, PartialEq)]
        struct AllDefault {
            #[serde(default)]
            quiet: bool,
        }
        let d: AllDefault = section(TEXT, "m.toml", &["app", "other"]).expect("defaults");
        assert_eq!(d, AllDefault::default());
    }

    #[test]
    fn time_scale_is_checked() {
        let text = TEXT.replace("time_scale = 4", "time_scale = 1e9");
        assert!(time_scale(&text, "m.toml").is_err());
    }
}
