#!/usr/bin/env python3
"""The MRCLAM dataset 6 sensors against the Vicon truth (the diagnosis in docs/mapping.md):
the camera's bearing and range errors by range, the bearing and range differences of two
landmarks in one frame (what a simultaneous ACRM pairing sees), and the odometry's error
over 20 s windows (truth path length / odometry path length, and the dead-reckoning error
with the true heading). Reads only tests/data/mrclam6; standard library only.

    python3 services/gpf/analysis/mrclam_sensor_errors.py [tests/data/mrclam6]
"""
import bisect
import collections
import math
import statistics as st
import sys

D = sys.argv[1] if len(sys.argv) > 1 else "tests/data/mrclam6"


def table(path):
    with open(path) as f:
        return [l.split() for l in f if l.strip() and not l.startswith("#")]


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


LM = {int(r[0]): (float(r[1]), float(r[2])) for r in table(f"{D}/Landmark_Groundtruth.dat")}
BAR = {int(r[1]): int(r[0]) for r in table(f"{D}/Barcodes.dat")}

for robot in range(1, 6):
    g = [tuple(map(float, r)) for r in table(f"{D}/Robot{robot}_Groundtruth.dat")]
    odo = [tuple(map(float, r)) for r in table(f"{D}/Robot{robot}_Odometry.dat")]
    T = [p[0] for p in g]

    def pose(t):
        k = min(max(bisect.bisect_left(T, t), 1), len(T) - 1)
        a, b = g[k - 1], g[k]
        u = (t - a[0]) / ((b[0] - a[0]) or 1.0)
        return a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2]), a[3] + u * wrap(b[3] - a[3])

    be, re_, frames = collections.defaultdict(list), collections.defaultdict(list), collections.defaultdict(list)
    for r in table(f"{D}/Robot{robot}_Measurement.dat"):
        t, s, rng, brg = float(r[0]), BAR.get(int(r[1])), float(r[2]), float(r[3])
        if not s or s <= 5:
            continue
        x, y, th = pose(t)
        lx, ly = LM[s]
        er = rng - math.hypot(lx - x, ly - y)
        eb = wrap(brg - wrap(math.atan2(ly - y, lx - x) - th))
        if abs(eb) > 0.5 or abs(er) > 1.5:  # misread barcodes
            continue
        k = min(int(rng), 6)
        be[k].append(eb)
        re_[k].append(er)
        frames[t].append((eb, er))
    cells = " ".join(
        f"[{k}-{k + 1} m: n {len(be[k])}, bearing sd {st.pstdev(be[k]):.3f}, range sd {st.pstdev(re_[k]):.3f}]"
        for k in sorted(be)
        if len(be[k]) > 5
    )
    db = [f[1][0] - f[0][0] for f in frames.values() if len(f) >= 2]
    dr = [f[1][1] - f[0][1] for f in frames.values() if len(f) >= 2]
    ratio, dr_err = [], []
    t0 = odo[0][0]
    while t0 + 20.0 < odo[-1][0]:
        seg = [o for o in odo if t0 <= o[0] < t0 + 20.0]
        t0 += 20.0
        if len(seg) < 3:
            continue
        px = py = length = 0.0
        for a, b in zip(seg, seg[1:]):
            th, dt = pose(a[0])[2], b[0] - a[0]
            px += a[1] * dt * math.cos(th)
            py += a[1] * dt * math.sin(th)
            length += abs(a[1]) * dt
        A, B = pose(seg[0][0]), pose(seg[-1][0])
        dr_err.append(math.hypot(px - (B[0] - A[0]), py - (B[1] - A[1])))
        pts = [p for p in g if seg[0][0] <= p[0] <= seg[-1][0]]
        true_len = sum(math.hypot(q[1] - p[1], q[2] - p[2]) for p, q in zip(pts, pts[1:]))
        if length > 0.3:
            ratio.append(true_len / length)
    q = lambda v, f: sorted(v)[int(f * (len(v) - 1))]
    print(f"Robot{robot}: camera {cells}")
    print(f"  one frame, two landmarks: sd of bearing difference {st.pstdev(db):.3f} rad, of range difference {st.pstdev(dr):.3f} m ({len(db)} frames)")
    print(f"  odometry, 20 s windows: truth/odometry path length p10 {q(ratio, .1):.3f} median {q(ratio, .5):.3f} p90 {q(ratio, .9):.3f}; dead-reckoning error with the true heading median {q(dr_err, .5):.3f} m, p90 {q(dr_err, .9):.3f} m")
