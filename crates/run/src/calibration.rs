//! Critical gaps of the gap-based merge strategies (4.1.2): the 50th and 85th percentiles
//! of the lead and lag gaps that the simulator's **human** merging drivers accepted.
//!
//! **\[choice\]** One calibration pass per condition, independent of the runs (so a run's
//! result never depends on which other seeds are run): the merge scenario of that
//! condition, traffic only (no AV), seed `calibration_seed`, the usual warm-up and then
//! `calibration_s` simulated seconds. Every merge decided after the warm-up counts; a
//! merge with no vehicle on a side (an unbounded gap) does not enter that side's
//! percentiles. Percentiles interpolate linearly (numpy's default).
//!
//! The pass runs on the experiment's backend, so under `--backend sumo` the gaps are those
//! SUMO's LC2013 ramp drivers accepted (recorded when a ramp vehicle's centre crosses from
//! the merge lane into lane 1). The same pass measures the realised freeway flow at the
//! upstream detector (veh/h/lane over lanes 1–3), reported beside the condition's demand.

use riskmerge_planner::config::{CriticalGaps, GapPair};
use riskmerge_sim_bridge::sumo::SumoConfig;
use riskmerge_sim_bridge::{
    BackendKind, Condition, EgoCommand, ScenarioConfig, ScenarioKind, open_backend,
};
use serde::{Deserialize, Serialize};

use crate::error::RunError;
use crate::metrics::percentile;
use crate::spec::{ExperimentConfig, Strategy};

/// The critical gaps of one condition and the sample they came from.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Calibration {
    /// Condition.
    pub condition: Condition,
    /// Traffic backend of the pass.
    pub backend: BackendKind,
    /// The percentiles (m).
    pub gaps: CriticalGaps,
    /// Human merges recorded.
    pub merges: usize,
    /// Of those, with a lead vehicle.
    pub lead_samples: usize,
    /// Of those, with a lag vehicle.
    pub lag_samples: usize,
    /// Traffic seed of the pass.
    pub seed: u64,
    /// Simulated time recorded after the warm-up (s).
    pub recorded_s: f64,
    /// The condition's freeway demand (veh/h/lane).
    pub demand_veh_h_per_lane: f64,
    /// Realised mean freeway flow (lanes 1–3) at the upstream detector over the recorded
    /// time (veh/h/lane).
    pub realised_flow_veh_h_per_lane: f64,
}

impl Calibration {
    /// Realised flow / demand.
    pub fn flow_ratio(&self) -> f64 {
        self.realised_flow_veh_h_per_lane / self.demand_veh_h_per_lane
    }
}

/// Percentiles of accepted gaps; a side with no sample gets 0 m (always accepted).
pub fn critical_gaps(lead: &[f64], lag: &[f64]) -> CriticalGaps {
    let p = |xs: &[f64], q| percentile(xs, q).unwrap_or(0.0);
    CriticalGaps {
        gap50: GapPair {
            lead_m: p(lead, 0.5),
            lag_m: p(lag, 0.5),
        },
        gap85: GapPair {
            lead_m: p(lead, 0.85),
            lag_m: p(lag, 0.85),
        },
    }
}

/// Runs the calibration pass of `condition`.
pub fn calibrate(condition: Condition, cfg: &ExperimentConfig) -> Result<Calibration, RunError> {
    let mut s = ScenarioConfig::new(ScenarioKind::Merge, condition);
    s.insert_ego = false;
    if let Some(w) = cfg.warm_up_s {
        s.warm_up_s = w;
    }
    s.max_run_s = cfg.calibration_s;
    s.backend = cfg.backend;
    s.sumo = cfg.sumo.clone();
    let mut sim = open_backend(s.backend, &s, &s.kind.map(), cfg.calibration_seed, &s.sumo)?;
    sim.reset_detectors();
    let start = sim.time();
    while !sim.step(&EgoCommand::default())?.is_terminal() {}
    let accepted: Vec<_> = sim
        .accepted_gaps()
        .iter()
        .filter(|g| g.time >= start)
        .collect();
    let lead: Vec<f64> = accepted.iter().filter_map(|g| g.lead_gap).collect();
    let lag: Vec<f64> = accepted.iter().filter_map(|g| g.lag_gap).collect();
    let flow = sim
        .detector_counts()
        .first()
        .map_or(0.0, |r| r.mean_freeway_flow_veh_h());
    Ok(Calibration {
        condition,
        backend: s.backend,
        gaps: critical_gaps(&lead, &lag),
        merges: accepted.len(),
        lead_samples: lead.len(),
        lag_samples: lag.len(),
        seed: cfg.calibration_seed,
        recorded_s: sim.time() - start,
        demand_veh_h_per_lane: s.demand_per_lane(),
        realised_flow_veh_h_per_lane: flow,
    })
}

/// Whether a run of `strategy` in scenario `kind` merges against critical gaps (the merge
/// gap strategies `gap50` and `gap85`).
pub fn needs_gaps(kind: ScenarioKind, strategy: Strategy) -> bool {
    kind == ScenarioKind::Merge && matches!(strategy, Strategy::Gap50 | Strategy::Gap85)
}

