# Parameters of the planner node (crate riskmerge_planner, struct PlannerConfig).
# These are the shipped defaults: PlannerConfig::default() is parsed from this file, so
# defaults are written only here. SI units throughout. Values of METHOD.md (Jin 2021)
# unless marked [choice].
planner:
  ros__parameters:
    scenario: merge             # merge | lane_change: which FSM runs
    decision_period_s: 0.2      # s: merge / TTC-baseline decision cycle [choice: the dissertation
                                #    states none; 0.2 s is its merge evaluation step Δk]
    input_period_s: 0.1         # s: the input cycle: the period of the slowest raw sensor behind the
                                #    surroundings and posteriors (GPS, 10 Hz) [choice]
    freshness_cycles: 3         # an input older than this many input cycles (0.3 s) is stale: no
                                #    maneuver starts on it (fail-safe)
    settle:                     # "settled in the target lane" [choice], all held for hold_s
      lateral_offset_m: 0.3     # m: |offset of the AV's centre from the lane centreline| below this
      heading_rad: 0.03         # rad: |heading relative to the road| below this
      hold_s: 1.0               # s
    merge:
      strategy: risk            # risk | gap50 | gap85 (4.1.2)
      merge_lane: 0             # lane index of the on-ramp merge (acceleration) lane
      target_lane: 1            # lane index of the freeway lane to merge into
      zone_length_m: 125.0      # m: merging zone = the last zone_length_m of the merge lane [choice:
                                #    the whole 125 m merge lane of 4.1.1]
      critical_gaps:            # m: placeholders; the experiment runner replaces them with the
        gap50:                  #    50th/85th percentiles of the gaps its human merges accepted
          lead_m: 15.0
          lag_m: 15.0
        gap85:
          lead_m: 35.0
          lag_m: 35.0
      feasibility:              # kinematic feasibility gate on every strategy's "safe" [choice: not
                                #    in METHOD; the risk threshold itself is risk_assessment's
                                #    merge.threshold, carried in each /risk/merge message]
        enabled: true           # false = METHOD §7's strategies alone
        max_decel_mps2: 4.6     # m/s²: braking the AV may need to stop closing on the lead, and
                                #    the lag vehicle on the AV (METHOD §8's bound a_AV >= -4.6)
        min_gap_m: 2.0          # m: gap left once speeds are equal (METHOD §8's D_min)
        min_lane_left_m: 11.0   # m: merge lane left ahead of the front bumper: the S-curve of two
                                #    arcs at the steering bound moving the AV's centre by
                                #    (lane width + AV width)/2 = 2.85 m takes 2·sqrt(R·y − y²/4) =
                                #    10.9 m, R = l_r / sin(atan(l_r·tan(0.25)/(l_f + l_r))) = 11.05 m
        hidden_lag_speed_mps: 33.0  # m/s: a vehicle hidden upstream in the target lane (beyond
                                #    perception's lag_view_m) drives at the lead's speed, or at
                                #    this (120 km/h) when no lead is seen [choice]
    lane_change:
      strategy: risk            # risk | ttc (4.2.2)
      origin_lane: 1            # lane the AV starts in
      target_lane: 2            # lane to change into (the leftmost lane in 4.2.1)
      optimisation_period_s: 1.0  # s: risk minimisation every second (4.2.2)
      risk_threshold: 0.40      # probability: a gap is acceptable when its minimum t1 risk <= this
      ttc_threshold_s: 3.0      # s: maneuver trigger and TTC baseline: both TTCs > this
      trigger:                  # when the AV decides to change lanes (t0) [choice]
        front_gap_m: 60.0       # m: a front vehicle at most this far ahead ...
        speed_deficit_mps: 2.0  # m/s: ... slower than desired_speed_mps by more than this
        desired_speed_mps: 29.166666666666668  # m/s: 105 km/h
      problem:                  # the optimisation problems (METHOD.md §8)
        d_min_m: 2.0            # m: minimum gap at the end of the horizon
        accel_min_mps2: -4.6    # m/s²
        accel_max_mps2: 4.0     # m/s²
        gap_horizon_s: 3.0      # s: t_adj, t_back in [0, this]
        maneuver_horizon_s: 1.5 # s: t_LC in [0, this]
        free_flow_speed_mps: 29.166666666666668  # m/s: regressor speed of a missing lead/front vehicle [choice]
        absent_lag_gap_m: 100.0 # m: Gap_lag of a missing lag vehicle in the t2 model [choice: radar range]
        forbid_reversing: true  # the AV's predicted speed must stay >= 0 [choice]
