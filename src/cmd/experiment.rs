//! `riskmerge experiment`: the dissertation's merge and lane-change experiments.
//!
//! Runs every (condition, strategy, seed) of one scenario in lockstep (sim → perception →
//! risk → planner → controller), in parallel over `--jobs` threads, and writes
//! `DIR/summary.json`, `DIR/report.md` and the PNG figures. Seeds are `first-seed ..
//! first-seed + seeds`. The same arguments give a byte-identical `summary.json`; the
//! progress bar and the elapsed time go to stderr only.
//!
//! `--backend sumo` runs the human traffic (and the critical-gap calibration) on Eclipse
//! SUMO instead of the built-in simulator; `--compare DIR` puts another run's
//! `DIR/summary.json` (e.g. the other backend's) beside this one in `report.md`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use riskmerge_control::ControllerConfig;
use riskmerge_experiment::compare::Comparison;
use riskmerge_experiment::output::{write_all, write_summary};
use riskmerge_experiment::report::ReportContext;
use riskmerge_experiment::{
    ExperimentConfig, PerceptionKind, RunResult, Strategy, run_experiment, specs,
};
use riskmerge_params::{NodeConfig, load_node_config};
use riskmerge_planner::PlannerConfig;
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_sim_bridge::sumo::SumoConfig;
use riskmerge_sim_bridge::{BackendKind, Condition, ScenarioKind};

