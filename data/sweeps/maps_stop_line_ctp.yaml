# The maps sweep (the same seed, movements and grid) with the road-geometry quarter circle among the
# CTP planner's candidates (a CTP at ratio 0 before the default three), the paper's planner otherwise
# (`profile: paper`; the default planner has the road-geometry path already): ours against the
# baseline path, paired (summary.md). The map is read from $CTP_DATA_DIR, else from
# ../shared/data beside the repository. What it shows: docs/results.md, "The road-geometry path
# among the candidates". Run: ctp sweep data/sweeps/maps_stop_line_ctp.yaml --out out/maps_stop_line_ctp --jobs 2
name: maps_stop_line_ctp
seed: 2026
mode: grid
repeats: 2
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt, profile: paper}
  - {name: baseline_abt, kind: pomdp, paths: baseline, solver: abt, profile: paper}
scenarios:
  intersections:
    - {map: "${CTP_DATA_DIR:-../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm", movement: "N>W", paths: {ratios: [0, 0.2, 0.4, 0.6]}}
    - {map: "${CTP_DATA_DIR:-../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm", movement: "W>S", paths: {ratios: [0, 0.2, 0.4, 0.6]}}
    - {map: "${CTP_DATA_DIR:-../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm", movement: "S>E", paths: {ratios: [0, 0.2, 0.4, 0.6]}}
  oncoming: [1]
  intentions: [left, straight, right]
  speeds_mps: [4, 6, 8, 10, 12]
  gaps_m: [20, 30, 40]
  behaviours: [constant_speed]
  ego_speeds_mps: [6]
  ego_distances_m: [20]
  approach: opposite
planner:
  budget: {iterations: 1000}  # per decision: reproducible whatever the load; outcomes and paths match a 50 ms budget (docs/evaluation.md)
run: {time_limit_s: 40}
