"""The catalogue at run time: payload types by schema id and messages by
name, from the generated tables in `messages`; decoding and encoding of
one payload by its schema id; plain (JSON-ready) values."""

import dataclasses
import math
import typing

import functools

from . import messages as _m
from ._serde import bincode as _bincode
from ._serde import serde_binary as _serde_binary
from .errors import DecodeError, UnknownMessage


# The runtime looks up each struct's type hints on every value it decodes;
# they never change, so once per class is enough (reading a log: 2.3x).
_serde_binary.get_type_hints = functools.lru_cache(maxsize=None)(_serde_binary.get_type_hints)


def schema_id(type_name: str, version: int = 1) -> int:
    """FNV-1a (32 bit) of "<TypeName>/v<version>" (docs/wire-protocol.md, Schema ids)."""
    h = 0x811C9DC5
    for byte in f"{type_name}/v{version}".encode():
        h = ((h ^ byte) * 0x01000193) & 0xFFFFFFFF
    return h


@dataclasses.dataclass(frozen=True)
class PayloadType:
    """One payload type: its name, version, schema id and Python type."""

    type_name: str
    version: int
    schema: int
    py_type: typing.Any

    def decode(self, payload: bytes):
        """The value filling exactly `payload`; DecodeError otherwise."""
        try:
            value, rest = _bincode.deserialize(bytes(payload), self.py_type)
        except Exception as e:  # the runtime raises ValueError, UnicodeError, RecursionError...
            raise DecodeError(f"{self.type_name} v{self.version}: {e}") from None
        if rest:
            raise DecodeError(
                f"{self.type_name} v{self.version}: {len(rest)} trailing bytes after {len(payload) - len(rest)} decoded"
            )
        return value

    def encode(self, value) -> bytes:
        try:
            return _bincode.serialize(value, self.py_type)
        except Exception as e:
            raise ValueError(f"cannot encode {value!r} as {self.type_name}: {e}") from None


PAYLOAD_TYPES: typing.Dict[int, PayloadType] = {
    schema: PayloadType(name, version, schema, py) for (name, version, schema, py) in _m.PAYLOAD_TYPES
}
MESSAGES: typing.Dict[str, PayloadType] = {name: PAYLOAD_TYPES[schema] for (name, schema) in _m.MESSAGES}
# The newest version of each Python class, for publishing a value by its type.
_BY_CLASS = {}
for _t in _m.PAYLOAD_TYPES:
    _BY_CLASS.setdefault(_t[3], PAYLOAD_TYPES[_t[2]])
_BY_CLASS.update({float: PAYLOAD_TYPES[schema_id("f64")], int: PAYLOAD_TYPES[schema_id("f64")]})


def message(name: str) -> PayloadType:
    """The payload type of a catalogue message; UnknownMessage names the nearest known names."""
    try:
        return MESSAGES[name]
    except KeyError:
        near = sorted(MESSAGES, key=lambda known: (_distance(name.upper(), known), known))[:3]
        raise UnknownMessage(f"unknown message {name!r}; nearest known names: {', '.join(near)}") from None


def payload_type_for(name: str, value) -> PayloadType:
    """The payload type to send `value` under `name`: the catalogue's for a
    catalogue name (the value must be of that type), else by the value's class."""
    if name in MESSAGES:
        t = MESSAGES[name]
        if not _is_instance(value, t.py_type):
            raise TypeError(f"{name} carries {t.type_name}, not {type(value).__name__}")
        return t
    for cls in type(value).__mro__:
        if cls in _BY_CLASS:
            return _BY_CLASS[cls]
    raise TypeError(f"{name} is not in the catalogue and {type(value).__name__} is no payload type")


def _is_instance(value, py_type) -> bool:
    if py_type is bytes:
        return isinstance(value, (bytes, bytearray))
    if py_type is _m.st.float64:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    return isinstance(value, py_type)


def plain(value):
    """The value as JSON-ready builtins, spelt as the Rust JSON export spells
    it: structs as dicts, unit enum variants as their names, bytes as lists
    of ints, tuples as lists, NaN and infinities as None (serde_json's null)."""
    if isinstance(value, float):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int):
        return int(value)
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {plain(k): plain(v) for k, v in value.items()}
    if hasattr(type(value), "INDEX"):  # an enum variant: Type__Variant
        variant = type(value).__name__.split("__", 1)[1]
        fields = dataclasses.fields(value)
        if not fields:
            return variant
        return {variant: {f.name: plain(getattr(value, f.name)) for f in fields}}
    if dataclasses.is_dataclass(value):
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    raise TypeError(f"no plain form for {type(value).__name__}")


def _distance(a: str, b: str) -> int:
    row = list(range(len(b) + 1))
    for i, ca in enumerate(a):
        diagonal, row[0] = row[0], i + 1
        for j, cb in enumerate(b):
            diagonal, row[j + 1] = row[j + 1], min(diagonal + (ca != cb), row[j] + 1, row[j + 1] + 1)
    return row[len(b)]
