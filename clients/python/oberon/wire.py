"""Protocol 2 on the stream (docs/wire-protocol.md): frames, the raw
handshake prefix, headers and control frames, with the generated types.
No I/O here: the blocking and asyncio clients share it."""

import struct
import typing

from . import messages as m
from .errors import ProtocolError

MAGIC = b"OBRN"
VERSION = m.PROTOCOL_VERSION
MAX_FRAME = 16 * 1024 * 1024
REFUSE_REASONS = {cls.INDEX: cls.__name__.split("__", 1)[1] for cls in m.RefuseReason.VARIANTS}


def frame(header: bytes, payload: bytes) -> bytes:
    """u32 LE length of what follows | u16 LE header length | header | payload."""
    return struct.pack("<IH", 2 + len(header) + len(payload), len(header)) + header + payload


def control_frame(control: m.Control) -> bytes:
    return frame(b"", control.bincode_serialize())


def hello_frame(hello: m.Hello) -> bytes:
    """The magic and version are raw bytes before the encoded body."""
    return frame(b"", MAGIC + struct.pack("<H", VERSION) + hello.bincode_serialize())


def message_frame(header: m.Header, payload: bytes) -> bytes:
    return frame(header.bincode_serialize(), payload)


class FrameReader:
    """Cuts whole frames off a byte stream. Lengths are checked before
    anything is buffered for them; `peer` names the other side in errors."""

    def __init__(self, peer: str, max_frame: int = MAX_FRAME):
        self.peer = peer
        self.max_frame = max_frame
        self._buf = bytearray()

    def feed(self, data: bytes) -> None:
        self._buf += data

    def pending(self) -> int:
        """Bytes of an incomplete frame (EOF now would break it)."""
        return len(self._buf)

    def next(self) -> typing.Optional[typing.Tuple[bytes, bytes]]:
        """(header bytes, payload bytes) of the next whole frame (header
        b"" for a control frame), or None until more bytes arrive."""
        buf = self._buf
        if len(buf) < 4:
            return None
        (length,) = struct.unpack_from("<I", buf, 0)
        if length < 2:
            raise ProtocolError(f"{self.peer}: frame length {length} is under 2 (the header length field)")
        if length > self.max_frame:
            raise ProtocolError(f"{self.peer}: frame length {length} is over the frame limit {self.max_frame}")
        if len(buf) < 4 + length:
            return None
        (header_len,) = struct.unpack_from("<H", buf, 4)
        if header_len + 2 > length:
            raise ProtocolError(f"{self.peer}: header length {header_len} overruns a frame of {length} bytes")
        header = bytes(buf[6 : 6 + header_len])
        payload = bytes(buf[6 + header_len : 4 + length])
        del buf[: 4 + length]
        return header, payload


def decode_header(peer: str, data: bytes) -> m.Header:
    try:
        return m.Header.bincode_deserialize(data)
    except Exception as e:
        raise ProtocolError(f"{peer}: a message header ({len(data)} bytes) does not decode: {e}") from None


def decode_control(peer: str, data: bytes) -> m.Control:
    try:
        return m.Control.bincode_deserialize(data)
    except Exception as e:
        raise ProtocolError(f"{peer}: a control frame ({len(data)} bytes) does not decode: {e}") from None


def decode_hello_reply(peer: str, header: bytes, payload: bytes) -> m.HelloReply:
    """The hub's answer to the Hello; the prefix is checked before the body
    (a body in another protocol version is never decoded)."""
    if header:
        raise ProtocolError(f"{peer}: the handshake reply is not a control frame")
    if payload[:4] != MAGIC:
        raise ProtocolError(f"{peer}: the handshake reply has magic {bytes(payload[:4])!r}, not {MAGIC!r}")
    if len(payload) < 6:
        raise ProtocolError(f"{peer}: the handshake reply ends inside its version")
    (version,) = struct.unpack_from("<H", payload, 4)
    if version != VERSION:
        side = "this client" if version > VERSION else "the hub"
        raise ProtocolError(f"{peer}: the hub speaks protocol {version}, this client {VERSION}: upgrade {side}")
    try:
        return m.HelloReply.bincode_deserialize(payload[6:])
    except Exception as e:
        raise ProtocolError(f"{peer}: the HelloReply does not decode: {e}") from None


def refuse_reason(reason: m.RefuseReason) -> str:
    name = REFUSE_REASONS.get(type(reason).INDEX, str(type(reason).INDEX))
    if isinstance(reason, m.RefuseReason__ProtocolMismatch):
        return f"{name} (client {reason.client}, hub {reason.hub})"
    return name
