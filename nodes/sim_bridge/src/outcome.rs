//! The AV's command and what a step reports.

use serde::{Deserialize, Serialize};

use crate::collision::Collision;
use crate::road::OffRoad;

/// The AV's command for one step, held constant over it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct EgoCommand {
    /// Longitudinal acceleration (m/s²), clamped to the AV's limits.
    pub accel: f64,
    /// Front-wheel steering angle (rad, positive to the left), clamped to ±max_steer.
    pub steer: f64,
}

/// Result of [`crate::Sim::step`]. Every variant except `Running` and `InvalidCommand` is
/// terminal: later calls return it again without advancing time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum StepOutcome {
    /// The run goes on.
    Running,
    /// Two footprints overlap (the AV or any two humans).
    Collision(Collision),
    /// The AV's footprint left the paved road (e.g. ran past the merge lane's end).
    EgoOffRoad {
        /// Simulation time (s).
        time: f64,
        /// Which boundary.
        reason: OffRoad,
    },
    /// The AV reached the end of the simulated section.
    EgoFinished {
        /// Simulation time (s).
        time: f64,
    },
    /// `max_run_s` passed since the AV's insertion (or since the warm-up without an AV).
    TimeLimit {
        /// Simulation time (s).
        time: f64,
    },
    /// The command had a non-finite field; nothing was advanced (not terminal).
    InvalidCommand,
}

impl StepOutcome {
    /// Whether the run has ended.
    pub fn is_terminal(&self) -> bool {
        !matches!(self, StepOutcome::Running | StepOutcome::InvalidCommand)
    }
}
