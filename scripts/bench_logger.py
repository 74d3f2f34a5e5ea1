#!/usr/bin/env python3
"""The logger and playback against the hub's 1 -> 1 lossless rate, in one run.

Each round measures, one after the other on the same machine:
  - the baseline: `oberon bench throughput --transport hub` (flood -> hub -> sink);
  - the logger with each compression: a hub, `oberon logger`, and
    `oberon bench-role flood --peers 0` of COUNT messages; the logger is
    stopped (SIGINT: it drains what the hub had routed to it) and the log's
    `oberon log info --json` gives what it wrote, its drops, and the receive
    time of its last message: logged rate = BENCH_DATA / (last - flood start);
  - playback: `oberon play LOG --rate 0` of the lz4 log through a fresh hub
    to one `bench-role sink` (its count and first-to-last rate);
  - large frames (--big-count frames of --big-size bytes, lz4): the logged
    rate in MB/s.

With --base OTHER_BINARY every logger, playback and large-frame run is made
with the base binary too, interleaved (base, then candidate) in each round,
so that an A/B on a loaded machine compares runs a few seconds apart.

Usage: scripts/bench_logger.py [--count N] [--size B] [--rounds R]
       [--compressions lz4,none,zstd] [--oberon target/release/oberon]
       [--base /tmp/oberon-base] [--big-count 20000] [--big-size 100000]
Prints one JSON object per measurement, then the medians and ratios.
"""

import argparse
import json
import os
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def load():
    return os.getloadavg()


class Hub:
    def __init__(self, oberon):
        self.addr = f"127.0.0.1:{free_port()}"
        self.proc = subprocess.Popen(
            [oberon, "hub", "--listen", self.addr],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        self.oberon = oberon
        self.wait_for(lambda names: True)

    def names(self):
        out = subprocess.run(
            [self.oberon, "status", "--json", "--hub", self.addr],
            capture_output=True,
            text=True,
        )
        if out.returncode != 0:
            return None
        return [p["name"] for p in json.loads(out.stdout)["processes"]]

    def wait_for(self, pred, timeout=20):
        end = time.time() + timeout
        while time.time() < end:
            names = self.names()
            if names is not None and pred(names):
                return
            time.sleep(0.1)
        raise SystemExit(f"hub {self.addr}: timed out")

    def stop(self):
        self.proc.terminate()
        self.proc.wait()


def baseline(args):
    out = subprocess.run(
        [args.oberon, "bench", "throughput", "--transport", "hub", "--json",
         "--count", str(args.count), "--size", str(args.size)],
        capture_output=True, text=True, check=True,
    )
    r = json.loads(out.stdout)["results"][0]
    return {"what": "hub 1->1", "msgs_per_s": r["msgs_per_s"], "lost": r["lost"]}


def log_info(oberon, path):
    out = subprocess.run([oberon, "log", "info", "--json", path],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def logger_run(args, oberon, compression, keep_dir, count=None, size=None):
    count = count or args.count
    size = size or args.size
    hub = Hub(oberon)
    logs = tempfile.mkdtemp(prefix=f"bench-logger-{compression}-")
    logger = subprocess.Popen(
        [oberon, "logger", "--hub", hub.addr, "--log-dir", logs,
         "--compression", compression],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
    )
    hub.wait_for(lambda names: "logger" in names)
    flood = subprocess.run(
        [oberon, "bench-role", "flood", "--hub", hub.addr, "--peers", "0",
         "--count", str(count), "--size", str(size)],
        capture_output=True, text=True, check=True,
    )
    sent = json.loads(flood.stdout.strip().splitlines()[-1])
    logger.send_signal(signal.SIGINT)
    files = logger.communicate(timeout=300)[0].split()
    hub.stop()
    info = log_info(oberon, files[-1])
    data = sum(c["count"] for c in info["channels"] if c["name"] == "BENCH_DATA")
    secs = (info["end"] - sent["start_ns"]) / 1e9
    result = {
        "what": f"logger {compression}" + (f" {size} B" if size != args.size else ""),
        "logged": data,
        "sent": sent["sent"],
        "drops": info.get("drops"),
        "msgs_per_s": data / secs if secs > 0 else None,
        "mb_per_s": data * size / secs / 1e6 if secs > 0 else None,
        "flood_msgs_per_s": sent["sent"] / ((sent["end_ns"] - sent["start_ns"]) / 1e9),
        "file_bytes": info["size"],
        "log": files[-1],
    }
    if not keep_dir:
        shutil.rmtree(logs, ignore_errors=True)
    return result, logs


def play_run(oberon, log):
    hub = Hub(oberon)
    sink = subprocess.Popen(
        [oberon, "bench-role", "sink", "--hub", hub.addr],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
    )
    assert sink.stdout.readline().strip() == "ready"
    subprocess.run(
        [oberon, "play", log, "--hub", hub.addr, "--rate", "0", "--force"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True,
    )
    report = json.loads(sink.communicate(timeout=60)[0].strip().splitlines()[-1])
    hub.stop()
    secs = (report["last_ns"] - report["first_ns"]) / 1e9
    return {
        "what": "play --rate 0",
        "received": report["received"],
        "msgs_per_s": report["received"] / secs if secs > 0 else None,
    }


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--count", type=int, default=10_000_000)
    p.add_argument("--size", type=int, default=100)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--compressions", default="lz4,none,zstd")
    p.add_argument("--oberon", default="target/release/oberon")
    p.add_argument("--base", help="a base binary, run interleaved with --oberon")
    p.add_argument("--no-play", action="store_true")
    p.add_argument("--big-count", type=int, default=20_000,
                   help="frames of --big-size bytes (0: no large-frame run)")
    p.add_argument("--big-size", type=int, default=100_000)
    args = p.parse_args()
    bins = [("", args.oberon)] if not args.base else [("base ", args.base), ("", args.oberon)]
    results = []

    def note(r, round_, tag, **extra):
        r.update(round=round_, load=load(), **extra)
        r["what"] = tag + r["what"]
        print(json.dumps(r), flush=True)
        results.append(r)

    for round_ in range(args.rounds):
        note(baseline(args), round_, "")
        for c in args.compressions.split(","):
            for tag, oberon in bins:
                keep = c == "lz4" and not args.no_play
                r, logs = logger_run(args, oberon, c, keep)
                note(r, round_, tag)
                if keep:
                    pr = play_run(oberon, r["log"])
                    note(pr, round_, tag, messages_in_log=r["logged"])
                    shutil.rmtree(logs, ignore_errors=True)
        if args.big_count:
            for tag, oberon in bins:
                r, _ = logger_run(args, oberon, "lz4", False, args.big_count, args.big_size)
                note(r, round_, tag)
    print("medians:", file=sys.stderr)
    base = statistics.median(r["msgs_per_s"] for r in results if r["what"] == "hub 1->1")
    for what in dict.fromkeys(r["what"] for r in results):
        rs = [r for r in results if r["what"] == what]
        rate = statistics.median(r["msgs_per_s"] for r in rs)
        extra = ""
        if "drops" in rs[0]:
            extra = f"  drops {[r['drops'] for r in rs]}  logged {[r['logged'] for r in rs]}"
            mb = statistics.median(r["mb_per_s"] for r in rs)
            extra = f"  {mb:,.0f} MB/s" + extra
        if "received" in rs[0]:
            extra = f"  received {[r['received'] for r in rs]}"
        print(f"  {what:<24} {rate:>12,.0f} msgs/s  {rate / base:.2f}x hub{extra}",
              file=sys.stderr)
    print(f"  load averages {[tuple(round(x, 2) for x in r['load']) for r in results]}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
