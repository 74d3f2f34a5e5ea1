"""tests/python_client.rs: serde-generate's bincode runtime is protocol 2's
Fixint layout byte for byte: every frame of a native log, decoded by the
generated code, encodes back to exactly the bytes the Rust side wrote
(header and payload). Prints {"types": {type: count}, "frames": N}."""

import collections
import json
import sys

from mcap.reader import make_reader

from oberon import catalogue, messages, wire

types = collections.Counter()
frames = 0
with open(sys.argv[1], "rb") as f:
    for _, _, record in make_reader(f).iter_messages(log_time_order=False):
        reader = wire.FrameReader("log")
        reader.feed(record.data)
        header_bytes, payload = reader.next()
        header = messages.Header.bincode_deserialize(header_bytes)
        if header.bincode_serialize() != header_bytes:
            sys.exit(f"header re-encoded differs: {header}")
        t = catalogue.PAYLOAD_TYPES[int(header.schema)]
        again = t.encode(t.decode(payload))
        if again != payload:
            sys.exit(f"{header.name} #{header.seq}: re-encoded {again.hex()} != logged {payload.hex()}")
        if wire.message_frame(header, again) != record.data:
            sys.exit(f"{header.name} #{header.seq}: the frame differs")
        frames += 1
        types[t.type_name] += 1
print(json.dumps({"types": types, "frames": frames}))
