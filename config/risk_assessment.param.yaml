# Parameters `risk_assessment` (riskmerge_risk_assessment::config::RiskConfig), generated from
# RiskConfig::default(). Do not edit: change the Rust default or doc comment and regenerate (a
# test fails when this file differs):
#   cargo run --quiet -- params gen
# Every parameter of the risk models.
risk_assessment:
  ros__parameters:
    # Merging: priors, threshold, τ.
    merge:
      # A side is safe when its posterior is below this. Allowed: [0, 1].
      threshold: 0.5
      # TTC threshold of a conflict, s. Allowed: (0, inf).
      tau: 2.0
      # Lead prior model.
      lead:
        # Intercept. Allowed: finite.
        intercept: 1.349326
        # Per m/s² of `Acce_Merge`. Allowed: finite.
        acce_merge: -0.443147
        # Per m of `Remaining_Distance`. Allowed: finite.
        remaining_distance: 0.051307
        # Per m/s of `Speed_lead`. Allowed: finite.
        speed_lead: -0.634264
        # Per m/s² of `Acce_lead`. Allowed: finite.
        acce_lead: -0.496883
        # Per m of `Gap_lead`. Allowed: finite.
        gap_lead: -0.574225
      # Lag prior model.
      lag:
        # Intercept. Allowed: finite.
        intercept: -1.375914
        # Per m/s of `Speed_Merge`. Allowed: finite.
        speed_merge: 0.357079
        # Per m/s² of `Acce_Merge`. Allowed: finite.
        acce_merge: -4.083407
        # Per m/s² of `Acce_lag`. Allowed: finite.
        acce_lag: 4.716775
        # Per m of `Remaining_Distance`. Allowed: finite.
        remaining_distance: 0.03088
        # Per m/s of `speed_dif = Speed_lag − Speed_Merge`. Allowed: finite.
        speed_dif: 5.674505
        # Per m of `Gap_lag`. Allowed: finite.
        gap_lag: -3.256164
    # Gap likelihoods.
    likelihood:
      # Δa, m. Allowed: (0, inf).
      delta_gap: 0.5
      # Lead side: L1 and L0.
      lead:
        # Gap given risk status 1 (L1).
        risky:
          # Allowed: one of weibull | gamma | uniform | lognormal | normal.
          family: "uniform"
          # Lower end, m. Allowed: finite.
          min: -4.997
          # Upper end (> min), m. Allowed: (-4.997, inf).
          max: 52.1
        # Gap given risk status 0 (L0).
        safe:
          # Allowed: one of weibull | gamma | uniform | lognormal | normal.
          family: "weibull"
          # Shape k > 0. Allowed: (0, inf).
          shape: 1.61
          # Scale λ > 0, m. Allowed: (0, inf).
          scale: 49.766
      # Lag side: L1 and L0.
      lag:
        # Gap given risk status 1 (L1).
        risky:
          # Allowed: one of weibull | gamma | uniform | lognormal | normal.
          family: "weibull"
          # Shape k > 0. Allowed: (0, inf).
          shape: 1.178
          # Scale λ > 0, m. Allowed: (0, inf).
          scale: 15.061
        # Gap given risk status 0 (L0).
        safe:
          # Allowed: one of weibull | gamma | uniform | lognormal | normal.
          family: "gamma"
          # Shape > 0. Allowed: (0, inf).
          shape: 3.821
          # Rate > 0, 1/m. Allowed: (0, inf).
          rate: 0.067
    # Lane changing: t1/t2 models, threshold, τ.
    lane_change:
      # TTC threshold of a conflict, s (τ of the lane change's TET/TIT). The acceptance
      # threshold on the risks is the planner's `lane_change.risk_threshold`. Allowed: (0, inf).
      tau: 3.0
      # Gap-selection model.
      t1:
        # Intercept. Allowed: finite.
        intercept: 2.24392
        # Per m/s of the lane-changing vehicle's (the AV's) speed. Allowed: finite.
        speed_lc_veh: 0.23483
        # Per m/s of the front vehicle's speed (current lane). Allowed: finite.
        speed_front: -0.18844
        # Per m/s of the lead vehicle's speed (target lane). Allowed: finite.
        speed_lead: -0.13023
      # Maneuvering model.
      t2:
        # Intercept. Allowed: finite.
        intercept: 0.780909
        # Per m/s of the lead vehicle's speed (target lane). Allowed: finite.
        speed_lead: -0.002122
        # Per m/s² of the lag vehicle's acceleration. Allowed: finite.
        acce_lag: 0.130804
        # Per m of the lag gap. Allowed: finite.
        gap_lag: -0.061061
    # TTC numerics.
    ttc:
      # |relative acceleration| below this is zero, m/s². Allowed: [0, inf).
      accel_epsilon: 1.0e-9
    # Evaluation metrics.
    metrics:
      # Gipps safe gap.
      gipps:
        # Reaction time τ, s. Allowed: [0, inf).
        tau: 0.9
        # The AV's maximum deceleration (positive), m/s². Allowed: (0, inf).
        b_av: 4.6
        # The lead vehicle's maximum deceleration (positive), m/s². Allowed: (0, inf).
        b_lead: 4.2
      # Δk of TET/TIT when merging, s. Allowed: (0, inf).
      merge_step: 0.2
      # Δk of TET/TIT when changing lanes, s. Allowed: (0, inf).
      lane_change_step: 0.02
