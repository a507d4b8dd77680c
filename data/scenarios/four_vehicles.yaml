# Four vehicles: two oncoming (straight, then left), one from the east going straight and one from the west turning right.
name: four_vehicles
intersection: ../intersections/default.yaml
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: north, lane: 0, intention: straight, distance_m: 26, speed_mps: 8, behaviour: constant_speed}
  - {approach: north, lane: 0, intention: left, distance_m: 46, speed_mps: 7, behaviour: slow_to_turn}
  - {approach: east, lane: 0, intention: straight, distance_m: 40, speed_mps: 8, behaviour: constant_speed}
  - {approach: west, lane: 1, intention: right, distance_m: 30, speed_mps: 6, behaviour: slow_to_turn}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
