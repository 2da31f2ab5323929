//! `controller`: `/perception/surroundings` + `/planner/state` -> `/control/command`
//! (`ackermann_msgs/AckermannDriveStamped`: acceleration, steering angle, speed one step
//! ahead), with the IDM + lateral MPC controller stage of the in-process runner.
//!
//! Parameters: only its own section (`controller: ros__parameters:`, with
//! `fail_safe.planner_timeout_s` and `fail_safe.safe_decel_mps2`), the lane width of the
//! shared map (`map.lane_width_m`, `config/map/<scenario>.param.yaml`, required), `suite.*`
//! and `use_sim_time`.
//!
//! Lockstep: the command of stamp t_k is computed once both inputs stamped t_k are there.
//! Real time: every new `Surroundings` gives a command with the newest planner state.
//! **Fail-safe**: with no planner state, or one older than `fail_safe.planner_timeout_s`
//! by the node's clock (real time; the cycle's stamp in lockstep), the controller keeps its current lane and decelerates at `fail_safe.safe_decel_mps2`
//! (ERROR on `/diagnostics` until the planner is back). A non-finite command is never
//! published: it is replaced by the same safe command. With no `Surroundings` for
//! `fail_safe.planner_timeout_s` in real time (perception gone) it publishes the hold
//! command (straight wheels, the same deceleration) every `1 / suite.rate_hz`, stamped with
//! the node clock. The receive loop is the shared one (`riskmerge_node::cycles`).

use std::process::ExitCode;
use std::time::Duration;

use riskmerge_control::ControllerConfig;
use riskmerge_control::stage::{ControllerStage, Fallback};
use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::riskmerge_msgs::msg::{PlannerState, Surroundings};
use riskmerge_node::NodeError;
use riskmerge_node::cycles::{Inputs, Node, Pairing, spin};
use riskmerge_node::help::{self, Direction, NodeHelp, TopicDoc};
use riskmerge_node::params::{ClockMode, MAP_GROUP, load, serve_group, shipped_defaults};
use riskmerge_node::runtime::Runtime;
use riskmerge_node::topics;
use riskmerge_ros::{NodeSetup, RosPublisher, RosTime};

const NAME: &str = "controller";

struct ControllerNode {
    stage: ControllerStage,
    clock_mode: ClockMode,
    tick_ns: i64,
    input_topic: String,
    command: RosPublisher<AckermannDriveStamped>,
    /// The last cycle ran on the safe planner state.
    planner_silent: bool,
    /// Real time: perception silent, hold commands going out.
    perception_silent: bool,
    /// The last cycle's surroundings were late (the stale hold).
    stale: Option<String>,
    last_hold_ns: i64,
}

impl Node for ControllerNode {
    type Primary = Surroundings;
    type Secondary = PlannerState;
    type Output = AckermannDriveStamped;

    fn cycle(
        &mut self,
        rt: &mut Runtime,
        _ns: i64,
        s: Surroundings,
        p: Option<PlannerState>,
    ) -> Result<AckermannDriveStamped, NodeError> {
        // The stage applies the fail-safe policies (planner silence, implausible input,
        // non-finite command). The planner state's age is judged at the node's clock in
        // real time (a late state is stale however it is stamped); in lockstep the cycle's
        // stamp is the node's time (sim_bridge advances only once this step is answered).
        let now = rt.judge_at(self.clock_mode, &s.header.stamp);
        let out = self.stage.step(&s, p.as_ref(), &now);
        self.planner_silent = out.planner_silent;
        self.stale = match &out.fallback {
            Some(f @ Fallback::StaleSurroundings { .. }) => Some(f.to_string()),
            _ => None,
        };
        if let Some(f) = &out.planner_fault {
            rt.counters.rejected += 1;
            rt.warn("planner_state", &format!("/planner/state: {f}"));
        }
        if self.planner_silent {
            rt.counters.fail_safe += 1;
        }
        match &out.fallback {
            None => self.perception_silent = false,
            Some(Fallback::Implausible(e)) => {
                rt.counters.rejected += 1;
                rt.warn("input", &format!("{}: rejected: {e}", self.input_topic));
            }
            Some(f @ Fallback::StaleSurroundings { .. }) => {
                rt.counters.fail_safe += 1;
                rt.warn("stale", &format!("{}: {f}", self.input_topic));
                self.perception_silent = false;
            }
            Some(f @ (Fallback::NonFiniteCommand | Fallback::NonFiniteSafeCommand)) => {
                rt.counters.rejected += 1;
                rt.warn("command", &f.to_string());
                self.perception_silent = false;
            }
        }
        self.command.publish(out.command.clone())?;
        Ok(out.command)
    }

    fn republish(&mut self, c: &AckermannDriveStamped) -> Result<(), NodeError> {
        Ok(self.command.publish(c.clone())?)
    }

