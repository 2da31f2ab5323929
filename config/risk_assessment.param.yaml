# Parameters of the risk_assessment node (crate riskmerge_risk_assessment, struct RiskConfig).
# These are the shipped defaults: the values of METHOD.md (Jin 2021). RiskConfig::default()
# is parsed from this file, so defaults are written only here. SI units throughout.
# A distribution is a group with a `family` key (weibull: shape, scale | gamma: shape, rate
# | uniform: min, max | lognormal: mu, sigma | normal: mean, std_dev); a later file or
# -p override that sets `family` replaces the whole group.
risk_assessment:
  ros__parameters:
    merge:
      threshold: 0.5          # probability: a side is safe when its posterior is below this (4.1.2)
      tau: 2.0                # s: TTC threshold of a conflict when merging (Eq. 3-1)
      lead:                   # prior model, conflict with the lead vehicle (Appendix C)
        intercept: 1.349326
        acce_merge: -0.443147          # per m/s², AV acceleration
        remaining_distance: 0.051307   # per m, distance to the end of the merge lane
        speed_lead: -0.634264          # per m/s
        acce_lead: -0.496883           # per m/s²
        gap_lead: -0.574225            # per m
      lag:                    # prior model, conflict with the lag vehicle (Appendix C)
        intercept: -1.375914
        speed_merge: 0.357079          # per m/s, AV speed
        acce_merge: -4.083407          # per m/s²
        acce_lag: 4.716775             # per m/s²
        remaining_distance: 0.030880   # per m
        speed_dif: 5.674505            # per m/s, speed_dif = speed_lag - speed_merge
        gap_lag: -3.256164             # per m
    likelihood:
      delta_gap: 0.5          # m: half-width Δa of the gap interval, L = F(a+Δa) - F(a-Δa) (Eq. 3-8)
      lead:
        risky:                # lead gap given risk status 1 (Table 3.3), m
          family: uniform
          min: -4.997
          max: 52.100
        safe:                 # lead gap given risk status 0, m
          family: weibull
          shape: 1.610
          scale: 49.766
      lag:
        risky:                # lag gap given risk status 1, m
          family: weibull
          shape: 1.178
          scale: 15.061
        safe:                 # lag gap given risk status 0; rate in 1/m
          family: gamma
          shape: 3.821
          rate: 0.067
    lane_change:              # the acceptance threshold (0.40, 4.2.2) is the planner's
                              #   lane_change.risk_threshold (config/planner.param.yaml)
      tau: 3.0                # s: TTC threshold of a conflict when changing lanes (Eq. 3-18)
      t1:                     # gap-selection model (Appendix D)
        intercept: 2.24392
        speed_lc_veh: 0.23483          # per m/s, AV speed
        speed_front: -0.18844          # per m/s, front vehicle (current lane)
        speed_lead: -0.13023           # per m/s, lead vehicle (target lane)
      t2:                     # maneuvering model (Appendix D)
        intercept: 0.780909
        speed_lead: -0.002122          # per m/s
        acce_lag: 0.130804             # per m/s²
        gap_lag: -0.061061             # per m
    ttc:
      accel_epsilon: 1.0e-9   # m/s²: |relative acceleration| below this is treated as 0
    metrics:
      gipps:                  # minimum safe gap to the lead vehicle (Eq. 4-1)
        tau: 0.9              # s, reaction time
        b_av: 4.6             # m/s², AV maximum deceleration
        b_lead: 4.2           # m/s², lead vehicle maximum deceleration
      merge_step: 0.2         # s: Δk of TET/TIT when merging (τ = merge.tau)
      lane_change_step: 0.02  # s: Δk of TET/TIT when changing lanes (τ = lane_change.tau)
