"""A zenoh program that knows nothing of OberonSuite but its documented key and
frame scheme (docs/wire-protocol.md, protocol 2).

It subscribes to HEADING from any source, decodes the first frame by hand and
prints it as one JSON line; then it publishes PY_NOTE (a generic string
message) as source py-client until it is killed.
"""

import json
import struct
import sys
import time

import zenoh


def read_u64(b, i):
    """Protocol 2: every integer fixed-width little-endian (bincode 1 layout)."""
    return struct.unpack_from("<Q", b, i)[0], i + 8


def read_str(b, i):
    n, i = read_u64(b, i)
    return b[i : i + n].decode(), i + n


def string(s):
    data = s.encode()
    return struct.pack("<Q", len(data)) + data


def parse_frame(frame):
    length, header_len = struct.unpack_from("<IH", frame, 0)
    assert length + 4 == len(frame), "length prefix covers the rest"
    h = frame[6 : 6 + header_len]
    name, i = read_str(h, 0)
    source, i = read_str(h, i)
    dest = None
    if h[i] == 1:
        dest, i = read_str(h, i + 1)
    else:
        i += 1
    seq, stamp, schema = struct.unpack_from("<QQI", h, i)
    i += 20
    assert i == len(h), "no trailing bytes in the header"
    return name, source, dest, seq, stamp, schema, frame[6 + header_len :]


def fnv1a32(text):
    h = 0x811C9DC5
    for byte in text.encode():
        h = ((h ^ byte) * 0x01000193) & 0xFFFFFFFF
    return h


def build_frame(name, source, seq, schema, payload):
    header = (
        string(name)
        + string(source)
        + bytes([0])  # dest: None = broadcast
        + struct.pack("<QQI", seq, time.time_ns(), schema)
    )
    body = struct.pack("<H", len(header)) + header + payload
    return struct.pack("<I", len(body)) + body


def main():
    endpoint, domain = sys.argv[1], sys.argv[2]
    conf = zenoh.Config()
    conf.insert_json5("mode", '"peer"')
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("connect/endpoints", json.dumps([endpoint]))
    session = zenoh.open(conf)
    sub = session.declare_subscriber(f"oberon/{domain}/msg/HEADING/*")
    sample = sub.recv()
    name, source, dest, seq, stamp, schema, payload = parse_frame(sample.payload.to_bytes())
    heading, sigma = struct.unpack("<dd", payload)
    print(json.dumps({
        "key": str(sample.key_expr), "name": name, "source": source, "dest": dest,
        "seq": seq, "schema": schema, "heading_schema": fnv1a32("Heading/v1"),
        "heading": heading, "sigma": sigma,
    }), flush=True)
    seq = 0
    while True:
        note = build_frame("PY_NOTE", "py-client", seq, fnv1a32("string/v1"), string("hello from python"))
        session.put(f"oberon/{domain}/msg/PY_NOTE/py-client", note)
        seq += 1
        time.sleep(0.1)


if __name__ == "__main__":
    main()
