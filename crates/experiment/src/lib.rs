//! The experiment runner: the dissertation's merge and lane-change experiments (Jin 2021,
//! METHOD.md §9–§10) reproduced in one process, deterministically per seed.
//!
//! The problem: compare the risk-based merge and lane-change strategies with their
//! baselines on many seeded traffic runs, with the metrics of §9, and report them beside
//! the published figures. The nodes' own per-cycle logic runs here, on the very messages
//! the DDS node suite exchanges, in lockstep at the simulator's 0.02 s step:
//!
//! backend → [`source`] (`Surroundings`) → `riskmerge_risk_assessment::stage` (`MergeRisk`) →
//! `riskmerge_planner::stage` (`PlannerState`, `ManeuverEvent`) → [`controller`]
//! (`AckermannDriveStamped`) → backend.
//!
//! - [`spec`]: strategies, run specifications, [`ExperimentConfig`];
//! - [`run`]: one run on a `riskmerge_sim_bridge::TrafficBackend` (built-in or SUMO);
//!   [`monitor`]: its measurements and result (shared with the `sim_bridge` node);
//!   [`observe`]: what it measures; [`metrics`]: the §9 formulas;
//! - [`calibration`]: critical gaps G50/G85 from the simulator's human merges;
//! - [`parallel`]: all runs on worker threads; [`result`]: runs, aggregates, JSON;
//! - [`report`] and [`plots`]: `report.md` and the PNG figures; [`output`] writes them;
//!   [`compare`]: the built-in vs SUMO section (another run's `summary.json` beside this one);
//! - [`soak`]: many seeds with randomised demand, yielding share and sensor noise
//!   ([`perturb`]), counting collisions and fail-safe activations; [`soak_report`] writes
//!   its figures.
//!
//! Nothing reads a clock or iterates a hash map: the same seeds give the same bytes.
#![warn(missing_docs)]

pub mod calibration;
pub mod compare;
pub mod error;
pub mod metrics;
pub mod monitor;
pub mod observe;
pub mod output;
pub mod parallel;
pub mod perturb;
pub mod plots;
pub mod report;
pub mod result;
pub mod run;
pub mod soak;
pub mod soak_report;
pub mod source;
pub mod spec;
pub mod trace;

pub use error::ExperimentError;
pub use parallel::{Experiment, run_experiment, specs};
pub use result::{Aggregate, RunResult, Summary};
pub use run::{run_one, run_perturbed};
pub use spec::{ExperimentConfig, PerceptionKind, RunSpec, Strategy};
