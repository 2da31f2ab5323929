//! `planner`: `/perception/surroundings` + `/risk/merge` -> `/planner/state`,
//! `/planner/events` (`ManeuverEvent`) and, in the lane change, `/risk/lane_change`
//! (`LaneChangeRisk`, the decision of every cycle that evaluates one), with
//! [`riskmerge_planner::stage::PlannerStage`] (the in-process runner's code).
//!
//! Parameters: only its own section (`planner: ros__parameters:`): the planner
//! configuration (`scenario`, `merge.strategy`, `merge.merge_lane`, `merge.target_lane`,
//! `lane_change.strategy|origin_lane|target_lane`, `merge.critical_gaps.*`, …) and the
//! node's own `ego_length_m`, `neighbour_length_m`, `run.label`, `run.seed`, `risk_wait_s`
//! (`riskmerge_planner::node_params`); plus `suite.*` and `use_sim_time`. It runs no
//! calibration: with the `gap50` / `gap85` merge strategy the critical gaps of that
//! strategy (`merge.critical_gaps.gap50.lead_m` and `.lag_m`, or `gap85`) must be given by a
//! parameter file or `-p` (`riskmerge gaps --condition C --params-out FILE` writes them from
//! the calibration pass `riskmerge experiment` runs); the shipped placeholders are refused
//! (exit 2, naming `merge.critical_gaps`).
//!
//! Lockstep: the cycle of stamp t_k runs once both inputs stamped t_k are there (if the
//! risk of t_k does not come within `risk_wait_s`, e.g. the risk node rejected that input,
//! the cycle runs without it, as the runner does). Real time: every new `Surroundings`
//! runs a cycle with the newest risk; the stage's own freshness bounds make it fail safe
//! on stale inputs, and no `Surroundings` at all for longer than them is reported (ERROR
//! `inputs`). Within a cycle the events are written before the state (sim_bridge relies
//! on it). The receive loop is the shared one (`riskmerge_node::cycles`).

use std::process::ExitCode;
use std::time::Duration;

use riskmerge_msgs::riskmerge_msgs::msg::{
    LaneChangeRisk, ManeuverEvent, MergeRisk, PlannerState, Surroundings,
};
use riskmerge_node::NodeError;
use riskmerge_node::cycles::{Inputs, Node, Pairing, spin};
use riskmerge_node::help::{self, Direction, NodeHelp, TopicDoc};

use riskmerge_node::params::{ClockMode, load_extra, serve_own, shipped_defaults};
use riskmerge_node::runtime::Runtime;
use riskmerge_node::topics;
use riskmerge_params::RosArgs;
use riskmerge_planner::PlannerConfig;
use riskmerge_planner::config::{MergeStrategy, Scenario};
use riskmerge_planner::node_params::PlannerNodeParams;
use riskmerge_planner::stage::{PlannerStage, StageOutput};
use riskmerge_ros::{NodeSetup, RosPublisher};

const NAME: &str = "planner";

/// The critical-gap keys the merge strategy of `cfg` needs (none for `risk` and the lane
/// change).
fn needed_gaps(cfg: &PlannerConfig) -> &'static [&'static str] {
    match (cfg.scenario, cfg.merge.strategy) {
        (Scenario::Merge, MergeStrategy::Gap50) => &[
            "merge.critical_gaps.gap50.lead_m",
            "merge.critical_gaps.gap50.lag_m",
        ],
        (Scenario::Merge, MergeStrategy::Gap85) => &[
            "merge.critical_gaps.gap85.lead_m",
            "merge.critical_gaps.gap85.lag_m",
        ],
        _ => &[],
    }
}

