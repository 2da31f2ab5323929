//! Errors of the experiment runner (a collision or a failed merge is a result, not an error).

use std::path::PathBuf;

/// Why an experiment could not be run or written.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The simulator rejected its configuration.
    #[error("simulator configuration: {0}")]
    Sim(#[from] riskmerge_sim_bridge::ConfigError),
    /// The traffic backend could not start or failed during a run (e.g. no `sumo`
    /// executable; the message says how to install it).
    #[error("traffic backend: {0}")]
    Backend(riskmerge_sim_bridge::BackendError),
    /// The planner rejected its configuration.
    #[error("planner configuration: {0}")]
    Planner(#[from] riskmerge_planner::ConfigError),
    /// The controller rejected its configuration.
    #[error("controller configuration: {0}")]
    Controller(#[from] riskmerge_control::ConfigError),
    /// The risk models could not be built.
    #[error("risk configuration: {0}")]
    Risk(#[from] riskmerge_risk_assessment::RiskError),
    /// The simulator has no AV (its configuration does not insert one).
    #[error("the simulation has no AV (ScenarioConfig.insert_ego is false)")]
    NoEgo,
    /// A strategy that does not belong to the scenario.
    #[error("strategy `{strategy}` does not apply to the {scenario} scenario")]
    StrategyMismatch {
        /// Strategy name.
        strategy: &'static str,
        /// Scenario name.
        scenario: &'static str,
    },
    /// The sensors or the perception stage rejected their configuration.
    #[error("sensors / perception configuration: {0}")]
    Perception(String),
    /// Writing an output file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The `summary.json` to compare with could not be read.
    #[error("--compare {path}: {message}")]
    Compare {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// Drawing a plot failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// A worker thread panicked (a defect, reported rather than hidden).
    #[error("a worker thread panicked while running {0}")]
    Worker(String),
}

// By hand, not `#[from]`: the backend's message is already part of this one, so it is not
// also a `source` (error chains would print it twice).
impl From<riskmerge_sim_bridge::BackendError> for ExperimentError {
    fn from(e: riskmerge_sim_bridge::BackendError) -> Self {
        ExperimentError::Backend(e)
    }
}
