# A T-junction of the INTERACTION dataset's DR_USA_Intersection_EP0 map (not shipped; found under
# $CTP_DATA_DIR or ../shared/data beside the repository), its second intersection ("ix1"): the ego
# turns left S>E (southbound, turning east) across the westbound lane of the through road, where
# a vehicle from the east arm (the map's westbound approach "W") goes straight on. There is no
# approach opposite the ego's at this junction.
name: ep0_crossing_traffic
intersection:
  map: ${CTP_DATA_DIR:-../../../../shared/data}/interaction_trajgen/maps/DR_USA_Intersection_EP0.osm
  movement: ix1:S>E
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: W, intention: straight, distance_m: 30, speed_mps: 8, behaviour: constant_speed}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, time_limit_s: 40}
