# Outcome of one lane-change risk minimisation over (a_AV, t) (METHOD.md section 8).
# "No feasible acceleration" is an outcome (feasible = false), not an error.

# False when this problem was not solved in this cycle (the other fields are then 0/false).
bool evaluated

# True when some (a_AV, t) satisfies every gap constraint (all gaps >= D_min).
bool feasible

# Minimum model risk in [0, 1] at the optimum (0 when not feasible).
float64 risk

# Optimal AV acceleration a_AV [m/s^2], within [-4.6, 4].
float64 accel_mps2

# Optimal horizon t [s]: t_adj / t_back in [0, 3], t_LC in [0, 1.5].
float64 horizon_s

# True when feasible and risk <= the acceptance threshold.
bool acceptable
