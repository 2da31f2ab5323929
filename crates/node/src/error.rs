//! Why a node stopped, by cause, with the process exit status of each cause (2 for a
//! configuration error, 1 for a run-time failure), and the one `main` every node binary
//! shares ([`main`]).

use std::process::ExitCode;

use riskmerge_params::ParamError;
use riskmerge_ros::{NodeSetup, RosError, SetupError, setup_node};
use thiserror::Error;

/// Why a node stopped.
#[derive(Debug, Error)]
pub enum NodeError {
    /// The node could not start (bad `--ros-args`, environment, names, signal handler).
    #[error(transparent)]
    Setup(Box<SetupError>),
    /// A parameter file or `-p` override is wrong (names the file, key and range).
    #[error(transparent)]
    Params(Box<ParamError>),
    /// DDS failed (or refused a name: then a configuration error).
    #[error(transparent)]
    Dds(Box<RosError>),
    /// The node's stage rejected its (syntactically valid) configuration.
    #[error("{what} configuration: {message}")]
    StageConfig {
        /// Which configuration (e.g. `planner`, `perception`).
        what: &'static str,
        /// Why.
        message: String,
    },
    /// A configuration the node cannot run with, beyond a single parameter (e.g. a
    /// backend that cannot start).
    #[error("{0}")]
    Config(String),
    /// A required parameter is missing or unusable for this run (names the key).
    #[error("parameter {key}: {message}")]
    Missing {
        /// The parameter's dotted name.
        key: &'static str,
        /// What is wrong with it.
        message: String,
    },
    /// A failure while running (timeout, lost peer, a stage failing at run time).
    #[error("{0}")]
    Run(String),
}

impl From<SetupError> for NodeError {
    fn from(e: SetupError) -> Self {
        NodeError::Setup(Box::new(e))
    }
}

impl From<ParamError> for NodeError {
    fn from(e: ParamError) -> Self {
        NodeError::Params(Box::new(e))
    }
}

impl From<RosError> for NodeError {
    fn from(e: RosError) -> Self {
        NodeError::Dds(Box::new(e))
    }
}

impl NodeError {
    /// The stage's configuration `what` was rejected with `e`.
    pub fn stage_config(what: &'static str, e: impl std::fmt::Display) -> Self {
        NodeError::StageConfig {
            what,
            message: e.to_string(),
        }
    }

    /// Process exit status: 2 for a configuration error, 1 for a run-time failure.
    pub fn exit_code(&self) -> u8 {
        match self {
            NodeError::Setup(e) => e.exit_code(),
            NodeError::Params(_)
            | NodeError::StageConfig { .. }
            | NodeError::Config(_)
            | NodeError::Missing { .. } => 2,
            NodeError::Dds(e) if e.is_config_error() => 2,
            NodeError::Dds(_) | NodeError::Run(_) => 1,
        }
    }
}

/// Turns `r` into the process exit status of node `name`, logging a failure (and writing
/// it to stderr as `name: message`).
pub fn exit_with(name: &str, r: Result<(), NodeError>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            log::error!("{e}");
            eprintln!("{name}: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// The `main` of a node binary: starts node `name` in namespace `/` from the process
/// arguments (`--ros-args …`), runs `run` on it and returns its exit status.
pub fn main(name: &str, run: impl FnOnce(NodeSetup) -> Result<(), NodeError>) -> ExitCode {
    let r = setup_node(name, "/", std::env::args().skip(1))
        .map_err(NodeError::from)
        .and_then(run);
    exit_with(name, r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn configuration_errors_exit_2_run_time_failures_1() {
        let params = ParamError::Invalid {
            key: "rate_hz".into(),
            origin: "f.yaml:3".into(),
            node: "/planner".into(),
            msg: "out of range".into(),
        };
        assert_eq!(NodeError::from(params).exit_code(), 2);
        assert_eq!(NodeError::stage_config("planner", "bad").exit_code(), 2);
        let missing = NodeError::Missing {
            key: "merge.critical_gaps",
            message: "absent".into(),
        };
        assert_eq!(missing.exit_code(), 2);
        assert_eq!(missing.to_string(), "parameter merge.critical_gaps: absent");
        assert_eq!(NodeError::Config("backend".into()).exit_code(), 2);
        assert_eq!(NodeError::Run("timeout".into()).exit_code(), 1);
        assert_eq!(
            NodeError::stage_config("perception", "lane_width_m <= 0").to_string(),
            "perception configuration: lane_width_m <= 0"
        );
    }
}
