# Two vehicles on the real DR_USA_Intersection_MA map (not shipped; found under $CTP_DATA_DIR or
# ../shared/data beside the repository): the ego turns left S>E (southbound, turning east); one
# vehicle comes the other way (from the south arm) and turns right, a second one follows it and
# goes straight on.
name: ma_two_vehicles
intersection:
  map: ${CTP_DATA_DIR:-../../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm
  movement: S>E
ego: {distance_m: 15.0, speed_mps: 5.0}
oncoming:
  - {approach: south, intention: right, distance_m: 20, speed_mps: 7, behaviour: slow_to_turn}
  - {approach: south, intention: straight, distance_m: 45, speed_mps: 9, behaviour: constant_speed}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
