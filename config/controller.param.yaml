# Parameters `controller` (riskmerge_control::config::ControllerConfig), generated from
# ControllerConfig::default(). Do not edit: change the Rust default or doc comment and
# regenerate (a test fails when this file differs):
#   cargo run --quiet -- params gen
# The whole controller configuration.
controller:
  ros__parameters:
    # Vehicle geometry.
    vehicle:
      # Distance from the centre of gravity to the front axle (m).
      lf: 1.4
      # Distance from the centre of gravity to the rear axle (m).
      lr: 1.4
      # Overall length (m).
      length: 5.0
      # Overall width (m).
      width: 2.0
    # Longitudinal controller.
    idm:
      # Desired speed v0 (m/s): the 105 km/h limit.
      v0: 29.166666666666664
      # Minimum gap s0 (m).
      s0: 2.0
      # Time headway T (s).
      time_headway: 1.5
      # Maximum acceleration a (m/s²); also the upper output clamp.
      a_max: 4.73
      # Comfortable deceleration b (m/s², positive).
      b_comf: 1.7
      # Acceleration exponent δ.
      delta: 4.0
      # Physical braking limit (m/s², positive): the lower output clamp.
      max_decel: 8.0
      # Deceleration commanded when an input is non-finite (m/s², positive).
      invalid_input_decel: 1.7
      # Where the AV stops before the end of a lane that ends (m): the virtual standstill
      # vehicle is placed so that IDM's standstill gap s0 ends this far before the lane end.
      lane_end_stop_margin: 12.0
    # Lateral controller.
    mpc:
      # Horizon length N (steps).
      horizon_steps: 50
      # Step length (s).
      dt: 0.02
      # w1, cross-track error weight.
      w_cross_track: 1.0
      # w2, heading change weight.
      w_heading_rate: 10.0
      # w3, steering change weight.
      w_steering_rate: 10.0
      # Steering bound |δ| ≤ max_steering (rad).
      max_steering: 0.25
      # SQP iterations (re-linearisations) per control step, at least 1.
      max_sqp_iterations: 2
      # SQP convergence: max |Δu| between iterations (rad).
      sqp_tolerance: 0.0001
      # Clarabel gap and feasibility tolerance (absolute and relative).
      solver_tolerance: 1.0e-6
      # Clarabel iteration limit.
      solver_max_iterations: 50
      # Linearise about the previous solution shifted by one step (true) or about holding the
      # previous steering (false).
      warm_start: true
      # Input-delay compensation (**[choice]**, not in METHOD §6): a command acts this many
      # steps after the stamp of the `Surroundings` it was computed from, so the MPC starts from
      # the state predicted that far ahead with the commands already sent (the model of the
      # MPC). 0: none, as in-process and in lockstep, where the simulator applies each command
      # from its own step. The controller node in real time adds one step (the clock's
      # zero-order hold: a command computed from the Surroundings of t acts from the next step
      # on); a vehicle's actuator delay goes here.
      input_delay_steps: 0
    # Defensive speed next to a merge lane (`crate::cut_in`).
    cut_in:
      # Whether the AV limits its speed for a vehicle ahead in the merge lane.
      enabled: true
      # Time from the vehicle's pull-out until the AV brakes (s, >= 0).
      reaction_s: 2.0
      # Braking the AV then applies (m/s², > 0, at most `idm.max_decel`).
      brake_decel_mps2: 6.0
      # Gap left behind the vehicle once stopped closing (m, >= 0).
      min_gap_m: 2.0
      # Time constant of the approach to the speed limit (s, > 0).
      time_constant_s: 1.0
    # Missing or stale input (`crate::stage`).
    fail_safe:
      # A planner state older than this at the node's clock is stale, and so are the
      # surroundings in real time when none came for this long (s, node clock).
      planner_timeout_s: 0.1
      # Deceleration of the safe state and of the hold command (m/s², positive; comfortable
      # braking).
      safe_decel_mps2: 1.7
      # Real time: a `Surroundings` older than this at the node's clock when the controller acts
      # (s; a late perception) is not steered by: the stale hold instead.
      surroundings_timeout_s: 0.3
      # The stale hold's deceleration (m/s², positive; firmer than `safe_decel_mps2`: the AV is
      # blind, straight wheels).
      stale_decel_mps2: 3.0
    # Bounds on the planner's acceleration override (`crate::stage`).
    planner_limits:
      # Lowest acceleration override applied (m/s², negative: braking).
      accel_min_mps2: -4.6
      # Highest acceleration override applied (m/s²).
      accel_max_mps2: 4.0
