//! `riskmerge soak`: the merge experiment over many seeds with randomised conditions
//! (issue 7, item 5; `riskmerge_experiment::soak`).
//!
//! Seed `s` runs condition `s mod 3` with a demand factor U[0.9, 1.1), a yielding share
//! U[0.25, 0.75) and a sensor-noise scale U[0.5, 2.0) drawn from the seed, the same for
//! every strategy. Writes `DIR/soak.json` (settings and per-strategy figures),
//! `DIR/runs.csv` (one row per run) and `DIR/report.md`; the same arguments give the same
//! bytes whatever `--jobs`. Progress and the elapsed time go to stderr. Collisions are a
//! measurement, so the exit code is 0 unless `--fail-on-collision` is given and a
//! risk-strategy run collided (with the AV involved) or left the road.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use riskmerge_experiment::soak::{SoakRecord, SoakSettings, run_soak, soak_items};
use riskmerge_experiment::soak_report::write_soak;
use riskmerge_experiment::{ExperimentConfig, PerceptionKind, Strategy};

use super::UsageError;

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum StrategyArg {
    Risk,
    Gap50,
    Gap85,
    All,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum PerceptionArg {
    GroundTruth,
    Sensors,
}

/// Arguments of `riskmerge soak`.
#[derive(Args)]
pub struct SoakArgs {
    /// Number of seeds (one run per seed and strategy).
    #[arg(long, default_value_t = 10_000)]
    seeds: u64,
    /// First traffic seed.
    #[arg(long, default_value_t = 0)]
    first_seed: u64,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
    /// Worker threads (default: available cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Merge strategy, or `all` (risk, gap50, gap85).
    #[arg(long, value_enum, default_value = "all")]
    strategy: StrategyArg,
    /// Where the Surroundings come from (sensors: the randomised noise applies).
    #[arg(long, value_enum, default_value = "sensors")]
    perception: PerceptionArg,
    /// Exit 1 (after writing the outputs) if any run of the risk strategy had an AV
    /// collision or left the road (CI's check).
    #[arg(long)]
    fail_on_collision: bool,
}

fn usage(msg: &str) -> anyhow::Error {
    anyhow::Error::new(UsageError(msg.to_string()))
}

/// Runs the subcommand.
pub fn run(args: SoakArgs) -> Result<()> {
    if args.seeds == 0 {
        return Err(usage("--seeds must be at least 1"));
    }
    if args.first_seed.checked_add(args.seeds).is_none() {
        return Err(usage("--first-seed + --seeds overflows"));
    }
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(usage("--jobs must be at least 1"));
    }
    let settings = SoakSettings {
        first_seed: args.first_seed,
        seeds: args.seeds,
        strategies: match args.strategy {
            StrategyArg::All => vec![Strategy::Risk, Strategy::Gap50, Strategy::Gap85],
            StrategyArg::Risk => vec![Strategy::Risk],
            StrategyArg::Gap50 => vec![Strategy::Gap50],
            StrategyArg::Gap85 => vec![Strategy::Gap85],
        },
        perception: match args.perception {
            PerceptionArg::GroundTruth => PerceptionKind::GroundTruth,
            PerceptionArg::Sensors => PerceptionKind::Sensors,
        },
    };
    let total = soak_items(&settings).len() as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} runs {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let started = Instant::now();
    let on_run = |r: &SoakRecord| {
        bar.set_message(format!("seed {} {}", r.draw.seed, r.strategy.name()));
        bar.inc(1);
    };
    let soak = run_soak(&settings, &ExperimentConfig::default(), jobs, &on_run)
        .context("running the soak")?;
    bar.finish_and_clear();
    let sum = write_soak(&args.out, &soak)?;
    eprintln!(
        "riskmerge soak: {total} runs in {:.1} s on {jobs} threads; wrote {}",
        started.elapsed().as_secs_f64(),
        args.out.display()
    );
    let mut risk_failures = 0;
    for s in &sum.strategies {
        let a = &s.all;
        eprintln!(
            "riskmerge soak: {}: {} AV collisions, {} off-road, {} other collisions in {} runs \
             ({} completed, {} timeouts, {} with fail-safe after start-up)",
            s.strategy.name(),
            a.av_collisions,
            a.off_road,
            a.collisions.saturating_sub(a.av_collisions),
            a.runs,
            a.completed,
            a.timeouts,
            a.fail_safe_runs_after_start
        );
        if s.strategy == Strategy::Risk {
            risk_failures = a.av_collisions + a.off_road;
        }
    }
    if args.fail_on_collision && risk_failures > 0 {
        bail!(
            "--fail-on-collision: {risk_failures} risk-strategy runs with an AV collision or \
             off-road (see {})",
            args.out.join("runs.csv").display()
        );
    }
    Ok(())
}
