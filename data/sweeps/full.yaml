# All six planners over 400 random scenarios (2,400 episodes): one to four oncoming vehicles, every
# intention, speeds, start gaps and headways, and every behaviour (constant speed, slowing to turn,
# driving-style noise, late appearance, a change of mind), on the default planner and car (the comfort
# profile; `--profile paper`: the paper's). Format: docs/evaluation.md.
# Run: ctp sweep data/sweeps/full.yaml --out out/full --jobs 2   (resumes when rerun)
name: full
seed: 5
mode: random
draws: 400
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt}
  - {name: baseline_abt, kind: pomdp, paths: baseline, solver: abt}
  - {name: ctp_pomcp, kind: pomdp, paths: ctp, solver: pomcp}
  - {name: oracle_abt, kind: pomdp, paths: ctp, solver: abt, oracle: true}
  - {name: gap_acceptance, kind: gap_acceptance, gap_s: 4.5, path: 1}
  - {name: cautious, kind: cautious, path: 1}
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
