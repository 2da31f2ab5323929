//! Closed-loop runs of the whole pipeline, kept short (20 s warm-up, 40 s run limit).

use riskmerge_experiment::output::write_summary;
use riskmerge_experiment::{ExperimentConfig, RunSpec, Strategy, run_experiment, specs};
use riskmerge_sim_bridge::{Condition, ScenarioKind};

fn short() -> ExperimentConfig {
    ExperimentConfig {
        warm_up_s: Some(20.0),
        max_run_s: Some(40.0),
        calibration_s: 60.0,
        ..ExperimentConfig::default()
    }
}

fn runs() -> Vec<RunSpec> {
    let mut v = specs(
        ScenarioKind::Merge,
        &[Condition::Uncongested],
        &[Strategy::Risk, Strategy::Gap50],
        0..2,
    );
    v.extend(specs(
        ScenarioKind::LaneChange,
        &[Condition::NearCongested],
        &[Strategy::Ttc],
        0..1,
    ));
    v
}

#[test]
fn same_seeds_give_identical_summary_bytes_whatever_the_threads() {
    let cfg = short();
    let list = runs();
    let a = run_experiment(&list, &cfg, 1, &|_| {}).unwrap();
    let mut reversed = list.clone();
    reversed.reverse();
    let b = run_experiment(&reversed, &cfg, 2, &|_| {}).unwrap();
    let (ja, jb) = (a.summary.to_json(), b.summary.to_json());
    assert_eq!(ja, jb);
    // Through the file writer too.
    let dir =
        std::env::temp_dir().join(format!("riskmerge_experiment_test_{}", std::process::id()));
    write_summary(&dir, &a.summary).unwrap();
    let written = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert_eq!(written, ja);
    let _ = std::fs::remove_dir_all(&dir);
    // The merge runs of the risk strategy complete in free-flowing traffic.
    let risk: Vec<_> = a
        .summary
        .runs
        .iter()
        .filter(|r| r.scenario == "merge" && r.strategy == "risk")
        .collect();
    assert_eq!(risk.len(), 2);
    assert!(
        risk.iter().all(|r| r.completed),
        "{:?}",
        risk.iter().map(|r| &r.detail.outcome).collect::<Vec<_>>()
    );
    assert!(risk.iter().all(|r| r.duration_s.is_some_and(|d| d > 0.0)));
}

#[test]
fn summary_json_has_exactly_the_issue_fields() {
    let cfg = short();
    let list = specs(
        ScenarioKind::Merge,
        &[Condition::Uncongested],
        &[Strategy::Gap85],
        3..4,
    );
    let e = run_experiment(&list, &cfg, 1, &|_| {}).unwrap();
    let v: serde_json::Value = serde_json::from_str(&e.summary.to_json()).unwrap();
    let top: Vec<&String> = v.as_object().unwrap().keys().collect();
    assert_eq!(top, ["aggregates", "backend", "calibrations", "runs"]);
    // The traffic backend and the calibration pass (with the realised flow) it ran on.
    assert_eq!(v["backend"], "builtin");
    let cal = &v["calibrations"][0];
    assert_eq!(cal["condition"], "uncongested");
    assert_eq!(cal["backend"], "builtin");
    assert_eq!(cal["demand_veh_h_per_lane"], 1200.0);
    let flow = cal["realised_flow_veh_h_per_lane"].as_f64().unwrap();
    assert!(flow > 0.0 && flow <= 1.2 * 1200.0, "{flow}");
    let run = v["runs"][0].as_object().unwrap();
    let mut keys: Vec<&str> = run.keys().map(String::as_str).collect();
    keys.sort_unstable();
    let mut want = vec![
        "scenario",
        "condition",
        "strategy",
        "seed",
        "completed",
        "collisions",
        "tet_s",
        "tit",
        "duration_s",
        "min_lead_gap_margin_m",
        "mean_lead_gap_margin_m",
        "lag_hard_brake_share",
        "mean_lag_accel",
        "target_lane_speed_change_pct",
    ];
    want.sort_unstable();
    assert_eq!(keys, want);
    assert_eq!(run["strategy"], "gap85");
    assert_eq!(run["seed"], 3);
    // Per condition and over all conditions, with the critical gaps used.
    let aggs = v["aggregates"].as_array().unwrap();
    assert_eq!(aggs.len(), 2);
    assert_eq!(aggs[0]["condition"], "uncongested");
    assert_eq!(aggs[1]["condition"], "all");
    let g = &aggs[0]["critical_gaps"];
    assert!(g["gap85"]["lead_m"].as_f64().unwrap() >= g["gap50"]["lead_m"].as_f64().unwrap());
    for k in want.iter().filter(|k| !matches!(**k, "seed" | "completed")) {
        assert!(aggs[0].get(*k).is_some(), "aggregate lacks {k}");
    }
}

#[test]
fn the_sensor_source_runs_the_same_pipeline() {
    let cfg = ExperimentConfig {
        perception: riskmerge_experiment::PerceptionKind::Sensors,
        max_run_s: Some(10.0),
        ..short()
    };
    let spec = RunSpec {
        kind: ScenarioKind::Merge,
        condition: Condition::Uncongested,
        strategy: Strategy::Risk,
        seed: 1,
    };
    let a = riskmerge_experiment::run_one(&spec, &cfg, None).unwrap();
    let b = riskmerge_experiment::run_one(&spec, &cfg, None).unwrap();
    // Deterministic for the traffic seed (sensor noise seeded from it).
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
    assert!(a.detail.steps > 0);
}
