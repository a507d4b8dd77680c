#!/usr/bin/env python3
"""Compares the results of two runs: every episodes.csv (row for row, sorted by episode) and
steps.csv (line for line) under directory A with the same file under B, timing columns aside
(planning_ms, planning_mean_ms, planning_p99_ms, and a replay's planning_max_ms). Used by scripts/check_same_results.sh and
scripts/slurm/check_local_cluster.sh.
Usage: compare_results.py A B [--reference-columns]; exit status 0 when every file is the same, 1
otherwise. With --reference-columns, B's files may have columns A's do not (listed, not compared)
and may lack some of A's (listed, left out): A's other columns are compared (a profile of a later
planner reproducing an earlier one)."""
import csv
import pathlib
import sys

TIMING = {"planning_ms", "planning_mean_ms", "planning_p99_ms", "planning_max_ms"}
a, b = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
subset = "--reference-columns" in sys.argv[3:]


def header(path):
    with open(path, newline="") as f:
        return next(csv.reader(f))


def rows(path, key, only=None):
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        cols = [c for c in r.fieldnames if c not in TIMING and (only is None or c in only)]
        data = [tuple(row[c] for c in cols) for row in r]
    if key:
        i = cols.index(key)
        data.sort(key=lambda t: int(t[i]))
    return cols, data


files = sorted(p.relative_to(a) for p in a.rglob("*.csv") if p.name in ("episodes.csv", "steps.csv"))
bad = 0
for rel in files:
    key = "episode" if rel.name == "episodes.csv" else None
    if not (b / rel).exists():
        print(f"check: {rel}: missing in {b}"); bad += 1; continue
    only = None
    if subset:
        ha, hb = header(a / rel), header(b / rel)
        gone = [c for c in ha if c not in hb and c not in TIMING]
        extra = [c for c in hb if c not in ha and c not in TIMING]
        if gone:
            print(f"check: {rel}: not in {b}'s file (not compared): {' '.join(gone)}")
        if extra:
            print(f"check: {rel}: not in the reference (not compared): {' '.join(extra)}")
        only = set(ha) & set(hb)
    ca, ra = rows(a / rel, key, only)
    cb, rb = rows(b / rel, key, only)
    if ca != cb:
        print(f"check: {rel}: columns differ: {ca} / {cb}"); bad += 1; continue
    diff = [i for i, (x, y) in enumerate(zip(ra, rb)) if x != y]
    if len(ra) != len(rb) or diff:
        first = diff[0] if diff else min(len(ra), len(rb))
        print(f"check: {rel}: {len(ra)} / {len(rb)} rows, {len(diff)} differ; first at row {first + 1}")
        bad += 1
    else:
        print(f"check: {rel}: {len(ra)} rows identical")
print(f"check: {len(files) - bad} of {len(files)} files identical")
sys.exit(1 if bad or not files else 0)
