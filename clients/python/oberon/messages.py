# Generated from the OberonSuite message catalogue by `oberon msg gen python clients/python/oberon`
# (serde-generate, protocol 2); do not edit: a test fails when it is stale.
# pyre-strict
from dataclasses import dataclass
import typing
from oberon._serde import serde_types as st
from oberon._serde import bincode

@dataclass(frozen=True)
class AbsoluteLandmark:
    id: st.uint32
    x: st.float64
    y: st.float64
    cov: typing.Tuple[st.float64, st.float64, st.float64, st.float64]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, AbsoluteLandmark)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'AbsoluteLandmark':
        v, buffer = bincode.deserialize(input, AbsoluteLandmark)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class Alarm:
    level: "AlarmLevel"
    what: str
    value: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Alarm)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Alarm':
        v, buffer = bincode.deserialize(input, Alarm)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class AlarmLevel:
    VARIANTS = []  # type: typing.Sequence[typing.Type[AlarmLevel]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, AlarmLevel)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'AlarmLevel':
        v, buffer = bincode.deserialize(input, AlarmLevel)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class AlarmLevel__warning(AlarmLevel):
    INDEX = 0  # type: int
    pass


@dataclass(frozen=True)
class AlarmLevel__critical(AlarmLevel):
    INDEX = 1  # type: int
    pass

AlarmLevel.VARIANTS = [
    AlarmLevel__warning,
    AlarmLevel__critical,
]


@dataclass(frozen=True)
class AppStatus:
    uptime: st.float64
    tick_rate: st.float64
    tick_rate_wanted: st.float64
    mail_rate: st.float64
    handler_p50: st.float64
    handler_max: st.float64
    inbox_depth: st.uint32
    mail: st.uint64
    bad_mail: st.uint64
    dropped: st.uint64
    warnings: typing.Sequence[str]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, AppStatus)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'AppStatus':
        v, buffer = bincode.deserialize(input, AppStatus)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class Control:
    VARIANTS = []  # type: typing.Sequence[typing.Type[Control]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Control)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Control':
        v, buffer = bincode.deserialize(input, Control)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class Control__Subscribe(Control):
    INDEX = 0  # type: int
    id: st.uint32
    name: str
    source: str


@dataclass(frozen=True)
class Control__Unsubscribe(Control):
    INDEX = 1  # type: int
    id: st.uint32


@dataclass(frozen=True)
class Control__StatusRequest(Control):
    INDEX = 2  # type: int
    pass


@dataclass(frozen=True)
class Control__Ping(Control):
    INDEX = 3  # type: int
    nonce: st.uint64


@dataclass(frozen=True)
class Control__Pong(Control):
    INDEX = 4  # type: int
    nonce: st.uint64


@dataclass(frozen=True)
class Control__DeliveryError(Control):
    INDEX = 5  # type: int
    seq: st.uint64
    dest: str
    reason: str


@dataclass(frozen=True)
class Control__Dropped(Control):
    INDEX = 6  # type: int
    count: st.uint64


@dataclass(frozen=True)
class Control__PingTimeout(Control):
    INDEX = 7  # type: int
    ms: st.uint32


@dataclass(frozen=True)
class Control__Discarded(Control):
    INDEX = 8  # type: int
    count: st.uint64
    at: st.uint64

Control.VARIANTS = [
    Control__Subscribe,
    Control__Unsubscribe,
    Control__StatusRequest,
    Control__Ping,
    Control__Pong,
    Control__DeliveryError,
    Control__Dropped,
    Control__PingTimeout,
    Control__Discarded,
]


@dataclass(frozen=True)
class Depth:
    depth: st.float64
    sigma: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Depth)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Depth':
        v, buffer = bincode.deserialize(input, Depth)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class Header:
    name: str
    source: str
    dest: typing.Optional[str]
    seq: st.uint64
    stamp: st.uint64
    schema: st.uint32

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Header)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Header':
        v, buffer = bincode.deserialize(input, Header)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class Heading:
    heading: st.float64
    sigma: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Heading)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Heading':
        v, buffer = bincode.deserialize(input, Heading)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class Hello:
    name: str
    version: str
    token: typing.Optional[str]
    replay: bool
    queue_frames: st.uint32
    queue_bytes: st.uint64
    overflow: "Overflow"

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Hello)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Hello':
        v, buffer = bincode.deserialize(input, Hello)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class HelloReply:
    VARIANTS = []  # type: typing.Sequence[typing.Type[HelloReply]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, HelloReply)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'HelloReply':
        v, buffer = bincode.deserialize(input, HelloReply)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class HelloReply__Welcome(HelloReply):
    INDEX = 0  # type: int
    hub_version: str
    max_frame: st.uint32
    ping_interval_ms: st.uint32


