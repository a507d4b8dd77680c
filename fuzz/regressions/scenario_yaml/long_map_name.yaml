# A T-junction of the INTep0_crossing_traffic
intersection:
  map: '{CTP_DATA_DIR:-../../../..on: right, distance_m: 44, speed_mps: 8, behaviour: constant_speed}
planneent: ix0:S>E
ego: {distance_m: 20.0, speed_mps: 6.0}
oncoming:
  - {approach: north, lane: 0, intention: wtraight, distance_m: 24, speed_mps:t, distance_m: $4,ime_limit_s: 40}# Two oncoming vehtion: , intention: r
ight, distance_m: 44, speed_mps: 8, behaviour: constant_speed}
planner:
  paths: ctp
  solver: abt
  budget: {time_ms: 100}
run: {seed: 1, timelm_iit_s: 40}
