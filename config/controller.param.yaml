# Parameters of the controller node (crate riskmerge_control, struct ControllerConfig).
# The shipped values equal ControllerConfig::default() (METHOD.md §5, §6; a test checks this).
# SI units throughout.
controller:
  ros__parameters:
    vehicle:                      # the AV's geometry (METHOD §6 [choice])
      lf: 1.4                     # m, centre of gravity to front axle
      lr: 1.4                     # m, centre of gravity to rear axle
      length: 5.0                 # m
      width: 2.0                  # m
    idm:                          # longitudinal control (METHOD §5, Eq. 3-12/3-13)
      v0: 29.166666666666664      # m/s, desired speed = the 105 km/h limit
      s0: 2.0                     # m, minimum gap
      time_headway: 1.5           # s
      a_max: 4.73                 # m/s², maximum acceleration; upper output clamp
      b_comf: 1.7                 # m/s², comfortable deceleration
      delta: 4.0                  # acceleration exponent
      max_decel: 8.0              # m/s², physical braking limit; lower output clamp is -max_decel
      invalid_input_decel: 1.7    # m/s², braking commanded on non-finite input
      lane_end_stop_margin: 12.0  # m, stop this far before the end of a lane that ends [choice:
                                  #    beyond the planner's merge.feasibility.min_lane_left_m, so a
                                  #    merge is still possible from standstill]
    mpc:                          # lateral control (METHOD §6, Eq. 3-14 to 3-17)
      horizon_steps: 50           # steps (h = 1 s)
      dt: 0.02                    # s
      w_cross_track: 1.0          # w1, on (y - y_ref)²
      w_heading_rate: 10.0        # w2, on (ψ_i - ψ_{i-1})²
      w_steering_rate: 10.0       # w3, on (δ_i - δ_{i-1})²
      max_steering: 0.25          # rad, |δ| bound
      max_sqp_iterations: 2       # linearisations (QPs) per control step (>= 1)
      sqp_tolerance: 0.0001       # rad, SQP stops when the steering sequence moves less than this
      solver_tolerance: 0.000001  # Clarabel gap/feasibility tolerance (abs and rel)
      solver_max_iterations: 50   # Clarabel iteration limit
      warm_start: true            # linearise about the previous solution shifted by one step
    cut_in:                       # defensive speed next to a merge lane [choice: not in METHOD]
      enabled: true               # limit the speed for the nearest vehicle ahead in the merge lane
      reaction_s: 2.0             # s: its pull-out until the AV brakes (perception places a car
                                  #    pulling out from standstill in the AV's lane about 2 s later)
      brake_decel_mps2: 6.0       # m/s²: braking the AV then applies (<= idm.max_decel)
      min_gap_m: 2.0              # m: gap left once the AV stopped closing
      time_constant_s: 1.0        # s: approach to the speed limit
    fail_safe:                    # missing or stale input (controller stage) [choice]
      planner_timeout_s: 0.1      # s (node clock): a planner state older than this is stale (safe
                                  #    state: keep the lane, decelerate); in real time, no
                                  #    surroundings for this long is perception silent (hold)
      safe_decel_mps2: 1.7        # m/s², deceleration of the safe state and the hold command
