# sim_bridge scenario parameters (riskmerge_sim_bridge::ScenarioConfig). Units: SI (m, s, m/s,
# m/s², rad); demands in veh/h. Generated from the Rust defaults, the one source:
#   cargo run -p riskmerge_sim_bridge --example write_params > config/sim_bridge.param.yaml
# (tests/params_file.rs checks this file equals them). Optional, absent here:
# demand_veh_h_per_lane overrides the condition's demand (veh/h/lane). The road itself (lanes,
# lane width, merge lane, length, speed limit) is the map, config/map/<scenario>.param.yaml
# (`map.*`, read by sim_bridge, perception and the controller).
sim_bridge:
  ros__parameters:
    kind: "merge"
    condition: "near-congested"
    ramp_demand_veh_h: 300.0
    yielding_share: 0.5
    warm_up_s: 120.0
    max_run_s: 120.0
    dt: 0.02
    decision_interval_s: 0.2
    insert_ego: true
    road:
      merge:
        detectors_x: [400.0, 1000.0]
      lane_change:
        detectors_x: [300.0, 1500.0]
    drivers:
      v0_factor:
        mean: 1.05
        sd: 0.05
        min: 0.9
        max: 1.2
      time_headway:
        mean: 0.7
        sd: 0.1
        min: 0.5
        max: 1.0
      s0:
        mean: 2.0
        sd: 0.3
        min: 1.5
        max: 3.0
      a_max:
        mean: 1.5
        sd: 0.25
        min: 0.8
        max: 2.5
      b_comf:
        mean: 2.0
        sd: 0.3
        min: 1.2
        max: 3.0
      delta: 4.0
      b_max: 9.0
      length:
        mean: 4.75
        sd: 0.15
        min: 4.5
        max: 5.0
      width:
        mean: 1.85
        sd: 0.07
        min: 1.7
        max: 2.0
      politeness:
        mean: 0.5
        sd: 0.15
        min: 0.0
        max: 1.0
      lane_change_threshold: 0.3
      b_safe: 2.0
      keep_right_bias: 0.0
      min_lane_change_speed: 5.0
      lane_change_cooldown_s: 4.0
      lane_change_duration_s:
        mean: 3.5
        sd: 0.5
        min: 2.5
        max: 5.0
      max_lane_change_heading: 0.3
      lane_overlap_min: 0.1
      critical_lead_time:
        mean: 0.3
        sd: 0.15
        min: 0.05
        max: 0.8
      critical_lag_time:
        mean: 0.5
        sd: 0.2
        min: 0.1
        max: 1.2
      merge_b_safe: 3.5
      merge_patience_s: 15.0
      critical_gap_min: 1.0
      lane_end_brake_decel: 4.5
    inflow:
      min_headway_s: 0.6
      insertion_max_decel: 1.5
      insertion_lookahead: 200.0
      ramp_entry_speed: 25.0
    yielding:
      max_decel: 2.5
      window_ahead: 60.0
      move_left_bias: 0.5
      lookback_before_zone: 30.0
      signal_offset: 0.3
    ego:
      bicycle:
        lf: 1.4
        lr: 1.4
        length: 5.0
        width: 2.0
      idm:
        v0: 29.166666666666664
        s0: 2.0
        time_headway: 1.5
        a_max: 4.73
        b_comf: 1.7
        delta: 4.0
      merge_start_x: 520.0
      merge_initial_speed: 20.0
      lane_change_start_x: 400.0
      lane_change_lane: 2
      slow_vehicle_speed: 21.0
      slow_vehicle_gap: 30.0
      clear_behind: 40.0
      clear_ahead: 10.0
      max_steer: 0.5
      max_accel: 5.0
      max_brake: 9.0
      finish_before_end: 100.0
    backend: "builtin"
    sumo:
      sumo_binary: ""
      netconvert_binary: ""
      net_dir: "config/sumo"
      lane_change_duration_s: 3.0
      connect_timeout_s: 30.0
