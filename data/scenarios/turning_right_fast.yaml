# The paper's Fig. 5 (a): the oncoming vehicle turns right (across the ego's target road) at a high speed.
name: turning_right_fast
intersection: ../intersections/default.yaml
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: north, lane: 0, intention: right, distance_m: 28, speed_mps: 10, behaviour: constant_speed}
planner:
  profile: paper  # the paper's planner, to reproduce its figure (docs/planner.md)
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
