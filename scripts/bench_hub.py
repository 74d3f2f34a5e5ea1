#!/usr/bin/env python3
"""The hub's and the bridge's figures against their in-run baselines, A/B.

Each round runs, with each binary in turn (the base first, then the
candidate, a few seconds apart, so that a loaded machine disturbs both alike):
  - latency: `oberon bench latency --transport hub --floor` (the hub's 100 B
    one-way p50 and p99 over the relay floor's, and the C floor's over the
    Rust floor's);
  - throughput: `oberon bench throughput|fanout --transport hub` (1 -> 1 and
    1 -> 8 lossless rates);
  - with --bridge: `oberon bench latency --transport all` (the bridge's p50
    over the hub's plus bare zenoh's, from the same run) and
    `oberon bench throughput --transport zenoh|bridge` (the bridge's lossless
    rate over bare zenoh's, measured back to back).

Usage: scripts/bench_hub.py [--rounds 3] [--oberon target/release/oberon]
       [--base /tmp/oberon-base] [--iterations 5000] [--count 1000000]
       [--bridge] [--no-hub]
Prints one JSON object per measurement, then for each binary the medians of
the rounds with the load average seen, and the issue's targets beside them.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys


def bench(oberon, *args):
    out = subprocess.run(
        [oberon, "bench", *args, "--json"],
        check=True,
        capture_output=True,
        text=True,
        timeout=900,
    ).stdout
    return json.loads(out)


def result(doc, transport, pattern):
    for r in doc["results"]:
        if r["transport"] == transport and r["pattern"] == pattern:
            return r
    raise KeyError(f"no {pattern} result for {transport}")


def ratio(doc, transport):
    for r in doc["floor_ratios"]:
        if r["transport"] == transport:
            return r
    raise KeyError(f"no floor ratio for {transport}")


def hub_round(oberon, args):
    lat = bench(
        oberon, "latency", "--transport", "hub", "--floor",
        "--sizes", "100", "--iterations", str(args.iterations),
    )
    hub = ratio(lat, "hub")
    fig = {
        "hub_p50_us": result(lat, "hub", "latency")["p50_us"],
        "floor_p50_us": result(lat, "floor", "latency")["p50_us"],
        "hub_over_floor_p50": hub["p50_over_floor"],
        "hub_over_floor_p99": hub["p99_over_floor"],
    }
    try:
        fig["c_over_rust_floor_p50"] = ratio(lat, "floor-c")["p50_over_floor"]
    except KeyError:
        pass
    count = ["--count", str(args.count)]
    for pattern, key, rate in (
        ("throughput", "one_to_one", "msgs_per_s"),
        ("fanout", "one_to_eight", "deliveries_per_s"),
    ):
        r = result(bench(oberon, pattern, "--transport", "hub", *count), "hub", pattern)
        fig[f"{key}_{rate}"] = r[rate]
        fig[key + "_lost"] = r["lost"]
    return fig


def bridge_round(oberon, args):
    lat = bench(
        oberon, "latency", "--transport", "all",
        "--sizes", "100", "--iterations", str(args.iterations),
    )
    p50 = {t: result(lat, t, "latency")["p50_us"] for t in ("hub", "zenoh", "bridge")}
    count = ["--count", str(args.count)]
    zenoh = result(bench(oberon, "throughput", "--transport", "zenoh", *count), "zenoh", "throughput")
    bridge = result(bench(oberon, "throughput", "--transport", "bridge", *count), "bridge", "throughput")
    return {
        "bridge_p50_us": p50["bridge"],
        "bridge_over_sum_p50": p50["bridge"] / (p50["hub"] + p50["zenoh"]),
        "bridge_msgs_per_s": bridge["msgs_per_s"],
        "bridge_over_zenoh_rate": bridge["msgs_per_s"] / zenoh["msgs_per_s"],
        "bridge_lost": bridge["lost"],
    }


TARGETS = {
    "hub_over_floor_p50": "at most 1.3",
    "hub_over_floor_p99": "at most 1.5",
    "c_over_rust_floor_p50": "0.9-1.1",
    "bridge_over_sum_p50": "at most 1.0",
    "bridge_over_zenoh_rate": "at least 0.6",
}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--oberon", default="target/release/oberon")
    p.add_argument("--base", help="a second binary, run before the candidate in each round")
    p.add_argument("--iterations", type=int, default=5000)
    p.add_argument("--count", type=int, default=1000000)
    p.add_argument("--bridge", action="store_true", help="also the zenoh bridge's figures")
    p.add_argument("--no-hub", action="store_true", help="skip the hub's figures")
    args = p.parse_args()
    binaries = [("base", args.base)] if args.base else []
    binaries.append(("candidate", args.oberon))
    for _, path in binaries:
        if not os.access(path, os.X_OK):
            sys.exit(f"bench_hub: {path} is not an executable oberon binary")
    rounds = {name: [] for name, _ in binaries}
    loads = []
    for n in range(args.rounds):
        for name, path in binaries:
            loads.append(os.getloadavg()[0])
            fig = {}
            if not args.no_hub:
                fig.update(hub_round(path, args))
            if args.bridge:
                fig.update(bridge_round(path, args))
            rounds[name].append(fig)
            print(json.dumps({"round": n, "binary": name, "load": loads[-1], **fig}), flush=True)
    print(f"\nload average (1 min) at each run: {min(loads):.1f}-{max(loads):.1f}")
    for name, figs in rounds.items():
        print(f"\n{name} ({dict(binaries)[name]}), medians of {len(figs)}:")
        for key in figs[0]:
            values = [f[key] for f in figs]
            med = statistics.median(values)
            spread = f"{min(values):.3g}-{max(values):.3g}"
            target = TARGETS.get(key, "")
            print(f"  {key:28} {med:12.4g}   ({spread})  {target}")


if __name__ == "__main__":
    main()
