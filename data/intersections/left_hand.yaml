# The default layout in left-hand traffic (UK, Japan, Australia...): vehicles keep left, and the
# turn across oncoming traffic is a right turn, from the south arm into the east arm.
name: left_hand
traffic: left
arms:
  all: {lanes_in: 2, lanes_out: 2, lane_width_m: 3.5}
ego:
  approach: south
