# An asymmetric intersection: a narrow one-lane-each-way road to the north, a wide three-lane
# approach from the east, a wider west arm whose stop line is set back further.
name: asymmetric
traffic: right
arms:
  north: {lanes_in: 1, lanes_out: 1, lane_width_m: 3.0}
  east: {lanes_in: 3, lanes_out: 2, lane_width_m: 3.25}
  south: {lanes_in: 2, lanes_out: 2, lane_width_m: 3.5}
  west: {lanes_in: 1, lanes_out: 2, lane_width_m: 3.75, stop_line_m: 12.0}
ego:
  approach: south
