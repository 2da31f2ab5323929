//! Runs one specification and prints its result and detail: `cargo run -p
//! riskmerge_experiment --example one_run -- merge risk near-congested 3`.

use riskmerge_experiment::calibration::calibrate;
use riskmerge_experiment::{ExperimentConfig, RunSpec, Strategy, run_one};
use riskmerge_sim_bridge::{Condition, ScenarioKind};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: &str| args.get(i).cloned().unwrap_or_else(|| d.to_string());
    let kind = if arg(1, "merge") == "merge" {
        ScenarioKind::Merge
    } else {
        ScenarioKind::LaneChange
    };
    let strategy = match arg(2, "risk").as_str() {
        "gap50" => Strategy::Gap50,
        "gap85" => Strategy::Gap85,
        "ttc" => Strategy::Ttc,
        _ => Strategy::Risk,
    };
    let condition = match arg(3, "near-congested").as_str() {
        "uncongested" => Condition::Uncongested,
        "congested" => Condition::Congested,
        _ => Condition::NearCongested,
    };
    let seed: u64 = arg(4, "0").parse().unwrap_or(0);
    let cfg = ExperimentConfig::default();
    let gaps = if matches!(strategy, Strategy::Gap50 | Strategy::Gap85) {
        match calibrate(condition, &cfg) {
            Ok(c) => {
                println!(
                    "calibration: {}",
                    serde_json::to_string(&c).unwrap_or_default()
                );
                Some(c.gaps)
            }
            Err(e) => {
                eprintln!("calibration failed: {e}");
                return;
            }
        }
    } else {
        None
    };
    let spec = RunSpec {
        kind,
        condition,
        strategy,
        seed,
    };
    match run_one(&spec, &cfg, gaps) {
        Ok(r) => {
            println!("{}", serde_json::to_string_pretty(&r).unwrap_or_default());
            let d = &r.detail;
            println!(
                "outcome: {} | final state {} | steps {} | sim {:.1} s | margins {} lag {}",
                d.outcome,
                d.final_state,
                d.steps,
                d.sim_time_s,
                d.margins.len(),
                d.lag_accels.len()
            );
        }
        Err(e) => eprintln!("error: {e}"),
    }
}
