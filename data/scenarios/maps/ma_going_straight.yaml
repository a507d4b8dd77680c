# The going-straight case on a real intersection: the S>E left turn (southbound, turning east) of
# the INTERACTION dataset's DR_USA_Intersection_MA map. The map is not shipped (its licence forbids
# redistribution): the path below finds it under $CTP_DATA_DIR, or else in ../shared/data beside the
# repository (a relative path is taken from this file's folder). The ego,
# southbound, comes from the north arm; the oncoming vehicle comes from the south arm (the map's
# northbound approach "N") and goes straight on.
name: ma_going_straight
intersection:
  map: ${CTP_DATA_DIR:-../../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_MA.osm
  movement: S>E
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: south, intention: straight, distance_m: 28, speed_mps: 8, behaviour: constant_speed}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
