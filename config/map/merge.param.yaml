# Parameters `/**` (riskmerge_map::MapConfig), generated from MapConfig::merge(). Do not edit:
# change the Rust default or doc comment and regenerate (a test fails when this file differs):
#   cargo run --quiet -- params gen
# The road: lanes `lowest_lane..=highest_lane`, each `lane_width_m` wide, over `x ∈ [0,
# length_m]`; with a merge lane (lane 0), lane 0 exists only for `x ∈ [ramp_start_x_m,
# merge_end_x_m]` and vehicles may leave it for lane 1 from `merge_start_x_m` on;
# `merge_end_x_m` is a hard end.
/**:
  ros__parameters:
    # The road: lanes `lowest_lane..=highest_lane`, each `lane_width_m` wide, over `x ∈ [0,
    # length_m]`; with a merge lane (lane 0), lane 0 exists only for `x ∈ [ramp_start_x_m,
    # merge_end_x_m]` and vehicles may leave it for lane 1 from `merge_start_x_m` on;
    # `merge_end_x_m` is a hard end.
    map:
      # Lane width (m). Allowed: [2, 6].
      lane_width_m: 3.7
      # Lowest (rightmost) lane index: 0 with a merge lane, 1 without. Allowed: 0 (with a merge
      # lane) or 1; 0 exactly when the merge-lane positions are set (lane 0 is the merge lane).
      lowest_lane: 0
      # Highest (leftmost) lane index. Allowed: above lowest_lane (at least two lanes), at most
      # 15.
      highest_lane: 3
      # Freeway length (m); vehicles leave the road beyond it. Allowed: [100, 100000].
      length_m: 1400.0
      # Where the on-ramp (lane 0, separated from lane 1 by the gore) begins (m); absent without
      # a merge lane. Allowed: [0, 1400].
      ramp_start_x_m: 450.0
      # Where the merge (acceleration) lane begins: lane changes 0 → 1 allowed from here (m);
      # absent without a merge lane. Allowed: [0, 1400]; at or after ramp_start_x_m.
      merge_start_x_m: 600.0
      # The merge lane's hard end (m); absent without a merge lane. Allowed: all three
      # merge-lane positions set, or none; [0, 1400]; after merge_start_x_m.
      merge_end_x_m: 725.0
      # Speed limit (m/s). Allowed: [1, 70].
      speed_limit_mps: 29.166666666666664