@dataclass(frozen=True)
class HelloReply__Refused(HelloReply):
    INDEX = 1  # type: int
    reason: "RefuseReason"
    message: str

HelloReply.VARIANTS = [
    HelloReply__Welcome,
    HelloReply__Refused,
]


@dataclass(frozen=True)
class HubProcessJoined:
    name: str
    address: str
    version: str
    since: st.uint64
    replay: bool

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, HubProcessJoined)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'HubProcessJoined':
        v, buffer = bincode.deserialize(input, HubProcessJoined)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class HubProcessLeft:
    name: str
    address: str
    reason: str

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, HubProcessLeft)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'HubProcessLeft':
        v, buffer = bincode.deserialize(input, HubProcessLeft)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class HubStatus:
    hub_version: str
    listen: str
    started: st.uint64
    now: st.uint64
    processes: typing.Sequence["ProcessStatus"]
    frames_routed: st.uint64
    recent_incidents: typing.Sequence["LinkIncident"]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, HubStatus)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'HubStatus':
        v, buffer = bincode.deserialize(input, HubStatus)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class KeyValues:
    fields: typing.Dict[str, str]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, KeyValues)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'KeyValues':
        v, buffer = bincode.deserialize(input, KeyValues)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class LandmarkObs:
    range: st.float64
    bearing: st.float64
    sigma_range: st.float64
    sigma_bearing: st.float64
    heading: st.float64
    sigma_heading: st.float64
    label: typing.Optional[st.uint32]
    stamp: st.uint64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, LandmarkObs)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'LandmarkObs':
        v, buffer = bincode.deserialize(input, LandmarkObs)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class LandmarkObsV1:
    range: st.float64
    bearing: st.float64
    sigma_range: st.float64
    sigma_bearing: st.float64
    heading: st.float64
    sigma_heading: st.float64
    label: typing.Optional[st.uint32]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, LandmarkObsV1)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'LandmarkObsV1':
        v, buffer = bincode.deserialize(input, LandmarkObsV1)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class LinkIncident:
    at: st.uint64
    process: str
    address: str
    reason: str

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, LinkIncident)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'LinkIncident':
        v, buffer = bincode.deserialize(input, LinkIncident)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class LoggerStatus:
    file: str
    messages: st.uint64
    bytes: st.uint64
    drops: st.uint64
    error: str
    gaps: st.uint64
    lost: st.uint64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, LoggerStatus)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'LoggerStatus':
        v, buffer = bincode.deserialize(input, LoggerStatus)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class LoggerStatusV1:
    file: str
    messages: st.uint64
    bytes: st.uint64
    drops: st.uint64
    error: str

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, LoggerStatusV1)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'LoggerStatusV1':
        v, buffer = bincode.deserialize(input, LoggerStatusV1)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class MapAbsolute:
    filter: "MapFilter"
    landmarks: typing.Sequence["AbsoluteLandmark"]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, MapAbsolute)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'MapAbsolute':
        v, buffer = bincode.deserialize(input, MapAbsolute)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class MapFilter:
    VARIANTS = []  # type: typing.Sequence[typing.Type[MapFilter]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, MapFilter)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'MapFilter':
        v, buffer = bincode.deserialize(input, MapFilter)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class MapFilter__gpf(MapFilter):
    INDEX = 0  # type: int
    pass


@dataclass(frozen=True)
class MapFilter__amf(MapFilter):
    INDEX = 1  # type: int
    pass

MapFilter.VARIANTS = [
    MapFilter__gpf,
    MapFilter__amf,
]


@dataclass(frozen=True)
class MapRelative:
    unconstrained: typing.Sequence["RelativeState"]
    constrained: typing.Sequence["RelativeState"]
    loops_used: st.uint32

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, MapRelative)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'MapRelative':
        v, buffer = bincode.deserialize(input, MapRelative)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class Odometry:
    v: st.float64
    w: st.float64
    stamp: st.uint64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Odometry)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Odometry':
        v, buffer = bincode.deserialize(input, Odometry)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class Overflow:
    VARIANTS = []  # type: typing.Sequence[typing.Type[Overflow]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, Overflow)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'Overflow':
        v, buffer = bincode.deserialize(input, Overflow)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class Overflow__DropOldest(Overflow):
    INDEX = 0  # type: int
    pass


