# The default symmetric intersection: two lanes each way on every arm, 3.5 m lanes,
# right-hand traffic, the ego arriving from the south and turning left into the west arm.
# Every field, its unit and its default: docs/intersection.md.
name: default
traffic: right
stop_line_setback_m: 4.0   # stop lines 4 m behind the crossing road's edge (a crosswalk and a margin)
arm_length_m: 40.0
arms:
  all: {lanes_in: 2, lanes_out: 2, lane_width_m: 3.5}
ego:
  approach: south
  lane: 0          # the inner lane, next to the road centreline
  target_lane: 0
paths:
  ratios: [0.2, 0.4, 0.6]
  min_turn_radius_m: 4.5
  goal_beyond_exit_m: 10.0
  conflict_distance_m: 3.2
