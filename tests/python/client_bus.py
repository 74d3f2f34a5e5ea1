"""tests/python_bus.rs: the package's live-bus features against a real hub
and Rust peers, in steps the test drives over stdin/stdout.
argv: blocking|asyncio HUB. Exits non-zero on the first failed check."""

import asyncio
import sys

import oberon
import oberon.aio
from oberon import messages as m
from oberon import wire


def say(text):
    print(text, flush=True)


def expect(cond, what):
    if not cond:
        print(f"FAILED: {what}", file=sys.stderr, flush=True)
        sys.exit(1)


def unknown_schema_frame(name):
    header = m.Header("PY_ODD", name, name, 10_000, 0, 0x12345678)
    return wire.message_frame(header, b"\x01\x02\x03")


class Blocking:
    """The same steps on both APIs: `call` runs one client operation."""

    def __init__(self, hub):
        self.c = oberon.connect("py-bus", hub, queue_frames=16, recv_buffer=65536, timeout=3.0)

    def call(self, name, *args, **kw):
        return getattr(self.c, name)(*args, **kw)

    def raw_write(self, data):
        self.c._write(data)

    def line(self):
        return sys.stdin.readline().strip()


class Async:
    def __init__(self, hub):
        self.loop = asyncio.new_event_loop()
        self.c = self.loop.run_until_complete(oberon.aio.connect("py-bus", hub, queue_frames=16, recv_buffer=65536, timeout=3.0))

    def call(self, name, *args, **kw):
        return self.loop.run_until_complete(getattr(self.c, name)(*args, **kw))

    def raw_write(self, data):
        self.loop.run_until_complete(self.c._write(data))

    def line(self):
        return self.loop.run_until_complete(self.loop.run_in_executor(None, sys.stdin.readline)).strip()


def next_message(bus, pred, what, timeout=10.0):
    events = []
    while True:
        event = bus.call("recv", timeout=timeout)
        expect(event is not None, f"{what}: nothing within {timeout} s (saw {events[-5:]})")
        events.append(event)
        if pred(event):
            return event, events


def main():
    mode, hub = sys.argv[1], sys.argv[2]
    bus = Blocking(hub) if mode == "blocking" else Async(hub)
    bus.call("subscribe", "HEAD*", "rust-*")
    bus.call("subscribe", "SONAR_PING", "rust-?ub")
    bus.call("barrier")
    say("READY")

    # Typed receive through name and source globs (`other` is filtered out).
    msg, seen = next_message(bus, lambda e: isinstance(e, oberon.Message), "a HEADING")
    expect(msg.source == "rust-pub" and isinstance(msg.value, m.Heading), f"typed HEADING from rust-pub, got {msg}")
    expect(msg.value.heading == 0.25 and msg.value.sigma == 0.01, f"values {msg.value}")

    # Publish typed, send point to point, and a destination nobody has.
    bus.call("publish", "PID_GAINS", m.PidGains(m.PidAxis__depth(), 1.5, 0.25, 0.125))
    bus.call("send", "rust-pub", "PY_NOTE", "hello from python")
    lost = bus.call("send", "nobody", "PY_NOTE", "to nobody")
    err, _ = next_message(bus, lambda e: isinstance(e, oberon.DeliveryError), "a DeliveryError")
    expect(err.seq == lost and err.dest == "nobody" and "nobody" in err.reason, f"{err}")

    # An unknown schema arrives raw with its header; the loop goes on.
    bus.raw_write(unknown_schema_frame("py-bus"))
    bus.call("send", "py-bus", "PY_NOTE", "after the odd one")
    odd, _ = next_message(bus, lambda e: isinstance(e, oberon.Message) and e.name == "PY_ODD", "the raw frame")
    expect(odd.raw and odd.value is None and odd.payload == b"\x01\x02\x03", f"raw {odd}")
    expect(odd.schema == 0x12345678 and odd.seq == 10_000 and "unknown schema 0x12345678" in odd.error, f"{odd}")
    after, _ = next_message(bus, lambda e: isinstance(e, oberon.Message) and e.name == "PY_NOTE", "the next")
    expect(after.value == "after the odd one" and after.dest == "py-bus", f"{after}")
    say("SENT")

    # Stopped (SIGSTOP) while the Rust side floods: the hub drops and says so.
    expect(bus.line() == "GO", "the test's GO")
    dropped, _ = next_message(bus, lambda e: isinstance(e, oberon.Dropped) and not e.local, "a Dropped", 20)
    expect(dropped.count > 0, f"{dropped}")
    say(f"DROPPED {dropped.count}")

    # The hub restarts on the same address: the client reconnects and
    # subscribes again by itself.
    msg, _ = next_message(
        bus,
        lambda e: isinstance(e, oberon.Message) and e.name == "HEADING" and e.value.heading == 0.5,
        "a HEADING after the hub's restart",
        60,
    )
    expect(bus.c.reconnects >= 1, f"reconnects {bus.c.reconnects}")
    say(f"RECONNECTED {bus.c.reconnects}")
    bus.call("close")


main()
