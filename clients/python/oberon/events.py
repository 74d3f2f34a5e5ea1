"""What a receive yields: a Message (typed, or raw when its schema is
unknown or its payload does not decode), Dropped, DeliveryError."""

import dataclasses
import typing

from . import catalogue
from . import messages as m
from .errors import DecodeError


@dataclasses.dataclass(frozen=True)
class Message:
    """One message. `value` is the decoded payload (a generated class, or
    float/str/bytes for the generic types); when `raw`, it is None and
    `error` says why (unknown schema, or a payload that does not decode)."""

    header: m.Header
    value: typing.Any
    payload: bytes
    type_name: typing.Optional[str]
    error: typing.Optional[str] = None
    log_time: typing.Optional[int] = None  # ns since the UNIX epoch: logs only

    @property
    def raw(self) -> bool:
        return self.error is not None

    @property
    def name(self) -> str:
        return self.header.name

    @property
    def source(self) -> str:
        return self.header.source

    @property
    def dest(self) -> typing.Optional[str]:
        return self.header.dest

    @property
    def seq(self) -> int:
        return int(self.header.seq)

    @property
    def stamp(self) -> int:
        return int(self.header.stamp)

    @property
    def schema(self) -> int:
        return int(self.header.schema)

    def plain(self):
        """The payload as JSON-ready builtins (see catalogue.plain)."""
        return None if self.raw else catalogue.plain(self.value)


def decode_message(header: m.Header, payload: bytes, log_time=None) -> Message:
    """Decodes by the header's schema id; never raises on the payload."""
    t = catalogue.PAYLOAD_TYPES.get(int(header.schema))
    if t is None:
        return Message(header, None, payload, None, f"unknown schema {int(header.schema):#010x} ({len(payload)} bytes)", log_time)
    try:
        return Message(header, t.decode(payload), payload, t.type_name, None, log_time)
    except DecodeError as e:
        return Message(header, None, payload, t.type_name, str(e), log_time)


@dataclasses.dataclass(frozen=True)
class Dropped:
    """`count` frames for this client were lost before the next one: by the
    hub (`local` False) or by this client's own full receive queue."""

    count: int
    local: bool = False


@dataclasses.dataclass(frozen=True)
class DeliveryError:
    """The hub did not deliver this client's frame `seq` to `dest`."""

    seq: int
    dest: str
    reason: str