@dataclass(frozen=True)
class Overflow__DropNewest(Overflow):
    INDEX = 1  # type: int
    pass

Overflow.VARIANTS = [
    Overflow__DropOldest,
    Overflow__DropNewest,
]


class PidAxis:
    VARIANTS = []  # type: typing.Sequence[typing.Type[PidAxis]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PidAxis)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PidAxis':
        v, buffer = bincode.deserialize(input, PidAxis)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class PidAxis__heading(PidAxis):
    INDEX = 0  # type: int
    pass


@dataclass(frozen=True)
class PidAxis__depth(PidAxis):
    INDEX = 1  # type: int
    pass

PidAxis.VARIANTS = [
    PidAxis__heading,
    PidAxis__depth,
]


@dataclass(frozen=True)
class PidGains:
    axis: "PidAxis"
    kp: st.float64
    ki: st.float64
    kd: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PidGains)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PidGains':
        v, buffer = bincode.deserialize(input, PidGains)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class PidMode:
    VARIANTS = []  # type: typing.Sequence[typing.Type[PidMode]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PidMode)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PidMode':
        v, buffer = bincode.deserialize(input, PidMode)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class PidMode__manual(PidMode):
    INDEX = 0  # type: int
    pass


@dataclass(frozen=True)
class PidMode__helm(PidMode):
    INDEX = 1  # type: int
    pass


@dataclass(frozen=True)
class PidMode__off(PidMode):
    INDEX = 2  # type: int
    pass

PidMode.VARIANTS = [
    PidMode__manual,
    PidMode__helm,
    PidMode__off,
]


@dataclass(frozen=True)
class PidSetpoint:
    heading: typing.Optional[st.float64]
    depth: typing.Optional[st.float64]
    surge: typing.Optional[st.float64]
    mode: typing.Optional["PidMode"]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PidSetpoint)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PidSetpoint':
        v, buffer = bincode.deserialize(input, PidSetpoint)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class PidStatus:
    mode: "PidMode"
    heading_setpoint: st.float64
    depth_setpoint: st.float64
    surge_setpoint: st.float64
    heading_error: st.float64
    depth_error: st.float64
    output: "ThrusterCmd"
    waypoint: typing.Optional[st.uint32]
    stopped: typing.Optional[str]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PidStatus)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PidStatus':
        v, buffer = bincode.deserialize(input, PidStatus)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class PlaybackClock:
    log_time: st.uint64
    rate: st.float64
    paused: bool

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PlaybackClock)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PlaybackClock':
        v, buffer = bincode.deserialize(input, PlaybackClock)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class PlaybackCommand:
    VARIANTS = []  # type: typing.Sequence[typing.Type[PlaybackCommand]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PlaybackCommand)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PlaybackCommand':
        v, buffer = bincode.deserialize(input, PlaybackCommand)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class PlaybackCommand__pause(PlaybackCommand):
    INDEX = 0  # type: int
    pass


@dataclass(frozen=True)
class PlaybackCommand__resume(PlaybackCommand):
    INDEX = 1  # type: int
    pass


@dataclass(frozen=True)
class PlaybackCommand__seek(PlaybackCommand):
    INDEX = 2  # type: int
    pass


@dataclass(frozen=True)
class PlaybackCommand__seek_by(PlaybackCommand):
    INDEX = 3  # type: int
    pass


@dataclass(frozen=True)
class PlaybackCommand__rate(PlaybackCommand):
    INDEX = 4  # type: int
    pass


@dataclass(frozen=True)
class PlaybackCommand__step(PlaybackCommand):
    INDEX = 5  # type: int
    pass

PlaybackCommand.VARIANTS = [
    PlaybackCommand__pause,
    PlaybackCommand__resume,
    PlaybackCommand__seek,
    PlaybackCommand__seek_by,
    PlaybackCommand__rate,
    PlaybackCommand__step,
]


