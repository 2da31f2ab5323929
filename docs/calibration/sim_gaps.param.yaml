# likelihood.lead/lag: gap distributions refitted by `riskmerge fit gaps`.
risk_assessment:
  ros__parameters:
    merge:
      threshold: 0.5
      tau: 2.0
      lead:
        intercept: 1.349326
        acce_merge: -0.443147
        remaining_distance: 0.051307
        speed_lead: -0.634264
        acce_lead: -0.496883
        gap_lead: -0.574225
      lag:
        intercept: -1.375914
        speed_merge: 0.357079
        acce_merge: -4.083407
        acce_lag: 4.716775
        remaining_distance: 0.03088
        speed_dif: 5.674505
        gap_lag: -3.256164
    likelihood:
      delta_gap: 0.5
      lead:
        risky:
          family: "normal"
          mean: 4.1767131920032545
          std_dev: 14.04590568631132
        safe:
          family: "lognormal"
          mu: 2.4678968906611582
          sigma: 1.0943264047845784
      lag:
        risky:
          family: "normal"
          mean: 3.783438586715738
          std_dev: 11.692230210923704
        safe:
          family: "lognormal"
          mu: 2.1668308607888154
          sigma: 1.3012234362318615
    lane_change:
      threshold: 0.4
      tau: 3.0
      t1:
        intercept: 2.24392
        speed_lc_veh: 0.23483
        speed_front: -0.18844
        speed_lead: -0.13023
      t2:
        intercept: 0.780909
        speed_lead: -0.002122
        acce_lag: 0.130804
        gap_lag: -0.061061
    ttc:
      accel_epsilon: 1.0e-9
    metrics:
      gipps:
        tau: 0.9
        b_av: 4.6
        b_lead: 4.2
      merge_step: 0.2
      lane_change_step: 0.02
