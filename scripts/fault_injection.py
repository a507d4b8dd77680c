#!/usr/bin/env python3
"""Fault injection for ctp's result files (docs/evaluation.md, "What a kill, a full disk or a second
run can do").

Kills `ctp sweep`, `ctp merge` and resumes of a sweep whose episodes.csv ends in a cut row with
SIGKILL at random instants (the startup, the repair of the cut row, the creation of sweep.json and
episodes.csv, the appends, the summaries, the figures), reruns each to completion and compares the
finished rows with an uninterrupted run, after every kill and at the end:
  lost        an episode that was finished (a whole row) and is no longer there
  duplicated  an episode with two rows in a finished file
  changed     a row that differs from the uninterrupted run's (the planning times aside)
  blocked     a rerun after a kill that did not exit 0 (a kill left the folder unusable)
Then, as root, a full disk (a small tmpfs): every run that fills it must exit non-zero with one
line naming the file, lose no finished row, and complete once space is freed; `ctp solve --json`
to /dev/full and to the full disk must exit non-zero. Not root: the full-disk part is skipped,
saying so.

With --replay DATA (the INTERACTION data folder: DATA/interaction_trajgen): the same kills on
`ctp replay` (MA's first recording, the two rule-based planners), its resumes of a cut
episodes.csv and `ctp merge` of its shards, in place of the sweep's (no full-disk part).

Usage: fault_injection.py CTP [--kills N] [--seed S] [--work DIR] [--no-full-disk] [--replay DATA]
Exit status 0 when every figure is 0, 1 otherwise; the figures are printed.
"""
import argparse
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

SWEEP = """name: faults
seed: 5
mode: grid
planners:
  - {name: ctp, kind: pomdp}
  - {name: gap, kind: gap_acceptance}
  - {name: cautious, kind: cautious}
scenarios: {intentions: [straight, right], speeds_mps: [6, 9, 12]}
planner: {budget: {iterations: 8}}
run: {time_limit_s: 20}
"""
# Resumes are killed on a large episodes.csv (many cheap episodes), so that a kill can land in the
# repair of its cut row.
BIG_SWEEP = """name: faults_big
seed: 9
mode: grid
repeats: {repeats}
planners:
  - {{name: gap, kind: gap_acceptance}}
  - {{name: cautious, kind: cautious}}
scenarios: {{intentions: [straight, right], speeds_mps: [6, 9, 12]}}
planner: {{budget: {{iterations: 8}}}}
run: {{time_limit_s: 20}}
"""
TIMING = ("planning_mean_ms", "planning_p99_ms", "planning_max_ms")  # a sweep's, a replay's


def parse_rows(path):
    """{episode: [row text without the timing columns, ...]} of the whole lines of `path`."""
    try:
        with open(path, "rb") as f:
            data = f.read().decode()
    except FileNotFoundError:
        return {}
    lines = data.split("\n")[:-1]  # the part after the last newline is a cut row (or nothing)
    if not lines:
        return {}
    header = lines[0].split(",")
    skip = {header.index(c) for c in TIMING if c in header}
    ep = header.index("episode")
    rows = {}
    for line in lines[1:]:
        if not line:
            continue
        cells = line.split(",")
        rows.setdefault(int(cells[ep]), []).append(",".join(c for i, c in enumerate(cells) if i not in skip))
    return rows


class Tally:
    def __init__(self, reference):
        self.ref = reference
        self.kills = self.lost = self.duplicated = self.changed = self.blocked = self.runs = 0
        # Where the kills landed, as the files show it: in the middle of writing a whole file (its
        # temporary file left behind), with a row cut (mid-append, or a resume killed before its
        # repair).
        self.mid_file = self.cut_rows = 0

    def check(self, path, before):
        """Checks the finished rows of `path` against the reference and against `before` (the
        episodes finished earlier); returns the episodes finished now."""
        rows = parse_rows(path)
        self.lost += len(before - set(rows))
        for k, texts in rows.items():
            self.duplicated += len(texts) - 1
            self.changed += sum(1 for t in texts if t != self.ref.get(k))
        return set(rows)

    def after_kill(self, csv):
        folder = os.path.dirname(csv)
        if os.path.isdir(folder) and any(".tmp." in name for name in os.listdir(folder)):
            self.mid_file += 1
        if os.path.exists(csv):
            with open(csv, "rb") as f:
                data = f.read()
            self.cut_rows += bool(data) and not data.endswith(b"\n")

    def line(self):
        return (f"kills {self.kills} (of which {self.mid_file} while a whole file was being written, {self.cut_rows} "
                f"leaving a cut row), runs {self.runs}, lost {self.lost}, duplicated {self.duplicated}, "
                f"changed {self.changed}, blocked {self.blocked}")

    def ok(self):
        return self.lost == self.duplicated == self.changed == self.blocked == 0


