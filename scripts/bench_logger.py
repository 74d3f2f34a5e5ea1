#!/usr/bin/env python3
"""The logger and playback against the hub's 1 -> 1 lossless rate, in one run.

Each round measures, one after the other on the same machine:
  - the baseline: `oberon bench throughput --transport hub` (flood -> hub -> sink);
  - the logger with each compression: a hub, `oberon logger`, and
    `oberon bench-role flood --peers 0` of COUNT messages; the logger is
    stopped (SIGINT: it drains what the hub had routed to it) and the log's
    `oberon log info --json` gives what it wrote, its drops, and the receive
    time of its last message: logged rate = BENCH_DATA / (last - flood start),
    and the logger's CPU time (user + sys) per logged message;
  - playback: `oberon play LOG --rate 0` of the lz4 log through a fresh hub
    to one `bench-role sink` (its count and first-to-last rate);
  - large frames (--big-count frames of --big-size bytes, lz4): the logged
    rate in MB/s;
  - timing at --rate 1: a log of --timing-count messages 1-10 ms apart
    (irregular) is played through a hub to a logger, and the receive-time
    gaps of that log are compared with the original's (median and p99 of
    |error|), beside this host's sleep lateness measured meanwhile (plain
    1-10 ms sleeps; Python's own overhead, tens of us, is in it).

With --base OTHER_BINARY every logger, playback and large-frame run is made
with the base binary too, interleaved (base, then candidate) in each round,
so that an A/B on a loaded machine compares runs a few seconds apart.

With --only-play the rounds measure just the hub's 1 -> 1 rate and
`play --rate 0` (and the --rate 1 timing run unless --timing-count 0), every
binary playing the same lz4 log of COUNT messages, logged once before the
first round by the last binary (or --play-log LOG, kept).

Usage: scripts/bench_logger.py [--count N] [--size B] [--rounds R]
       [--compressions lz4,none,zstd] [--oberon target/release/oberon]
       [--base /tmp/oberon-base] [--big-count 20000] [--big-size 100000]
       [--only-play [--play-log LOG]] [--timing-count 1000]
Prints one JSON object per measurement, then the medians and ratios.
"""

import argparse
import json
import os
import resource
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
    # The logger's own CPU time: the only child reaped in between.
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    logger.send_signal(signal.SIGINT)
    files = logger.communicate(timeout=300)[0].split()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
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
        "cpu_us_per_msg": cpu / data * 1e6 if data else None,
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


def lcg_gaps(n):
    x, out = 12345, []
    for _ in range(n):
        x = (x * 6364136223846793005 + 1442695040888963407) % 2**64
        out.append(1_000_000 + (x >> 33) % 9_000_000)
    return out


def sleep_lateness(stop):
    late = []
    gaps = lcg_gaps(100_000)
    i = 0
    while not stop.is_set():
        d = gaps[i % len(gaps)] / 1e9
        i += 1
        t = time.perf_counter()
        time.sleep(d)
        late.append(time.perf_counter() - t - d)
    return late


def pct(xs, q):
    xs = sorted(xs)
    return xs[min(len(xs) - 1, int(len(xs) * q))]


def export_t(oberon, log):
    out = subprocess.run([oberon, "log", "export", log], capture_output=True,
                         text=True, check=True).stdout
    lines = [json.loads(l) for l in out.splitlines() if l.strip()]
    return [l for l in lines if l["name"] == "BENCH_DATA"]


