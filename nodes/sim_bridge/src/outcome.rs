//! The AV's command and what a step reports.

use serde::{Deserialize, Serialize};

use crate::collision::{Collision, Sweep};
use crate::config::ScenarioConfig;
use crate::road::{OffRoad, Road};
use crate::vehicle::Vehicle;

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

/// What the run-end rule looks at after a step (both backends).
pub(crate) struct RunEnd<'a> {
    /// The collision sweep (keeps the pairs already in contact).
    pub sweep: &'a mut Sweep,
    /// Every vehicle after the step.
    pub vehicles: &'a [Vehicle],
    /// The road.
    pub road: &'a Road,
    /// The scenario.
    pub cfg: &'a ScenarioConfig,
    /// The AV's bicycle-state x, once it is inserted.
    pub ego_x: Option<f64>,
    /// Simulation time (s).
    pub time: f64,
    /// When the run (after the warm-up) started; `None` during the warm-up.
    pub run_start: Option<f64>,
}

/// The run-end rule of both backends, in priority order: a collision, the AV off the road,
/// the AV finished (`ego.finish_before_end` before the road end), the time limit
/// (`max_run_s` after the warm-up); else running.
pub(crate) fn run_end(e: RunEnd<'_>) -> StepOutcome {
    let time = e.time;
    if let Some(c) = e.sweep.first_collision(e.vehicles, time) {
        return StepOutcome::Collision(c);
    }
    if let Some(x) = e.ego_x {
        let v = e.vehicles.iter().find(|v| v.is_ego());
        if let Some(reason) = v.and_then(|v| e.road.off_road(&v.footprint())) {
            return StepOutcome::EgoOffRoad { time, reason };
        }
        if x >= e.road.length - e.cfg.ego.finish_before_end {
            return StepOutcome::EgoFinished { time };
        }
    }
    if let Some(start) = e.run_start
        && time - start >= e.cfg.max_run_s - 1e-9
    {
        return StepOutcome::TimeLimit { time };
    }
    StepOutcome::Running
}
