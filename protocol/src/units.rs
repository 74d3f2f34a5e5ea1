//! Quantities with an explicit unit suffix (`90deg`, `50cm`, `250ms`),
//! converted into the unit a field is kept in (SI units and radians on the
//! wire; some mission keys name another unit, such as `heading_deg`).
//!
//! A bare number is already in the field's unit. A suffix of another
//! dimension, an unknown suffix and a value that is not finite are errors.
//! The `de` functions are serde `deserialize_with` helpers for settings;
//! [`with_units`] shows a decoded payload with each value's unit.

use std::f64::consts::PI;
use std::fmt;

/// What a unit measures; only units of one dimension convert.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Angle,
    Length,
    Time,
    Speed,
    AngularRate,
    Frequency,
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Dimension::Angle => "an angle",
            Dimension::Length => "a length",
            Dimension::Time => "a time",
            Dimension::Speed => "a speed",
            Dimension::AngularRate => "an angular rate",
            Dimension::Frequency => "a frequency",
        })
    }
}

/// One unit symbol and its size in the SI unit (radian) of its dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub symbol: &'static str,
    pub dimension: Dimension,
    pub scale: f64,
}

const DEG: f64 = PI / 180.0;
const KNOT: f64 = 1852.0 / 3600.0;

const fn unit(symbol: &'static str, dimension: Dimension, scale: f64) -> Unit {
    Unit {
        symbol,
        dimension,
        scale,
    }
}

/// Every symbol accepted, spellings of one unit side by side.
pub const UNITS: &[Unit] = &[
    unit("rad", Dimension::Angle, 1.0),
    unit("mrad", Dimension::Angle, 1e-3),
    unit("deg", Dimension::Angle, DEG),
    unit("°", Dimension::Angle, DEG),
    unit("m", Dimension::Length, 1.0),
    unit("km", Dimension::Length, 1e3),
    unit("cm", Dimension::Length, 1e-2),
    unit("mm", Dimension::Length, 1e-3),
    unit("s", Dimension::Time, 1.0),
    unit("ms", Dimension::Time, 1e-3),
    unit("us", Dimension::Time, 1e-6),
    unit("µs", Dimension::Time, 1e-6),
    unit("ns", Dimension::Time, 1e-9),
    unit("min", Dimension::Time, 60.0),
    unit("h", Dimension::Time, 3600.0),
    unit("m/s", Dimension::Speed, 1.0),
    unit("cm/s", Dimension::Speed, 1e-2),
    unit("mm/s", Dimension::Speed, 1e-3),
    unit("km/h", Dimension::Speed, 1.0 / 3.6),
    unit("kn", Dimension::Speed, KNOT),
    unit("kt", Dimension::Speed, KNOT),
    unit("rad/s", Dimension::AngularRate, 1.0),
    unit("deg/s", Dimension::AngularRate, DEG),
    unit("°/s", Dimension::AngularRate, DEG),
    // Gyro biases are quoted per hour.
    unit("deg/h", Dimension::AngularRate, DEG / 3600.0),
    unit("°/h", Dimension::AngularRate, DEG / 3600.0),
    unit("Hz", Dimension::Frequency, 1.0),
    unit("hz", Dimension::Frequency, 1.0),
    unit("kHz", Dimension::Frequency, 1e3),
    unit("khz", Dimension::Frequency, 1e3),
];

/// The unit of a symbol, when it is one of [`UNITS`].
pub fn lookup(symbol: &str) -> Option<&'static Unit> {
    UNITS.iter().find(|u| u.symbol == symbol)
}

/// Why a quantity was refused; each names the text it was given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    #[error("{text:?} is not a number with an optional unit (such as 90deg, 50cm, 250ms)")]
    NotANumber { text: String },
    #[error("{text:?}: unknown unit {unit:?} (known: {known})")]
    UnknownUnit {
        text: String,
        unit: String,
        known: String,
    },
    #[error("{text:?}: {given} is {given_dimension}, but this value is {expected_dimension} in {expected}")]
    WrongDimension {
        text: String,
        given: String,
        given_dimension: Dimension,
        expected: String,
        expected_dimension: Dimension,
    },
    #[error("{text:?}: this value is in {expected}, which takes no unit suffix")]
    NoSuffixHere { text: String, expected: String },
    #[error("{text:?} is not a finite number")]
    NotFinite { text: String },
}

fn known_symbols() -> String {
    UNITS.iter().map(|u| u.symbol).collect::<Vec<_>>().join(" ")
}

