//! The run's metrics inside `sim_bridge`: the experiment runner's own
//! [`riskmerge_experiment::monitor::RunMonitor`] (one code path for the in-process and the
//! DDS summaries), re-exported here for the node binaries.

pub use riskmerge_experiment::monitor::{RunMonitor, summary_json};
