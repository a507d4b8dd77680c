# The paper sweep (the same seed and grid) with the road-geometry quarter circle among the CTP planner's
# candidates (default_stop_line_ctp.yaml: ratios 0, 0.2, 0.4, 0.6), the paper's planner otherwise
# (`profile: paper`): ours against the baseline path, paired (summary.md). What it shows: docs/results.md, "The road-geometry path among the candidates".
# Run: ctp sweep data/sweeps/paper_stop_line_ctp.yaml --out out/paper_stop_line_ctp --jobs 2
name: paper_stop_line_ctp
seed: 2024
mode: grid
repeats: 2
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt, profile: paper}
  - {name: baseline_abt, kind: pomdp, paths: baseline, solver: abt, profile: paper}
scenarios:
  intersections: [../intersections/default_stop_line_ctp.yaml]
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