def run(cmd, timeout=600):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=timeout)


def run_killed(cmd, delay_s):
    """Starts `cmd`, SIGKILLs it after `delay_s`; True if it was killed (False: it ended first)."""
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        p.wait(timeout=delay_s)
        return False, p.returncode
    except subprocess.TimeoutExpired:
        p.send_signal(signal.SIGKILL)
        p.wait()
        return True, None


def kill_until_done(t, cmd, csv, kills, max_delay_s, rng, before=frozenset()):
    """Runs `cmd` again and again, SIGKILLed at random instants until it was killed `kills` times
    (a run that ends first counts as a run); then once more, to completion."""
    done = set(before)
    killed_here = attempts = 0
    while killed_here < kills and attempts < 4 * kills:
        attempts += 1
        killed, status = run_killed(cmd, rng.uniform(0.0, max_delay_s) * rng.choice([0.05, 0.3, 1.0]))
        t.runs += 1
        if killed:
            t.kills += 1
            killed_here += 1
            t.after_kill(csv)
        elif status != 0:
            t.blocked += 1
        done = t.check(csv, done)
    r = run(cmd)
    t.runs += 1
    if r.returncode != 0:
        t.blocked += 1
        print(f"  rerun failed ({r.returncode}): {r.stderr.strip()}", file=sys.stderr)
    done = t.check(csv, done)
    t.lost += len(set(t.ref) - done)  # at the end, every episode is there


def cut_copy(src, dst, rng, missing):
    """A copy of sweep folder `src` without its last 1 to `missing` rows, the next one cut."""
    shutil.copytree(src, dst)
    path = os.path.join(dst, "episodes.csv")
    with open(path, "rb") as f:
        lines = f.read().split(b"\n")[:-1]
    keep = max(2, len(lines) - rng.randint(1, missing))  # the header and at least one row
    cut = lines[keep][: rng.randint(1, len(lines[keep]) - 1)]
    with open(path, "wb") as f:
        f.write(b"\n".join(lines[:keep]) + b"\n" + cut)
    return set(parse_rows(path))


def reference(ctp, sweep, out):
    """The uninterrupted run of `sweep` into `out`: {episode: row}, and its seconds."""
    t0 = time.monotonic()
    r = run([ctp, "sweep", sweep, "--out", out, "--quiet", "--jobs", "2"])
    if r.returncode != 0:
        sys.exit(f"the uninterrupted sweep failed: {r.stderr}")
    return {k: v[0] for k, v in parse_rows(os.path.join(out, "episodes.csv")).items()}, time.monotonic() - t0


def kill_resumes(t, ctp, work, quota, big_repeats, rng):
    """Resumes of a large episodes.csv whose last row is cut, killed early and often (in the repair)."""
    big = os.path.join(work, "faults_big.yaml")
    with open(big, "w") as f:
        f.write(BIG_SWEEP.format(repeats=big_repeats))
    big_ref_dir = os.path.join(work, "reference_big")
    big_ref, big_s = reference(ctp, big, big_ref_dir)
    probe = os.path.join(work, "resume_probe")
    cut_copy(big_ref_dir, probe, rng, 1)
    t0 = time.monotonic()
    run([ctp, "sweep", big, "--out", probe, "--quiet"])
    resume_s = time.monotonic() - t0
    print(f"uninterrupted large sweep: {len(big_ref)} episodes in {big_s:.2f} s; a resume of its cut file {resume_s:.2f} s")
    tb = Tally(big_ref)
    for i, k in enumerate(quota):
        d = os.path.join(work, f"resume{i}")
        before = cut_copy(big_ref_dir, d, rng, 3)
        kill_until_done(tb, [ctp, "sweep", big, "--out", d, "--quiet"], os.path.join(d, "episodes.csv"), k, resume_s, rng, before)
        shutil.rmtree(d)
    for name in ("kills", "lost", "duplicated", "changed", "blocked", "runs", "mid_file", "cut_rows"):
        setattr(t, name, getattr(t, name) + getattr(tb, name))


