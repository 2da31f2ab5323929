# METHOD §7's merge strategies alone: the planner's kinematic feasibility gate off.
planner:
  ros__parameters:
    merge:
      feasibility:
        enabled: false
