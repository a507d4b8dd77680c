#!/usr/bin/env python3
"""What calling the planner from Python costs over calling it from C++: the same hand-written
closed loop (the ego at the commanded acceleration, each oncoming vehicle at constant speed on its
route) on the default scenario, in Python through the module and in C++ (bench_python_twin), with
the same planner and budget. Each decision is timed from building the observation to the planner's
answer. With an iteration budget the two take the same decisions (checked), so the difference is
the binding's cost; with a time budget both search until the deadline.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/bench_python.py [--rounds R] [--iterations N] [--time-ms T]

Prints per budget the median and mean decision time of each side and the overhead
(Python / C++ - 1). Rounds alternate the two sides; the first episode of each process warms up.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import time

import ctp

ROOT = pathlib.Path(__file__).resolve().parents[1]


def python_episode(scenario):
    """The loop of bench_python_twin.cc, operation for operation."""
    planner = ctp.Planner.from_scenario(scenario)
    spec = scenario.to_dict()
    x = scenario.intersection
    dt, vmax = planner.decision_step_s, planner.max_speed_mps
    paths = planner.paths
    ego_s, ego_v, ego_path = -spec["ego"]["distance_m"], spec["ego"]["speed_mps"], -1
    others = [{"id": i, "approach": o["approach"], "lane": o["lane"], "route": x.route(o["approach"], o["lane"], o["intention"]).path,
               "s": -o["distance_m"], "v": o["speed_mps"], "appear_s": o["appear_s"]} for i, o in enumerate(spec["oncoming"])]
    decisions, times, iterations, goal, t = [], [], [], False, 0.0
    while t < spec["run"]["time_limit_s"]:
        t0 = time.perf_counter()
        seen = [ctp.Vehicle(id=o["id"], approach=o["approach"], lane=o["lane"], position=o["route"].point_at(o["s"]), speed_mps=o["v"])
                for o in others if t >= o["appear_s"]]
        d = planner.step(ego_s, ego_v, ego_path, seen)
        times.append(1000.0 * (time.perf_counter() - t0))
        decisions.append([d.accel_mps2, int(d.turn), d.path])
        iterations.append(d.iterations)
        if ego_path < 0 and d.path >= 0:
            ego_path = d.path
        a = d.accel_mps2
        v1 = min(max(ego_v + a * dt, 0.0), vmax)
        ego_s += 0.5 * ego_v * (ego_v / -a) if a < 0 and v1 == 0.0 else 0.5 * (ego_v + v1) * dt
        ego_v = v1
        if ego_path < 0 and ego_s > paths[-1].turn_s_m:
            ego_path = len(paths) - 1
        for o in others:
            if t >= o["appear_s"]:
                o["s"] += o["v"] * dt
        t += dt
        if ego_path >= 0 and ego_s >= paths[ego_path].goal_s_m:
            goal = True
            break
    return {"goal": goal, "decisions": decisions, "step_ms": times, "iterations": iterations}


def compare(twin, scenario_path, budget_args, rounds, per_round):
    scenario = ctp.load_scenario(scenario_path)
    if budget_args[0] == "--iterations":
        scenario.set_budget(iterations=int(budget_args[1]))
    else:
        scenario.set_budget(time_ms=float(budget_args[1]))
    python_episode(scenario)  # warm-up
    cpp, py = [], []
    for _ in range(rounds):
        out = subprocess.run([twin, scenario_path, *budget_args, "--episodes", str(per_round + 1)], check=True, capture_output=True, text=True)
        cpp += [json.loads(line) for line in out.stdout.splitlines()[1:]]
        py += [python_episode(scenario) for _ in range(per_round)]
    return cpp, py


def report(name, cpp, py, deterministic):
    c = [ms for e in cpp for ms in e["step_ms"]]
    p = [ms for e in py for ms in e["step_ms"]]
    same = all(e["decisions"] == cpp[0]["decisions"] for e in cpp + py) if deterministic else None
    goals = sum(e["goal"] for e in cpp + py)
    over_median = statistics.median(p) / statistics.median(c) - 1.0
    over_mean = statistics.fmean(p) / statistics.fmean(c) - 1.0
    print(f"{name}: {len(c)} C++ and {len(p)} Python decisions, {goals} of {len(cpp) + len(py)} episodes at the goal"
          + ("" if same is None else f", same decisions in both: {'yes' if same else 'NO'}"))
    print(f"  C++    median {statistics.median(c):8.3f} ms  mean {statistics.fmean(c):8.3f} ms  p99 {sorted(c)[int(0.99 * (len(c) - 1))]:8.3f} ms")
    print(f"  Python median {statistics.median(p):8.3f} ms  mean {statistics.fmean(p):8.3f} ms  p99 {sorted(p)[int(0.99 * (len(p) - 1))]:8.3f} ms")
    print(f"  Python overhead: {100 * over_median:+.2f} % (medians), {100 * over_mean:+.2f} % (means), "
          f"{statistics.fmean(p) - statistics.fmean(c):+.3f} ms per decision")
    ci = statistics.fmean(i for e in cpp for i in e["iterations"])
    pi = statistics.fmean(i for e in py for i in e["iterations"])
    print(f"  iterations per decision: C++ {ci:.0f}, Python {pi:.0f} ({100 * (pi / ci - 1):+.2f} %)")
    return same is not False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default=str(ROOT / "data/scenarios/default.yaml"))
    ap.add_argument("--twin", default=str(ROOT / "build/release/bench/bench_python_twin"))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--per-round", type=int, default=2, help="episodes per side and round")
    ap.add_argument("--iterations", type=int, default=3000, help="iteration budget (deterministic decisions)")
    ap.add_argument("--time-ms", type=float, default=100.0, help="time budget per decision")
    args = ap.parse_args()
    ok = True
    if args.iterations:
        cpp, py = compare(args.twin, args.scenario, ["--iterations", str(args.iterations)], args.rounds, args.per_round)
        ok &= report(f"{args.iterations} iterations per decision", cpp, py, True)
    if args.time_ms:
        cpp, py = compare(args.twin, args.scenario, ["--time-ms", str(args.time_ms)], args.rounds, args.per_round)
        ok &= report(f"{args.time_ms:g} ms per decision", cpp, py, False)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
