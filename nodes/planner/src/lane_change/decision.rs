//! One decision cycle of the gap-selection stage (dissertation Figure 3.7) and the TTC
//! rules: the maneuver trigger of the risk-based strategy and the TTC baseline.
//!
//! 1. Minimise the risk for the downstream gap (stage 1a). If the minimum risk is ≤ the
//!    threshold the gap is *acceptable*: the AV applies the optimal acceleration.
//! 2. Otherwise minimise the risk for the upstream gap (stage 1b); if acceptable, apply its
//!    optimal acceleration.
//! 3. With an acceptable gap, the maneuvering stage is triggered when the TTC to that gap's
//!    lead and lag vehicles are both > the TTC threshold (3 s).
//! 4. If neither gap is acceptable, the AV keeps its IDM speed until the next cycle.
//!
//! **\[choice\] TTC of a chosen gap.** TTC follows METHOD.md §1 with the AV's *current*
//! acceleration. For the downstream gap the lead is vehicle 3 and the lag vehicle 1. For
//! the upstream gap the lead is vehicle 1 (starting gap `−(D_AV,1 + L_AV + L_1)`) and the
//! lag vehicle 2 (its gap to the AV, `D_2,1 + L_1 + D_AV,1`): while the AV is still beside or ahead of
//! vehicle 1 that gap is ≤ 0, TTC is 0 and the maneuver cannot start, exactly as it
//! should. A missing vehicle has TTC = ∞ (no conflict).

use crate::risk::{LaneChangeT1, ttc};
use serde::{Deserialize, Serialize};

use super::problems::{downstream_gap, upstream_gap};
use super::types::{ProblemParams, Scene, StageOutcome};

/// Which target-lane gap the AV goes for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GapChoice {
    /// Between vehicles 1 and 3 (Eq. 3-23).
    Downstream,
    /// Between vehicles 2 and 1 (Eq. 3-24).
    Upstream,
}

/// TTC values of a gap (`None` = never, i.e. TTC = ∞).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GapTtc {
    /// TTC between the AV and the gap's lead vehicle (s).
    pub lead_s: Option<f64>,
    /// TTC between the gap's lag vehicle and the AV (s).
    pub lag_s: Option<f64>,
}

impl GapTtc {
    /// Both TTCs strictly greater than `threshold_s`.
    pub fn both_above(&self, threshold_s: f64) -> bool {
        [self.lead_s, self.lag_s]
            .iter()
            .all(|t| t.is_none_or(|t| t > threshold_s))
    }
}

fn finite_or_none(t: f64) -> Option<f64> {
    t.is_finite().then_some(t)
}

/// TTC to the lead and lag vehicle of `gap` (see the module docs).
pub fn gap_ttc(scene: &Scene, gap: GapChoice) -> GapTtc {
    let e = &scene.ego;
    let s = &scene.around;
    let lead_of = |g: f64, v: f64, a: f64| ttc(g, e.speed_mps - v, e.accel_mps2 - a);
    let lag_of = |g: f64, v: f64, a: f64| ttc(g, v - e.speed_mps, a - e.accel_mps2);
    let (lead, lag) = match gap {
        GapChoice::Downstream => (
            s.lead.map(|n| lead_of(n.gap_m, n.speed_mps, n.accel_mps2)),
            s.lag.map(|n| lag_of(n.gap_m, n.speed_mps, n.accel_mps2)),
        ),
        GapChoice::Upstream => match s.lag {
            // Without vehicle 1 there is no upstream gap: nothing to be safe against is not
            // the same as safe, so report TTC 0 (never triggers).
            None => (Some(0.0), Some(0.0)),
            Some(v1) => (
                Some(lead_of(
                    -(v1.gap_m + e.length_m + v1.length_m),
                    v1.speed_mps,
                    v1.accel_mps2,
                )),
                s.lag2
                    .map(|v2| lag_of(v2.gap_m, v2.speed_mps, v2.accel_mps2)),
            ),
        },
    };
    GapTtc {
        lead_s: lead.and_then(finite_or_none),
        lag_s: lag.and_then(finite_or_none),
    }
}

/// Thresholds of the gap-selection stage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GapRules {
    /// A gap is acceptable when its minimum risk is ≤ this (0.40 in 4.2.2).
    pub risk_threshold: f64,
    /// The maneuver starts when both TTCs are > this (3 s).
    pub ttc_threshold_s: f64,
}

/// Everything one gap-selection cycle found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GapDecision {
    /// Stage 1a result.
    pub downstream: StageOutcome,
    /// Stage 1b result; `None` when not evaluated (downstream acceptable, or no vehicle 1).
    pub upstream: Option<StageOutcome>,
    /// The acceptable gap, if any.
    pub chosen: Option<GapChoice>,
    /// TTCs of the chosen gap (of the downstream gap when none is chosen).
    pub ttc: GapTtc,
    /// True when the maneuvering stage should begin now.
    pub start_maneuver: bool,
}

impl GapDecision {
    /// The chosen gap's stage outcome.
    pub fn chosen_outcome(&self) -> Option<StageOutcome> {
        match self.chosen? {
            GapChoice::Downstream => Some(self.downstream),
            GapChoice::Upstream => self.upstream,
        }
    }
}

fn acceptable(o: &StageOutcome, threshold: f64) -> bool {
    o.risk().is_some_and(|r| r <= threshold)
}

/// One gap-selection cycle (module docs, steps 1–4).
pub fn select_gap(
    scene: &Scene,
    params: &ProblemParams,
    t1: &LaneChangeT1,
    rules: &GapRules,
) -> GapDecision {
    let downstream = downstream_gap(scene, params, t1);
    let (upstream, chosen) = if acceptable(&downstream, rules.risk_threshold) {
        (None, Some(GapChoice::Downstream))
    } else {
        let up = upstream_gap(scene, params, t1);
        let ok = up.is_some_and(|u| acceptable(&u, rules.risk_threshold));
        (up, ok.then_some(GapChoice::Upstream))
    };
    let ttc = gap_ttc(scene, chosen.unwrap_or(GapChoice::Downstream));
    GapDecision {
        downstream,
        upstream,
        chosen,
        ttc,
        start_maneuver: chosen.is_some() && ttc.both_above(rules.ttc_threshold_s),
    }
}

/// The TTC baseline (4.2.2): change now when the TTC to the lead and to the lag vehicle
/// in the target lane are both > `threshold_s`.
pub fn ttc_baseline(scene: &Scene, threshold_s: f64) -> (GapTtc, bool) {
    let t = gap_ttc(scene, GapChoice::Downstream);
    (t, t.both_above(threshold_s))
}
