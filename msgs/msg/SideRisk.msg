# Crash risk on one side of a merge (the lead or the lag vehicle in the target lane), with
# every input the models used (METHOD.md sections 1-4). Units: SI (m, s, m/s, m/s^2).

# Which side this is.
uint8 SIDE_LEAD=0
uint8 SIDE_LAG=1
uint8 side

# False when no vehicle was detected on this side (nothing in radar range). Then the side
# has no conflict, posterior is 0 (METHOD.md section 4 [choice]), and the gap/other-vehicle
# inputs below are 0 and were not used.
bool vehicle_seen

# Perception track id of the vehicle (0 when vehicle_seen is false).
uint32 track_id

# Bumper-to-bumper gap between the AV and the vehicle [m]; negative means overlap.
float64 gap_m

# --- Inputs of the prior model (logistic regression, METHOD.md section 2) ---
# Speed_Merge: AV speed [m/s].
float64 av_speed_mps
# Acce_Merge: AV acceleration [m/s^2].
float64 av_accel_mps2
# Speed_lead / Speed_lag: speed of the vehicle on this side [m/s].
float64 other_speed_mps
# Acce_lead / Acce_lag: acceleration of the vehicle on this side [m/s^2].
float64 other_accel_mps2
# Remaining_Distance: from the AV to the end of the merging lane [m].
float64 remaining_distance_m
# speed_dif = Speed_lag - Speed_Merge [m/s]; used by the lag model only (0 on the lead side).
float64 speed_dif_mps

# --- Bayesian update (METHOD.md sections 3-4) ---
# Prior probability of a conflict, from the logistic model, in [0, 1].
float64 prior
# Likelihood of the measured gap given risk status 1: F(gap + 0.5) - F(gap - 0.5).
float64 lik_risky
# Likelihood of the measured gap given risk status 0.
float64 lik_safe
# Posterior probability of a conflict given the gap, in [0, 1].
float64 posterior

# How the posterior was obtained.
uint8 POSTERIOR_BAYES=0              # Bayes' theorem with non-zero likelihoods
uint8 POSTERIOR_BOTH_ZERO_OVERLAP=1  # both likelihoods 0 and gap < 0: posterior = 1
uint8 POSTERIOR_BOTH_ZERO_PRIOR=2    # both likelihoods 0 and gap >= 0: posterior = prior
uint8 POSTERIOR_NO_VEHICLE=3         # vehicle_seen is false: posterior = 0
uint8 posterior_rule

# --- Time to collision (METHOD.md section 1) ---
# TTC between the AV and the vehicle [s]; +inf when they never meet (ttc_finite false).
float64 ttc_s
# False when the vehicles never meet on the current speeds and accelerations.
bool ttc_finite
# Conflict threshold tau [s] (2 s for merging).
float64 ttc_threshold_s
# Conflict indicator: TTC <= ttc_threshold_s.
bool conflict
