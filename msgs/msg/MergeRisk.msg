# Merge crash risk of one decision cycle: both sides of the target-lane gap, their inputs,
# priors, likelihoods and posteriors, and the risk-based merge decision (METHOD.md 1-4).
# Published by risk_assessment on /risk/merge every cycle.

# header.stamp: time of the perception data the risk was computed from.
std_msgs/Header header

# Risk with respect to the lead vehicle (target lane, downstream of the AV).
SideRisk lead

# Risk with respect to the lag vehicle (target lane, upstream of the AV).
SideRisk lag

# Risk threshold on the posteriors (0.5 in the dissertation).
float64 threshold

# True when lead.posterior < threshold and lag.posterior < threshold.
bool safe_to_merge

# Risk status (Eq. 3-5): true when the lead or the lag side is in conflict.
bool risk_status

# Decision-cycle counter of the risk node (starts at 0).
uint32 cycle
