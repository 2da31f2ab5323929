//! `riskmerge`: the command-line tool of the riskmerge suite.
//!
//! Each subcommand lives in its own module under `src/cmd/`; this file only parses the
//! command line, sets up logging and turns errors into exit codes.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod cmd;

/// Risk-based freeway merging and lane changing: models, experiments, calibration and bags.
#[derive(Parser)]
#[command(name = "riskmerge", version, about)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    // Subcommands are added here, one variant per module of `cmd`.
    /// Risk models on CSV rows (prior, posterior) and TTC.
    Risk(cmd::risk::RiskArgs),
    /// Refit the risk models and gap distributions from data (logit, glmm, gaps).
    Fit(cmd::fit::FitArgs),
    /// Run the merge or lane-change experiment; write summary.json, report.md and plots.
    ///
    /// Needs: a writable --out directory (created); for the figures a TrueType font file
    /// (--font); for gap50 / gap85 nothing more (the critical-gap calibration runs in this
    /// process first); with --backend sumo a `sumo` executable (SUMO_HOME, the venv's
    /// eclipse-sumo, or PATH). --risk-config / --planner-config / --controller-config are ROS 2
    /// parameter files of those nodes (`config/*.param.yaml` form). Minutes per condition:
    /// build with --release.
    Experiment(cmd::experiment::ExperimentArgs),
    /// One run in this process; prints the one-line summary sim_bridge prints.
    ///
    /// Needs: nothing but this binary (the shipped node configurations are built in); with
    /// --backend sumo a `sumo` executable (SUMO_HOME, the venv's eclipse-sumo, or PATH);
    /// --risk-config / --planner-config / --controller-config are ROS 2 parameter files of
    /// those nodes. Output: one JSON line (outcome, METHOD §9 metrics, steps, planner state).
    Run(cmd::run::RunArgs),
    /// Critical gaps of a condition as a planner parameter file (for gap50 / gap85).
    ///
    /// Needs: a writable --params-out path (a ROS 2 parameter file for the planner is written
    /// there); with --backend sumo a `sumo` executable. Runs the calibration pass (human
    /// merges in the simulator) in this process.
    Gaps(cmd::gaps::GapsArgs),
    /// MCAP bags: info, play, rerisk, export (CSV), recover.
    Bag(cmd::bag::BagArgs),
    /// Soak: the merge experiment over many seeds with randomised conditions.
    ///
    /// Needs: a writable --out directory (runs.csv and soak.json are written there); nothing
    /// else (in-process, perception from the simulated sensors). --fail-on-collision makes an
    /// AV collision or an off-road run of the risk strategy exit 1.
    Soak(cmd::soak::SoakArgs),
    /// Generated parameter files, JSON schemas and README tables: gen | check.
    Params(cmd::params::ParamsArgs),
    /// Topics on the DDS domain without ROS 2: list, echo (as ros2 topic echo), hz.
    Topic(cmd::topic::TopicArgs),
}

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("info")).init();
    let cli = Cli::parse();
    let result: anyhow::Result<()> = match cli.cmd {
        Cmd::Risk(args) => cmd::risk::run(args),
        Cmd::Fit(args) => cmd::fit::run(args),
        Cmd::Experiment(args) => cmd::experiment::run(args),
        Cmd::Run(args) => cmd::run::run(args),
        Cmd::Gaps(args) => cmd::gaps::run(args),
        Cmd::Bag(args) => cmd::bag::run(args),
        Cmd::Soak(args) => cmd::soak::run(args),
        Cmd::Params(args) => cmd::params::run(args),
        Cmd::Topic(args) => cmd::topic::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("riskmerge: error: {e:#}");
            ExitCode::from(cmd::exit_code(&e))
        }
    }
}
