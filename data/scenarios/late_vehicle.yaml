# A second oncoming vehicle appears mid-run (it was occluded): the planner repairs its kept tree.
name: late_vehicle
intersection: ../intersections/default.yaml
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: north, lane: 0, intention: right, distance_m: 20.0, speed_mps: 7.0}
  - {approach: north, lane: 0, intention: straight, distance_m: 40.0, speed_mps: 9.0, appear_s: 2.0}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
