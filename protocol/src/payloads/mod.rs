//! Payload types for every message of the suite, their topics, and the
//! message catalogue's table: per message its payload type, publishers,
//! nominal rate and meaning; per payload type its JSON codec, strict JSON
//! Schema, binary layout and protocol-1 reader (see `crate::catalogue`).

mod hub;
mod map;
mod playback;
mod services;
mod sonar;
mod vehicle;

pub use hub::*;
pub use map::*;
pub use playback::*;
pub use services::*;
pub use sonar::*;
pub use vehicle::*;

use schemars::JsonSchema;
use serde::{de::DeserializeOwned, Serialize};
use serde_reflection::{Format, Tracer};

use crate::catalogue::schema::json_schema;
use crate::catalogue::trace::trace;
use crate::codec::{self, Layout};
use crate::topic::{Payload, Topic};

/// One payload type, by schema id: JSON codec, schema, layout, upgrade.
#[derive(Debug, Clone, Copy)]
pub struct PayloadCodec {
    pub type_name: &'static str,
    pub version: u32,
    pub schema: u32,
    pub to_json: fn(&[u8]) -> Result<serde_json::Value, String>,
    /// Typed by serde: an unknown, missing or mistyped field is an error
    /// that names it.
    pub from_json: fn(serde_json::Value) -> Result<Vec<u8>, String>,
    /// The strict JSON Schema (`catalogue::schema`).
    pub json_schema: fn() -> serde_json::Value,
    /// Traces the binary layout (`catalogue::layout`).
    pub trace: fn(&mut Tracer) -> serde_reflection::Result<Format>,
    /// Re-encodes a protocol-1 (varint) payload in this build's layout.
    pub upgrade_v1: fn(&[u8]) -> Result<Vec<u8>, String>,
}

/// A message of the catalogue.
#[derive(Debug, Clone, Copy)]
pub struct MessageInfo {
    pub name: &'static str,
    pub codec: PayloadCodec,
    /// The processes that publish it (`any` where any process may).
    pub publishers: &'static [&'static str],
    /// Nominal rate: `30 Hz`, `per ping`, `on change`...
    pub rate: &'static str,
    /// What it is, in a sentence.
    pub summary: &'static str,
}

fn to_json<T: DeserializeOwned + Serialize>(bytes: &[u8]) -> Result<serde_json::Value, String> {
    let value: T = codec::decode_exact(bytes, "payload").map_err(|e| e.to_string())?;
    serde_json::to_value(&value).map_err(|e| e.to_string())
}

fn from_json<T: DeserializeOwned + Serialize>(value: serde_json::Value) -> Result<Vec<u8>, String> {
    let typed: T = serde_json::from_value(value).map_err(|e| e.to_string())?;
    codec::encode_to_vec(&typed, "payload").map_err(|e| e.to_string())
}

fn upgrade_v1<T: DeserializeOwned + Serialize>(bytes: &[u8]) -> Result<Vec<u8>, String> {
    let value: T =
        codec::decode_exact_in(Layout::Varint, bytes, "payload").map_err(|e| e.to_string())?;
    codec::encode_to_vec(&value, "payload").map_err(|e| e.to_string())
}

const fn codec_of<T: Payload + JsonSchema>() -> PayloadCodec {
    PayloadCodec {
        type_name: T::TYPE_NAME,
        version: T::VERSION,
        schema: T::SCHEMA,
        to_json: to_json::<T>,
        from_json: from_json::<T>,
        json_schema: json_schema::<T>,
        trace: trace::<T>,
        upgrade_v1: upgrade_v1::<T>,
    }
}