def timing_run(args, oberon):
    import threading
    work = tempfile.mkdtemp(prefix="bench-timing-")
    # A source log: a short flood, logged, re-timed 1-10 ms apart.
    r, logs = logger_run(args, oberon, "lz4", True, args.timing_count, args.size)
    lines = export_t(oberon, r["log"])
    shutil.rmtree(logs, ignore_errors=True)
    t = lines[0]["t"]
    for line, gap in zip(lines, lcg_gaps(len(lines))):
        line["t"] = t
        t += gap
    jsonl = os.path.join(work, "src.jsonl")
    with open(jsonl, "w") as f:
        f.writelines(json.dumps(l) + "\n" for l in lines)
    src = os.path.join(work, "src.mcap")
    subprocess.run([oberon, "log", "import", jsonl, src], check=True,
                   capture_output=True)
    want = [l["t"] for l in export_t(oberon, src)]
    # Played at 1x to a logger.
    hub = Hub(oberon)
    out_dir = os.path.join(work, "out")
    logger = subprocess.Popen(
        [oberon, "logger", "--hub", hub.addr, "--log-dir", out_dir, "--compression", "lz4"],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
    )
    hub.wait_for(lambda names: "logger" in names)
    stop = threading.Event()
    late = []
    probe = threading.Thread(target=lambda: late.extend(sleep_lateness(stop)))
    probe.start()
    subprocess.run([oberon, "play", src, "--hub", hub.addr, "--rate", "1", "--force"],
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    stop.set()
    probe.join()
    time.sleep(0.3)
    logger.send_signal(signal.SIGINT)
    files = logger.communicate(timeout=60)[0].split()
    hub.stop()
    got = [l["t"] for l in export_t(oberon, files[-1])]
    shutil.rmtree(work, ignore_errors=True)
    errs = [abs((b1 - b0) - (a1 - a0))
            for (a0, a1), (b0, b1) in zip(zip(want, want[1:]), zip(got, got[1:]))]
    return {
        "what": "play --rate 1 timing",
        "messages": len(want),
        "received": len(got),
        "msgs_per_s": 0,
        "err_median_us": pct(errs, 0.5) / 1e3,
        "err_p99_us": pct(errs, 0.99) / 1e3,
        "sleep_late_median_us": pct(late, 0.5) * 1e6,
        "sleep_late_p99_us": pct(late, 0.99) * 1e6,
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
    p.add_argument("--only-play", action="store_true",
                   help="only the hub's rate, play --rate 0 of one shared log and the timing run")
    p.add_argument("--play-log", help="with --only-play: the log to play (else one is made)")
    p.add_argument("--big-count", type=int, default=20_000,
                   help="frames of --big-size bytes (0: no large-frame run)")
    p.add_argument("--big-size", type=int, default=100_000)
    p.add_argument("--timing-count", type=int, default=1_000,
                   help="messages of the --rate 1 timing run (0: none)")
    args = p.parse_args()
    bins = [("", args.oberon)] if not args.base else [("base ", args.base), ("", args.oberon)]
    results = []

    def note(r, round_, tag, **extra):
        r.update(round=round_, load=load(), **extra)
        r["what"] = tag + r["what"]
        print(json.dumps(r), flush=True)
        results.append(r)

    shared_log, shared_dir = args.play_log, None
    if args.only_play and not shared_log:
        r, shared_dir = logger_run(args, bins[-1][1], "lz4", True)
        shared_log = r["log"]
        print(json.dumps({"what": "log to play", "logged": r["logged"],
                          "drops": r["drops"], "log": shared_log}), flush=True)
    for round_ in range(args.rounds):
        note(baseline(args), round_, "")
        if args.only_play:
            info = log_info(bins[-1][1], shared_log)
            messages = sum(c["count"] for c in info["channels"] if c["name"] == "BENCH_DATA")
            for tag, oberon in bins:
                note(play_run(oberon, shared_log), round_, tag, messages_in_log=messages)
            if args.timing_count:
                for tag, oberon in bins:
                    note(timing_run(args, oberon), round_, tag)
            continue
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
        if args.timing_count:
            for tag, oberon in bins:
                note(timing_run(args, oberon), round_, tag)
    if shared_dir:
        shutil.rmtree(shared_dir, ignore_errors=True)
    print("medians:", file=sys.stderr)
    base = statistics.median(r["msgs_per_s"] for r in results if r["what"] == "hub 1->1")
    for what in dict.fromkeys(r["what"] for r in results):
        rs = [r for r in results if r["what"] == what]
        rate = statistics.median(r["msgs_per_s"] for r in rs)
        extra = ""
        if "drops" in rs[0]:
            extra = f"  drops {[r['drops'] for r in rs]}  logged {[r['logged'] for r in rs]}"
            mb = statistics.median(r["mb_per_s"] for r in rs)
            cpu = statistics.median(r["cpu_us_per_msg"] for r in rs)
            extra = f"  {mb:,.0f} MB/s  logger CPU {cpu:.2f} us/msg" + extra
        if "received" in rs[0]:
            extra = f"  received {[r['received'] for r in rs]}"
        if "err_p99_us" in rs[0]:
            print(f"  {what:<24} spacing error median "
                  f"{statistics.median(r['err_median_us'] for r in rs):.0f} us, p99 "
                  f"{statistics.median(r['err_p99_us'] for r in rs):.0f} us; host sleep "
                  f"lateness median {statistics.median(r['sleep_late_median_us'] for r in rs):.0f}"
                  f" us, p99 {statistics.median(r['sleep_late_p99_us'] for r in rs):.0f} us"
                  f"  received {[r['received'] for r in rs]} of {rs[0]['messages']}",
                  file=sys.stderr)
            continue
        print(f"  {what:<24} {rate:>12,.0f} msgs/s  {rate / base:.2f}x hub{extra}",
              file=sys.stderr)
    print(f"  load averages {[tuple(round(x, 2) for x in r['load']) for r in results]}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
