# The AV stops 0.5 m before the merge-lane end (the shipped value before the feasibility gate).
controller:
  ros__parameters:
    idm:
      lane_end_stop_margin: 0.5
