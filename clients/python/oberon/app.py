"""An app skeleton mirroring the Rust App (crate oberon-app): a start hook,
one ordered inbox over every subscribed topic, ticks in mission time, the
mission section as strict settings, and a clean stop on SIGINT/SIGTERM.

    class Watchdog(oberon.app.App):
        @dataclasses.dataclass
        class Settings:
            max_depth: float
            tick_rate: float = 1.0
        def start(self, settings, ctx):
            ctx.subscribe("DEPTH", source="sampler")
            ctx.every(1.0 / settings.tick_rate)
        def on_mail(self, ctx, mail):
            depth = mail.get("DEPTH")
        def on_tick(self, ctx, tick):
            ctx.publish("ALARM", ...)

    if __name__ == "__main__":
        oberon.app.main(Watchdog, "watchdog")
"""

import argparse
import dataclasses
import os
import signal
import sys
import time
import typing

from . import catalogue, messages
from .client import Client
from .errors import OberonError
from .events import DeliveryError, Dropped, Message
from .options import Options, read_token

HEALTH_PERIOD = 1.0  # wall seconds between APP_STATUS


class App:
    """Override `start` (may return nothing) and whichever hooks you need."""

    Settings: typing.Any = None  # a dataclass for the mission section, or None

    def start(self, settings, ctx: "Context") -> None:
        pass

    def on_mail(self, ctx: "Context", mail: "Mail") -> None:
        pass

    def on_tick(self, ctx: "Context", tick: "Tick") -> None:
        pass

    def on_stop(self, ctx: "Context") -> None:
        """After the inbox drained, before the link closes."""


@dataclasses.dataclass(frozen=True)
class Tick:
    count: int  # 1 for the first tick
    now: float  # mission seconds since the app started


class Mail:
    """One message of the inbox, decoded once by the framework."""

    def __init__(self, message: Message):
        self.message = message

    def get(self, name: str):
        """The value when this mail is `name`, else None."""
        return self.message.value if self.message.name == name else None

    def __getattr__(self, attr):
        return getattr(self.message, attr)


class Context:
    def __init__(self, client: Client, name: str, time_scale: float, mission: typing.Optional[str]):
        self.client = client
        self.name = name
        self.mission = mission
        self.time_scale = time_scale
        self._started = time.monotonic()
        self.period: typing.Optional[float] = None
        self.warnings: typing.List[str] = []
        self._topics: typing.List[typing.Tuple[str, str]] = []

    def now(self) -> float:
        """Mission seconds since the app started: wall elapsed x time_scale."""
        return (time.monotonic() - self._started) * self.time_scale

    def subscribe(self, name: str, source: str = "*") -> None:
        self._topics.append((name, source))
        self.client.subscribe(name, source)

    def every(self, period: float) -> None:
        """A tick every `period` mission seconds."""
        if not (period > 0 and period < float("inf")):
            raise OberonError(f"{self.name}: a tick period must be positive and finite, not {period}")
        self.period = period

    def publish(self, name: str, value) -> int:
        return self.client.publish(name, value)

    def send(self, dest: str, name: str, value) -> int:
        return self.client.send(dest, name, value)

    def warn(self, text: str) -> None:
        self.warnings.append(text)
        print(f"{self.name}: warning: {text}", file=sys.stderr, flush=True)


def load_settings(settings_type, mission: typing.Optional[str], section: str):
    """The mission's `[app.<name>]` table as `settings_type` (a dataclass),
    strictly: unknown keys, missing keys and wrong types are errors naming
    FILE:LINE:COL and the key."""
    table, text = {}, ""
    if mission:
        text, data = _read_toml(mission)
        table = data
        for part in section.split("."):
            table = table.get(part, {}) if isinstance(table, dict) else {}
    if settings_type is None:
        return table or None
    fields = {f.name: f for f in dataclasses.fields(settings_type)}
    where = lambda key: _locate(mission, text, section, key)  # noqa: E731
    for key in table:
        if key not in fields:
            raise OberonError(f"{where(key)}: key `{section}.{key}`: unknown field, expected one of {', '.join(fields)}")
    values = {}
    for name, f in fields.items():
        if name not in table:
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
                raise OberonError(f"{mission or 'no mission'}: key `{section}.{name}`: missing (no default)")
            continue
        value, want = table[name], f.type if isinstance(f.type, type) else None
        if want is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if want is not None and not isinstance(value, want):
            raise OberonError(f"{where(name)}: key `{section}.{name}`: expected {want.__name__}, found {type(value).__name__} {value!r}")
        values[name] = value
    return settings_type(**values)


def _read_toml(path):
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib
    try:
        with open(path, "rb") as f:
            raw = f.read()
        return raw.decode(), tomllib.loads(raw.decode())
    except OSError as e:
        raise OberonError(f"cannot read mission {path}: {e.strerror}") from None
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as e:
        raise OberonError(f"{path}: {e}") from None


def _locate(path, text, section, key) -> str:
    """FILE:LINE:COL of `key =` inside `[section]` (tomllib keeps no positions)."""
    current = None
    for number, line in enumerate(text.splitlines(), 1):
        stripped = line.strip()
        if stripped.startswith("["):
            current = stripped.strip("[]").strip()
        elif current == section and stripped.split("=", 1)[0].strip() == key:
            return f"{path}:{number}:{line.index(key) + 1}"
    return f"{path}"