@dataclass(frozen=True)
class PlaybackControl:
    target: str
    command: "PlaybackCommand"
    value: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PlaybackControl)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PlaybackControl':
        v, buffer = bincode.deserialize(input, PlaybackControl)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class PlaybackStatus:
    file: str
    position_s: st.float64
    duration_s: st.float64
    rate: st.float64
    paused: bool
    sent: st.uint64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PlaybackStatus)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PlaybackStatus':
        v, buffer = bincode.deserialize(input, PlaybackStatus)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class PrincipalReturn:
    bearing: st.float64
    range: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, PrincipalReturn)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'PrincipalReturn':
        v, buffer = bincode.deserialize(input, PrincipalReturn)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class ProcessStatus:
    name: str
    address: str
    version: str
    since: st.uint64
    replay: bool
    msgs_in_per_s: st.float64
    msgs_out_per_s: st.float64
    bytes_in_per_s: st.float64
    bytes_out_per_s: st.float64
    msgs_in_per_s_10s: st.float64
    msgs_out_per_s_10s: st.float64
    bytes_in_per_s_10s: st.float64
    bytes_out_per_s_10s: st.float64
    msgs_in: st.uint64
    msgs_out: st.uint64
    drops: st.uint64
    queued_frames: st.uint64
    subscriptions: typing.Sequence["SubscriptionInfo"]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, ProcessStatus)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'ProcessStatus':
        v, buffer = bincode.deserialize(input, ProcessStatus)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


class RefuseReason:
    VARIANTS = []  # type: typing.Sequence[typing.Type[RefuseReason]]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, RefuseReason)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'RefuseReason':
        v, buffer = bincode.deserialize(input, RefuseReason)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class RefuseReason__NameInUse(RefuseReason):
    INDEX = 0  # type: int
    pass


@dataclass(frozen=True)
class RefuseReason__BadName(RefuseReason):
    INDEX = 1  # type: int
    pass


@dataclass(frozen=True)
class RefuseReason__ProtocolMismatch(RefuseReason):
    INDEX = 2  # type: int
    client: st.uint16
    hub: st.uint16


@dataclass(frozen=True)
class RefuseReason__AuthFailed(RefuseReason):
    INDEX = 3  # type: int
    pass


@dataclass(frozen=True)
class RefuseReason__BadHello(RefuseReason):
    INDEX = 4  # type: int
    pass

RefuseReason.VARIANTS = [
    RefuseReason__NameInUse,
    RefuseReason__BadName,
    RefuseReason__ProtocolMismatch,
    RefuseReason__AuthFailed,
    RefuseReason__BadHello,
]


@dataclass(frozen=True)
class RelativeState:
    i: st.uint32
    j: st.uint32
    estimate: typing.Tuple[st.float64, st.float64]
    cov: typing.Tuple[st.float64, st.float64, st.float64, st.float64]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, RelativeState)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'RelativeState':
        v, buffer = bincode.deserialize(input, RelativeState)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class SimTruth:
    x: st.float64
    y: st.float64
    depth: st.float64
    psi: st.float64
    surge: st.float64
    yaw_rate: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, SimTruth)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'SimTruth':
        v, buffer = bincode.deserialize(input, SimTruth)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class SimWorld:
    pool_length: st.float64
    pool_width: st.float64
    landmarks: typing.Sequence["WorldLandmark"]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, SimWorld)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'SimWorld':
        v, buffer = bincode.deserialize(input, SimWorld)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class SonarPing:
    bearing: st.float64
    max_range: st.float64
    bins: bytes

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, SonarPing)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'SonarPing':
        v, buffer = bincode.deserialize(input, SonarPing)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class SubscriptionInfo:
    id: st.uint32
    name: str
    source: str

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, SubscriptionInfo)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'SubscriptionInfo':
        v, buffer = bincode.deserialize(input, SubscriptionInfo)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class ThrusterCmd:
    port: st.float64
    starboard: st.float64
    vertical: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, ThrusterCmd)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'ThrusterCmd':
        v, buffer = bincode.deserialize(input, ThrusterCmd)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class VehiclePose:
    filter: "MapFilter"
    x: st.float64
    y: st.float64
    cov: typing.Tuple[st.float64, st.float64, st.float64, st.float64]

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, VehiclePose)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'VehiclePose':
        v, buffer = bincode.deserialize(input, VehiclePose)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class VsiQuery:
    variable: str

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, VsiQuery)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'VsiQuery':
        v, buffer = bincode.deserialize(input, VsiQuery)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class VsiReply:
    variable: str
    found: bool
    value: st.float64
    sigma: st.float64
    stamp: st.uint64
    age: st.float64
    source: str
    schema: st.uint32
    payload: bytes

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, VsiReply)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'VsiReply':
        v, buffer = bincode.deserialize(input, VsiReply)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class WorldLandmark:
    id: st.uint32
    x: st.float64
    y: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, WorldLandmark)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'WorldLandmark':
        v, buffer = bincode.deserialize(input, WorldLandmark)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


@dataclass(frozen=True)
class YawRate:
    rate: st.float64

    def bincode_serialize(self) -> bytes:
        return bincode.serialize(self, YawRate)

    @staticmethod
    def bincode_deserialize(input: bytes) -> 'YawRate':
        v, buffer = bincode.deserialize(input, YawRate)
        if buffer:
            raise st.DeserializationError("Some input bytes were not read");
        return v


