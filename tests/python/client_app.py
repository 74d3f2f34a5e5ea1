"""tests/python_app.rs: an oberon.app.App under the launcher's environment
(OBERON_HUB, OBERON_NAME, OBERON_MISSION): settings from [app.probe],
HEADING mail, ticks in mission time, a clean stop on SIGTERM."""

import dataclasses

import oberon.app
from oberon import messages as m


class Probe(oberon.app.App):
    @dataclasses.dataclass
    class Settings:
        gain: float
        label: str = "probe"
        tick: float = 1.0

    def start(self, settings, ctx):
        self.settings = settings
        self.mails = 0
        ctx.subscribe("HEADING", source="rust-*")
        ctx.every(settings.tick)
        print(f"started {settings.label} gain {settings.gain} scale {ctx.time_scale}", flush=True)

    def on_mail(self, ctx, mail):
        heading = mail.get("HEADING")
        assert isinstance(heading, m.Heading), mail
        self.mails += 1
        ctx.publish("PROBE_ECHO", heading.heading * self.settings.gain)

    def on_tick(self, ctx, tick):
        ctx.publish("PROBE_TICK", float(ctx.now()))

    def on_stop(self, ctx):
        print(f"stopped after {self.mails} mails", flush=True)


oberon.app.main(Probe, "probe")