macro_rules! payload_types {
    ($($ty:ty => $type_name:literal $(v $version:literal)?),* $(,)?) => {
        $(impl Payload for $ty {
            const TYPE_NAME: &'static str = $type_name;
            $(const VERSION: u32 = $version;)?
        })*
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
    Odometry => "Odometry",
    Depth => "Depth",
    SonarPing => "SonarPing",
    PrincipalReturn => "PrincipalReturn",
    // Version 2 added `stamp`; version 1 stays readable for old logs.
    LandmarkObs => "LandmarkObs" v 2,
    LandmarkObsV1 => "LandmarkObs" v 1,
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
    // Version 2 added `gaps` and `lost`; version 1 stays readable for old logs.
    LoggerStatus => "LoggerStatus" v 2,
    LoggerStatusV1 => "LoggerStatus" v 1,
    PlaybackStatus => "PlaybackStatus",
    AppStatus => "AppStatus",
    Alarm => "Alarm",
    PlaybackControl => "PlaybackControl",
    PlaybackClock => "PlaybackClock",
    KeyValues => "KeyValues",
}

macro_rules! catalogue {
    ($($name:ident: $ty:ty, from [$($from:literal),+], $rate:literal, $summary:literal;)*) => {
        $(pub const $name: Topic<$ty> = Topic::new(stringify!($name));)*
        /// The catalogue: every message of the suite, with its payload type.
        pub const MESSAGES: &[MessageInfo] = &[
            $(MessageInfo {
                name: stringify!($name),
                codec: codec_of::<$ty>(),
                publishers: &[$($from),+],
                rate: $rate,
                summary: $summary,
            }),*
        ];
    };
}

catalogue! {
    SIM_TRUTH: SimTruth, from ["sim"], "50 Hz",
        "The vehicle's true state; only the simulation knows it.";
    SIM_WORLD: SimWorld, from ["sim"], "1 Hz",
        "The simulated world: pool size and point targets.";
    YAW_RATE: YawRate, from ["sampler"], "30 Hz",
        "The gyro's rate of turn, bias and noise included.";
    HEADING: Heading, from ["sampler"], "30 Hz",
        "Heading integrated from the gyro, with a standard deviation that grows with time.";
    ODOMETRY: Odometry, from ["sim"], "10 Hz",
        "What the odometer (a DVL) measures: forward speed and rate of turn, noise included, with their time.";
    DEPTH: Depth, from ["sampler"], "10 Hz",
        "Depth from the pressure sensor.";
    SONAR_PING: SonarPing, from ["sonar"], "per ping",
        "One ping of the scanning sonar: echo intensity along the head's bearing.";
    PRINCIPAL_RETURN: PrincipalReturn, from ["sonar"], "per ping with a return",
        "The strongest valid return of a ping (thesis 6.2.1).";
    LANDMARK_OBS: LandmarkObs, from ["sonar"], "per detection",
        "A point landmark seen by the sonar, in the vehicle frame (thesis 6.2.2).";
    VSI_QUERY: VsiQuery, from ["any"], "on request (point to point)",
        "Asks the VSI blackboard for the latest value of a message.";
    VSI_REPLY: VsiReply, from ["vsi"], "on request (point to point)",
        "The VSI's answer: the latest value, its stamp and age.";
    PID_SETPOINT: PidSetpoint, from ["psd", "pub"], "on change",
        "New set points for the controller; absent fields keep their value.";
    PID_GAINS: PidGains, from ["psd", "pub"], "on change",
        "New gains for one loop of the controller.";
    THRUSTER_CMD: ThrusterCmd, from ["pid"], "20 Hz",
        "Thruster demands from the controller.";
    PID_STATUS: PidStatus, from ["pid"], "2 Hz",
        "The controller's mode, set points, errors, outputs and waypoint.";
    MAP_RELATIVE: MapRelative, from ["gpf"], "per projection",
        "The relative map: every relative state before and after projection.";
    MAP_ABSOLUTE: MapAbsolute, from ["gpf"], "per projection",
        "An absolute map of landmarks from the GPF or the AMF.";
    VEHICLE_POSE: VehiclePose, from ["gpf"], "per fix",
        "The vehicle's position from the GPF or the AMF.";
    HUB_PROCESS_JOINED: HubProcessJoined, from ["commhub"], "on join",
        "A process joined the hub.";
    HUB_PROCESS_LEFT: HubProcessLeft, from ["commhub"], "on leave",
        "A process left the hub, and why.";
    HUB_STATUS: HubStatus, from ["commhub"], "1 Hz",
        "The hub's status: every process, its rates, drops and filters.";
    LOGGER_STATUS: LoggerStatus, from ["logger"], "1 Hz",
        "The logger's file, counts and write error.";
    PLAYBACK_STATUS: PlaybackStatus, from ["play"], "1 Hz",
        "Playback's position, rate and state.";
    APP_STATUS: AppStatus, from ["any"], "1 Hz",
        "A process's health: tick and message rates, handler times, inbox depth, warnings.";
    ALARM: Alarm, from ["any"], "on event",
        "An alarm raised by a process: how bad, what is wrong, the value.";
    PLAYBACK_CONTROL: PlaybackControl, from ["any"], "on command",
        "Pause, resume, seek, step or change the rate of a running playback.";
    PLAYBACK_CLOCK: PlaybackClock, from ["play"], "10 Hz with --clock",
        "The log's time during playback, for apps that run on log time.";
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