/// Splits `"1.5e-3 s"` into its number and its (trimmed) suffix.
fn split_number(text: &str) -> Option<(&str, &str)> {
    let b = text.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let digits = |i: &mut usize| {
        let start = *i;
        while *i < b.len() && b[*i].is_ascii_digit() {
            *i += 1;
        }
        *i - start
    };
    let mut mantissa = digits(&mut i);
    if i < b.len() && b[i] == b'.' {
        i += 1;
        mantissa += digits(&mut i);
    }
    if mantissa == 0 {
        return None;
    }
    // An exponent only when digits follow: "2e" is not one, "1em" neither.
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if digits(&mut j) > 0 {
            i = j;
        }
    }
    Some((&text[..i], text[i..].trim()))
}

/// `text` (a number, optionally with a unit suffix) in `field_unit`.
///
/// `field_unit` is the unit the value is kept in (`"rad"`, `"m"`, `"Hz"`,
/// or a unit outside [`UNITS`], which then takes bare numbers only).
pub fn parse_quantity(text: &str, field_unit: &str) -> Result<f64, UnitError> {
    let trimmed = text.trim();
    let (number, suffix) = split_number(trimmed).ok_or_else(|| UnitError::NotANumber {
        text: text.to_owned(),
    })?;
    let value: f64 = number.parse().map_err(|_| UnitError::NotANumber {
        text: text.to_owned(),
    })?;
    let converted = if suffix.is_empty() {
        value
    } else {
        let given = lookup(suffix).ok_or_else(|| UnitError::UnknownUnit {
            text: text.to_owned(),
            unit: suffix.to_owned(),
            known: known_symbols(),
        })?;
        let expected = lookup(field_unit).ok_or_else(|| UnitError::NoSuffixHere {
            text: text.to_owned(),
            expected: field_unit.to_owned(),
        })?;
        if given.dimension != expected.dimension {
            return Err(UnitError::WrongDimension {
                text: text.to_owned(),
                given: given.symbol.to_owned(),
                given_dimension: given.dimension,
                expected: expected.symbol.to_owned(),
                expected_dimension: expected.dimension,
            });
        }
        value * given.scale / expected.scale
    };
    finite(converted, text)
}

/// `value` itself when finite.
pub fn finite(value: f64, text: &str) -> Result<f64, UnitError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(UnitError::NotFinite {
            text: text.to_owned(),
        })
    }
}

/// A decoded payload as `field=value unit` pairs, nested records in
/// braces, for people (`spy`, `log cat`). `unit_of` gets a field's dotted
/// path (`output.port`, `landmarks[].x`) and gives its unit; dimensionless
/// (`1`) and unknown units are left out.
pub fn with_units(value: &serde_json::Value, unit_of: &dyn Fn(&str) -> Option<String>) -> String {
    let mut out = String::new();
    match value {
        serde_json::Value::Object(map) => write_fields(&mut out, map, "", unit_of),
        other => write_value(&mut out, other, "", unit_of),
    }
    out
}

fn write_fields(
    out: &mut String,
    map: &serde_json::Map<String, serde_json::Value>,
    prefix: &str,
    unit_of: &dyn Fn(&str) -> Option<String>,
) {
    for (i, (key, v)) in map.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        let path = if prefix.is_empty() {
            key.clone()
        } else {
            format!("{prefix}.{key}")
        };
        out.push_str(key);
        out.push('=');
        write_value(out, v, &path, unit_of);
    }
}

fn write_value(
    out: &mut String,
    v: &serde_json::Value,
    path: &str,
    unit_of: &dyn Fn(&str) -> Option<String>,
) {
    use serde_json::Value;
    let unit = || unit_of(path).filter(|u| !u.is_empty() && u != "1");
    match v {
        Value::Object(map) => {
            out.push('{');
            write_fields(out, map, path, unit_of);
            out.push('}');
        }
        Value::Array(items) => {
            let item_path = format!("{path}[]");
            out.push('[');
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(", ");
                }
                match item {
                    Value::Object(map) => {
                        out.push('{');
                        write_fields(out, map, &item_path, unit_of);
                        out.push('}');
                    }
                    other => out.push_str(&other.to_string()),
                }
            }
            out.push(']');
            // A numeric array's unit (a position, a covariance) follows it.
            if items.iter().any(Value::is_number) {
                if let Some(u) = unit() {
                    out.push(' ');
                    out.push_str(&u);
                }
            }
        }
        Value::Number(n) => {
            out.push_str(&n.to_string());
            if let Some(u) = unit() {
                out.push(' ');
                out.push_str(&u);
            }
        }
        other => out.push_str(&other.to_string()),
    }
}

