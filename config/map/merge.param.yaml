# The merge scenario's road (riskmerge_map::MapConfig::merge), read by sim_bridge,
# perception and the controller. Units: m, m/s. Generated from the Rust constructors (the one source):
#   cargo run -p riskmerge_map --example write_map_params
# (tests/shipped.rs checks this file equals them).
/**:
  ros__parameters:
    map:
      lane_width_m: 3.7
      lowest_lane: 0
      highest_lane: 3
      length_m: 1400.0
      ramp_start_x_m: 450.0
      merge_start_x_m: 600.0
      merge_end_x_m: 725.0
      speed_limit_mps: 29.166666666666664
