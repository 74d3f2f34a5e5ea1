"""tests/python_client.rs: a native log read with oberon.log, one line per
message as the head of `oberon log cat`'s: TIME NAME SOURCE->DEST #SEQ,
then the count of raw fallbacks on stderr. argv: LOG [ONLY]."""

import sys
import time

import oberon.log

only = sys.argv[2] if len(sys.argv) > 2 else None
raw = 0
out = []
for msg in oberon.log.read(sys.argv[1], only=only):
    raw += msg.raw
    seconds, ns = divmod(msg.log_time, 1_000_000_000)
    stamp = time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(seconds)) + f".{ns // 1_000_000:03d}Z"
    out.append(f"{stamp} {msg.name} {msg.source}->{msg.dest or '*'} #{msg.seq}")
print("\n".join(out))
print(f"raw {raw}", file=sys.stderr)