/// serde `deserialize_with` helpers: a key takes either a number (in the
/// key's unit) or a string with a unit suffix, for a scalar, an `Option`,
/// a fixed array or a `Vec` of them:
/// `#[serde(deserialize_with = "oberon_protocol::units::de::metres")]`.
/// The longest time any mission key or flag may name (about 116 days):
/// longer is a typo, and would overflow the conversions to `Duration`.
pub const MAX_SECONDS: f64 = 1e7;
/// The rates a process may be asked to run at, in Hz.
pub const RATE_HZ: std::ops::RangeInclusive<f64> = 1e-3..=1e4;

/// `seconds` if it is a finite time in `[0, MAX_SECONDS]` (`> 0` unless
/// `zero_ok`); else what is wrong, for an error that names the key.
pub fn check_seconds(seconds: f64, zero_ok: bool) -> Result<f64, String> {
    let low_ok = if zero_ok {
        seconds >= 0.0
    } else {
        seconds > 0.0
    };
    if seconds.is_finite() && low_ok && seconds <= MAX_SECONDS {
        Ok(seconds)
    } else {
        let low = if zero_ok { "[0" } else { "(0" };
        Err(format!("{seconds} s is outside {low}, {MAX_SECONDS:e}] s"))
    }
}

/// `hz` if it is a rate within [`RATE_HZ`]; else what is wrong.
pub fn check_rate(hz: f64) -> Result<f64, String> {
    if RATE_HZ.contains(&hz) {
        Ok(hz)
    } else {
        Err(format!(
            "{hz} Hz is outside [{:e}, {:e}] Hz",
            RATE_HZ.start(),
            RATE_HZ.end()
        ))
    }
}

/// A period as a `Duration`, never panicking: bounded to [1 us, MAX_SECONDS].
pub fn period(seconds: f64) -> std::time::Duration {
    let s = if seconds.is_nan() {
        MAX_SECONDS
    } else {
        seconds.clamp(1e-6, MAX_SECONDS)
    };
    std::time::Duration::from_secs_f64(s)
}

pub mod de {
    use std::fmt;
    use std::marker::PhantomData;

    use serde::de::{Deserializer, Error, Visitor};
    use serde::Deserialize;

    /// A unit a key is kept in.
    pub trait KeyUnit {
        const SYMBOL: &'static str;
    }

    /// One value deserialised in unit `U`.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Quantity<U>(pub f64, PhantomData<U>);

    struct QuantityVisitor<U>(PhantomData<U>);

    impl<U: KeyUnit> Visitor<'_> for QuantityVisitor<U> {
        type Value = f64;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(
                f,
                "a number in {} or a string with a unit, such as \"90deg\" or \"50cm\"",
                U::SYMBOL
            )
        }

        fn visit_f64<E: Error>(self, v: f64) -> Result<f64, E> {
            super::finite(v, &v.to_string()).map_err(E::custom)
        }

        fn visit_i64<E: Error>(self, v: i64) -> Result<f64, E> {
            Ok(v as f64)
        }

        fn visit_u64<E: Error>(self, v: u64) -> Result<f64, E> {
            Ok(v as f64)
        }

        fn visit_str<E: Error>(self, v: &str) -> Result<f64, E> {
            super::parse_quantity(v, U::SYMBOL).map_err(E::custom)
        }
    }

    impl<'de, U: KeyUnit> Deserialize<'de> for Quantity<U> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_any(QuantityVisitor::<U>(PhantomData))
                .map(|v| Quantity(v, PhantomData))
        }
    }

    /// A value type whose numbers are read in unit `U`.
    pub trait Measured<U>: Sized {
        fn deserialize_in<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error>;
    }

    /// `T` read through [`Measured`], for containers of quantities.
    struct Via<T, U>(T, PhantomData<U>);

    impl<'de, U, T: Measured<U>> Deserialize<'de> for Via<T, U> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            T::deserialize_in(d).map(|v| Via(v, PhantomData))
        }
    }

    impl<U: KeyUnit> Measured<U> for f64 {
        fn deserialize_in<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            Quantity::<U>::deserialize(d).map(|q| q.0)
        }
    }

    impl<U, T: Measured<U>> Measured<U> for Option<T> {
        fn deserialize_in<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            Option::<Via<T, U>>::deserialize(d).map(|o| o.map(|v| v.0))
        }
    }

    impl<U, T: Measured<U>> Measured<U> for Vec<T> {
        fn deserialize_in<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            Vec::<Via<T, U>>::deserialize(d).map(|v| v.into_iter().map(|x| x.0).collect())
        }
    }

    macro_rules! arrays {
        ($($n:literal)*) => {$(
            impl<U, T: Measured<U>> Measured<U> for [T; $n] {
                fn deserialize_in<'de, D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                    <[Via<T, U>; $n]>::deserialize(d).map(|a| a.map(|x| x.0))
                }
            }
        )*};
    }
    arrays!(2 3 4);

    macro_rules! key_units {
        ($($marker:ident $symbol:literal $fn_name:ident),* $(,)?) => {$(
            #[doc = concat!("Keys kept in ", $symbol, ".")]
            #[derive(Debug, Clone, Copy, PartialEq, Eq)]
            pub struct $marker;
            impl KeyUnit for $marker {
                const SYMBOL: &'static str = $symbol;
            }
            #[doc = concat!("Deserialises a key kept in ", $symbol, ".")]
            pub fn $fn_name<'de, D: Deserializer<'de>, T: Measured<$marker>>(
                d: D,
            ) -> Result<T, D::Error> {
                T::deserialize_in(d)
            }
        )*};
    }

    key_units! {
        Radians "rad" radians,
        Degrees "deg" degrees,
        Metres "m" metres,
        Seconds "s" seconds,
        Milliseconds "ms" milliseconds,
        Hertz "Hz" hertz,
        MetresPerSecond "m/s" metres_per_second,
        RadiansPerSecond "rad/s" radians_per_second,
    }
}