def _arguments(name: str, argv):
    env = os.environ
    p = argparse.ArgumentParser(prog=name)
    p.add_argument("--hub", default=env.get("OBERON_HUB", "127.0.0.1:7500"))
    p.add_argument("--name", default=env.get("OBERON_NAME", name))
    p.add_argument("--token-file", default=env.get("OBERON_TOKEN_FILE"))
    p.add_argument("--mission", default=env.get("OBERON_MISSION"))
    p.add_argument("--tls-ca", default=env.get("OBERON_TLS_CA"))
    return p.parse_args(argv)


def run(app_class, name: str, argv=None) -> int:
    """Runs the app until SIGINT/SIGTERM; returns the exit code."""
    args = _arguments(name, argv)
    stop = []  # a stop while starting up ends cleanly too
    signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    signal.signal(signal.SIGINT, lambda *_: stop.append(True))
    try:
        section = f"app.{args.name}"
        settings = load_settings(getattr(app_class, "Settings", None), args.mission, section)
        time_scale = 1.0
        if args.mission:
            time_scale = float(_read_toml(args.mission)[1].get("mission", {}).get("time_scale", 1.0))
        options = Options(
            name=args.name,
            hub=args.hub,
            token=read_token(args.token_file) if args.token_file else None,
            tls_ca=args.tls_ca,
            tls_cert=os.environ.get("OBERON_TLS_CERT"),
            tls_key=os.environ.get("OBERON_TLS_KEY"),
        )
        client = Client(options)
    except OberonError as e:
        print(f"{name}: {e}", file=sys.stderr)
        return 2
    ctx = Context(client, args.name, time_scale, args.mission)
    app = app_class()
    try:
        app.start(settings, ctx)
        _loop(app, ctx, stop)
        while (event := client.recv(timeout=0)) is not None:  # drain the inbox
            _deliver(app, ctx, event)
        app.on_stop(ctx)
    except OberonError as e:
        print(f"{args.name}: {e}", file=sys.stderr)
        return 1
    finally:
        client.close()
    return 0


def main(app_class, name: str, argv=None) -> None:
    sys.exit(run(app_class, name, argv))


class _Health:
    def __init__(self):
        self.mail = self.bad_mail = self.ticks = self.mail_in_report = self.dropped = 0
        self.inbox_max = 0
        self.handler_us: typing.List[float] = []
        self.next = time.monotonic() + HEALTH_PERIOD


def _loop(app, ctx: Context, stop) -> None:
    ticks = 0
    health = _Health()
    ctx._health = health
    next_tick = None if ctx.period is None else time.monotonic() + ctx.period / ctx.time_scale
    while not stop:
        now = time.monotonic()
        wait = 0.1 if next_tick is None else max(0.0, min(0.1, next_tick - now))
        event = ctx.client.recv(timeout=wait)
        if event is not None:
            _deliver(app, ctx, event)
        if next_tick is not None and time.monotonic() >= next_tick:
            ticks += 1
            health.ticks += 1
            next_tick += ctx.period / ctx.time_scale
            _timed(health, lambda: app.on_tick(ctx, Tick(ticks, ctx.now())))
        if time.monotonic() >= health.next:
            _publish_health(ctx, health)


def _deliver(app, ctx: Context, event) -> None:
    health = getattr(ctx, "_health", None) or _Health()
    if isinstance(event, Dropped):
        health.dropped += event.count
        ctx.warn(f"{event.count} messages lost ({'this app fell behind' if event.local else 'dropped by the hub'})")
    elif isinstance(event, DeliveryError):
        ctx.warn(f"message #{event.seq} not delivered to {event.dest}: {event.reason}")
    elif isinstance(event, Message):
        expected = catalogue.MESSAGES.get(event.name)
        if event.raw or (expected is not None and expected.schema != event.schema):
            health.bad_mail += 1
            ctx.warn(f"bad mail: {event.name} from {event.source} ({event.error or f'schema {event.schema:#010x} is not {expected.type_name}'})")
            return
        health.mail += 1
        health.mail_in_report += 1
        health.inbox_max = max(health.inbox_max, len(ctx.client.inbox))
        _timed(health, lambda: app.on_mail(ctx, Mail(event)))


def _timed(health: _Health, call) -> None:
    start = time.perf_counter()
    call()
    health.handler_us.append((time.perf_counter() - start) * 1e6)


def _publish_health(ctx: Context, health: _Health) -> None:
    """APP_STATUS once a second, the same report the Rust framework sends."""
    health.next += HEALTH_PERIOD
    times = sorted(health.handler_us) or [0.0]
    status = messages.AppStatus(
        uptime=time.monotonic() - ctx._started,
        tick_rate=float(health.ticks) / HEALTH_PERIOD,
        tick_rate_wanted=0.0 if ctx.period is None else ctx.time_scale / ctx.period,
        mail_rate=float(health.mail_in_report) / HEALTH_PERIOD,
        handler_p50=times[len(times) // 2],
        handler_max=times[-1],
        inbox_depth=health.inbox_max,
        mail=health.mail,
        bad_mail=health.bad_mail,
        dropped=health.dropped,
        warnings=[w[:200] for w in ctx.warnings[-8:]],
    )
    health.ticks, health.mail_in_report, health.inbox_max, health.handler_us = 0, 0, 0, []
    ctx.publish("APP_STATUS", status)