/// The settings of the calibration pass outside `riskmerge experiment` (`riskmerge gaps`,
/// `riskmerge run`): the experiment's defaults on traffic backend `backend`, so every
/// caller gets the gaps `riskmerge experiment` gives the same condition. They depend on the
/// condition and the backend only, not on a run's seed or warm-up.
pub fn calibration_config(backend: BackendKind, sumo: &SumoConfig) -> ExperimentConfig {
    ExperimentConfig {
        backend,
        sumo: sumo.clone(),
        ..ExperimentConfig::default()
    }
}

/// The calibration of a run of `strategy` in `kind` under `condition` on `backend`
/// ([`calibration_config`]); `None` when the strategy uses no gaps (no pass runs).
pub fn calibration_for(
    kind: ScenarioKind,
    condition: Condition,
    strategy: Strategy,
    backend: BackendKind,
    sumo: &SumoConfig,
) -> Result<Option<Calibration>, RunError> {
    if !needs_gaps(kind, strategy) {
        return Ok(None);
    }
    calibrate(condition, &calibration_config(backend, sumo)).map(Some)
}

/// The planner parameter file that gives a planner node `gaps` (entries for `planner`,
/// `merge.critical_gaps.gap50|gap85.lead_m|lag_m`; doubles in shortest round-trip form, so
/// the node reads back exactly these values), headed by comment lines `header`.
pub fn gaps_param_file(gaps: &CriticalGaps, header: &[String]) -> String {
    #[derive(Serialize)]
    struct Merge<'a> {
        critical_gaps: &'a CriticalGaps,
    }
    #[derive(Serialize)]
    struct Planner<'a> {
        merge: Merge<'a>,
    }
    let mut text: String = header.iter().map(|l| format!("# {l}\n")).collect();
    // A struct of four doubles always serialises.
    // `/**/planner`: the planner in any namespace (a suite run with `-r __ns:=/av1` too);
    // a plain `planner` key is the root namespace's only, as in rcl.
    match riskmerge_params::to_param_yaml(
        "/**/planner",
        &Planner {
            merge: Merge {
                critical_gaps: gaps,
            },
        },
    ) {
        Ok(t) => text.push_str(&t),
        Err(e) => text.push_str(&format!("# cannot write the gaps: {e}\n")),
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_file_reads_back_exactly() {
        let gaps = CriticalGaps {
            gap50: GapPair {
                lead_m: 0.1 + 0.2,
                lag_m: 12.0,
            },
            gap85: GapPair {
                lead_m: 1.0 / 3.0,
                lag_m: 31.000000000000004,
            },
        };
        let text = gaps_param_file(&gaps, &["critical gaps".to_string()]);
        assert!(
            text.starts_with("# critical gaps\n/**/planner:\n  ros__parameters:\n"),
            "{text}"
        );
        let file = riskmerge_params::ParamFile::parse(&text, "gaps.yaml").expect("parses");
        // The planner in any namespace, and no other node.
        assert_eq!(file.params_for("/av1/planner"), file.params_for("/planner"));
        assert!(file.params_for("/controller").is_empty());
        let set = file.params_for("/planner");
        let get = |k: &str| match set.get(k).map(|p| &p.value) {
            Some(riskmerge_params::ParamValue::Double(x)) => *x,
            other => panic!("{k}: {other:?}"),
        };
        assert_eq!(get("merge.critical_gaps.gap50.lead_m"), 0.1 + 0.2);
        assert_eq!(get("merge.critical_gaps.gap50.lag_m"), 12.0);
        assert_eq!(get("merge.critical_gaps.gap85.lead_m"), 1.0 / 3.0);
        assert_eq!(get("merge.critical_gaps.gap85.lag_m"), 31.000000000000004);
        assert_eq!(set.iter().count(), 4);
    }

    #[test]
    fn only_merge_gap_strategies_calibrate() {
        for (kind, strategy, needed) in [
            (ScenarioKind::Merge, Strategy::Risk, false),
            (ScenarioKind::Merge, Strategy::Gap50, true),
            (ScenarioKind::Merge, Strategy::Gap85, true),
            (ScenarioKind::LaneChange, Strategy::Risk, false),
            (ScenarioKind::LaneChange, Strategy::Ttc, false),
        ] {
            assert_eq!(needs_gaps(kind, strategy), needed, "{kind:?} {strategy:?}");
        }
        let none = calibration_for(
            ScenarioKind::LaneChange,
            Condition::Congested,
            Strategy::Risk,
            BackendKind::Builtin,
            &SumoConfig::default(),
        );
        assert!(none.expect("no pass").is_none());
        let c = calibration_config(BackendKind::Sumo, &SumoConfig::default());
        assert_eq!(
            c.calibration_seed,
            ExperimentConfig::default().calibration_seed
        );
        assert_eq!(c.warm_up_s, None);
        assert_eq!(c.backend, BackendKind::Sumo);
    }

    #[test]
    fn percentiles_of_accepted_gaps() {
        // numpy.percentile([5, 10, 20, 40], [50, 85]) = 15.0, 31.0
        // numpy.percentile([8, 12], [50, 85]) = 10.0, 11.4
        let g = critical_gaps(&[20.0, 5.0, 40.0, 10.0], &[12.0, 8.0]);
        assert_eq!(g.gap50.lead_m, 15.0);
        assert!((g.gap85.lead_m - 31.0).abs() < 1e-12);
        assert_eq!(g.gap50.lag_m, 10.0);
        assert!((g.gap85.lag_m - 11.4).abs() < 1e-12);
        let none = critical_gaps(&[], &[3.0]);
        assert_eq!(none.gap85.lead_m, 0.0);
    }
}
