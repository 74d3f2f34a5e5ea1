#!/usr/bin/env python3
"""A program of one's own on the OberonSuite bus, in Python.

missions/example-own-app.toml starts it next to the suite's processes:

    [[process]]
    name = "helm"
    command = ["python3", "../examples/helm.py"]

It uses the package in clients/python (`pip install ./clients/python`; from
a checkout it finds it by itself). It joins the hub at OBERON_HUB as
OBERON_NAME (with the token in OBERON_TOKEN_FILE when there is one),
subscribes to HEADING, and once a second publishes HELM_NOTE, a string
message of its own: how many headings it has read and the latest one.
`oberon spy HELM_NOTE` shows them. The wire protocol itself
(docs/wire-protocol.md) is the package's business: the types are generated
from the message catalogue, and a reader thread answers the hub's pings.
"""

import math
import os
import signal
import sys
import time

# Before the package loads: a stop during start-up is a clean exit too.
stop = []
signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
signal.signal(signal.SIGINT, lambda *_: stop.append(True))

try:
    import oberon
except ImportError:  # run from a checkout without `pip install ./clients/python`
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "clients", "python"))
    import oberon


def say(text):
    print(f"helm.py: {text}", flush=True)


def main():
    try:
        bus = oberon.connect(name=os.environ.get("OBERON_NAME", "helm"), version="helm.py 2")
    except oberon.OberonError as e:
        if stop:  # told to stop while joining: nothing to report
            return
        sys.exit(f"helm.py: {e}")
    say(f"joined the hub at {bus.options.hub} as {bus.options.name} (hub {bus.session.welcome.hub_version})")
    bus.subscribe("HEADING")

    headings, last, notes = 0, None, 0
    next_note = time.monotonic() + 1.0
    while not stop:
        event = bus.recv(timeout=max(0.0, min(0.2, next_note - time.monotonic())))
        if isinstance(event, oberon.Message) and isinstance(event.value, oberon.messages.Heading):
            last = event.value.heading
            headings += 1
            if headings == 1:
                say(f"first HEADING from {event.source}: {math.degrees(last):.1f} deg")
        elif isinstance(event, (oberon.Dropped, oberon.DeliveryError)):
            say(f"{event}")
        if time.monotonic() >= next_note:
            next_note += 1.0
            note = f"{headings} headings" + ("" if last is None else f", last {math.degrees(last):.1f} deg")
            bus.publish("HELM_NOTE", note)
            notes += 1
    say(f"stopping after {notes} notes")
    bus.close()


if __name__ == "__main__":
    main()
