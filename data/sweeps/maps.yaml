# CTP against the baseline path on a real intersection: three left-turn movements of the
# INTERACTION dataset's DR_USA_Intersection_MA map, on the default planner (`--profile paper`: the
# paper's) (E>N is left out: with the default path
# parameters its first candidate cannot end on the goal). The map is not shipped (its licence
# forbids redistribution); it is read from $CTP_DATA_DIR, else from ../shared/data beside the
# repository. One vehicle from the arm opposite the ego's, each intention, speeds 4 to 12 m/s,
# start gaps 20/30/40 m, two seeds each. Format: docs/evaluation.md.
# Run: ctp sweep data/sweeps/maps.yaml --out out/maps --jobs 2
name: maps
seed: 2026
mode: grid
repeats: 2
planners:
  - {name: ctp_abt, kind: pomdp, paths: ctp, solver: abt}
  - {name: baseline_abt, kind: pomdp, paths: baseline, solver: abt}
scenarios:
  intersections:
    - {map: "${CTP_DATA_DIR:-../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm", movement: "N>W"}
    - {map: "${CTP_DATA_DIR:-../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm", movement: "W>S"}
    - {map: "${CTP_DATA_DIR:-../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm", movement: "S>E"}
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
