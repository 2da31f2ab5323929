//! The merge strategies' decision rules (4.1.2, METHOD.md §7).
//!
//! - `risk`: merge when the lead **and** the lag posterior are both strictly below the
//!   planner's threshold (`merge.risk_threshold`, 0.5). A side with no vehicle seen has no
//!   conflict: its posterior is taken as 0 whatever the input carries (METHOD.md §4) —
//!   provided the surroundings agree that the side is empty ([`check_risk`]).
//! - `gap50` / `gap85`: merge when the lead gap ≥ the critical lead gap **and** the lag gap ≥
//!   the critical lag gap. A side with no vehicle seen has an unbounded gap.

use crate::config::{GapPair, MergeStrategy};
use crate::inputs::{Invalid, MergeRiskView, SideRiskView, SurroundingsView};
use crate::output::MergeDecision;

fn used_posterior(s: &SideRiskView) -> f64 {
    if s.seen { s.posterior } else { 0.0 }
}

/// What the risk rule may act on: the posteriors compared against the planner's own
/// `threshold` (a risk compared against another is refused, [`Invalid::ThresholdMismatch`]),
/// and a side taken as empty only when the surroundings agree ([`Invalid::UnseenSide`]): a
/// stale or hostile risk cannot call a side free that perception sees occupied.
pub fn check_risk(
    risk: &MergeRiskView,
    around: &SurroundingsView,
    threshold: f64,
) -> Result<(), Invalid> {
    if risk.threshold != threshold {
        return Err(Invalid::ThresholdMismatch {
            sent: risk.threshold,
            own: threshold,
        });
    }
    for (side, r, n) in [
        ("lead", &risk.lead, around.lead),
        ("lag", &risk.lag, around.lag),
    ] {
        if !r.seen && n.is_some() {
            return Err(Invalid::UnseenSide {
                side: side.to_owned(),
            });
        }
    }
    Ok(())
}

/// The risk-based rule at the planner's `threshold` (`merge.risk_threshold`).
pub fn risk_rule(risk: &MergeRiskView, threshold: f64) -> MergeDecision {
    let (lead, lag) = (used_posterior(&risk.lead), used_posterior(&risk.lag));
    MergeDecision {
        strategy: MergeStrategy::Risk,
        safe: lead < threshold && lag < threshold,
        lead_posterior: Some(lead),
        lag_posterior: Some(lag),
        lead_gap_m: None,
        lag_gap_m: None,
        lead_threshold: threshold,
        lag_threshold: threshold,
        infeasible: None,
    }
}

/// The gap-based rule with the critical gaps `critical` (`strategy` is recorded only).
pub fn gap_rule(
    strategy: MergeStrategy,
    around: &SurroundingsView,
    critical: &GapPair,
) -> MergeDecision {
    let lead = around.lead.map(|n| n.gap_m);
    let lag = around.lag.map(|n| n.gap_m);
    MergeDecision {
        strategy,
        safe: lead.is_none_or(|g| g >= critical.lead_m) && lag.is_none_or(|g| g >= critical.lag_m),
        lead_posterior: None,
        lag_posterior: None,
        lead_gap_m: lead,
        lag_gap_m: lag,
        lead_threshold: critical.lead_m,
        lag_threshold: critical.lag_m,
        infeasible: None,
    }
}

