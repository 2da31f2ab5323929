//! Per-run results, aggregates and `summary.json`.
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
use riskmerge_sim_bridge::{BackendKind, Collision, Condition, ScenarioKind, StepOutcome};
use serde::{Deserialize, Serialize};

use crate::calibration::Calibration;
use crate::metrics::{HARD_BRAKE_MPS2, mean, min, share_below};
use crate::spec::{RunSpec, Strategy, condition_rank, scenario_name, scenario_rank};

/// Diagnostics of a run that are not part of `summary.json`.
#[derive(Debug, Clone, Default)]
pub struct RunDetail {
    /// The run.
    pub spec: Option<RunSpec>,
    /// How the run ended, in words.
    pub outcome: String,
    /// The collision that ended the run, if any.
    pub collision: Option<Collision>,
    /// The AV left the road (e.g. past the merge-lane end).
    pub off_road: bool,
    /// Gipps margins sampled (m).
    pub margins: Vec<f64>,
    /// Lag accelerations sampled (m/s²).
    pub lag_accels: Vec<f64>,
    /// Planner state number at the end.
    pub final_state: u8,
    /// Planner events seen.
    pub events: u32,
    /// Simulated time after the AV appeared (s).
    pub sim_time_s: f64,
    /// Simulation steps run.
    pub steps: u64,
    /// Planner cycles whose output had `fail_safe` set (a stale, missing or invalid input
    /// blocked a decision); counted by [`crate::run::run_one`].
    pub fail_safe_cycles: u64,
    /// Of those, the cycles after the first cycle without fail-safe (i.e. not start-up
    /// cycles waiting for the first sensor messages).
    pub fail_safe_after_start_cycles: u64,
    /// Time of the last fail-safe cycle after the AV appeared (s), if any.
    pub last_fail_safe_s: Option<f64>,
    /// The terminal simulator outcome that ended the run (`None`: the maneuver ended and
    /// its after-window elapsed), as recorded by [`crate::run::run_one`].
    pub terminal: Option<StepOutcome>,
}

impl RunDetail {
    /// Detail of a run that has not started.
    pub fn new(spec: RunSpec) -> Self {
        RunDetail {
            spec: Some(spec),
            outcome: "running".to_string(),
            ..RunDetail::default()
        }
    }

    /// Whether the AV was one of the colliding vehicles.
    pub fn av_collision(&self) -> bool {
        self.collision.is_some_and(|c| c.involves_av())
    }
}

/// One run's metrics (the fields of `summary.json`'s `runs`).
#[derive(Debug, Clone, Serialize)]
pub struct RunResult {
    /// `merge` or `lane-change`.
    pub scenario: String,
    /// Traffic condition.
    pub condition: String,
    /// Strategy.
    pub strategy: String,
    /// Traffic seed.
    pub seed: u64,
    /// The maneuver ended (settled in the target lane).
    pub completed: bool,
    /// Collisions (any two footprints; the simulator stops at the first).
    pub collisions: u32,
    /// TET (s).
    pub tet_s: f64,
    /// TIT (s·(1/s), the inverse-TTC form).
    pub tit: f64,
    /// Prepare start to maneuver end (s).
    pub duration_s: Option<f64>,
    /// Minimum Gipps margin during the maneuver (m).
    pub min_lead_gap_margin_m: Option<f64>,
    /// Mean Gipps margin during the maneuver (m).
    pub mean_lead_gap_margin_m: Option<f64>,
    /// Share of maneuver samples with the lag vehicle braking harder than 4.2 m/s².
    pub lag_hard_brake_share: Option<f64>,
    /// Mean lag acceleration during the maneuver (m/s²).
    pub mean_lag_accel: Option<f64>,
    /// Target-lane mean speed, after vs before (%).
    pub target_lane_speed_change_pct: Option<f64>,
    /// Not serialised.
    #[serde(skip)]
    pub detail: RunDetail,
}

impl RunResult {
    /// The order runs are reported in.
    pub fn sort_key(&self) -> (u8, u8, u8, u64) {
        let spec = self.detail.spec;
        (
            spec.map_or(9, |s| scenario_rank(s.kind)),
            spec.map_or(9, |s| condition_rank(s.condition)),
            spec.map_or(9, |s| s.strategy as u8),
            self.seed,
        )
    }
}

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
