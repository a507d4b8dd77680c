#!/usr/bin/env python3
"""A left turn planned by ctp and driven by a simulator written here: each decision period this
script moves the ego along its path at the commanded acceleration and every oncoming vehicle along
its route at its own speed, tells the planner what the ego sees, and carries its decision out. The
scenario (the ego's start, the vehicles, the planner's parameters) comes from a scenario file, by
default data/scenarios/default.yaml.

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/left_turn.py [--iterations N] [SCENARIO]

Exit status 0 when the ego reaches its goal, 1 when it does not within the scenario's time limit.
"""
import argparse
import math
import pathlib
import sys

import ctp

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", nargs="?", default=str(ROOT / "data/scenarios/default.yaml"))
    ap.add_argument("--iterations", type=int, default=500, help="search iterations per decision (0: the scenario's budget)")
    ap.add_argument("--quiet", action="store_true", help="print only the outcome")
    args = ap.parse_args()

    scenario = ctp.load_scenario(args.scenario)
    if args.iterations:
        scenario.set_budget(iterations=args.iterations)
    planner = ctp.Planner.from_scenario(scenario)
    spec = scenario.to_dict()
    x = scenario.intersection
    dt = planner.decision_step_s

    # This script's world: the ego on the approach, s = 0 at its stop line; each oncoming vehicle
    # on the route of its (hidden) intention, s = 0 at its own stop line, at constant speed.
    ego_s, ego_v, ego_path = -spec["ego"]["distance_m"], spec["ego"]["speed_mps"], -1
    others = []
    for i, o in enumerate(spec["oncoming"]):
        route = x.route(o["approach"], o["lane"], o["intention"]).path
        others.append({"id": i, "approach": o["approach"], "lane": o["lane"], "route": route,
                       "s": -o["distance_m"], "v": o["speed_mps"], "appear_s": o["appear_s"]})
    paths = planner.paths
    closest = math.inf

    t = 0.0
    while t < spec["run"]["time_limit_s"]:
        seen = [ctp.Vehicle(id=o["id"], approach=o["approach"], lane=o["lane"], position=o["route"].point_at(o["s"]),
                            speed_mps=o["v"]) for o in others if t >= o["appear_s"]]
        d = planner.step(ego_s, ego_v, ego_path, seen)
        if not args.quiet:
            beliefs = "  ".join(f"{i}: L {b[0]:.2f} S {b[1]:.2f} R {b[2]:.2f}" for i, b in zip(d.vehicle_ids, d.beliefs))
            print(f"t {t:4.1f} s  s {ego_s:6.2f} m  v {ego_v:5.2f} m/s  accel {d.accel_mps2:+4.1f}"
                  f"{'  turn' if d.turn else '      '}  path {d.path:2d}  {len(d.root_actions)} root actions  {beliefs}")

        # Carry the decision out: commit to the path turned onto, constant acceleration for one
        # period, speed within [0, top speed].
        if ego_path < 0 and d.path >= 0:
            ego_path = d.path
        a = d.accel_mps2
        v1 = min(max(ego_v + a * dt, 0.0), planner.max_speed_mps)
        ego_s += 0.5 * ego_v * (ego_v / -a) if a < 0 and v1 == 0.0 else 0.5 * (ego_v + v1) * dt
        ego_v = v1
        if ego_path < 0 and ego_s > paths[-1].turn_s_m:
            ego_path = len(paths) - 1
        for o in others:
            if t >= o["appear_s"]:
                o["s"] += o["v"] * dt
        t += dt

        here = paths[ego_path].path.point_at(ego_s)  # uncommitted (-1): the last path, on the approach until its CTP
        for o in others:
            if t >= o["appear_s"]:
                closest = min(closest, math.dist(here, o["route"].point_at(o["s"])))
        if ego_path >= 0 and ego_s >= paths[ego_path].goal_s_m:
            print(f"goal reached via {paths[ego_path].name} at t = {t:.1f} s; closest centre distance {closest:.1f} m")
            return 0
    print(f"no goal within {spec['run']['time_limit_s']} s")
    return 1


if __name__ == "__main__":
    sys.exit(main())
