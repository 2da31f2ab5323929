//! The kinematic feasibility gate of the merge (**[choice]**, not in METHOD.md).
//!
//! METHOD.md §7 starts State 3 as soon as the strategy says "safe". The lead prior of §2 has
//! no term for the AV's own speed or the closing speed, so on our free on-ramp the risk rule
//! accepts lead gaps the AV cannot stop in (it arrives at 15–22 m/s behind a lead at 5–10
//! m/s), and at the lane end it accepts merges with less lane left than the turn needs (the
//! traces are in `docs/experiments/README.md`). A planning stack would not start a maneuver
//! that is physically impossible whatever the crash-risk model says, so every strategy's
//! "safe" (risk, gap50, gap85 alike) passes through this gate when it is enabled:
//!
//! - **lead**: when the AV is faster than the lead, it must be able to cancel the closing
//!   speed `w = v_AV − v_lead` with at most `max_decel_mps2` while the lead keeps its current
//!   deceleration (accelerating leads are not counted on): `w² / (2·(b + min(a_lead, 0)))
//!   ≤ gap_lead − min_gap_m`; and `gap_lead ≥ min_gap_m` in any case;
//! - **lag**: the same for the lag vehicle closing on the AV (`w = v_lag − v_AV`, the AV's
//!   current deceleration counted), with the lag driver braking at most `max_decel_mps2`;
//! - **lane**: at least `min_lane_left_m` of free merge lane ahead of the AV's front bumper:
//!   to the lane end, and to where the vehicle ahead in the merge lane would stand if it
//!   braked at `max_decel_mps2` now (`gap + v² / (2·b)`). The kinematic bicycle moves
//!   sideways only while it rolls forwards, so a merge from behind a stopped car is not one.
//!
//! - **beyond the roles** (also **[choice]**): the lead check applies to `far_lead` and the
//!   lag check to `far_lag`, the vehicles in the lane beyond the target lane, which may move
//!   into the target lane while the AV does (neither sees the other's move coming); and when
//!   no lag is seen but perception sees the target lane only `lag_view_m` upstream of the
//!   AV (radar range, or a tracked vehicle hiding the lane), the lag check applies to a
//!   vehicle hidden just beyond that, at the lead's speed or `hidden_lag_speed_mps` without
//!   a lead.
//!
//! The shipped values are METHOD.md §8's own bounds (a_AV ≥ −4.6 m/s², D_min = 2 m) and
//! the S-curve length at the MPC's steering bound (`config/planner.param.yaml`). A side
//! with no vehicle seen passes (the lag side only if perception reports no view limit, or
//! sees far enough). Inputs are assumed validated (finite) by the FSM.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::config::FeasibilityConfig;
use crate::inputs::{EgoState, Neighbour, SurroundingsView};

/// Why a merge is not feasible now.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Infeasible {
    /// Less free merge lane ahead of the front bumper than the turn needs (to the lane end,
    /// or to where the vehicle ahead would stop).
    LaneLeft {
        /// Free lane left (m).
        left_m: f64,
        /// Lane needed (m).
        need_m: f64,
    },
    /// The AV could not stop closing on the lead within the gap.
    Lead {
        /// Lead gap (m).
        gap_m: f64,
        /// Gap needed (m): stopping distance plus `min_gap_m`.
        need_m: f64,
    },
    /// The lag vehicle could not stop closing on the AV within the gap.
    Lag {
        /// Lag gap (m).
        gap_m: f64,
        /// Gap needed (m).
        need_m: f64,
    },
    /// The AV could not stop closing on the vehicle ahead in the lane beyond the target lane.
    FarLead {
        /// Its gap (m).
        gap_m: f64,
        /// Gap needed (m).
        need_m: f64,
    },
    /// The vehicle behind in the lane beyond the target lane could not stop closing on the AV.
    FarLag {
        /// Its gap (m).
        gap_m: f64,
        /// Gap needed (m).
        need_m: f64,
    },
    /// No lag is seen, but perception sees too little of the target lane upstream to know
    /// that a vehicle hidden there could stop.
    HiddenLag {
        /// How far upstream perception sees (m).
        view_m: f64,
        /// View needed (m).
        need_m: f64,
    },
}