def kill_tests(ctp, work, kills, big_repeats, rng):
    sweep = os.path.join(work, "faults.yaml")
    with open(sweep, "w") as f:
        f.write(SWEEP)
    ref_dir = os.path.join(work, "reference")
    t0 = time.monotonic()
    r = run([ctp, "sweep", sweep, "--out", ref_dir, "--quiet"])
    full_s = time.monotonic() - t0
    if r.returncode != 0:
        sys.exit(f"the uninterrupted sweep failed: {r.stderr}")
    ref = {k: v[0] for k, v in parse_rows(os.path.join(ref_dir, "episodes.csv")).items()}
    print(f"uninterrupted sweep: {len(ref)} episodes in {full_s:.2f} s")
    t = Tally(ref)
    # The kills: a third in sweeps from nothing, a third in resumes of cut files (killed early, in
    # their repair), a third in merges (into a new folder and into one of the shards).
    quota = split_kills(kills)
    for i, k in enumerate(quota[0]):
        d = os.path.join(work, f"sweep{i}")
        kill_until_done(t, [ctp, "sweep", sweep, "--out", d, "--quiet"], os.path.join(d, "episodes.csv"), k, full_s, rng)
    kill_resumes(t, ctp, work, quota[1], big_repeats, rng)
    shards = []
    for i in range(2):
        d = os.path.join(work, f"shard{i}")
        if run([ctp, "sweep", sweep, "--out", d, "--quiet", "--no-figures", "--shard", f"{i}/2"]).returncode != 0:
            sys.exit("a shard failed")
        shards.append(d)
    merge_s = time.monotonic()
    run([ctp, "merge", "--sweep", sweep, *shards, "--out", os.path.join(work, "merge_timing")])
    merge_s = time.monotonic() - merge_s
    for i, k in enumerate(quota[2]):
        into_shard = i % 2 == 1
        s = [os.path.join(work, f"m{i}_shard{j}") for j in range(2)]
        for j in range(2):
            shutil.copytree(shards[j], s[j])
        out = s[0] if into_shard else os.path.join(work, f"merged{i}")
        before = set(parse_rows(os.path.join(s[0], "episodes.csv"))) if into_shard else set()
        kill_until_done(t, [ctp, "merge", "--sweep", sweep, *s, "--out", out], os.path.join(out, "episodes.csv"), k, 1.2 * merge_s, rng, before)
    return t


