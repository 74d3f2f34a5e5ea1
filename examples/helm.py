#!/usr/bin/env python3
"""A program of one's own on the OberonSuite bus, in plain Python.

missions/example-own-app.toml starts it next to the suite's processes:

    [[process]]
    name = "helm"
    command = ["python3", "../examples/helm.py"]

It knows nothing of the suite but docs/wire-protocol.md (protocol 2). It joins
the hub at OBERON_HUB as OBERON_NAME (showing the token in OBERON_TOKEN_FILE
when there is one), subscribes to HEADING, answers the hub's pings, and once
a second publishes HELM_NOTE, a string message of its own: how many headings
it has read and the latest one. `oberon spy HELM_NOTE` shows them.

Standard library only. Every byte of the encoding is in `Wire`: protocol 2
is bincode's fixed-int little-endian layout (u64 lengths, u32 enum
variants); integers are written with their width named at each use.
"""

import math
import os
import select
import signal
import socket
import struct
import sys
import time


class Wire:
    """Protocol 2 on the wire: frames, handshake, control frames, headers
    and the two payloads this program uses (string, Heading)."""

    MAGIC = b"OBRN"
    VERSION = 2
    # Control enum variants, in declaration order (protocol/src/control.rs).
    SUBSCRIBE, UNSUBSCRIBE, STATUS_REQUEST, PING, PONG, DELIVERY_ERROR, DROPPED = range(7)
    REFUSE_REASONS = ["NameInUse", "BadName", "ProtocolMismatch", "AuthFailed", "BadHello"]

    # ---- integers and the types built on them ---------------------------
    # Protocol 2: every integer fixed-width little-endian; lengths are u64,
    # enum variants u32 (docs/wire-protocol.md).

    WIDTH = {"u8": "<B", "u16": "<H", "u32": "<I", "u64": "<Q"}

    @classmethod
    def uint(cls, n, width):
        return struct.pack(cls.WIDTH[width], n)

    @classmethod
    def read_uint(cls, b, i, width):
        """Decodes a `width` integer at offset i; returns (value, next offset)."""
        fmt = cls.WIDTH[width]
        return struct.unpack_from(fmt, b, i)[0], i + struct.calcsize(fmt)

    @classmethod
    def string(cls, s):
        data = s.encode()
        return cls.uint(len(data), "u64") + data

    @classmethod
    def read_string(cls, b, i):
        n, i = cls.read_uint(b, i, "u64")
        return b[i : i + n].decode(), i + n

    @classmethod
    def option_string(cls, s):
        return b"\x00" if s is None else b"\x01" + cls.string(s)

    @classmethod
    def read_option_string(cls, b, i):
        if b[i] == 0:
            return None, i + 1
        return cls.read_string(b, i + 1)

    @staticmethod
    def f64(x):
        return struct.pack("<d", x)

    @staticmethod
    def read_f64(b, i):
        return struct.unpack_from("<d", b, i)[0], i + 8

    @staticmethod
    def schema(type_name, version=1):
        """The schema id: FNV-1a (32 bit) of "<TypeName>/v<version>"."""
        h = 0x811C9DC5
        for byte in f"{type_name}/v{version}".encode():
            h = ((h ^ byte) * 0x01000193) & 0xFFFFFFFF
        return h

    # ---- frames -----------------------------------------------------------

    @staticmethod
    def frame(header, payload):
        """u32 LE length of what follows | u16 LE header length | header | payload."""
        return struct.pack("<IH", 2 + len(header) + len(payload), len(header)) + header + payload

    @classmethod
    def control(cls, body, handshake=False):
        prefix = cls.MAGIC + struct.pack("<H", cls.VERSION) if handshake else b""
        return cls.frame(b"", prefix + body)

    @staticmethod
    def split(buf):
        """Cuts the complete frames off the front of `buf` (a bytearray):
        returns [(header bytes, payload bytes)]; header b"" for control."""
        frames = []
        while len(buf) >= 4:
            (length,) = struct.unpack_from("<I", buf, 0)
            if length < 2 or length > 16 * 1024 * 1024:
                raise ValueError(f"bad frame length {length}")
            if len(buf) < 4 + length:
                break
            (header_len,) = struct.unpack_from("<H", buf, 4)
            if header_len + 2 > length:
                raise ValueError(f"header length {header_len} overruns frame of {length}")
            frame = bytes(buf[: 4 + length])
            del buf[: 4 + length]
            frames.append((frame[6 : 6 + header_len], frame[6 + header_len :]))
        return frames

    # ---- records ----------------------------------------------------------

    @classmethod
    def hello(cls, name, token):
        """Hello {name, version, token, replay, queue_frames, queue_bytes, overflow}."""
        body = (
            cls.string(name)
            + cls.string("helm.py 1")
            + cls.option_string(token)
            + b"\x00"  # replay: false
            + cls.uint(8192, "u32")  # queue_frames
            + cls.uint(16 * 1024 * 1024, "u64")  # queue_bytes
            + cls.uint(0, "u32")  # overflow: variant 0, DropOldest
        )
        return cls.control(body, handshake=True)

    @classmethod
    def read_hello_reply(cls, payload):
        """Welcome -> (True, hub version); Refused -> (False, reason text)."""
        if payload[:4] != cls.MAGIC:
            raise ValueError(f"bad magic {payload[:4]!r}")
        (version,) = struct.unpack_from("<H", payload, 4)
        if version != cls.VERSION:
            raise ValueError(f"the hub speaks protocol {version}, this program {cls.VERSION}")
        variant, i = cls.read_uint(payload, 6, "u32")
        if variant == 0:
            hub_version, i = cls.read_string(payload, i)
            return True, hub_version
        reason, i = cls.read_uint(payload, i, "u32")
        if reason == 2:  # ProtocolMismatch {client: u16, hub: u16}
            _, i = cls.read_uint(payload, i, "u16")
            _, i = cls.read_uint(payload, i, "u16")
        message, _ = cls.read_string(payload, i)
        name = cls.REFUSE_REASONS[reason] if reason < len(cls.REFUSE_REASONS) else str(reason)
        return False, f"{name}: {message}"

    @classmethod
    def subscribe(cls, sub_id, name_glob, source_glob):
        body = cls.uint(cls.SUBSCRIBE, "u32") + cls.uint(sub_id, "u32") + cls.string(name_glob) + cls.string(source_glob)
        return cls.control(body)

    @classmethod
    def pong(cls, nonce):
        return cls.control(cls.uint(cls.PONG, "u32") + cls.uint(nonce, "u64"))

    @classmethod
    def read_control(cls, payload):
        """(variant, the nonce of a Ping, else None)."""
        variant, i = cls.read_uint(payload, 0, "u32")
        nonce = cls.read_uint(payload, i, "u64")[0] if variant == cls.PING else None
        return variant, nonce

    @classmethod
    def message(cls, name, source, seq, type_name, payload):
        """A broadcast: header {name, source, dest: None, seq, stamp, schema}."""
        header = (
            cls.string(name)
            + cls.string(source)
            + cls.option_string(None)
            + cls.uint(seq, "u64")
            + cls.uint(time.time_ns(), "u64")
            + cls.uint(cls.schema(type_name), "u32")
        )
        return cls.frame(header, payload)

    @classmethod
    def read_header(cls, h):
        name, i = cls.read_string(h, 0)
        source, i = cls.read_string(h, i)
        _dest, i = cls.read_option_string(h, i)
        seq, i = cls.read_uint(h, i, "u64")
        stamp, i = cls.read_uint(h, i, "u64")
        schema, i = cls.read_uint(h, i, "u32")
        if i != len(h):
            raise ValueError("trailing bytes after the header")
        return {"name": name, "source": source, "seq": seq, "stamp": stamp, "schema": schema}

    @classmethod
    def read_heading(cls, payload):
        """Heading {heading: f64 rad, sigma: f64 rad}."""
        if len(payload) != 16:
            raise ValueError(f"a Heading is 16 bytes, not {len(payload)}")
        heading, i = cls.read_f64(payload, 0)
        sigma, _ = cls.read_f64(payload, i)
        return heading, sigma


