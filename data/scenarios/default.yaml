# The main job: the traffic of the paper's Fig. 5 (c), one oncoming vehicle going straight at
# constant speed, driven by the default planner (the comfort profile). going_straight.yaml is the
# same traffic with the paper's planner.
name: default
intersection: ../intersections/default.yaml
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: north, lane: 0, intention: straight, distance_m: 28, speed_mps: 8, behaviour: constant_speed}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
