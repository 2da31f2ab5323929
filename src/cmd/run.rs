//! `riskmerge run`: one run in this process (no DDS), printing the one-line run summary
//! `sim_bridge` prints at the end of a DDS run (`riskmerge_run::summary_json` plus
//! `backend`), so a lockstep DDS run can be compared with it field for field.
//!
//! The run is `riskmerge_run::run_one` with the shipped node configurations (or
//! `--risk-config`, `--planner-config`, `--controller-config`); the gap strategies get the
//! critical gaps of the calibration pass `riskmerge experiment` and `riskmerge gaps` run for
//! the condition on the same backend.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use riskmerge_run::calibration::calibration_for;
use riskmerge_run::{ExperimentConfig, RunSpec, run_one, summary_json};

use super::experiment::{
    BackendArg, ConditionArg, PerceptionArg, ScenarioArg, StrategyArg, node_configs, sumo_config,
    usage,
};

/// Arguments of `riskmerge run`.
#[derive(Args)]
pub struct RunArgs {
    /// Which scenario.
    #[arg(long, value_enum)]
    scenario: ScenarioArg,
    /// Traffic condition (the lane change runs near-congested traffic only).
    #[arg(long, value_enum, default_value = "near-congested")]
    condition: ConditionArg,
    /// Strategy (merge: risk, gap50, gap85; lane change: risk, ttc).
    #[arg(long, value_enum, default_value = "risk")]
    strategy: StrategyArg,
    /// Traffic seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Where the Surroundings come from.
    #[arg(long, value_enum, default_value = "ground-truth")]
    perception: PerceptionArg,
    /// Sensor-noise seed (perception sensors; default: the traffic seed XOR 0x5e450000, as
    /// the experiments use). `launch-scripts/merge.sh --sensor-seed N` gives sim_bridge the
    /// same: with equal seeds the lockstep suite's run equals this one.
    #[arg(long, value_name = "N")]
    sensor_seed: Option<u64>,
    /// Traffic simulator.
    #[arg(long, value_enum, default_value = "builtin")]
    backend: BackendArg,
    /// The `sumo` executable (default: search SUMO_HOME, the venv's eclipse-sumo, PATH).
    #[arg(long, value_name = "FILE")]
    sumo_binary: Option<PathBuf>,
    /// Traffic-only warm-up before the AV appears (s; default: the simulator's).
    #[arg(long, value_name = "S")]
    warm_up: Option<f64>,
    /// Run length limit after the AV appears (s; default: the simulator's).
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// ROS 2 parameter file for the risk_assessment node, over the shipped defaults.
    #[arg(long, value_name = "FILE")]
    risk_config: Option<PathBuf>,
    /// ROS 2 parameter file for the planner node, over the shipped defaults (scenario,
    /// strategy and lanes are set by the run).
    #[arg(long, value_name = "FILE")]
    planner_config: Option<PathBuf>,
    /// ROS 2 parameter file for the controller node, over the shipped defaults.
    #[arg(long, value_name = "FILE")]
    controller_config: Option<PathBuf>,
}

/// Checks a time option: finite and positive (`--warm-up` may be 0).
fn seconds(flag: &str, v: Option<f64>, zero_ok: bool) -> Result<Option<f64>> {
    match v {
        Some(s) if !s.is_finite() || s < 0.0 || (s == 0.0 && !zero_ok) => Err(usage(format!(
            "{flag} must be a {} number of seconds, got {s}",
            if zero_ok { "non-negative" } else { "positive" }
        ))),
        other => Ok(other),
    }
}

/// Runs the subcommand.
pub fn run(args: RunArgs) -> Result<()> {
    let kind = args.scenario.kind();
    let condition = args
        .condition
        .one()
        .ok_or_else(|| usage("--condition: one condition, not `all`".into()))?;
    let strategy = args
        .strategy
        .one()
        .ok_or_else(|| usage("--strategy: one strategy, not `all`".into()))?;
    if !strategy.fits(kind) {
        return Err(usage(format!(
            "--strategy {} does not apply to the {} scenario",
            strategy.name(),
            riskmerge_run::spec::scenario_name(kind)
        )));
    }
    if kind == riskmerge_sim_bridge::ScenarioKind::LaneChange
        && condition != riskmerge_sim_bridge::Condition::NearCongested
    {
        return Err(usage(
            "--condition: the lane-change scenario runs near-congested traffic only".into(),
        ));
    }
    let warm_up_s = seconds("--warm-up", args.warm_up, true)?;
    let max_run_s = seconds("--duration", args.duration, false)?;
    let (risk, planner, controller) = node_configs(
        args.risk_config.as_deref(),
        args.planner_config.as_deref(),
        args.controller_config.as_deref(),
    )?;
    let cfg = ExperimentConfig {
        risk,
        planner,
        controller,
        backend: args.backend.kind(),
        sumo: sumo_config(args.sumo_binary.as_deref()),
        perception: args.perception.kind(),
        warm_up_s,
        max_run_s,
        sensor_seed: args.sensor_seed,
        ..ExperimentConfig::default()
    };
    let spec = RunSpec {
        kind,
        condition,
        strategy,
        seed: args.seed,
    };
    let gaps = calibration_for(kind, condition, strategy, cfg.backend, &cfg.sumo)
        .context("critical-gap calibration")?
        .map(|c| c.gaps);
    let r = run_one(&spec, &cfg, gaps).context("in-process run")?;
    let mut summary = summary_json(&r);
    summary["backend"] = serde_json::json!(cfg.backend.name());
    println!("{summary}");
    Ok(())
}
