# Parameters `sim_bridge` (riskmerge_sim_bridge::config::ScenarioConfig +
# riskmerge_suite::bridge_params::BridgeParams), generated from ScenarioConfig::default() and
# BridgeParams::default(). Do not edit: change the Rust default or doc comment and regenerate (a
# test fails when this file differs):
#   cargo run --quiet -- params gen
# The whole scenario. The run's seed is passed to `crate::Sim::new` separately.
sim_bridge:
  ros__parameters:
    # Merge or lane change. Allowed: one of merge | lane-change.
    kind: "merge"
    # Traffic condition (sets the demand unless overridden). Allowed: one of uncongested |
    # near-congested | congested.
    condition: "near-congested"
    # On-ramp demand (veh/h), merge scenario only.
    ramp_demand_veh_h: 300.0
    # Share of freeway drivers who yield to a merging vehicle (0..=1).
    yielding_share: 0.5
    # Traffic-only simulated time before the AV is inserted (s).
    warm_up_s: 120.0
    # Run length limit after the AV is inserted (s).
    max_run_s: 120.0
    # Integration step of every vehicle, the AV included (s).
    dt: 0.02
    # Human lane-change / merge decisions are taken every this many seconds (a multiple of dt).
    decision_interval_s: 0.2
    # Insert the AV after the warm-up (false: traffic-only runs, e.g. flow checks).
    insert_ego: true
    # Traffic detectors along the road.
    road:
      # Merge scenario.
      merge:
        # Detector positions (m).
        detectors_x: [400.0, 1000.0]
      # Lane-change scenario.
      lane_change:
        # Detector positions (m).
        detectors_x: [300.0, 1500.0]
    # Human driver parameter distributions.
    drivers:
      # Desired speed as a multiple of the speed limit.
      v0_factor:
        # Mean.
        mean: 1.05
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.05
        # Lower clamp.
        min: 0.9
        # Upper clamp.
        max: 1.2
      # IDM time headway T (s).
      time_headway:
        # Mean.
        mean: 0.7
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.1
        # Lower clamp.
        min: 0.5
        # Upper clamp.
        max: 1.0
      # IDM minimum gap s0 (m).
      s0:
        # Mean.
        mean: 2.0
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.3
        # Lower clamp.
        min: 1.5
        # Upper clamp.
        max: 3.0
      # IDM maximum acceleration a (m/s²).
      a_max:
        # Mean.
        mean: 1.5
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.25
        # Lower clamp.
        min: 0.8
        # Upper clamp.
        max: 2.5
      # IDM comfortable deceleration b (m/s²).
      b_comf:
        # Mean.
        mean: 2.0
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.3
        # Lower clamp.
        min: 1.2
        # Upper clamp.
        max: 3.0
      # IDM exponent δ (same for everyone).
      delta: 4.0
      # Physical braking limit of every human vehicle (m/s², positive).
      b_max: 9.0
      # Vehicle length (m).
      length:
        # Mean.
        mean: 4.75
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.15
        # Lower clamp.
        min: 4.5
        # Upper clamp.
        max: 5.0
      # Vehicle width (m).
      width:
        # Mean.
        mean: 1.85
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.07
        # Lower clamp.
        min: 1.7
        # Upper clamp.
        max: 2.0
      # MOBIL politeness factor p.
      politeness:
        # Mean.
        mean: 0.5
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.15
        # Lower clamp.
        min: 0.0
        # Upper clamp.
        max: 1.0
      # MOBIL switching threshold Δa_th (m/s²).
      lane_change_threshold: 0.3
      # MOBIL safe deceleration b_safe imposed on the new follower (m/s², positive).
      b_safe: 2.0
      # MOBIL keep-right bias a_bias (m/s²; 0 = symmetric).
      keep_right_bias: 0.0
      # Humans start discretionary (MOBIL) lane changes only at or above this speed (m/s).
      min_lane_change_speed: 5.0
      # Minimum time between two lane changes of one driver (s).
      lane_change_cooldown_s: 4.0
      # Duration of the lateral motion of a lane change (s).
      lane_change_duration_s:
        # Mean.
        mean: 3.5
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.5
        # Lower clamp.
        min: 2.5
        # Upper clamp.
        max: 5.0
      # Largest heading of a human lane change (rad): at low speed the lateral motion slows so
      # that the heading stays below it.
      max_lane_change_heading: 0.3
      # Minimum lateral overlap with a lane for a vehicle to count as "in" it (m).
      lane_overlap_min: 0.1
      # Critical lead gap of a merging driver: `critical_gap_min + t·v_own` (t in s).
      critical_lead_time:
        # Mean.
        mean: 0.3
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.15
        # Lower clamp.
        min: 0.05
        # Upper clamp.
        max: 0.8
      # Critical lag gap of a merging driver: `critical_gap_min + t·v_lag` (t in s).
      critical_lag_time:
        # Mean.
        mean: 0.5
        # Standard deviation (0 = every driver gets the mean).
        sd: 0.2
        # Lower clamp.
        min: 0.1
        # Upper clamp.
        max: 1.2
      # Safe deceleration a merging driver may impose on the lag vehicle, and accept for itself
      # behind the lead (m/s², positive).
      merge_b_safe: 3.5
      # Impatience of a ramp driver: over this time after entering the merge zone, the critical
      # gap times shrink linearly to 0 and the accepted deceleration of the lag vehicle (and its
      # own) grows linearly from `merge_b_safe` to `b_max` (s).
      merge_patience_s: 15.0
      # Constant part of the critical gaps (m).
      critical_gap_min: 1.0
      # Near the merge-lane end, a ramp driver brakes once stopping needs this deceleration
      # (m/s²).
      lane_end_brake_decel: 4.5
    # Upstream boundary.
    inflow:
      # Minimum of the shifted-exponential arrival headway (s).
      min_headway_s: 0.6
      # A queued vehicle is inserted once its IDM acceleration at entry would be ≥ −this
      # (m/s²).
      insertion_max_decel: 1.5
      # Leaders farther than this from the entry point are ignored at insertion (m).
      insertion_lookahead: 200.0
      # Speed at which ramp vehicles enter (m/s), capped by their desired speed.
      ramp_entry_speed: 25.0
    # Cooperative behaviour of yielding drivers.
    yielding:
      # Hardest deceleration a yielding driver accepts to open a gap (m/s², positive).
      max_decel: 2.5
      # A merge-lane vehicle is yielded to if its centre is at most this far ahead (m).
      window_ahead: 60.0
      # Extra MOBIL incentive to move from lane 1 to lane 2 when such a vehicle is near (m/s²).
      move_left_bias: 0.5
      # Yielding starts this far upstream of the merge-lane start (m).
      lookback_before_zone: 30.0
      # A yielding driver also gives way to the AV in an adjacent lane once the AV's centre is
      # this far off its lane centre towards the driver's lane (its visible intent; m).
      signal_offset: 0.3
    # The AV.
    ego:
      # Kinematic bicycle geometry (METHOD.md §6).
      bicycle:
        # Distance from the centre of gravity to the front axle (m).
        lf: 1.4
        # Distance from the centre of gravity to the rear axle (m).
        lr: 1.4
        # Overall length (m).
        length: 5.0
        # Overall width (m).
        width: 2.0
      # IDM the humans' MOBIL uses to predict the AV's reaction (METHOD.md §5 values).
      idm:
        # Desired speed v0 (m/s).
        v0: 29.166666666666664
        # Minimum standstill gap s0 (m).
        s0: 2.0
        # Desired time headway T (s).
        time_headway: 1.5
        # Maximum acceleration a (m/s², > 0).
        a_max: 4.73
        # Comfortable deceleration b (m/s², > 0).
        b_comf: 1.7
        # Acceleration exponent δ.
        delta: 4.0
      # Merge: AV start, centre x (m), on the ramp.
      merge_start_x: 520.0
      # Merge: AV initial speed (m/s).
      merge_initial_speed: 20.0
      # Lane change: AV start, centre x (m).
      lane_change_start_x: 400.0
      # Lane change: the AV's lane (the target is the leftmost lane).
      lane_change_lane: 2
      # Lane change: the slower vehicle's desired and initial speed (m/s).
      slow_vehicle_speed: 21.0
      # Lane change: bumper-to-bumper gap from the AV to the slower vehicle (m).
      slow_vehicle_gap: 30.0
      # Human vehicles in the AV's lane this far behind its rear are removed at insertion (m).
      clear_behind: 40.0
      # Human vehicles in the AV's lane this far ahead of the AV (or of the slower vehicle) are
      # removed at insertion (m).
      clear_ahead: 10.0
      # Steering is clamped to ±this (rad), the AV's physical limit.
      max_steer: 0.5
      # Acceleration command is clamped to [−max_brake, max_accel] (m/s²).
      max_accel: 5.0
      # See `max_accel` (m/s², positive).
      max_brake: 9.0
      # The run ends (ego finished) once the AV's centre passes this distance before the road
      # end (m).
      finish_before_end: 100.0
    # Which traffic simulator runs the scenario (`builtin` or `sumo`; see
    # `crate::open_backend`). Allowed: one of builtin | sumo.
    backend: "builtin"
    # How to run SUMO when `backend` is `sumo`.
    sumo:
      # The `sumo` executable; empty = search (`$SUMO_HOME/bin`, the venv's eclipse-sumo wheel,
      # `PATH`).
      sumo_binary: ""
      # The `netconvert` executable (only for regenerating networks); empty = search.
      netconvert_binary: ""
      # Directory of the generated network and route files (relative paths: to the working
      # directory, then to the repository root).
      net_dir: "config/sumo"
      # Seconds a human lane change takes in SUMO (`--lanechange.duration`; 0 = SUMO's
      # instantaneous lane jump, which would look like a teleport to the AV's sensors).
      lane_change_duration_s: 3.0
      # How long to wait for SUMO's TraCI port (s).
      connect_timeout_s: 30.0
    # The AV's decision strategy (`risk`, `gap50`, `gap85`, `ttc`), for the summary and the
    # events (the planner is given the same). Allowed: one of risk | gap50 | gap85 | ttc.
    strategy: "risk"
    # Traffic seed.
    seed: 1
    # Sensor-noise seed.
    sensor_seed: 1
    # What sim_bridge publishes for the AV: `ground-truth` (the exact `Surroundings`, as the
    # in-process runner's default) or `sensors` (raw sensors for the perception node). Allowed:
    # one of ground-truth | sensors.
    perception: "ground-truth"
    # A recorder runs: sim_bridge starts only once it reads every pipeline topic, so the bag
    # holds every message of the run.
    record: false
    # A live_view node runs (launchers' `--live`): sim_bridge starts only once it reads every
    # topic waited for, too (its readers would otherwise stand in for a node's or the recorder's
    # in the counts).
    live: false
    # Lockstep: give up when a step is not answered within this (s, wall clock). Allowed: (0,
    # inf).
    step_timeout_s: 10.0
    # Give up when the other nodes are not discovered within this (s, wall clock). Allowed: (0,
    # inf).
    start_timeout_s: 30.0
    # Lockstep: resend a step's messages when unanswered for this long (s, wall clock). Allowed:
    # (0, inf).
    resend_s: 0.5
    # A node heard on `/diagnostics` and then silent this long (s, wall clock) is reported dead
    # (check `nodes`, ERROR); nodes publish at least once a second. Allowed: (0, inf).
    node_silence_s: 3.0
    # Real time: the newest `/control/command` is applied while stamped at most this long before
    # sim_bridge's clock (s, sim time); older, the AV holds (straight wheels, braking at
    # `hold_decel_mps2`): the drive-by-wire watchdog. Allowed: (0, inf).
    command_timeout_s: 1.0
    # Real time: the hold command's deceleration (m/s², positive; firm, so that an AV left
    # without commands stops within its lane). Allowed: [0.1, 10].
    hold_decel_mps2: 4.0
    # Print a progress line on stdout every this many seconds of sim time (`progress: t=… s,
    # state …, the posteriors of the planner's last risk message`; the launchers show it in
    # place); 0: none. The run summary stays stdout's last line. Allowed: [0, inf).
    progress_s: 1.0
    # The measurements of the run summary (METHOD §9): τ, Δk, Gipps (defaults: the shipped
    # risk configuration's), the end rule and the speed windows.
    monitor:
      # TTC threshold τ of TET/TIT in the merge (s); the risk node's `merge.tau`. Allowed: (0,
      # inf).
      merge_tau_s: 2.0
      # TTC threshold τ of TET/TIT in the lane change (s); the risk node's `lane_change.tau`.
      # Allowed: (0, inf).
      lane_change_tau_s: 3.0
      # Δk of TET/TIT in the merge (s); the risk node's `metrics.merge_step`. Allowed: (0,
      # inf).
      merge_step_s: 0.2
      # Δk of TET/TIT in the lane change (s); the risk node's `metrics.lane_change_step`.
      # Allowed: (0, inf).
      lane_change_step_s: 0.02
      # Gipps safe gap of the lead-gap margin; the risk node's `metrics.gipps`.
      gipps:
        # Reaction time τ, s. Allowed: [0, inf).
        tau: 0.9
        # The AV's maximum deceleration (positive), m/s². Allowed: (0, inf).
        b_av: 4.6
        # The lead vehicle's maximum deceleration (positive), m/s². Allowed: (0, inf).
        b_lead: 4.2
      # The run goes on this long after the maneuver ended (s). Allowed: [0, inf).
      post_maneuver_s: 5.0
      # Length of the "before" and "after" windows of the target-lane speed (s). Allowed: (0,
      # inf).
      speed_window_s: 5.0
      # Target-lane vehicles counted for the speed: this far upstream of the AV (m) ... Allowed:
      # [0, inf).
      speed_zone_behind_m: 200.0
      # ... to this far downstream (m). Allowed: [0, inf).
      speed_zone_ahead_m: 100.0
    # The scene markers (`/scene/road` once, `/scene/markers` at `scene.rate_hz`).
    scene:
      # Rate of `/scene/markers` (Hz, sim time): every `round(1 / (rate_hz · dt))`-th step (at
      # least every step), from the first. Output only: the run is the same at any rate.
      # Allowed: (0, inf).
      rate_hz: 10.0