    fn admit_secondary(&mut self, rt: &mut Runtime, p: PlannerState) -> Option<PlannerState> {
        if p.accel_override_mps2.is_finite() {
            Some(p)
        } else {
            rt.counters.rejected += 1;
            rt.warn(
                "state",
                "non-finite accel_override_mps2 in /planner/state rejected",
            );
            None
        }
    }

    fn tick(&mut self, rt: &mut Runtime, _last: Option<i64>) -> Result<(), NodeError> {
        // Real time, perception silent: nothing to steer by, so straight wheels and
        // comfortable braking, once per period, until surroundings come back.
        if self.clock_mode != ClockMode::Realtime {
            return Ok(());
        }
        let now = rt.clock.now().nanos();
        let stamp = riskmerge_ros::clock::to_msg_time(RosTime::from_nanos(now));
        if let Some(hold) = self
            .stage
            .silence(&stamp, rt.quiet_s())
            .filter(|_| now > self.last_hold_ns + self.tick_ns)
        {
            self.command.publish(hold)?;
            self.last_hold_ns = now;
            self.perception_silent = true;
            rt.warn(
                "silent",
                "no /perception/surroundings: holding straight wheels and braking",
            );
        }
        Ok(())
    }

    fn fail_safe(
        &self,
        _rt: &Runtime,
        _last: Option<(i64, &AckermannDriveStamped)>,
    ) -> Option<String> {
        if self.perception_silent {
            Some("perception silent: straight wheels and braking".to_owned())
        } else if let Some(why) = &self.stale {
            Some(why.clone())
        } else {
            self.planner_silent
                .then(|| "planner silent: holding the lane and decelerating".to_owned())
        }
    }
}

fn run(mut ns: NodeSetup) -> Result<(), NodeError> {
    let fqn = ns.node.fully_qualified_name();
    let (text, text_name) = shipped_defaults::<ControllerConfig>()?;
    let loaded = load::<ControllerConfig>(&ns.node, &ns.ros_args, (&text, &text_name))?;
    ns.node.set_qos_overrides(loaded.qos_overrides.clone());
    let map = loaded.map(&fqn)?;
    let mut served = loaded.parameter_table(&fqn)?;
    serve_group(&mut served, &map, MAP_GROUP)?;
    ns.node.serve_parameters(served)?;
    let mut stage =
        ControllerStage::new(&loaded.config, &map).map_err(|e| NodeError::stage_config(NAME, e))?;
    if loaded.suite.clock_mode == ClockMode::Realtime {
        // The clock's zero-order hold: a command computed from the Surroundings of t acts
        // from the next period of the clock on (in lockstep, sim_bridge waits for it).
        let period = 1.0 / loaded.suite.rate_hz;
        stage.add_input_delay_steps((period / loaded.config.mpc.dt).round().max(1.0) as usize);
    }
    let timeout_ns = (loaded.config.fail_safe.planner_timeout_s * 1e9) as i64;
    let node = &mut ns.node;
    let surroundings =
        node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let planner = node.subscription::<PlannerState>(topics::PLANNER_STATE, topics::pipeline())?;
    let mut me = ControllerNode {
        stage,
        clock_mode: loaded.suite.clock_mode,
        tick_ns: (1e9 / loaded.suite.rate_hz) as i64,
        input_topic: surroundings.topic().to_owned(),
        command: node.publisher(topics::COMMAND, topics::pipeline())?,
        planner_silent: false,
        perception_silent: false,
        stale: None,
        last_hold_ns: i64::MIN / 2,
    };
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    log::info!(
        "{} ready ({:?}; the MPC compensates an input delay of {} step(s))",
        node.fully_qualified_name(),
        loaded.suite.clock_mode,
        me.stage.input_delay_steps()
    );
    let inputs = Inputs {
        primary: &surroundings,
        secondary: Some(&planner),
        pairing: Pairing::for_mode(loaded.suite.clock_mode, None, Some(timeout_ns)),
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
        TopicDoc::of::<PlannerState>(Direction::In, topics::PLANNER_STATE, q()),
        TopicDoc::of::<AckermannDriveStamped>(Direction::Out, topics::COMMAND, q()),
    ];
    topics.extend(help::standard_topics(true));
    Ok(NodeHelp {
        name: NAME,
        summary: "IDM speed and MPC steering (METHOD §8) following the planner's state, with \
                  the fail-safe holds, as /control/command",
        topics,
        params: vec![
            help::params_of::<ControllerConfig>()?,
            help::map_params()?,
            help::suite_params()?,
        ],
        notes: vec![
            "Shipped files: config/suite.param.yaml, config/controller.param.yaml and the road \
             config/map/merge.param.yaml (or lane_change.param.yaml), which is required.",
        ],
    })
}

fn main() -> ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    riskmerge_node::error::main(NAME, run)
}