impl fmt::Display for Infeasible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Infeasible::LaneLeft { left_m, need_m } => {
                write!(
                    f,
                    "only {left_m:.1} m of free merge lane left (< {need_m} m)"
                )
            }
            Infeasible::Lead { gap_m, need_m } => {
                write!(
                    f,
                    "lead gap {gap_m:.1} m < {need_m:.1} m needed to stop closing"
                )
            }
            Infeasible::Lag { gap_m, need_m } => {
                write!(
                    f,
                    "lag gap {gap_m:.1} m < {need_m:.1} m needed to stop closing"
                )
            }
            Infeasible::FarLead { gap_m, need_m } => write!(
                f,
                "gap to the lead beyond the target lane {gap_m:.1} m < {need_m:.1} m needed"
            ),
            Infeasible::FarLag { gap_m, need_m } => write!(
                f,
                "gap to the lag beyond the target lane {gap_m:.1} m < {need_m:.1} m needed"
            ),
            Infeasible::HiddenLag { view_m, need_m } => write!(
                f,
                "target lane seen only {view_m:.1} m upstream (< {need_m:.1} m needed)"
            ),
        }
    }
}

/// Why a merge is not feasible now, or `None` when it is.
pub fn infeasibility(
    ego: &EgoState,
    around: &SurroundingsView,
    cfg: &FeasibilityConfig,
) -> Option<Infeasible> {
    // Free lane ahead for the turn: to the lane end, and to where the vehicle ahead in the
    // merge lane would stand if it braked at the bound now.
    let front_room = around
        .front
        .map(|f| f.gap_m + f.speed_mps.max(0.0).powi(2) / (2.0 * cfg.max_decel_mps2));
    let room = match (ego.merge_end_distance_m, front_room) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    if let Some(left_m) = room
        && left_m < cfg.min_lane_left_m
    {
        return Some(Infeasible::LaneLeft {
            left_m,
            need_m: cfg.min_lane_left_m,
        });
    }
    let lead_need = |lead: &Neighbour| {
        cfg.min_gap_m + stopping_need(ego.speed_mps - lead.speed_mps, lead.accel_mps2, cfg)
    };
    let lag_need = |lag_speed: f64| {
        cfg.min_gap_m + stopping_need(lag_speed - ego.speed_mps, ego.accel_mps2, cfg)
    };
    let h = &around.hazards;
    if let Some(lead) = &around.lead {
        let need_m = lead_need(lead);
        if lead.gap_m < need_m {
            return Some(Infeasible::Lead {
                gap_m: lead.gap_m,
                need_m,
            });
        }
    }
    if let Some(lag) = &around.lag {
        let need_m = lag_need(lag.speed_mps);
        if lag.gap_m < need_m {
            return Some(Infeasible::Lag {
                gap_m: lag.gap_m,
                need_m,
            });
        }
    } else if let Some(view_m) = h.lag_view_m {
        let speed = around
            .lead
            .map_or(cfg.hidden_lag_speed_mps, |l| l.speed_mps.max(0.0));
        let need_m = lag_need(speed);
        if view_m < need_m {
            return Some(Infeasible::HiddenLag { view_m, need_m });
        }
    }
    if let Some(far) = &h.far_lead {
        let need_m = lead_need(far);
        if far.gap_m < need_m {
            return Some(Infeasible::FarLead {
                gap_m: far.gap_m,
                need_m,
            });
        }
    }
    if let Some(far) = &h.far_lag {
        let need_m = lag_need(far.speed_mps);
        if far.gap_m < need_m {
            return Some(Infeasible::FarLag {
                gap_m: far.gap_m,
                need_m,
            });
        }
    }
    None
}