/// A gap strategy's critical gaps must come from a parameter file or `-p` (the
/// calibration), never from the shipped placeholders; and be positive.
fn check_gaps(cfg: &PlannerConfig, ros_args: &RosArgs, fqn: &str) -> Result<(), NodeError> {
    let needed = needed_gaps(cfg);
    if needed.is_empty() {
        return Ok(());
    }
    let given = ros_args.params_for(fqn, NAME, "family")?;
    let missing: Vec<&str> = needed
        .iter()
        .copied()
        .filter(|k| given.get(k).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(NodeError::Missing {
            key: "merge.critical_gaps",
            message: format!(
                "strategy {:?} needs {} from the calibration (riskmerge gaps --condition C --params-out FILE, then --params-file FILE); the shipped values are placeholders",
                cfg.merge.strategy,
                missing.join(" and ")
            ),
        });
    }
    let g = &cfg.merge.critical_gaps;
    let pair = if cfg.merge.strategy == MergeStrategy::Gap50 {
        g.gap50
    } else {
        g.gap85
    };
    if !(pair.lead_m > 0.0 && pair.lag_m > 0.0) {
        return Err(NodeError::Missing {
            key: "merge.critical_gaps",
            message: format!(
                "strategy {:?} needs positive critical gaps, got lead {} m lag {} m",
                cfg.merge.strategy, pair.lead_m, pair.lag_m
            ),
        });
    }
    Ok(())
}

struct PlannerNode {
    stage: PlannerStage,
    clock_mode: ClockMode,
    input_topic: String,
    state: RosPublisher<PlannerState>,
    events: RosPublisher<ManeuverEvent>,
    lane_change_risk: RosPublisher<LaneChangeRisk>,
}

impl Node for PlannerNode {
    type Primary = Surroundings;
    type Secondary = MergeRisk;
    type Output = StageOutput;

    fn cycle(
        &mut self,
        rt: &mut Runtime,
        _ns: i64,
        s: Surroundings,
        risk: Option<MergeRisk>,
    ) -> Result<StageOutput, NodeError> {
        // The stage replaces an implausible message by "nothing known" (the cycle of its
        // stamp still runs, fail-safe, so lockstep goes on) and says why.
        // Freshness is judged at the node's clock in real time, never by the input's own
        // stamp (a late `Surroundings` is stale however it is stamped); in lockstep the
        // cycle's stamp is the node's time (sim_bridge advances only once it is answered).
        let now = rt.judge_at(self.clock_mode, &s.header.stamp);
        let o = self.stage.step(Some(&s), risk.as_ref(), &now);
        if let Some(e) = &o.rejected {
            rt.counters.rejected += 1;
            rt.warn("input", &format!("{}: rejected: {e}", self.input_topic));
        }
        if let Some(why) = &o.output.fail_safe {
            rt.counters.fail_safe += 1;
            rt.warn("fail_safe", &format!("no maneuver: {why}"));
        }
        for e in &o.events {
            self.events.publish(e.clone())?;
        }
        if let Some(l) = &o.lane_change_risk {
            self.lane_change_risk.publish(l.clone())?;
        }
        self.state.publish(o.state.clone())?;
        Ok(o)
    }

    fn republish(&mut self, o: &StageOutput) -> Result<(), NodeError> {
        if let Some(l) = &o.lane_change_risk {
            self.lane_change_risk.publish(l.clone())?;
        }
        Ok(self.state.publish(o.state.clone())?)
    }

    fn fail_safe(&self, rt: &Runtime, last: Option<(i64, &StageOutput)>) -> Option<String> {
        // Real time: no surroundings at all (perception or sim_bridge gone) is stale input
        // too, though no cycle runs to say so.
        let silent = match self.clock_mode {
            ClockMode::Realtime => {
                let now = riskmerge_ros::clock::to_msg_time(rt.clock.now());
                self.stage
                    .silence(&now, rt.quiet_s())
                    .map(|f| f.to_string())
            }
            ClockMode::Lockstep => None,
        };
        silent
            .or_else(|| last.and_then(|(_, o)| o.output.fail_safe.as_ref().map(|r| r.to_string())))
    }
}

