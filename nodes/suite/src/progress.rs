//! sim_bridge's progress line: every `progress_s` of sim time, one line on stdout with the
//! sim time, the planner's state and the posteriors of the last risk message, which the
//! launchers show in place while the scenario runs (the run summary stays stdout's last
//! line).

use riskmerge_msgs::riskmerge_msgs::msg::{LaneChangeRisk, MergeRisk, PlannerState};

/// What the last risk message said, for the progress line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RiskView {
    /// No risk message yet.
    None,
    /// `/risk/merge`: the lead's and the lag's posteriors.
    Merge {
        /// Lead posterior.
        lead: f64,
        /// Lag posterior.
        lag: f64,
    },
    /// `/risk/lane_change`: the risks at the start (t1) and at the crossing (t2) of the
    /// optimal maneuver.
    LaneChange {
        /// Risk at t1.
        t1: f64,
        /// Risk at t2.
        t2: f64,
    },
}

impl From<&MergeRisk> for RiskView {
    fn from(m: &MergeRisk) -> Self {
        RiskView::Merge {
            lead: m.lead.posterior,
            lag: m.lag.posterior,
        }
    }
}

impl From<&LaneChangeRisk> for RiskView {
    fn from(m: &LaneChangeRisk) -> Self {
        RiskView::LaneChange {
            t1: m.t1_risk,
            t2: m.t2_risk,
        }
    }
}

/// The name of a `PlannerState.state` (0: no state received yet).
pub fn state_name(state: u8) -> &'static str {
    match state {
        0 => "waiting for the planner",
        PlannerState::STATE_LANE_KEEPING => "lane keeping (state 1)",
        PlannerState::STATE_PREPARE_MERGE => "prepare merge (state 2)",
        PlannerState::STATE_MERGING => "merging (state 3)",
        PlannerState::STATE_LC_KEEPING => "lane keeping",
        PlannerState::STATE_LC_GAP_SELECTION => "gap selection (stage 1)",
        PlannerState::STATE_LC_MANEUVERING => "maneuvering (stage 2)",
        PlannerState::STATE_LC_DONE => "in the target lane",
        _ => "unknown state",
    }
}

/// When the next line is due: every `every_s` of sim time from the first step (never when
/// `every_s` is 0).
#[derive(Debug, Clone)]
pub struct Progress {
    every_s: f64,
    next_s: Option<f64>,
}

impl Progress {
    /// Lines every `every_s` seconds of sim time; 0 (or not finite and positive): none.
    pub fn new(every_s: f64) -> Self {
        Progress {
            every_s,
            next_s: None,
        }
    }

    /// True when a line is due at sim time `t` (the first step's is).
    pub fn due(&mut self, t: f64) -> bool {
        if !(self.every_s.is_finite() && self.every_s > 0.0 && t.is_finite()) {
            return false;
        }
        match self.next_s {
            Some(next) if t + 1e-9 < next => false,
            _ => {
                self.next_s = Some(t + self.every_s);
                true
            }
        }
    }
}

/// The line: `progress: t=132.40 s  merging (state 3)  lead 0.020 lag 0.310`.
pub fn line(t: f64, state: u8, risk: RiskView) -> String {
    let risk = match risk {
        RiskView::None => "no risk message yet".to_owned(),
        RiskView::Merge { lead, lag } => format!("posterior lead {lead:.3} lag {lag:.3}"),
        RiskView::LaneChange { t1, t2 } => format!("risk t1 {t1:.3} t2 {t2:.3}"),
    };
    format!("progress: t={t:.2} s  {}  {risk}", state_name(state))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_come_every_period_of_sim_time() {
        let mut p = Progress::new(1.0);
        let ts: Vec<f64> = (0..=150).map(|k| 120.0 + 0.02 * k as f64).collect();
        let due: Vec<f64> = ts.iter().copied().filter(|&t| p.due(t)).collect();
        assert_eq!(due.len(), 4, "{due:?}"); // 120, 121, 122, 123
        assert!((due[3] - 123.0).abs() < 1e-6);
        let mut off = Progress::new(0.0);
        assert!(!ts.iter().any(|&t| off.due(t)));
    }

    #[test]
    fn the_line_names_state_and_posteriors() {
        let l = line(
            132.4,
            PlannerState::STATE_MERGING,
            RiskView::Merge {
                lead: 0.02,
                lag: 0.31,
            },
        );
        assert_eq!(
            l,
            "progress: t=132.40 s  merging (state 3)  posterior lead 0.020 lag 0.310"
        );
        assert!(line(1.0, 0, RiskView::None).contains("waiting for the planner"));
    }
}
