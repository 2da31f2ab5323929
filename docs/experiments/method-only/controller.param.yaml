# The AV stops 0.5 m before the merge-lane end (the shipped value before the feasibility gate),
# without the defensive speed limit beside the merge lane (riskmerge_control::cut_in).
controller:
  ros__parameters:
    idm:
      lane_end_stop_margin: 0.5
    cut_in:
      enabled: false              # no defensive speed beside the merge lane (not in METHOD)
