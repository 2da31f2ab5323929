//! Words for run traces (the `trace_run` and `soak_trace` examples): where the other vehicle
//! of a collision was, relative to the AV.

use riskmerge_sim_bridge::{Collision, EGO_ID, Sim};

/// `# hit vehicle …` for collision `c` of `sim`: the other vehicle's id, lane and target
/// lane, its offset from the AV (dx > 0: ahead; dy > 0: to the left), speed and
/// acceleration, and the AV's speed, lateral position, heading and lane. `None` when the AV
/// or the other vehicle is no longer in the simulation.
pub fn collision_line(sim: &Sim, c: &Collision) -> Option<String> {
    let ego = sim.ego()?;
    let other = if c.a == EGO_ID { c.b } else { c.a };
    let v = sim.vehicle(other)?;
    Some(format!(
        "# hit vehicle {} (lane {:?}, target {:?}): dx = {:.2} m, dy = {:.2} m, v = {:.2}, a = {:.2}; AV v = {:.2}, y = {:.2}, psi = {:.3}, lane {:?}",
        v.id,
        v.lane,
        v.target_lane,
        v.x - ego.x,
        v.y - ego.y,
        v.speed,
        v.accel,
        ego.speed,
        ego.y,
        ego.heading,
        ego.lane
    ))
}

/// The AV stack of one run, for tracing: risk, planner and controller stages set up as
/// [`crate::run::run_one`] sets them up, stepped one cycle at a time.
pub struct Stack {
    risk: riskmerge_risk_assessment::stage::RiskStage,
    planner: riskmerge_planner::stage::PlannerStage,
    controller: crate::controller::ControllerStage,
}

/// One cycle of a [`Stack`]: the posteriors (none when the risk stage rejected the
/// input), the planner's output and the command.
pub struct Cycle {
    /// `/risk/merge`.
    pub risk: Option<riskmerge_msgs::riskmerge_msgs::msg::MergeRisk>,
    /// The planner stage's output.
    pub planner: riskmerge_planner::stage::StageOutput,
    /// `/control/command`.
    pub command: riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped,
}

impl Stack {
    /// The stack of `spec` on `sim` with `cfg`'s node configurations; `gaps` are the
    /// critical gaps of a gap strategy.
    pub fn new(
        spec: &crate::spec::RunSpec,
        cfg: &crate::spec::ExperimentConfig,
        sim: &Sim,
        gaps: Option<riskmerge_planner::config::CriticalGaps>,
    ) -> Result<Self, riskmerge_run::RunError> {
        let pcfg = crate::run::planner_config(spec, &cfg.planner, &sim.mission())?;
        let mut planner = riskmerge_planner::stage::PlannerStage::new(
            pcfg,
            riskmerge_planner::stage::StageConfig {
                ego_length_m: cfg.controller.vehicle.length,
                neighbour_length_m: cfg.neighbour_length_m,
                scenario_label: spec.label(),
                seed: spec.seed,
            },
        )?;
        if let Some(g) = gaps {
            planner.set_critical_gaps(g);
        }
        Ok(Stack {
            risk: riskmerge_risk_assessment::stage::RiskStage::new(cfg.risk.clone())?,
            planner,
            controller: crate::controller::ControllerStage::new(
                &cfg.controller,
                sim.road().lane_width,
            )?,
        })
    }

    /// One cycle on surroundings `s` at `stamp`.
    pub fn step(
        &mut self,
        s: &riskmerge_msgs::riskmerge_msgs::msg::Surroundings,
        stamp: &riskmerge_msgs::builtin_interfaces::msg::Time,
    ) -> Cycle {
        let risk = self.risk.step(s).ok();
        let planner = self.planner.step(Some(s), risk.as_ref(), stamp);
        let command = self.controller.step(s, &planner.state, stamp);
        Cycle {
            risk,
            planner,
            command,
        }
    }
}
