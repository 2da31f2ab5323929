# Lane-change risk and decision of one decision cycle (METHOD.md section 8): the two-stage
# minimisation of the t1 (gap selection) and t2 (maneuvering) logistic risk models.
# Published by risk_assessment every decision cycle.

std_msgs/Header header

# Stage of the lane change this cycle evaluated.
uint8 STAGE_IDLE=0                      # no lane change requested
uint8 STAGE_GAP_SELECTION_DOWNSTREAM=1  # stage 1a: gap between vehicle 1 (lag) and 3 (lead)
uint8 STAGE_GAP_SELECTION_UPSTREAM=2    # stage 1b: gap between vehicle 2 and vehicle 1
uint8 STAGE_MANEUVERING=3               # stage 2: from t1 until the lane marking is crossed
uint8 stage

# Stage 1a result (t1 model, downstream gap).
RiskOptimum downstream
# Stage 1b result (t1 model, upstream gap); evaluated only if downstream is not acceptable.
RiskOptimum upstream
# Stage 2 result (t2 model).
RiskOptimum maneuver

# Summary of the stage above: t1-model risk of the gap in use (the smallest acceptable one,
# else the smallest evaluated one; 0 if none), and the t2-model risk (0 when not evaluated).
float64 t1_risk
float64 t2_risk

# Optimal AV acceleration [m/s^2] and horizon [s] of the stage in use.
float64 optimal_accel_mps2
float64 optimal_horizon_s

# Whether the stage in use has a feasible / an acceptable optimum.
bool feasible
bool acceptable

# Acceptance threshold on the risk (0.40 in 4.2.2).
float64 threshold

# Gap the AV is heading for.
uint8 GAP_NONE=0
uint8 GAP_DOWNSTREAM=1
uint8 GAP_UPSTREAM=2
uint8 selected_gap

# TTC to the lead (vehicle 3) and lag (vehicle 1) vehicles in the target lane [s];
# +inf when they never meet or no vehicle is there (the *_finite flag is then false).
float64 ttc_lead_s
bool ttc_lead_finite
float64 ttc_lag_s
bool ttc_lag_finite
# TTC threshold [s] (3 s for lane changing).
float64 ttc_threshold_s

# Risk status (Eq. 3-19): true when any of lead, lag, front, following is in conflict.
bool risk_status

# What the AV should do.
uint8 DECISION_KEEP=0             # no acceptable gap: keep the IDM speed until next cycle
uint8 DECISION_ADJUST=1           # apply optimal_accel_mps2 to reach the selected gap
uint8 DECISION_START_MANEUVER=2   # gap acceptable and both TTC > threshold: start t1
uint8 DECISION_MANEUVER=3         # maneuvering: apply optimal_accel_mps2
uint8 DECISION_COMPLETE=4         # the AV is in the target lane
uint8 decision
