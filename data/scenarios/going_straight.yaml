# The paper's Fig. 5 (c): one oncoming vehicle going straight at constant speed (the paper's planner;
# default.yaml: the same traffic with the default one).
name: going_straight
intersection: ../intersections/default.yaml
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: north, lane: 0, intention: straight, distance_m: 28, speed_mps: 8, behaviour: constant_speed}
planner:
  profile: paper  # the paper's planner, to reproduce its figure (docs/planner.md)
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
