# The default intersection (default.yaml) with a fourth critical turning point at the start of the
# turn (ratio 0), whose path is the road-geometry quarter circle the baseline planner drives: the
# planner then has the baseline's path among its candidates. Every field: docs/intersection.md.
name: default_stop_line_ctp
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
  ratios: [0.0, 0.2, 0.4, 0.6]   # the default three CTPs and one at the start of the turn (its path: the baseline quarter circle)
  min_turn_radius_m: 4.5
  goal_beyond_exit_m: 10.0
  conflict_distance_m: 3.2
