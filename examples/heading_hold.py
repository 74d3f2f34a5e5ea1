#!/usr/bin/env python3
"""An app of one's own with the Python package (oberon.app): it holds a
heading. On the sampler's first HEADING it publishes a PID_SETPOINT for the pid
(manual mode, the heading and depth of its mission section), and every
`note_period` mission seconds it publishes HOLD_NOTE: how many headings it
has read and the latest error. A mission starts it:

    [[process]]
    name = "hold"
    command = ["python3", "../examples/heading_hold.py"]

    [app.hold]
    heading_deg = 45.0
    depth = 1.0
"""

import dataclasses
import math
import os
import sys

try:
    import oberon
except ImportError:  # run from a checkout without `pip install ./clients/python`
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "clients", "python"))
    import oberon
import oberon.app
from oberon import messages as m


class HeadingHold(oberon.app.App):
    @dataclasses.dataclass
    class Settings:
        heading_deg: float = 45.0
        depth: float = 1.0
        note_period: float = 1.0  # mission seconds

    def start(self, settings, ctx):
        self.settings = settings
        self.target = math.radians(settings.heading_deg)
        self.headings = 0
        self.last = None
        ctx.subscribe("HEADING", source="sampler")
        ctx.every(settings.note_period)

    def on_mail(self, ctx, mail):
        heading = mail.get("HEADING")
        if heading is None:
            return
        self.headings += 1
        self.last = heading.heading
        if self.headings == 1:
            ctx.publish("PID_SETPOINT", m.PidSetpoint(self.target, self.settings.depth, None, m.PidMode__manual()))
            print(f"{ctx.name}: first HEADING {math.degrees(heading.heading):.1f} deg; setpoint {self.settings.heading_deg} deg sent", flush=True)

    def on_tick(self, ctx, tick):
        error = "" if self.last is None else f", error {math.degrees(self.target - self.last):.1f} deg"
        ctx.publish("HOLD_NOTE", f"{self.headings} headings{error}")

    def on_stop(self, ctx):
        print(f"{ctx.name}: stopping after {self.headings} headings", flush=True)


if __name__ == "__main__":
    oberon.app.main(HeadingHold, "hold")