def split_kills(kills):
    """The kills in three parts (runs from nothing, resumes of cut files, merges), each in trials
    of about 10 (every trial a fresh folder), the total exactly `kills`."""
    parts = [kills // 3 + (1 if i < kills % 3 else 0) for i in range(3)]
    return [[n // max(1, n // 10) + (1 if j < n % max(1, n // 10) else 0) for j in range(max(1, n // 10))] for n in parts]


def kill_replay_tests(ctp, work, kills, data, rng):
    """The kills of kill_tests on `ctp replay` and the merge of its shards."""
    d = os.path.join(data, "interaction_trajgen")
    cmd = [ctp, "replay", "--map", os.path.join(d, "maps", "DR_USA_Intersection_MA.osm"), "--tracks",
           os.path.join(d, "recorded_trackfiles", "DR_USA_Intersection_MA", "vehicle_tracks_000.csv"),
           "--planners", "gap_acceptance,cautious", "--quiet", "--no-figures"]
    ref_dir = os.path.join(work, "reference")
    t0 = time.monotonic()
    r = run(cmd + ["--out", ref_dir])
    full_s = time.monotonic() - t0
    if r.returncode != 0:
        sys.exit(f"the uninterrupted replay failed: {r.stderr}")
    ref = {k: v[0] for k, v in parse_rows(os.path.join(ref_dir, "episodes.csv")).items()}
    print(f"uninterrupted replay: {len(ref)} episodes in {full_s:.2f} s")
    t = Tally(ref)
    quota = split_kills(kills)
    for i, k in enumerate(quota[0]):
        out = os.path.join(work, f"replay{i}")
        kill_until_done(t, cmd + ["--out", out], os.path.join(out, "episodes.csv"), k, full_s, rng)
    for i, k in enumerate(quota[1]):
        out = os.path.join(work, f"resume{i}")
        before = cut_copy(ref_dir, out, rng, 3)
        kill_until_done(t, cmd + ["--out", out], os.path.join(out, "episodes.csv"), k, full_s, rng, before)
    shards = [os.path.join(work, f"shard{j}") for j in range(2)]
    for j, s in enumerate(shards):
        if run(cmd + ["--shard", f"{j}/2", "--out", s]).returncode != 0:
            sys.exit("a replay shard failed")
    merge_s = time.monotonic()
    run([ctp, "merge", *shards, "--no-figures", "--out", os.path.join(work, "merge_timing")])
    merge_s = time.monotonic() - merge_s
    for i, k in enumerate(quota[2]):
        out = os.path.join(work, f"merged{i}")
        kill_until_done(t, [ctp, "merge", *shards, "--no-figures", "--out", out], os.path.join(out, "episodes.csv"), k, 1.2 * merge_s, rng)
    return t


def fill_disk(path):
    """Writes `path` until its file system is full."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    try:
        while True:
            os.write(fd, b"\0" * 4096)
    except OSError:
        pass
    finally:
        os.close(fd)


def full_disk_tests(ctp, work):
    """Each run on a nearly full tmpfs must end non-zero with one line naming the file, or succeed
    whole; a rerun after space is freed completes the sweep. Returns (cases, failures)."""
    if os.geteuid() != 0:
        print("full disk: skipped (mounting a small tmpfs needs root)")
        return 0, 0
    sweep = os.path.join(work, "faults.yaml")
    ref = {k: v[0] for k, v in parse_rows(os.path.join(work, "reference", "episodes.csv")).items()}
    mnt = os.path.join(work, "tmpfs")
    os.makedirs(mnt)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", mnt]).returncode != 0:
        print("full disk: skipped (cannot mount a tmpfs here)")
        return 0, 0
    cases = failures = 0
    try:
        for free_pages in [0, 2, 4, 5, 6, 7, 8, 12, 20, 40]:
            for p in os.listdir(mnt):
                shutil.rmtree(os.path.join(mnt, p)) if os.path.isdir(os.path.join(mnt, p)) else os.remove(os.path.join(mnt, p))
            out = os.path.join(mnt, "out")
            fill = os.path.join(mnt, "filler")
            fill_disk(fill)  # then free `free_pages` pages of 4 KiB
            os.truncate(fill, max(0, os.path.getsize(fill) - free_pages * 4096))
            r = run([ctp, "sweep", sweep, "--out", out, "--quiet"])
            cases += 1
            err = r.stderr.strip().splitlines()
            rows = parse_rows(os.path.join(out, "episodes.csv"))
            bad = any(len(v) > 1 or v[0] != ref.get(k) for k, v in rows.items())
            if r.returncode == 0:
                bad |= set(rows) != set(ref)
            else:
                bad |= not err or mnt not in err[-1] or "No space left on device" not in err[-1]
            bad |= any(".tmp." in name for name in os.listdir(out)) if os.path.isdir(out) else False  # no temporary file left
            os.remove(fill)
            again = run([ctp, "sweep", sweep, "--out", out, "--quiet"])
            bad |= again.returncode != 0 or not set(rows) <= set(parse_rows(os.path.join(out, "episodes.csv"))) or \
                {k: v[0] for k, v in parse_rows(os.path.join(out, "episodes.csv")).items()} != ref
            print(f"  {free_pages:2d} free pages: exit {r.returncode}, {len(rows)} rows kept, "
                  f"{err[-1] if err else '(no message)'}; after freeing: exit {again.returncode}{'  FAILED' if bad else ''}")
            failures += bad
        # ctp solve --json: to /dev/full and to a full disk.
        fill_disk(os.path.join(mnt, "filler"))
        for target in ["/dev/full", os.path.join(mnt, "report.json")]:
            r = run([ctp, "solve", "--problem", "tiger", "--solver", "abt", "--iterations", "50", "--runs", "2", "--json", target])
            cases += 1
            err = r.stderr.strip().splitlines()
            bad = r.returncode == 0 or not err or target not in err[-1] or os.path.exists(os.path.join(mnt, "report.json"))
            print(f"  solve --json {target}: exit {r.returncode}, {err[-1] if err else '(no message)'}{'  FAILED' if bad else ''}")
            failures += bad
    finally:
        subprocess.run(["umount", mnt])
    return cases, failures


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("ctp")
    ap.add_argument("--kills", type=int, default=30)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work", default="")
    ap.add_argument("--no-full-disk", action="store_true")
    ap.add_argument("--replay", default="", metavar="DATA", help="kill ctp replay on DATA's MA recording instead of ctp sweep")
    ap.add_argument("--big-repeats", type=int, default=40, help="size of the resumed sweep: 12 episodes per repeat")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    work = a.work or tempfile.mkdtemp(prefix="ctp_faults_")
    if a.work:
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
    try:
        t0 = time.monotonic()
        if a.replay:
            t = kill_replay_tests(os.path.abspath(a.ctp), work, a.kills, a.replay, rng)
        else:
            t = kill_tests(os.path.abspath(a.ctp), work, a.kills, a.big_repeats, rng)
        print(f"kills: {t.line()} ({time.monotonic() - t0:.1f} s)")
        cases, failures = (0, 0) if a.no_full_disk or a.replay else full_disk_tests(os.path.abspath(a.ctp), work)
        if cases:
            print(f"full disk: {cases} cases, {failures} failed")
        return 0 if t.ok() and failures == 0 else 1
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
