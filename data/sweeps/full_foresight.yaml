# `full`'s 400 scenarios (the same seed, draws and scenario space) for ours, the oracle, and four
# oracles of limited foresight, told each vehicle's true intention only once it is within 0, 10,
# 20 or 30 m of its stop line: what knowing intentions that early would be worth, against what
# the intention filter reads from positions alone (a route shows a few metres past the stop line).
# The paper's planner (`profile: paper`), as its figures in docs/evaluation.md were measured.
# Format: docs/evaluation.md; what it shows: docs/evaluation.md, "What earlier knowledge would be worth".
# Run: ctp sweep data/sweeps/full_foresight.yaml --out out/full_foresight --jobs 2
name: full_foresight
seed: 5
mode: random
draws: 400
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt, profile: paper}
  - {name: told_0m, kind: pomdp, paths: ctp, solver: abt, told_within_m: 0, profile: paper}
  - {name: told_10m, kind: pomdp, paths: ctp, solver: abt, told_within_m: 10, profile: paper}
  - {name: told_20m, kind: pomdp, paths: ctp, solver: abt, told_within_m: 20, profile: paper}
  - {name: told_30m, kind: pomdp, paths: ctp, solver: abt, told_within_m: 30, profile: paper}
  - {name: oracle_abt, kind: pomdp, paths: ctp, solver: abt, oracle: true, profile: paper}
scenarios:
  intersections: [../intersections/default.yaml]
  oncoming: [1, 2, 3, 4]
  intentions: [left, straight, right]
  speeds_mps: [5, 6, 7, 8, 9, 10, 11, 12]
  gaps_m: [15, 20, 25, 30, 35, 40, 45]
  headways_m: [15, 25, 35]
  behaviours: [constant_speed, slow_to_turn, noisy, late_appearance, change_of_mind]
  styles: [aggressive, neutral, conservative]
  ego_speeds_mps: [4, 6, 8]
  ego_distances_m: [20]
  appear_s: 2.0
  change_at_s: 1.0
planner:
  budget: {iterations: 1000}  # per decision: reproducible whatever the load; outcomes and paths match a 50 ms budget (docs/evaluation.md)
run: {time_limit_s: 40}
