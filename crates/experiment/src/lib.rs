//! The experiment runner: the dissertation's merge and lane-change experiments (Jin 2021,
//! METHOD.md §9–§10) reproduced in one process, deterministically per seed.
//!
//! The problem: compare the risk-based merge and lane-change strategies with their
//! baselines on many seeded traffic runs, with the metrics of §9, and report them beside
//! the published figures. The nodes' own per-cycle logic runs here, on the very messages
//! the DDS node suite exchanges, in lockstep at the simulator's 0.02 s step:
//!
//! backend → [`source`] (`Surroundings`) → `riskmerge_risk_assessment::stage` (`MergeRisk`) →
//! `riskmerge_planner::stage` (`PlannerState`, `ManeuverEvent`) → `riskmerge_control::stage`
//! (`AckermannDriveStamped`) → backend.
//!
//! One run — [`spec`], [`run`], [`monitor`], [`observe`], [`metrics`], [`calibration`],
//! [`source`], [`perturb`] — is `riskmerge_run`'s (re-exported here); this
//! crate is the harness around many of them:
//! - [`parallel`]: all runs on worker threads; [`result`]: aggregates, `summary.json`;
//! - [`report`] and [`plots`]: `report.md` and the PNG figures; [`output`] writes them;
//!   [`compare`]: the built-in vs SUMO section (another run's `summary.json` beside this one);
//! - [`soak`]: many seeds with randomised demand, yielding share and sensor noise
//!   ([`perturb`]), counting collisions and fail-safe activations; [`soak_report`] writes
//!   its figures.
//!
//! Nothing reads a clock or iterates a hash map: the same seeds give the same bytes.
#![warn(missing_docs)]

pub mod compare;
pub mod error;
pub mod output;
pub mod parallel;
pub mod plots;
pub mod report;
pub mod result;
pub mod soak;
pub mod soak_report;
pub mod trace;

/// One run's modules live in `riskmerge_run`; re-exported so the harness reads as one API.
pub use riskmerge_run::{calibration, metrics, monitor, observe, perturb, run, source, spec};

pub use error::ExperimentError;
pub use parallel::{Experiment, run_experiment, specs};
pub use result::{Aggregate, RunResult, Summary};
pub use riskmerge_run::{
    ExperimentConfig, PerceptionKind, RunSpec, Strategy, run_one, run_perturbed,
};