/// Distance the follower needs to cancel closing speed `closing` (m/s) braking at
/// `cfg.max_decel_mps2` while its leader accelerates at `leader_accel` (only braking
/// counts); 0 when not closing, infinite when the leader brakes at least that hard.
fn stopping_need(closing: f64, leader_accel: f64, cfg: &FeasibilityConfig) -> f64 {
    let relative = cfg.max_decel_mps2 + leader_accel.min(0.0);
    if closing <= 0.0 {
        0.0
    } else if relative <= 0.0 {
        f64::INFINITY
    } else {
        closing * closing / (2.0 * relative)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inputs::Hazards;

    const CFG: FeasibilityConfig = FeasibilityConfig {
        enabled: true,
        max_decel_mps2: 4.0,
        min_gap_m: 2.0,
        min_lane_left_m: 11.0,
        hidden_lag_speed_mps: 30.0,
    };

    fn ego(speed: f64, accel: f64, left: Option<f64>) -> EgoState {
        EgoState {
            lane: 0,
            lateral_offset_m: 0.0,
            heading_rad: 0.0,
            speed_mps: speed,
            accel_mps2: accel,
            length_m: 5.0,
            merge_end_distance_m: left,
        }
    }

    fn n(gap_m: f64, speed_mps: f64, accel_mps2: f64) -> Neighbour {
        Neighbour {
            gap_m,
            speed_mps,
            accel_mps2,
            length_m: 5.0,
        }
    }

    fn around(lead: Option<Neighbour>, lag: Option<Neighbour>) -> SurroundingsView {
        SurroundingsView {
            lead,
            lag,
            ..SurroundingsView::default()
        }
    }

    #[test]
    fn lead_closing_speed_against_hand_values() {
        // closing 8 m/s at 4 m/s²: 64 / 8 = 8 m, plus 2 m => needs a 10 m gap.
        let e = ego(20.0, 0.0, Some(60.0));
        assert_eq!(
            infeasibility(&e, &around(Some(n(10.0, 12.0, 0.0)), None), &CFG),
            None
        );
        let r = infeasibility(&e, &around(Some(n(9.99, 12.0, 0.0)), None), &CFG).unwrap();
        assert_eq!(
            r,
            Infeasible::Lead {
                gap_m: 9.99,
                need_m: 10.0
            }
        );
        assert!(r.to_string().starts_with("lead gap 10.0 m < 10.0 m"), "{r}");
        // lead braking at 2 m/s²: relative 2 m/s² => 16 m + 2 m.
        assert!(infeasibility(&e, &around(Some(n(17.9, 12.0, -2.0)), None), &CFG).is_some());
        assert!(infeasibility(&e, &around(Some(n(18.0, 12.0, -2.0)), None), &CFG).is_none());
        // an accelerating lead is not counted on.
        assert!(infeasibility(&e, &around(Some(n(9.0, 12.0, 3.0)), None), &CFG).is_some());
        // lead braking harder than the bound while the AV closes: never feasible.
        assert!(infeasibility(&e, &around(Some(n(500.0, 19.0, -4.0)), None), &CFG).is_some());
        // not closing: only the minimum gap matters.
        assert!(infeasibility(&e, &around(Some(n(2.0, 25.0, -9.0)), None), &CFG).is_none());
        assert!(infeasibility(&e, &around(Some(n(1.9, 25.0, 0.0)), None), &CFG).is_some());
    }

    #[test]
    fn lag_closing_speed_counts_the_av_braking() {
        // lag 6 m/s faster, AV steady: 36 / 8 = 4.5 m + 2 m.
        let e = ego(10.0, 0.0, Some(60.0));
        assert!(infeasibility(&e, &around(None, Some(n(6.5, 16.0, 0.0))), &CFG).is_none());
        let r = infeasibility(&e, &around(None, Some(n(6.4, 16.0, 0.0))), &CFG).unwrap();
        assert!(
            matches!(r, Infeasible::Lag { need_m, .. } if need_m == 6.5),
            "{r}"
        );
        // AV braking at 1 m/s²: relative 3 m/s² => 6 m + 2 m.
        let b = ego(10.0, -1.0, Some(60.0));
        assert!(infeasibility(&b, &around(None, Some(n(7.9, 16.0, 0.0))), &CFG).is_some());
        assert!(infeasibility(&b, &around(None, Some(n(8.0, 16.0, 0.0))), &CFG).is_none());
        // side by side (negative gap) is never feasible.
        assert!(infeasibility(&e, &around(None, Some(n(-1.0, 5.0, 0.0))), &CFG).is_some());
    }

    #[test]
    fn far_lane_vehicles_are_checked_like_lead_and_lag() {
        let e = ego(20.0, 0.0, Some(60.0));
        let far = |far_lead, far_lag| SurroundingsView {
            hazards: Hazards {
                far_lead,
                far_lag,
                lag_view_m: None,
            },
            ..SurroundingsView::default()
        };
        // Beyond the target lane, 8 m/s slower ahead: needs 10 m, as a lead would.
        assert!(infeasibility(&e, &far(Some(n(10.0, 12.0, 0.0)), None), &CFG).is_none());
        let r = infeasibility(&e, &far(Some(n(9.9, 12.0, 0.0)), None), &CFG).unwrap();
        assert!(
            matches!(r, Infeasible::FarLead { need_m, .. } if need_m == 10.0),
            "{r}"
        );
        // Beside the AV (overlapping) in the far lane: never.
        let r = infeasibility(&e, &far(None, Some(n(-3.0, 20.0, 0.0))), &CFG).unwrap();
        assert!(r.to_string().contains("beyond the target lane"), "{r}");
        // 6 m/s faster behind: 36 / 8 + 2 = 6.5 m.
        assert!(infeasibility(&e, &far(None, Some(n(6.5, 26.0, 0.0))), &CFG).is_none());
        assert!(infeasibility(&e, &far(None, Some(n(6.4, 26.0, 0.0))), &CFG).is_some());
    }

    #[test]
    fn a_hidden_lag_is_assumed_beyond_the_view() {
        // AV stopped; lane seen 30 m upstream; the lead drives at 12 m/s: a hidden vehicle at
        // 12 m/s needs 144 / 8 + 2 = 20 m.
        let e = ego(0.0, 0.0, Some(60.0));
        let view = |lag_view_m, lead, lag| SurroundingsView {
            lead,
            lag,
            hazards: Hazards {
                lag_view_m: Some(lag_view_m),
                ..Hazards::default()
            },
            ..SurroundingsView::default()
        };
        let lead = Some(n(20.0, 12.0, 0.0));
        assert!(infeasibility(&e, &view(20.0, lead, None), &CFG).is_none());
        let r = infeasibility(&e, &view(19.9, lead, None), &CFG).unwrap();
        assert_eq!(
            r,
            Infeasible::HiddenLag {
                view_m: 19.9,
                need_m: 20.0
            }
        );
        // No lead: the configured speed, 30 m/s: 900 / 8 + 2 = 114.5 m.
        assert!(infeasibility(&e, &view(114.5, None, None), &CFG).is_none());
        assert!(infeasibility(&e, &view(114.4, None, None), &CFG).is_some());
        // A seen lag bounds what matters: its own check applies, not the view's.
        let lag = Some(n(10.0, 2.0, 0.0));
        assert!(infeasibility(&e, &view(5.0, None, lag), &CFG).is_none());
    }

    #[test]
    fn lane_left_and_absent_vehicles() {
        let none = around(None, None);
        assert!(infeasibility(&ego(0.0, 0.0, Some(11.0)), &none, &CFG).is_none());
        let r = infeasibility(&ego(0.0, 0.0, Some(10.9)), &none, &CFG).unwrap();
        assert!(
            r.to_string().contains("10.9 m of free merge lane left"),
            "{r}"
        );
        // a car stopped 5 m ahead in the merge lane leaves 5 m; 9 m ahead at 3.9 m/s leaves
        // 9 + 3.9² / 8 = 10.90 m, at 4.5 m/s 11.53 m.
        let front = |gap_m, speed_mps| SurroundingsView {
            front: Some(n(gap_m, speed_mps, 0.0)),
            ..SurroundingsView::default()
        };
        let r = infeasibility(&ego(0.0, 0.0, Some(60.0)), &front(5.0, 0.0), &CFG).unwrap();
        assert_eq!(
            r,
            Infeasible::LaneLeft {
                left_m: 5.0,
                need_m: 11.0
            }
        );
        assert!(infeasibility(&ego(0.0, 0.0, Some(60.0)), &front(9.0, 3.9), &CFG).is_some());
        assert!(infeasibility(&ego(0.0, 0.0, Some(60.0)), &front(9.0, 4.5), &CFG).is_none());
        // not in a lane that ends: no lane bound.
        assert!(infeasibility(&ego(30.0, 0.0, None), &none, &CFG).is_none());
    }
}
