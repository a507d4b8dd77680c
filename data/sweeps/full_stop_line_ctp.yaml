# `full`'s 400 scenarios (the same seed, draws and scenario space) for ours, the baseline path and
# the oracle, on the default intersection with a fourth CTP at the start of the turn (ratio 0):
# ours and the oracle then have the baseline's quarter circle among their candidate paths. The paper's
# planner otherwise (`profile: paper`; the default planner has the road-geometry path already).
# Format: docs/evaluation.md; what it shows: docs/results.md, "With a CTP at the start of the turn".
# Run: ctp sweep data/sweeps/full_stop_line_ctp.yaml --out out/full_stop_line_ctp --jobs 2
name: full_stop_line_ctp
seed: 5
mode: random
draws: 400
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt, profile: paper}
  - {name: baseline_abt, kind: pomdp, paths: baseline, solver: abt, profile: paper}
  - {name: oracle_abt, kind: pomdp, paths: ctp, solver: abt, oracle: true, profile: paper}
scenarios:
  intersections: [../intersections/default_stop_line_ctp.yaml]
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
  budget: {iterations: 1000}  # per decision, as in full.yaml
run: {time_limit_s: 40}
