//! One riskmerge run, composed: what to run, how the planner is configured for it, the
//! critical gaps of the gap strategies, the in-process lockstep run and its result — the
//! layer between the node libraries and the experiment harness (`riskmerge_experiment`,
//! many seeds) and the DDS wiring (`sim_bridge`, `riskmerge run`, `riskmerge gaps`).
//!
//! In one process, in lockstep at the simulator's 0.02 s step, every stage sees exactly the
//! messages a node would receive:
//!
//! backend → [`source`] (`Surroundings`) → `riskmerge_risk_assessment::stage` (`MergeRisk`) →
//! `riskmerge_planner::stage` (`PlannerState`, `ManeuverEvent`) → `riskmerge_control::stage`
//! (`AckermannDriveStamped`) → backend.
//!
//! - [`spec`]: [`Strategy`] and its names, [`RunSpec`], [`PerceptionKind`],
//!   [`ExperimentConfig`] (the node configurations and settings of a run);
//! - [`run`]: [`planner_config`] (the planner configuration of a run), [`run_one`] and
//!   [`run_perturbed`] (one run on a `riskmerge_sim_bridge::TrafficBackend`, built-in or
//!   SUMO); [`perturb`]: the soak's per-run changes;
//! - [`calibration`]: [`calibrate`], the critical gaps G50/G85 from the simulator's human
//!   merges;
//! - [`monitor`]: [`RunMonitor`], the measurements of a run (shared with the `sim_bridge`
//!   node, so the in-process and the DDS summaries come from one code path) and
//!   [`summary_json`], the one-line summary; [`observe`]: what it measures; [`metrics`]:
//!   the §9 formulas; [`result`]: [`RunResult`].
//!
//! Seconds ↔ stamps use the one conversion of `riskmerge_msgs::time`. Nothing reads a
//! clock or iterates a hash map: the same seed gives the same bytes.
#![warn(missing_docs)]

pub mod calibration;
pub mod error;
pub mod metrics;
pub mod monitor;
pub mod observe;
pub mod perturb;
pub mod result;
pub mod run;
pub mod source;
pub mod spec;

pub use calibration::{Calibration, calibrate};
pub use error::RunError;
pub use monitor::{MonitorConfig, RunMonitor, summary_json};
pub use result::{RunDetail, RunResult};
pub use run::{planner_config, run_one, run_perturbed};
pub use spec::{Evaluation, ExperimentConfig, PerceptionKind, RunSpec, Strategy};
