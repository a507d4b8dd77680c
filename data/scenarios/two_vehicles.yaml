# Two oncoming vehicles one behind the other: the first goes straight, the second turns right.
name: two_vehicles
intersection: ../intersections/default.yaml
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: north, lane: 0, intention: straight, distance_m: 24, speed_mps: 8, behaviour: constant_speed}
  - {approach: north, lane: 0, intention: right, distance_m: 44, speed_mps: 8, behaviour: constant_speed}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
