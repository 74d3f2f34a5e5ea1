"""tests/python_client.rs: a spy on the live bus with the oberon package.
Prints "READY" once subscribed, then one JSON line per message (shaped as
`oberon log export --format jsonl`, without the log time) until the hub
goes away; last a summary line {"summary": {...}}."""

import json
import sys

import oberon
import oberon.log

client = oberon.connect("pyspy", sys.argv[1], reconnect=False, timeout=30.0)  # a loaded machine
client.subscribe("*", "*")
client.barrier()
print("READY", flush=True)
count = raw = dropped = 0
try:
    while True:
        event = client.recv()
        if isinstance(event, oberon.Message):
            count += 1
            raw += event.raw
            print(oberon.log.to_jsonl(event), flush=False)
        elif isinstance(event, oberon.Dropped):
            dropped += event.count
except oberon.NotConnected:
    pass
print(json.dumps({"summary": {"messages": count, "raw": raw, "dropped": dropped}}), flush=True)
