# Parameters `planner` (riskmerge_planner::config::PlannerConfig +
# riskmerge_planner::node_params::PlannerNodeParams), generated from PlannerConfig::default()
# and PlannerNodeParams::default(). Do not edit: change the Rust default or doc comment and
# regenerate (a test fails when this file differs):
#   cargo run --quiet -- params gen
# The whole planner configuration.
planner:
  ros__parameters:
    # Which FSM runs. Allowed: one of merge | lane_change.
    scenario: "merge"
    # Decision cycle of the merge FSM and of the TTC baseline (s). The dissertation states no
    # merge decision period; the shipped 0.2 s is its merge evaluation step Δk. Allowed: (0,
    # inf).
    decision_period_s: 0.2
    # The input cycle (s): the period of the slowest raw sensor behind the surroundings and the
    # posteriors (GPS, 10 Hz) **[choice]**. Inputs arrive every perception cycle (0.02 s), but
    # none is new in substance more often than this. Allowed: (0, inf).
    input_period_s: 0.1
    # An input older than this many input cycles is stale. Allowed: [1, inf].
    freshness_cycles: 3
    # When a maneuver has ended.
    settle:
      # |lateral offset from the lane centreline| below this (m). Allowed: (0, inf).
      lateral_offset_m: 0.3
      # |heading relative to the road| below this (rad). Allowed: (0, inf).
      heading_rad: 0.03
      # For at least this long (s). Allowed: [0, inf).
      hold_s: 1.0
    # Merge FSM.
    merge:
      # Strategy evaluated each decision cycle in State 2. Allowed: one of risk | gap50 | gap85.
      strategy: "risk"
      # Lane index of the on-ramp merge (acceleration) lane.
      merge_lane: 0
      # Lane index of the freeway lane to merge into. Allowed: != merge.merge_lane.
      target_lane: 1
      # The merging zone: the AV is in it when in `merge_lane` with at most this much merge lane
      # left ahead (m). Allowed: (0, inf).
      zone_length_m: 125.0
      # Critical gaps of the gap-based strategies.
      critical_gaps:
        # 50th percentiles.
        gap50:
          # Critical lead gap (m). Allowed: finite.
          lead_m: 15.0
          # Critical lag gap (m). Allowed: finite.
          lag_m: 15.0
        # 85th percentiles.
        gap85:
          # Critical lead gap (m). Allowed: finite.
          lead_m: 35.0
          # Critical lag gap (m). Allowed: finite.
          lag_m: 35.0
      # The `risk` strategy's threshold: merge when both posteriors are below it (METHOD §4,
      # 0.5). The planner's own setting: a `/risk/merge` whose `threshold` differs (another risk
      # configuration, or a hostile publisher) is reported and treated as unsafe. Set it equal
      # to risk_assessment's `merge.threshold`. Allowed: [0, 1].
      risk_threshold: 0.5
      # Kinematic feasibility gate on every strategy's "safe" (`crate::merge::feasibility`).
      feasibility:
        # Whether the gate applies (false = METHOD.md §7's strategies alone).
        enabled: true
        # Deceleration the AV (lead side) and the lag vehicle (lag side) may need (m/s², > 0).
        # Allowed: (0, inf).
        max_decel_mps2: 4.6
        # Gap that must remain once the speeds are equal (m, >= 0). Allowed: [0, inf).
        min_gap_m: 2.0
        # Merge lane that must be left ahead of the AV's front bumper (m, >= 0). Allowed: [0,
        # inf).
        min_lane_left_m: 11.0
        # Speed of a vehicle that may be hidden upstream in the target lane, when no lead shows
        # the lane's traffic speed (m/s, >= 0). Allowed: [0, inf).
        hidden_lag_speed_mps: 33.0
    # Lane-change FSM.
    lane_change:
      # Strategy. Allowed: one of risk | ttc.
      strategy: "risk"
      # Lane the AV starts in.
      origin_lane: 1
      # Lane to change into (the leftmost in 4.2.1). Allowed: != lane_change.origin_lane.
      target_lane: 2
      # Risk minimisation period, the dissertation's 1 s decision cycle (s). Allowed: (0, inf).
      optimisation_period_s: 1.0
      # A gap is acceptable when its minimum t1 risk is ≤ this. Allowed: [0, 1].
      risk_threshold: 0.4
      # TTC threshold of the maneuver trigger and of the baseline (s). Allowed: [0, inf).
      ttc_threshold_s: 3.0
      # When to decide to change lanes.
      trigger:
        # The front vehicle is at most this far ahead (m). Allowed: [0, inf).
        front_gap_m: 60.0
        # ... and slower than `desired_speed_mps` by more than this (m/s). Allowed: finite.
        speed_deficit_mps: 2.0
        # The AV's desired speed (m/s). Allowed: [0, inf).
        desired_speed_mps: 29.166666666666668
      # Limits of the optimisation problems.
      problem:
        # Minimum gap at the end of the horizon, `D_min` (m).
        d_min_m: 2.0
        # Lower acceleration bound (m/s²).
        accel_min_mps2: -4.6
        # Upper acceleration bound (m/s²).
        accel_max_mps2: 4.0
        # Stage-1 horizon upper bound, `t_adj, t_back ≤` this (s).
        gap_horizon_s: 3.0
        # Stage-2 horizon upper bound, `t_LC ≤` this (s).
        maneuver_horizon_s: 1.5
        # Speed of a missing lead or front vehicle in the regressors (m/s).
        free_flow_speed_mps: 29.166666666666668
        # `Gap_lag` of a missing lag vehicle in the stage-2 regressors (m).
        absent_lag_gap_m: 100.0
        # Require the AV's predicted speed to stay ≥ 0.
        forbid_reversing: true
    # The AV's length (m); default the controller's vehicle length
    # (`riskmerge_dynamics::bicycle::BicycleParams::default().length`). Allowed: [1, 30].
    ego_length_m: 5.0
    # Length assumed for every perceived vehicle (m). Allowed: [1, 30].
    neighbour_length_m: 5.0
    # The run.
    run:
      # `ManeuverEvent.scenario`, e.g. `merge_congested` (empty by default).
      label: ""
      # `ManeuverEvent.seed`: the traffic seed of the run.
      seed: 0
    # Lockstep: a cycle whose `/risk/merge` has not come this long (s, wall clock) after its
    # `Surroundings` runs without it (the risk node rejected that input), as the in-process
    # runner does; half of sim_bridge's default step timeout (10 s). Allowed: (0, inf).
    risk_wait_s: 5.0
