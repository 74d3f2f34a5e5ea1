"""tests/python_app.rs: oberon.app.load_settings is strict; prints one
line per case: "CASE: message" (or the settings when they load)."""

import dataclasses
import os
import sys
import tempfile

import oberon
import oberon.app


@dataclasses.dataclass
class Settings:
    max_depth: float
    tick_rate: float = 1.0


CASES = {
    "good": "[mission]\nname = 'x'\n\n[app.watchdog]\nmax_depth = 3\n",
    "unknown": "[mission]\nname = 'x'\n\n[app.watchdog]\nmax_depth = 3.0\n  max_depht = 4.0\n",
    "type": "[app.watchdog]\nmax_depth = 'deep'\n",
    "missing": "[app.watchdog]\ntick_rate = 2.0\n",
    "syntax": "[app.watchdog\nmax_depth = 1\n",
}
with tempfile.TemporaryDirectory() as d:
    for case, text in CASES.items():
        path = os.path.join(d, f"{case}.toml")
        with open(path, "w") as f:
            f.write(text)
        try:
            print(f"{case}: {oberon.app.load_settings(Settings, path, 'app.watchdog')}")
        except oberon.OberonError as e:
            print(f"{case}: {str(e).replace(d + os.sep, '')}")
sys.stdout.flush()
