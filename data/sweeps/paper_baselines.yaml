# The paper sweep (the same seed and grid) with both baselines: the road-geometry quarter circle
# whose ego waits where its path's first conflict begins (`paths: baseline`), and the paper's own
# baseline, the same path with the ego waiting at its stop line while the way is blocked
# (`paths: stop_line`), all with the paper's planner (`profile: paper`). summary.md pairs ours against each. What it shows: docs/results.md,
# "The paper's stop-line baseline". Run: ctp sweep data/sweeps/paper_baselines.yaml --out out/paper_baselines --jobs 2
name: paper_baselines
seed: 2024
mode: grid
repeats: 2
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt, profile: paper}
  - {name: baseline_abt, kind: pomdp, paths: baseline, solver: abt, profile: paper}
  - {name: stop_line_abt, kind: pomdp, paths: stop_line, solver: abt, profile: paper}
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
  budget: {iterations: 1000}  # per decision, as in paper.yaml
run: {time_limit_s: 40}
