#!/usr/bin/python3
"""What separates recorded drivers' exits before the stop line: features of their motion at the
checkpoints of `ctp intentions` (from its intentions.csv and the track files it names), and how
well each feature, and all of them together, tell the exits apart per approach.

    /usr/bin/python3 scripts/intention_features.py OUT/intentions.csv [--at 20,10,5,0]

Features at a checkpoint (the vehicle's observation there, and the recorded samples before it):
  speed        speed, m/s
  decel        speed 2 s earlier minus speed now, m/s (turners slow down)
  heading      heading relative to the approach's mean heading at 20 m before the line (or the farthest checkpoint), rad (left +)
  yaw_rate     heading change over the last 0.5 s / 0.5 s, rad/s (left +)
  lateral      offset left of the approach's mean stop-line crossing point, m (the lane occupied)
Per approach (site movement and arm) and checkpoint: the accuracy of a Gaussian class-conditional
model (diagonal covariance, class frequencies as prior) under leave-one-out, with each feature
alone and with all together, beside the prior's (the most frequent exit) and the three
predictors' of intentions.csv. Prints Markdown tables. numpy only.
"""
import argparse
import csv
import math
import os
from collections import defaultdict

import numpy as np

FEATURES = ["speed", "decel", "heading", "yaw_rate", "lateral"]
EXITS = ["left", "straight", "right"]


def load_track_file(path, cache):
    if path in cache:
        return cache[path]
    tracks = defaultdict(list)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["agent_type"] != "car":
                continue
            tracks[int(row["track_id"])].append(
                (float(row["x"]), float(row["y"]), float(row["vx"]), float(row["vy"]), float(row["psi_rad"])))
    cache[path] = {k: np.array(v) for k, v in tracks.items()}
    return cache[path]


def wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def read_rows(path):
    vehicles = {}
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            key = (r["file"], int(r["track_id"]), r["passage"])
            v = vehicles.setdefault(key, {"approach": r["movement"] + "/" + r["arm"], "truth": r["truth"], "at": {}})
            if r["axis"] == "distance":
                v["at"][float(r["at"])] = r
    return vehicles


def features_of(samples, j, u_psi, origin):
    x, y, vx, vy, psi = samples[j]
    speed = math.hypot(vx, vy)
    j2 = max(0, j - 20)
    speed2 = math.hypot(samples[j2][2], samples[j2][3])
    j5 = max(0, j - 5)
    u = np.array([math.cos(u_psi), math.sin(u_psi)])
    d = np.array([x, y]) - origin
    lateral = u[0] * d[1] - u[1] * d[0]
    return [speed, speed2 - speed, wrap(psi - u_psi), wrap(psi - samples[j5][4]) / max(1e-9, 0.1 * (j - j5)), lateral]


def credit(row, predictor, truth):
    """1/n when the truth ties with n - 1 others for the most probable (as ctp intentions scores)."""
    p = [float(row[f"{predictor}_{e}"]) for e in EXITS]
    best = max(p)
    tied = [e for e, x in zip(EXITS, p) if x >= best - 1e-9 * best]
    return 1.0 / len(tied) if truth in tied else 0.0


def loo_accuracy(X, y):
    """Leave-one-out accuracy of a diagonal Gaussian class-conditional model with class priors."""
    n = len(y)
    if n < 3:
        return float("nan")
    classes = sorted(set(y))
    y = np.array(y)
    correct = 0.0
    for i in range(n):
        mask = np.arange(n) != i
        best, best_c = -1e300, None
        for c in classes:
            Xi = X[mask & (y == c)]
            if len(Xi) == 0:
                continue
            mu = Xi.mean(axis=0)
            var = Xi.var(axis=0) + 1e-3 + (0.0 if len(Xi) > 1 else 1.0)
            ll = math.log(len(Xi) / (n - 1)) - 0.5 * np.sum((X[i] - mu) ** 2 / var + np.log(var))
            if ll > best:
                best, best_c = ll, c
        correct += 1.0 if best_c == y[i] else 0.0
    return correct / n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("intentions_csv")
    ap.add_argument("--at", default="20,10,5,0", help="distance checkpoints, m before the line")
    a = ap.parse_args()
    base = os.path.dirname(os.path.abspath(a.intentions_csv))
    vehicles = read_rows(a.intentions_csv)
    cache = {}
    # Approach frames: mean heading at 20 m before the line, mean position at the line.
    frame = {}
    by_approach = defaultdict(list)
    for key, v in vehicles.items():
        by_approach[v["approach"]].append(key)
    for name, keys in by_approach.items():
        psis, pts = [], []
        for key in keys:
            samples = load_track_file(key[0] if os.path.isabs(key[0]) else os.path.join(base, key[0]), cache)[key[1]]
            v = vehicles[key]
            first = max(v["at"])  # the farthest checkpoint it was observed at (20 m if it reached it)
            psis.append(samples[int(v["at"][min(first, 20.0) if 20.0 in v["at"] else first]["sample"])][4])
            if 0.0 in v["at"]:
                pts.append(samples[int(v["at"][0.0]["sample"])][:2])
        if not psis or not pts:
            continue
        frame[name] = (math.atan2(np.mean(np.sin(psis)), np.mean(np.cos(psis))), np.mean(np.array(pts), axis=0))
    checkpoints = [float(x) for x in a.at.split(",")]
    print("| approach | checkpoint, m | vehicles | exits L/S/R | prior | filter | nearest | " + " | ".join(FEATURES) + " | all |")
    print("|---" * (8 + len(FEATURES)) + "|")
    totals = defaultdict(lambda: defaultdict(float))
    for name in sorted(frame):
        u_psi, origin = frame[name]
        for c in checkpoints:
            X, y, filt, near = [], [], [], []
            for key in by_approach[name]:
                v = vehicles[key]
                if c not in v["at"]:
                    continue
                r = v["at"][c]
                samples = cache[key[0] if os.path.isabs(key[0]) else os.path.join(base, key[0])][key[1]]
                X.append(features_of(samples, int(r["sample"]), u_psi, origin))
                y.append(v["truth"])
                filt.append(credit(r, "filter", v["truth"]))
                near.append(credit(r, "nearest", v["truth"]))
            if len(y) < 3:
                continue
            X = np.array(X)
            counts = [y.count(e) for e in EXITS]
            prior = max(counts) / len(y)
            single = [loo_accuracy(X[:, [k]], y) for k in range(len(FEATURES))]
            both = loo_accuracy(X, y)
            row = [prior, np.mean(filt), np.mean(near)] + single + [both]
            for k, val in enumerate(row):
                totals[c][k] += val * len(y)
            totals[c]["n"] += len(y)
            print(f"| {name} | {c:g} | {len(y)} | {'/'.join(map(str, counts))} | " + " | ".join(f"{x:.3f}" for x in row) + " |")
    print()
    print("| all approaches, weighted | checkpoint, m | vehicles | | prior | filter | nearest | " + " | ".join(FEATURES) + " | all |")
    print("|---" * (8 + len(FEATURES)) + "|")
    for c in checkpoints:
        n = totals[c]["n"]
        if n == 0:
            continue
        print(f"| | {c:g} | {int(n)} | | " + " | ".join(f"{totals[c][k] / n:.3f}" for k in range(3 + len(FEATURES) + 1)) + " |")


if __name__ == "__main__":
    main()