impl MergeDecision {
    /// One-line explanation for the planner's `reason`.
    pub fn describe(&self) -> String {
        let verdict = match (self.infeasible, self.safe) {
            (Some(why), _) => format!("safe but not feasible: {why}"),
            (None, true) => "safe".to_string(),
            (None, false) => "not safe".to_string(),
        };
        let fmt = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.3}"));
        match self.strategy {
            MergeStrategy::Risk => format!(
                "risk: {verdict} (posterior lead {} lag {}, threshold {})",
                fmt(self.lead_posterior),
                fmt(self.lag_posterior),
                self.lead_threshold
            ),
            s => format!(
                "{}: {verdict} (gap lead {} ≥ {} m, lag {} ≥ {} m)",
                if s == MergeStrategy::Gap50 {
                    "gap50"
                } else {
                    "gap85"
                },
                fmt(self.lead_gap_m),
                self.lead_threshold,
                fmt(self.lag_gap_m),
                self.lag_threshold
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inputs::Neighbour;

    fn side(seen: bool, posterior: f64) -> SideRiskView {
        SideRiskView { seen, posterior }
    }

    #[test]
    fn risk_rule_table() {
        // (lead, lag, safe) at threshold 0.5; strictly below is required.
        let rows = [
            (side(true, 0.2), side(true, 0.3), true),
            (side(true, 0.5), side(true, 0.1), false),
            (side(true, 0.1), side(true, 0.5), false),
            (side(true, 0.49), side(true, 0.49), true),
            (side(false, 0.9), side(true, 0.1), true), // unseen side: no conflict
            (side(true, 0.9), side(false, 0.0), false),
            (side(false, 1.0), side(false, 1.0), true),
        ];
        for (i, (lead, lag, want)) in rows.into_iter().enumerate() {
            let d = risk_rule(
                &MergeRiskView {
                    lead,
                    lag,
                    threshold: 0.5,
                },
                0.5,
            );
            assert_eq!(d.safe, want, "row {i}: {d:?}");
        }
        // The planner's threshold decides, not the one sent: 0.45 < 0.5 but not < 0.4.
        let r = MergeRiskView {
            lead: side(true, 0.45),
            lag: side(true, 0.1),
            threshold: 0.5,
        };
        assert!(risk_rule(&r, 0.5).safe);
        assert!(!risk_rule(&r, 0.4).safe);
    }

    #[test]
    fn a_risk_at_another_threshold_or_calling_an_occupied_side_free_is_refused() {
        let n = Neighbour {
            gap_m: 20.0,
            speed_mps: 25.0,
            accel_mps2: 0.0,
            length_m: 5.0,
        };
        let around = SurroundingsView {
            lead: Some(n),
            lag: None,
            ..SurroundingsView::default()
        };
        let ok = MergeRiskView {
            lead: side(true, 0.1),
            lag: side(false, 0.0),
            threshold: 0.5,
        };
        assert_eq!(check_risk(&ok, &around, 0.5), Ok(()));
        // A publisher saying threshold 1.0 (every posterior "safe") is refused.
        let hostile = MergeRiskView {
            threshold: 1.0,
            ..ok
        };
        assert_eq!(
            check_risk(&hostile, &around, 0.5),
            Err(Invalid::ThresholdMismatch {
                sent: 1.0,
                own: 0.5
            })
        );
        // The lead is there in the surroundings; a risk saying "no lead" is refused.
        let blind = MergeRiskView {
            lead: side(false, 0.0),
            ..ok
        };
        assert_eq!(
            check_risk(&blind, &around, 0.5),
            Err(Invalid::UnseenSide {
                side: "lead".to_owned()
            })
        );
        // Seen by the risk, absent in the surroundings: the posterior is used (no refusal).
        let empty = SurroundingsView::default();
        assert_eq!(check_risk(&ok, &empty, 0.5), Ok(()));
    }

    #[test]
    fn gap_rule_table() {
        let n = |gap_m: f64| Neighbour {
            gap_m,
            speed_mps: 25.0,
            accel_mps2: 0.0,
            length_m: 5.0,
        };
        let crit = GapPair {
            lead_m: 20.0,
            lag_m: 30.0,
        };
        let rows = [
            (Some(20.0), Some(30.0), true), // equality accepts
            (Some(19.9), Some(40.0), false),
            (Some(50.0), Some(29.9), false),
            (None, Some(31.0), true),
            (Some(25.0), None, true),
            (None, None, true),
            (Some(-1.0), None, false),
        ];
        for (i, (lead, lag, want)) in rows.into_iter().enumerate() {
            let around = SurroundingsView {
                lead: lead.map(n),
                lag: lag.map(n),
                ..SurroundingsView::default()
            };
            let d = gap_rule(MergeStrategy::Gap85, &around, &crit);
            assert_eq!(d.safe, want, "row {i}: {d:?}");
        }
    }
}
