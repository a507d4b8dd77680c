# The paper's comparison: CTP candidate paths against the single quarter-circle baseline path,
# same POMDP and ABT, one oncoming vehicle with each of its three intentions over a range of speeds
# and start gaps, with the paper's planner (`profile: paper`; `ctp sweep ... --profile comfort` runs
# the default on the same scenarios). Format: docs/evaluation.md. Run: ctp sweep data/sweeps/paper.yaml --out out/paper --jobs 2
name: paper
seed: 2024
mode: grid
repeats: 2
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt, profile: paper}
  - {name: baseline_abt, kind: pomdp, paths: baseline, solver: abt, profile: paper}
scenarios:
  intersections: [../intersections/default.yaml]
  oncoming: [1]
  intentions: [left, straight, right]
  speeds_mps: [4, 6, 8, 10, 12]
  gaps_m: [20, 30, 40]
  behaviours: [constant_speed]
  ego_speeds_mps: [6]
  ego_distances_m: [20]
planner:
  budget: {iterations: 1000}  # per decision: reproducible whatever the load; outcomes and paths match a 50 ms budget (docs/evaluation.md)
run: {time_limit_s: 40}