use super::UsageError;

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ScenarioArg {
    Merge,
    LaneChange,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ConditionArg {
    Uncongested,
    NearCongested,
    Congested,
    All,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum StrategyArg {
    Risk,
    Gap50,
    Gap85,
    Ttc,
    All,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum BackendArg {
    Builtin,
    Sumo,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum PerceptionArg {
    GroundTruth,
    Sensors,
}

/// Arguments of `riskmerge experiment`.
#[derive(Args)]
pub struct ExperimentArgs {
    /// Which experiment.
    #[arg(long, value_enum)]
    scenario: ScenarioArg,
    /// Traffic condition(s); the lane change runs its near-congested demand only
    /// (default: all for merge, near-congested for lane change).
    #[arg(long, value_enum)]
    condition: Option<ConditionArg>,
    /// Strategy or `all` of the scenario's (merge: risk, gap50, gap85; lane change: risk, ttc).
    #[arg(long, value_enum, default_value = "all")]
    strategy: StrategyArg,
    /// Runs per condition and strategy.
    #[arg(long)]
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
    /// Where the Surroundings come from.
    #[arg(long, value_enum, default_value = "ground-truth")]
    perception: PerceptionArg,
    /// Traffic simulator: the built-in one or Eclipse SUMO (`pip install eclipse-sumo`, or
    /// SUMO_HOME / PATH).
    #[arg(long, value_enum, default_value = "builtin")]
    backend: BackendArg,
    /// The `sumo` executable (default: search SUMO_HOME, the venv's eclipse-sumo, PATH).
    #[arg(long, value_name = "FILE")]
    sumo_binary: Option<PathBuf>,
    /// Another experiment's output directory (or summary.json) to show side by side in
    /// report.md (e.g. the built-in run next to the SUMO run).
    #[arg(long, value_name = "DIR")]
    compare: Option<PathBuf>,
    /// Write summary.json only (no report, no figures).
    #[arg(long)]
    summary_only: bool,
    /// ROS 2 parameter file for the risk_assessment node, applied over the shipped
    /// defaults for the risk stage of every run.
    #[arg(long, value_name = "FILE")]
    risk_config: Option<PathBuf>,
    /// ROS 2 parameter file for the planner node, applied over the shipped defaults
    /// (scenario, strategy and lanes are still set per run), e.g. with
    /// `merge.feasibility.enabled: false` for METHOD §7's strategies alone.
    #[arg(long, value_name = "FILE")]
    planner_config: Option<PathBuf>,
    /// ROS 2 parameter file for the controller node, applied over the shipped defaults.
    #[arg(long, value_name = "FILE")]
    controller_config: Option<PathBuf>,
    /// TrueType font for the figures' text.
    #[arg(long, default_value = riskmerge_experiment::plots::DEFAULT_FONT)]
    font: PathBuf,
}

pub(crate) fn usage(msg: String) -> anyhow::Error {
    anyhow::Error::new(UsageError(msg))
}

/// A node's configuration: its shipped defaults, then `path` (errors name file and key).
pub(crate) fn node_config<C: NodeConfig + Default>(path: &Path, flag: &str) -> Result<C> {
    let bad = |e: riskmerge_params::ParamError| usage(format!("{flag} {}: {e}", path.display()));
    let defaults = riskmerge_params::to_param_yaml(C::NODE_NAME, &C::default()).map_err(bad)?;
    load_node_config::<C, _>(Some((&defaults, "<shipped defaults>")), &[path], &[])
        .map(|(c, _)| c)
        .map_err(bad)
}

impl ScenarioArg {
    /// The scenario.
    pub(crate) fn kind(self) -> ScenarioKind {
        match self {
            ScenarioArg::Merge => ScenarioKind::Merge,
            ScenarioArg::LaneChange => ScenarioKind::LaneChange,
        }
    }
}

impl ConditionArg {
    /// The one condition named (`None` for `all`).
    pub(crate) fn one(self) -> Option<Condition> {
        match self {
            ConditionArg::Uncongested => Some(Condition::Uncongested),
            ConditionArg::NearCongested => Some(Condition::NearCongested),
            ConditionArg::Congested => Some(Condition::Congested),
            ConditionArg::All => None,
        }
    }
}

impl StrategyArg {
    /// The one strategy named (`None` for `all`).
    pub(crate) fn one(self) -> Option<Strategy> {
        match self {
            StrategyArg::Risk => Some(Strategy::Risk),
            StrategyArg::Gap50 => Some(Strategy::Gap50),
            StrategyArg::Gap85 => Some(Strategy::Gap85),
            StrategyArg::Ttc => Some(Strategy::Ttc),
            StrategyArg::All => None,
        }
    }
}

impl BackendArg {
    /// The backend.
    pub(crate) fn kind(self) -> BackendKind {
        match self {
            BackendArg::Builtin => BackendKind::Builtin,
            BackendArg::Sumo => BackendKind::Sumo,
        }
    }
}

impl PerceptionArg {
    /// The perception source.
    pub(crate) fn kind(self) -> PerceptionKind {
        match self {
            PerceptionArg::GroundTruth => PerceptionKind::GroundTruth,
            PerceptionArg::Sensors => PerceptionKind::Sensors,
        }
    }
}

/// The shipped SUMO settings with `--sumo-binary` if given.
pub(crate) fn sumo_config(binary: Option<&Path>) -> SumoConfig {
    let mut sumo = SumoConfig::default();
    if let Some(b) = binary {
        sumo.sumo_binary = b.display().to_string();
    }
    sumo
}

/// The node configurations of `--risk-config`, `--planner-config`, `--controller-config`
/// (shipped defaults where not given).
pub(crate) fn node_configs(
    risk: Option<&Path>,
    planner: Option<&Path>,
    controller: Option<&Path>,
) -> Result<(RiskConfig, PlannerConfig, ControllerConfig)> {
    let risk = match risk {
        Some(path) => RiskConfig::from_param_files(&[path.to_path_buf()], &[])
            .map_err(|e| usage(format!("--risk-config {}: {e}", path.display())))?,
        None => RiskConfig::default(),
    };
    let planner = match planner {
        Some(path) => node_config::<PlannerConfig>(path, "--planner-config")?,
        None => PlannerConfig::default(),
    };
    let controller = match controller {
        Some(path) => node_config::<ControllerConfig>(path, "--controller-config")?,
        None => ControllerConfig::default(),
    };
    Ok((risk, planner, controller))
}

/// Runs the subcommand.
pub fn run(args: ExperimentArgs) -> Result<()> {
    let kind = args.scenario.kind();
    let conditions: Vec<Condition> = match (kind, args.condition) {
        (
            ScenarioKind::LaneChange,
            None | Some(ConditionArg::All | ConditionArg::NearCongested),
        ) => {
            vec![Condition::NearCongested]
        }
        (ScenarioKind::LaneChange, Some(_)) => {
            return Err(usage(
                "--condition: the lane-change experiment runs near-congested traffic only".into(),
            ));
        }
        (_, None) => Condition::ALL.to_vec(),
        (_, Some(c)) => c.one().map_or(Condition::ALL.to_vec(), |c| vec![c]),
    };
    let strategies: Vec<Strategy> = args
        .strategy
        .one()
        .map_or(Strategy::of(kind).to_vec(), |s| vec![s]);
    if let Some(s) = strategies.iter().find(|s| !s.fits(kind)) {
        return Err(usage(format!(
            "--strategy {} does not apply to this scenario",
            s.name()
        )));
    }
    if args.seeds == 0 {
        return Err(usage("--seeds must be at least 1".into()));
    }
    let end = args
        .first_seed
        .checked_add(args.seeds)
        .ok_or_else(|| usage("--first-seed + --seeds overflows".into()))?;
    let (risk, planner, controller) = node_configs(
        args.risk_config.as_deref(),
        args.planner_config.as_deref(),
        args.controller_config.as_deref(),
    )?;
    let compare = match &args.compare {
        Some(dir) => Some(Comparison::load(dir).map_err(|e| usage(e.to_string()))?),
        None => None,
    };
    let cfg = ExperimentConfig {
        risk,
        planner,
        controller,
        backend: args.backend.kind(),
        sumo: sumo_config(args.sumo_binary.as_deref()),
        perception: args.perception.kind(),
        ..ExperimentConfig::default()
    };
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(usage("--jobs must be at least 1".into()));
    }
    let list = specs(kind, &conditions, &strategies, args.first_seed..end);
    let bar = ProgressBar::new(list.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} runs {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let started = Instant::now();
    let on_run = |r: &RunResult| {
        bar.set_message(format!("{} {} seed {}", r.condition, r.strategy, r.seed));
        bar.inc(1);
    };
    let experiment =
        run_experiment(&list, &cfg, jobs, &on_run).context("running the experiment")?;
    bar.finish_and_clear();
    let ctx = ReportContext {
        command: std::env::args().skip(1).collect::<Vec<_>>().join(" "),
        perception: match cfg.perception {
            PerceptionKind::GroundTruth => "ground-truth".into(),
            PerceptionKind::Sensors => "sensors".into(),
        },
        compare,
    };
    if args.summary_only {
        write_summary(&args.out, &experiment.summary)?;
    } else {
        write_all(&args.out, &experiment, &ctx, &args.font)?;
    }
    eprintln!(
        "riskmerge experiment: {} runs in {:.1} s on {jobs} threads; wrote {}",
        list.len(),
        started.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}