def say(text):
    print(f"helm.py: {text}", flush=True)


def main():
    hub = os.environ.get("OBERON_HUB", "127.0.0.1:7500")
    name = os.environ.get("OBERON_NAME", "helm")
    token = None
    if os.environ.get("OBERON_TOKEN_FILE"):
        with open(os.environ["OBERON_TOKEN_FILE"]) as f:
            token = f.read().strip()
    host, port = hub.rsplit(":", 1)

    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    signal.signal(signal.SIGINT, lambda *_: stop.append(True))

    sock = socket.create_connection((host, int(port)), timeout=5)
    sock.sendall(Wire.hello(name, token))
    buf = bytearray()
    reply = None
    while reply is None:
        data = sock.recv(65536)
        if not data:
            sys.exit("helm.py: the hub closed the connection during the handshake")
        buf += data
        frames = Wire.split(buf)
        if frames:
            reply = frames[0]
    welcome, detail = Wire.read_hello_reply(reply[1])
    if not welcome:
        sys.exit(f"helm.py: the hub refused {name!r}: {detail}")
    say(f"joined the hub at {hub} as {name} (hub {detail})")
    sock.settimeout(None)
    sock.sendall(Wire.subscribe(1, "HEADING", "*"))

    heading_schema = Wire.schema("Heading")
    headings, last, seq = 0, None, 0
    next_note = time.monotonic() + 1.0
    while not stop:
        wait = max(0.0, next_note - time.monotonic())
        try:
            readable, _, _ = select.select([sock], [], [], wait)
        except InterruptedError:
            continue
        if readable:
            data = sock.recv(65536)
            if not data:
                sys.exit("helm.py: the hub closed the connection")
            buf += data
            for header, payload in Wire.split(buf):
                if not header:
                    variant, nonce = Wire.read_control(payload)
                    if variant == Wire.PING:
                        sock.sendall(Wire.pong(nonce))
                    continue
                h = Wire.read_header(header)
                if h["name"] == "HEADING" and h["schema"] == heading_schema:
                    last, _sigma = Wire.read_heading(payload)
                    headings += 1
                    if headings == 1:
                        say(f"first HEADING from {h['source']}: {math.degrees(last):.1f} deg")
        if time.monotonic() >= next_note:
            next_note += 1.0
            note = f"{headings} headings" + ("" if last is None else f", last {math.degrees(last):.1f} deg")
            seq += 1
            sock.sendall(Wire.message("HELM_NOTE", name, seq, "string", Wire.string(note)))
    say(f"stopping after {seq} notes")
    sock.close()


if __name__ == "__main__":
    main()
