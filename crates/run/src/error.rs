//! Errors of a run (a collision or a failed merge is a result, not an error).

/// Why a run (or a calibration pass) could not be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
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
}

// By hand, not `#[from]`: the backend's message is already part of this one, so it is not
// also a `source` (error chains would print it twice).
impl From<riskmerge_sim_bridge::BackendError> for RunError {
    fn from(e: riskmerge_sim_bridge::BackendError) -> Self {
        RunError::Backend(e)
    }
}
