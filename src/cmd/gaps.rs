//! `riskmerge gaps`: the critical gaps G50/G85 of one condition, written as a planner
//! parameter file (`planner: ros__parameters: merge: critical_gaps: …`, doubles in shortest
//! round-trip form) for a planner node running a gap strategy (`--params-file FILE`).
//!
//! The gaps come from the calibration pass `riskmerge experiment` gives its gap-strategy
//! runs of that condition (`riskmerge_run::calibration`, the experiment's defaults on the
//! chosen backend), so a DDS run and the in-process runner merge against the same gaps.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;
use riskmerge_run::calibration::{calibrate, calibration_config, gaps_param_file};

use super::experiment::{BackendArg, ConditionArg, sumo_config, usage};

/// Arguments of `riskmerge gaps`.
#[derive(Args)]
pub struct GapsArgs {
    /// Traffic condition of the calibration pass.
    #[arg(long, value_enum)]
    condition: ConditionArg,
    /// Traffic simulator of the pass.
    #[arg(long, value_enum, default_value = "builtin")]
    backend: BackendArg,
    /// The `sumo` executable (default: search SUMO_HOME, the venv's eclipse-sumo, PATH).
    #[arg(long, value_name = "FILE")]
    sumo_binary: Option<PathBuf>,
    /// The planner parameter file to write.
    #[arg(long, value_name = "FILE")]
    params_out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: GapsArgs) -> Result<()> {
    let condition = args
        .condition
        .one()
        .ok_or_else(|| usage("--condition: one condition, not `all`".into()))?;
    let cfg = calibration_config(
        args.backend.kind(),
        &sumo_config(args.sumo_binary.as_deref()),
    );
    let c = calibrate(condition, &cfg).context("critical-gap calibration")?;
    let header = [
        format!(
            "Critical gaps of the {} merge: `riskmerge gaps --condition {} --backend {}`.",
            condition.name(),
            condition.name(),
            c.backend.name()
        ),
        format!(
            "{} human merges ({} with a lead, {} with a lag) in {} s after the warm-up, traffic seed {}.",
            c.merges, c.lead_samples, c.lag_samples, c.recorded_s, c.seed
        ),
    ];
    let text = gaps_param_file(&c.gaps, &header);
    std::fs::write(&args.params_out, text)
        .with_context(|| format!("--params-out {}", args.params_out.display()))?;
    eprintln!(
        "riskmerge gaps: {} ({}): gap50 lead {} m lag {} m, gap85 lead {} m lag {} m; wrote {}",
        condition.name(),
        c.backend.name(),
        c.gaps.gap50.lead_m,
        c.gaps.gap50.lag_m,
        c.gaps.gap85.lead_m,
        c.gaps.gap85.lag_m,
        args.params_out.display()
    );
    Ok(())
}