#[cfg(test)]
mod bounds_tests {
    use super::*;

    #[test]
    fn extreme_times_and_rates_are_refused_and_periods_never_panic() {
        for bad in [1e300, f64::INFINITY, f64::NAN, -1.0, 0.0] {
            assert!(check_seconds(bad, false).is_err(), "{bad}");
        }
        assert_eq!(check_seconds(0.0, true), Ok(0.0));
        for bad in [1e-300, 1e300, 0.0, f64::NAN, f64::INFINITY] {
            assert!(check_rate(bad).is_err(), "{bad}");
        }
        assert_eq!(check_rate(50.0), Ok(50.0));
        for s in [1e300, 1e-300, f64::NAN, f64::INFINITY, -5.0] {
            let p = period(s);
            assert!(p > std::time::Duration::ZERO);
        }
    }
}

/// An angle wrapped to (-pi, pi]: the one wrap every process uses.
pub fn wrap_pi(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    // In range already: returned exactly (the shift below would round).
    if a > -PI && a <= PI {
        return a;
    }
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn angles_wrap_into_the_half_open_interval() {
        use std::f64::consts::PI;
        assert_eq!(wrap_pi(PI), PI);
        assert!(close(wrap_pi(-PI), PI));
        assert!(close(wrap_pi(3.0 * PI / 2.0), -PI / 2.0));
        assert!(close(wrap_pi(-7.0), -7.0 + 2.0 * PI));
        assert_eq!(wrap_pi(0.25), 0.25);
    }

    #[test]
    fn suffixes_convert_into_the_field_unit() {
        for (text, field, want) in [
            ("90deg", "rad", PI / 2.0),
            ("90 deg", "rad", PI / 2.0),
            ("30°", "rad", PI / 6.0),
            ("1.2rad", "rad", 1.2),
            ("1.2rad", "deg", 1.2 / DEG),
            ("50cm", "m", 0.5),
            ("3mm", "m", 0.003),
            ("2m", "m", 2.0),
            ("1km", "m", 1000.0),
            ("250ms", "s", 0.25),
            ("2s", "ms", 2000.0),
            ("1min", "s", 60.0),
            ("1h", "s", 3600.0),
            ("5us", "s", 5e-6),
            ("20cm/s", "m/s", 0.2),
            ("1kn", "m/s", 1852.0 / 3600.0),
            ("-45deg/s", "rad/s", -PI / 4.0),
            ("1.5rad/s", "rad/s", 1.5),
            ("10deg/h", "rad/s", 10.0 * DEG / 3600.0),
            ("2kHz", "Hz", 2000.0),
            ("1e3m", "km", 1.0),
            ("-1.5e-1s", "s", -0.15),
            (".5m", "m", 0.5),
        ] {
            let got = parse_quantity(text, field).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!(close(got, want), "{text} in {field}: {got}, not {want}");
        }
    }

    #[test]
    fn a_bare_number_is_in_the_field_unit() {
        assert_eq!(parse_quantity("90", "deg"), Ok(90.0));
        assert_eq!(parse_quantity(" 1.5 ", "rad"), Ok(1.5));
        // Units outside the table (N, kg, demands) take bare numbers.
        assert_eq!(parse_quantity("-0.5", "1"), Ok(-0.5));
        assert_eq!(parse_quantity("3", "N"), Ok(3.0));
    }

    #[test]
    fn a_wrong_dimension_names_both_units() {
        let e = parse_quantity("50cm", "rad").expect_err("length for an angle");
        let msg = e.to_string();
        assert!(msg.contains("cm") && msg.contains("rad"), "{msg}");
        assert!(
            msg.contains("a length") && msg.contains("an angle"),
            "{msg}"
        );
        let e = parse_quantity("2Hz", "s").expect_err("frequency for a time");
        assert!(matches!(e, UnitError::WrongDimension { .. }), "{e}");
    }

    #[test]
    fn bad_text_is_refused() {
        for text in ["", "deg", "fast", "1.2.3m", "--1", "e5", "."] {
            assert!(parse_quantity(text, "m").is_err(), "{text:?} accepted");
        }
        assert!(matches!(
            parse_quantity("3furlongs", "m"),
            Err(UnitError::UnknownUnit { .. })
        ));
        assert!(matches!(
            parse_quantity("3m", "N"),
            Err(UnitError::NoSuffixHere { .. })
        ));
        for text in ["inf", "NaN", "-inf", "1e400", "1e400deg"] {
            assert!(parse_quantity(text, "rad").is_err(), "{text:?} accepted");
        }
        assert!(matches!(
            parse_quantity("1e308km", "m"),
            Err(UnitError::NotFinite { .. })
        ));
    }

    #[test]
    fn values_are_shown_with_their_units() {
        let v = serde_json::json!({
            "heading": 1.5, "sigma": 0.01, "label": null, "mode": "helm",
            "output": {"port": 0.5}, "cov": [1.0, 0.0],
            "landmarks": [{"id": 3, "x": 2.0}],
        });
        let unit_of = |path: &str| -> Option<String> {
            match path {
                "heading" | "sigma" => Some("rad".into()),
                "cov" => Some("m^2".into()),
                "landmarks[].x" => Some("m".into()),
                "output.port" => Some("1".into()),
                _ => None,
            }
        };
        let text = with_units(&v, &unit_of);
        for part in [
            "heading=1.5 rad",
            "sigma=0.01 rad",
            "label=null",
            "mode=\"helm\"",
            "output={port=0.5}",
            "cov=[1.0, 0.0] m^2",
            "landmarks=[{id=3 x=2.0 m}]",
        ] {
            assert!(text.contains(part), "{part:?} not in {text:?}");
        }
    }

    #[derive(Debug, serde::Deserialize)]
    struct Keys {
        #[serde(deserialize_with = "de::degrees")]
        heading_deg: f64,
        #[serde(deserialize_with = "de::metres")]
        start: [f64; 2],
        #[serde(deserialize_with = "de::metres")]
        waypoints: Vec<[f64; 2]>,
        #[serde(default, deserialize_with = "de::seconds")]
        duration: Option<f64>,
    }

    #[test]
    fn serde_keys_take_numbers_or_suffixed_strings() {
        let k: Keys = serde_json::from_str(
            r#"{"heading_deg": 90, "start": ["50cm", 2],
                "waypoints": [[1, "1km"]], "duration": "2min"}"#,
        )
        .expect("valid");
        assert_eq!(k.heading_deg, 90.0);
        assert_eq!(k.start, [0.5, 2.0]);
        assert_eq!(k.waypoints, vec![[1.0, 1000.0]]);
        assert_eq!(k.duration, Some(120.0));
        let k: Keys = serde_json::from_str(
            r#"{"heading_deg": "0.5rad", "start": [0, 0], "waypoints": [], "duration": null}"#,
        )
        .expect("valid");
        assert!(close(k.heading_deg, 0.5 / DEG));
        assert_eq!(k.duration, None);
        let e = serde_json::from_str::<Keys>(
            r#"{"heading_deg": "5m", "start": [0, 0], "waypoints": []}"#,
        )
        .expect_err("a length for an angle");
        assert!(e.to_string().contains("deg"), "{e}");
        let e = serde_json::from_str::<Keys>(
            r#"{"heading_deg": true, "start": [0, 0], "waypoints": []}"#,
        )
        .expect_err("not a number");
        assert!(e.to_string().contains("a number in deg"), "{e}");
    }
}
