//! The planner: the FSM the configuration's `scenario` selects, behind one `step`.

use crate::config::{ConfigError, CriticalGaps, PlannerConfig, Scenario};
use crate::inputs::PlannerInputs;
use crate::lane_change::LaneChangeFsm;
use crate::merge::MergeFsm;
use crate::output::PlannerOutput;

/// Either FSM.
#[derive(Debug, Clone)]
pub enum Planner {
    /// Merge scenario.
    Merge(MergeFsm),
    /// Lane-change scenario.
    LaneChange(LaneChangeFsm),
}

impl Planner {
    /// Validates `cfg` and builds the FSM of `cfg.scenario`.
    pub fn new(cfg: PlannerConfig) -> Result<Self, ConfigError> {
        Ok(match cfg.scenario {
            Scenario::Merge => Planner::Merge(MergeFsm::new(cfg)?),
            Scenario::LaneChange => Planner::LaneChange(LaneChangeFsm::new(cfg)?),
        })
    }

    /// One step at time `now` (s).
    pub fn step(&mut self, inputs: &PlannerInputs, now: f64) -> PlannerOutput {
        match self {
            Planner::Merge(m) => m.step(inputs, now),
            Planner::LaneChange(l) => l.step(inputs, now),
        }
    }

    /// Replaces the merge critical gaps (no effect on the lane-change FSM).
    pub fn set_critical_gaps(&mut self, gaps: CriticalGaps) {
        if let Planner::Merge(m) = self {
            m.set_critical_gaps(gaps);
        }
    }
}