fn run(mut ns: NodeSetup) -> Result<(), NodeError> {
    let fqn = ns.node.fully_qualified_name();
    let (text, text_name) = shipped_defaults::<PlannerConfig>()?;
    let (loaded, own) = load_extra::<PlannerConfig, PlannerNodeParams>(
        &fqn,
        ns.node.name(),
        &ns.ros_args,
        (&text, &text_name),
    )?;
    ns.node.set_qos_overrides(loaded.qos_overrides.clone());
    check_gaps(&loaded.config, &ns.ros_args, &fqn)?;
    let mut served = loaded.parameter_table(&fqn)?;
    serve_own(&mut served, &own)?;
    ns.node.serve_parameters(served)?;
    let cfg = loaded.config;
    let stage =
        PlannerStage::new(cfg, own.stage_config()).map_err(|e| NodeError::stage_config(NAME, e))?;
    let node = &mut ns.node;
    let surroundings =
        node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let risk = node.subscription::<MergeRisk>(topics::MERGE_RISK, topics::pipeline())?;
    let mut me = PlannerNode {
        stage,
        clock_mode: loaded.suite.clock_mode,
        input_topic: surroundings.topic().to_owned(),
        events: node.publisher(topics::PLANNER_EVENTS, topics::events())?,
        lane_change_risk: node.publisher(topics::LANE_CHANGE_RISK, topics::pipeline())?,
        state: node.publisher(topics::PLANNER_STATE, topics::pipeline())?,
    };
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    log::info!(
        "{} ready: {:?} {:?}/{:?} run {:?} seed {} ({:?})",
        node.fully_qualified_name(),
        cfg.scenario,
        cfg.merge.strategy,
        cfg.lane_change.strategy,
        own.run.label,
        own.run.seed,
        loaded.suite.clock_mode
    );
    let inputs = Inputs {
        primary: &surroundings,
        secondary: Some(&risk),
        pairing: Pairing::for_mode(
            loaded.suite.clock_mode,
            Some(Duration::from_secs_f64(own.risk_wait_s)),
            None,
        ),
        tick: Duration::from_millis(20),
        max_future_ns: (loaded.suite.max_future_s * 1e9) as i64,
    };
    let cycles = spin(&mut me, &mut rt, inputs, &ns.shutdown)?;
    log::info!("stopping after {cycles} cycles");
    Ok(())
}

fn help() -> Result<NodeHelp, String> {
    let q = topics::pipeline;
    let mut topics = vec![
        TopicDoc::of::<Surroundings>(Direction::In, topics::SURROUNDINGS, q()),
        TopicDoc::of::<MergeRisk>(Direction::In, topics::MERGE_RISK, q()).only("merge"),
        TopicDoc::of::<PlannerState>(Direction::Out, topics::PLANNER_STATE, q()),
        TopicDoc::of::<ManeuverEvent>(Direction::Out, topics::PLANNER_EVENTS, topics::events()),
        TopicDoc::of::<LaneChangeRisk>(Direction::Out, topics::LANE_CHANGE_RISK, q())
            .only("lane change"),
    ];
    topics.extend(help::standard_topics(true));
    let own = help::params_of::<PlannerConfig>()?
        .with_extra(help::params_of::<PlannerNodeParams>()?)
        .map_err(|e| e.to_string())?;
    Ok(NodeHelp {
        name: NAME,
        summary: "the merge FSM (METHOD §7) and the lane-change decision (METHOD §8) on the \
                  surroundings and the merge risk, as /planner/state and /planner/events",
        topics,
        params: vec![own, help::map_params()?, help::suite_params()?],
        notes: vec![
            "Shipped files: config/suite.param.yaml, config/planner.param.yaml and the road \
             config/map/merge.param.yaml (or lane_change.param.yaml). gap50/gap85 need \
             merge.critical_gaps (a file written by `riskmerge gaps`).",
        ],
    })
}

fn main() -> ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    riskmerge_node::error::main(NAME, run)
}