# ---- the catalogue ----

PROTOCOL_VERSION = 2

# (type name, version, schema id, Python type) of every payload type.
PAYLOAD_TYPES = [
    ("f64", 1, 0xb65b89ad, st.float64),
    ("string", 1, 0x77241758, str),
    ("bytes", 1, 0x037edc9c, bytes),
    ("SimTruth", 1, 0x5fc329d3, SimTruth),
    ("SimWorld", 1, 0x0a0a1470, SimWorld),
    ("YawRate", 1, 0xa868964e, YawRate),
    ("Heading", 1, 0x691ce9fb, Heading),
    ("Odometry", 1, 0x61d12b52, Odometry),
    ("Depth", 1, 0x13b6e7ae, Depth),
    ("SonarPing", 1, 0x2ea8fde4, SonarPing),
    ("PrincipalReturn", 1, 0xb10a98f5, PrincipalReturn),
    ("LandmarkObs", 2, 0x3bd4e3ce, LandmarkObs),
    ("LandmarkObs", 1, 0x3ad4e23b, LandmarkObsV1),
    ("VsiQuery", 1, 0x035ca1c5, VsiQuery),
    ("VsiReply", 1, 0xc1ace4e1, VsiReply),
    ("PidSetpoint", 1, 0x413f6e3c, PidSetpoint),
    ("PidGains", 1, 0xe032cbc6, PidGains),
    ("ThrusterCmd", 1, 0x11129b98, ThrusterCmd),
    ("PidStatus", 1, 0xe14ca7e4, PidStatus),
    ("MapRelative", 1, 0x69a619ef, MapRelative),
    ("MapAbsolute", 1, 0x8b91d4c0, MapAbsolute),
    ("VehiclePose", 1, 0xb7fad23a, VehiclePose),
    ("HubProcessJoined", 1, 0x3b5fbd24, HubProcessJoined),
    ("HubProcessLeft", 1, 0xa85fcf64, HubProcessLeft),
    ("HubStatus", 1, 0xb29f60d2, HubStatus),
    ("LoggerStatus", 2, 0xfc7ce780, LoggerStatus),
    ("LoggerStatus", 1, 0xff7cec39, LoggerStatusV1),
    ("PlaybackStatus", 1, 0x8d80d652, PlaybackStatus),
    ("AppStatus", 1, 0x6814ac12, AppStatus),
    ("Alarm", 1, 0xb56d02be, Alarm),
    ("PlaybackControl", 1, 0x214ae62f, PlaybackControl),
    ("PlaybackClock", 1, 0x866d2f8e, PlaybackClock),
    ("KeyValues", 1, 0xf54ad626, KeyValues),
]

# (message name, schema id of its payload type) of every message.
MESSAGES = [
    ("SIM_TRUTH", 0x5fc329d3),
    ("SIM_WORLD", 0x0a0a1470),
    ("YAW_RATE", 0xa868964e),
    ("HEADING", 0x691ce9fb),
    ("ODOMETRY", 0x61d12b52),
    ("DEPTH", 0x13b6e7ae),
    ("SONAR_PING", 0x2ea8fde4),
    ("PRINCIPAL_RETURN", 0xb10a98f5),
    ("LANDMARK_OBS", 0x3bd4e3ce),
    ("VSI_QUERY", 0x035ca1c5),
    ("VSI_REPLY", 0xc1ace4e1),
    ("PID_SETPOINT", 0x413f6e3c),
    ("PID_GAINS", 0xe032cbc6),
    ("THRUSTER_CMD", 0x11129b98),
    ("PID_STATUS", 0xe14ca7e4),
    ("MAP_RELATIVE", 0x69a619ef),
    ("MAP_ABSOLUTE", 0x8b91d4c0),
    ("VEHICLE_POSE", 0xb7fad23a),
    ("HUB_PROCESS_JOINED", 0x3b5fbd24),
    ("HUB_PROCESS_LEFT", 0xa85fcf64),
    ("HUB_STATUS", 0xb29f60d2),
    ("LOGGER_STATUS", 0xfc7ce780),
    ("PLAYBACK_STATUS", 0x8d80d652),
    ("APP_STATUS", 0x6814ac12),
    ("ALARM", 0xb56d02be),
    ("PLAYBACK_CONTROL", 0x214ae62f),
    ("PLAYBACK_CLOCK", 0x866d2f8e),
]
