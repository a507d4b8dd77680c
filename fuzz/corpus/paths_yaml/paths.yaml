paths:
  ratios: [0.2, 0.4, 0.6]
  min_turn_radius_m: 4.5
  goal_beyond_exit_m: 10.0
  conflict_distance_m: 3.2
