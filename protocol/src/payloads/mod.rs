//! Payload types for every message in DESIGN.md's table, their topics, and a
//! registry that maps names and schema ids to JSON codecs (for `spy`, `pub`
//! and log export).

mod hub;
mod map;
mod services;
mod sonar;
mod vehicle;

pub use hub::*;
pub use map::*;
pub use services::*;
pub use sonar::*;
pub use vehicle::*;

use serde::{de::DeserializeOwned, Serialize};

use crate::codec;
use crate::topic::{Payload, Topic};

/// Encode and decode one payload type to and from JSON, by schema.
#[derive(Debug, Clone, Copy)]
pub struct PayloadCodec {
    pub type_name: &'static str,
    pub schema: u32,
    pub to_json: fn(&[u8]) -> Result<serde_json::Value, String>,
    pub from_json: fn(serde_json::Value) -> Result<Vec<u8>, String>,
}

/// A known message: its name and payload type.
#[derive(Debug, Clone, Copy)]
pub struct MessageInfo {
    pub name: &'static str,
    pub codec: PayloadCodec,
}

fn to_json<T: DeserializeOwned + Serialize>(bytes: &[u8]) -> Result<serde_json::Value, String> {
    let value: T = codec::decode_exact(bytes, "payload").map_err(|e| e.to_string())?;
    serde_json::to_value(&value).map_err(|e| e.to_string())
}

fn from_json<T: DeserializeOwned + Serialize>(value: serde_json::Value) -> Result<Vec<u8>, String> {
    let typed: T = serde_json::from_value(value).map_err(|e| e.to_string())?;
    codec::encode_to_vec(&typed, "payload").map_err(|e| e.to_string())
}

const fn codec_of<T: Payload>() -> PayloadCodec {
    PayloadCodec {
        type_name: T::TYPE_NAME,
        schema: T::SCHEMA,
        to_json: to_json::<T>,
        from_json: from_json::<T>,
    }
}

macro_rules! payload_types {
    ($($ty:ty => $type_name:literal),* $(,)?) => {
        $(impl Payload for $ty { const TYPE_NAME: &'static str = $type_name; })*
        /// Every payload type this build knows, for decoding by schema id.
        pub const PAYLOAD_TYPES: &[PayloadCodec] = &[
            codec_of::<f64>(), codec_of::<String>(), codec_of::<Vec<u8>>(),
            $(codec_of::<$ty>()),*
        ];
    };
}

payload_types! {
    SimTruth => "SimTruth",
    SimWorld => "SimWorld",
    YawRate => "YawRate",
    Heading => "Heading",
    Depth => "Depth",
    SonarPing => "SonarPing",
    PrincipalReturn => "PrincipalReturn",
    LandmarkObs => "LandmarkObs",
    VsiQuery => "VsiQuery",
    VsiReply => "VsiReply",
    PidSetpoint => "PidSetpoint",
    PidGains => "PidGains",
    ThrusterCmd => "ThrusterCmd",
    PidStatus => "PidStatus",
    MapRelative => "MapRelative",
    MapAbsolute => "MapAbsolute",
    VehiclePose => "VehiclePose",
    HubProcessJoined => "HubProcessJoined",
    HubProcessLeft => "HubProcessLeft",
    HubStatus => "HubStatus",
    LoggerStatus => "LoggerStatus",
    PlaybackStatus => "PlaybackStatus",
    KeyValues => "KeyValues",
}

macro_rules! topics {
    ($($name:ident: $ty:ty),* $(,)?) => {
        $(pub const $name: Topic<$ty> = Topic::new(stringify!($name));)*
        /// Every message name of DESIGN.md's table with its payload type.
        pub const MESSAGES: &[MessageInfo] = &[
            $(MessageInfo { name: stringify!($name), codec: codec_of::<$ty>() }),*
        ];
    };
}

topics! {
    SIM_TRUTH: SimTruth,
    SIM_WORLD: SimWorld,
    YAW_RATE: YawRate,
    HEADING: Heading,
    DEPTH: Depth,
    SONAR_PING: SonarPing,
    PRINCIPAL_RETURN: PrincipalReturn,
    LANDMARK_OBS: LandmarkObs,
    VSI_QUERY: VsiQuery,
    VSI_REPLY: VsiReply,
    PID_SETPOINT: PidSetpoint,
    PID_GAINS: PidGains,
    THRUSTER_CMD: ThrusterCmd,
    PID_STATUS: PidStatus,
    MAP_RELATIVE: MapRelative,
    MAP_ABSOLUTE: MapAbsolute,
    VEHICLE_POSE: VehiclePose,
    HUB_PROCESS_JOINED: HubProcessJoined,
    HUB_PROCESS_LEFT: HubProcessLeft,
    HUB_STATUS: HubStatus,
    LOGGER_STATUS: LoggerStatus,
    PLAYBACK_STATUS: PlaybackStatus,
}

/// The payload type of a known message name.
pub fn message_info(name: &str) -> Option<&'static MessageInfo> {
    MESSAGES.iter().find(|m| m.name == name)
}

/// The payload codec of a schema id, when this build knows the type.
pub fn payload_codec(schema: u32) -> Option<&'static PayloadCodec> {
    PAYLOAD_TYPES.iter().find(|c| c.schema == schema)
}

/// Decodes a payload to JSON by its schema id (the name only disambiguates
/// nothing: schemas are unique). `Err` names what is unknown or wrong.
pub fn payload_to_json(name: &str, schema: u32, bytes: &[u8]) -> Result<serde_json::Value, String> {
    match payload_codec(schema) {
        Some(codec) => (codec.to_json)(bytes).map_err(|e| format!("{name}: {e}")),
        None => Err(format!(
            "{name}: unknown schema {schema:#010x} ({} bytes)",
            bytes.len()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schema_ids_are_unique() {
        for (i, a) in PAYLOAD_TYPES.iter().enumerate() {
            for b in &PAYLOAD_TYPES[i + 1..] {
                assert_ne!(a.schema, b.schema, "{} and {}", a.type_name, b.type_name);
            }
        }
    }

    #[test]
    fn json_round_trip_through_registry() {
        let info = message_info("HEADING").expect("HEADING is known");
        let bytes = (info.codec.from_json)(serde_json::json!({"heading": 1.5, "sigma": 0.01}))
            .expect("valid fields");
        let back = (info.codec.to_json)(&bytes).expect("decodes");
        assert_eq!(back["heading"], 1.5);
        let missing = (info.codec.from_json)(serde_json::json!({"heading": 1.5}));
        assert!(missing.expect_err("sigma is required").contains("sigma"));
    }
}
