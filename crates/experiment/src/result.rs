//! Aggregates and `summary.json` (one run's [`RunResult`] is `riskmerge_run`'s).
//!
//! `summary.json` is `{"backend": ..., "calibrations": [...], "runs": [...], "aggregates":
//! [...]}`: the traffic backend (`builtin` / `sumo`), the critical-gap calibration passes
//! (with the realised flow of each condition), the runs and the aggregates. Runs are sorted by scenario,
//! condition, strategy and seed; a metric with no sample (e.g. no lead vehicle during the
//! maneuver) is `null`. Aggregates are per (scenario, condition, strategy), plus, for the
//! merge, one per strategy over all conditions (`"condition": "all"`, the dissertation's
//! totals). In an aggregate, `tet_s`, `tit` and `collisions` are **totals** over its runs
//! (as Table 4.1 reports them), `duration_s` and `target_lane_speed_change_pct` are means
//! over the runs that have them, `min_lead_gap_margin_m` is the minimum, and
//! `mean_lead_gap_margin_m`, `lag_hard_brake_share`, `mean_lag_accel` pool every sample of
//! every run (so `margin_samples` is the dissertation's `n`). Floats are written by
//! serde_json's shortest round-trip formatting, so the same runs give the same bytes.

use riskmerge_planner::config::CriticalGaps;
use riskmerge_run::calibration::Calibration;
use riskmerge_run::metrics::{HARD_BRAKE_MPS2, mean, min, share_below};
pub use riskmerge_run::result::{RunDetail, RunResult};
use riskmerge_run::spec::{Strategy, scenario_name};
use riskmerge_sim_bridge::{BackendKind, Condition, ScenarioKind};
use serde::{Deserialize, Serialize};

/// Metrics over the runs of one (scenario, condition, strategy).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Aggregate {
    /// Scenario.
    pub scenario: String,
    /// Condition, or `all`.
    pub condition: String,
    /// Strategy.
    pub strategy: String,
    /// Runs.
    pub runs: usize,
    /// Runs whose maneuver ended.
    pub completed: usize,
    /// Total collisions.
    pub collisions: u32,
    /// Runs whose collision involved the AV.
    pub av_collisions: u32,
    /// Runs in which the AV left the road.
    pub off_road: u32,
    /// Total TET (s).
    pub tet_s: f64,
    /// Total TIT.
    pub tit: f64,
    /// Mean duration over completed runs (s).
    pub duration_s: Option<f64>,
    /// Minimum margin over runs (m).
    pub min_lead_gap_margin_m: Option<f64>,
    /// Mean margin over all samples (m).
    pub mean_lead_gap_margin_m: Option<f64>,
    /// Margin samples.
    pub margin_samples: usize,
    /// Share of lag samples below −4.2 m/s².
    pub lag_hard_brake_share: Option<f64>,
    /// Mean lag acceleration over all samples (m/s²).
    pub mean_lag_accel: Option<f64>,
    /// Lag samples.
    pub lag_samples: usize,
    /// Mean target-lane speed change (%).
    pub target_lane_speed_change_pct: Option<f64>,
    /// Critical gaps the gap strategies used (merge), else `null`.
    pub critical_gaps: Option<CriticalGaps>,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Traffic backend of every run.
    pub backend: BackendKind,
    /// Critical-gap calibration passes (merge gap strategies), with realised flows.
    pub calibrations: Vec<Calibration>,
    /// Every run, sorted.
    pub runs: Vec<RunResult>,
    /// Aggregates, in report order.
    pub aggregates: Vec<Aggregate>,
}

fn aggregate(
    kind: ScenarioKind,
    condition: &str,
    strategy: Strategy,
    runs: &[&RunResult],
    gaps: Option<CriticalGaps>,
) -> Aggregate {
    let margins: Vec<f64> = runs
        .iter()
        .flat_map(|r| r.detail.margins.iter().copied())
        .collect();
    let lags: Vec<f64> = runs
        .iter()
        .flat_map(|r| r.detail.lag_accels.iter().copied())
        .collect();
    let durations: Vec<f64> = runs.iter().filter_map(|r| r.duration_s).collect();
    let mins: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.min_lead_gap_margin_m)
        .collect();
    let speeds: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.target_lane_speed_change_pct)
        .collect();
    Aggregate {
        scenario: scenario_name(kind).to_string(),
        condition: condition.to_string(),
        strategy: strategy.name().to_string(),
        runs: runs.len(),
        completed: runs.iter().filter(|r| r.completed).count(),
        collisions: runs.iter().map(|r| r.collisions).sum(),
        av_collisions: runs
            .iter()
            .map(|r| u32::from(r.detail.av_collision()))
            .sum(),
        off_road: runs.iter().map(|r| u32::from(r.detail.off_road)).sum(),
        tet_s: runs.iter().map(|r| r.tet_s).sum(),
        tit: runs.iter().map(|r| r.tit).sum(),
        duration_s: mean(&durations),
        min_lead_gap_margin_m: min(&mins),
        mean_lead_gap_margin_m: mean(&margins),
        margin_samples: margins.len(),
        lag_hard_brake_share: share_below(&lags, HARD_BRAKE_MPS2),
        mean_lag_accel: mean(&lags),
        lag_samples: lags.len(),
        target_lane_speed_change_pct: mean(&speeds),
        critical_gaps: gaps,
    }
}

/// Sorts the runs and computes the aggregates. `gaps` gives the critical gaps used per
/// merge condition. `backend` and `calibrations` are left for the caller to fill in.
pub fn summarise(mut runs: Vec<RunResult>, gaps: &[(Condition, CriticalGaps)]) -> Summary {
    runs.sort_by_key(RunResult::sort_key);
    let mut aggregates = Vec::new();
    let gaps_of = |c: Condition| gaps.iter().find(|(k, _)| *k == c).map(|(_, g)| *g);
    for kind in [ScenarioKind::Merge, ScenarioKind::LaneChange] {
        for &strategy in Strategy::of(kind) {
            let of = |c: Option<Condition>| -> Vec<&RunResult> {
                runs.iter()
                    .filter(|r| {
                        r.detail.spec.is_some_and(|s| {
                            s.kind == kind
                                && s.strategy == strategy
                                && c.is_none_or(|c| s.condition == c)
                        })
                    })
                    .collect()
            };
            let mut any = false;
            for c in Condition::ALL {
                let rs = of(Some(c));
                if rs.is_empty() {
                    continue;
                }
                any = true;
                let g = (kind == ScenarioKind::Merge).then(|| gaps_of(c)).flatten();
                aggregates.push(aggregate(kind, c.name(), strategy, &rs, g));
            }
            if any && kind == ScenarioKind::Merge {
                aggregates.push(aggregate(kind, "all", strategy, &of(None), None));
            }
        }
    }
    Summary {
        backend: BackendKind::Builtin,
        calibrations: Vec::new(),
        runs,
        aggregates,
    }
}

impl Summary {
    /// The JSON text of `summary.json` (pretty, trailing newline).
    pub fn to_json(&self) -> String {
        // Serialising plain structs of numbers, strings and options cannot fail.
        let mut s = serde_json::to_string_pretty(self)
            .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
        s.push('\n');
        s
    }

    /// The aggregate of (scenario, condition, strategy), if present.
    pub fn aggregate(&self, scenario: &str, condition: &str, strategy: &str) -> Option<&Aggregate> {
        self.aggregates
            .iter()
            .find(|a| a.scenario == scenario && a.condition == condition && a.strategy == strategy)
    }
}
