//! `autoware_adapter`: Autoware's `/perception/object_recognition/objects`
//! (`autoware_perception_msgs/PredictedObjects`) and `/localization/kinematic_state`
//! (`nav_msgs/Odometry`; `/localization/acceleration` when fresh) with the map file ->
//! the suite's `perception/surroundings`, with [`riskmerge_autoware_adapter::Adapter`];
//! with `publish_control`, the suite's `control/command` -> Autoware's
//! `/control/command/control_cmd` (`autoware_control_msgs/Control`).
//!
//! Parameters: its own section (`autoware_adapter: ros__parameters:`, defaults
//! `AdapterConfig::default()`); the road from the shared `map.*` group (required);
//! `suite.*` and `use_sim_time`.
//!
//! A cycle runs on every new object message (its stamp names the cycle and is the
//! output's), paired with the odometry: in lockstep the one of the same stamp, in real time
//! the newest at most `odometry_max_age_s` older (none: the surroundings are unknown). The
//! Autoware topics are absolute (as Autoware names them; remap with `-r`); the output is
//! namespace-relative like the whole pipeline. QoS of the inputs: `topics::sensor_input`
//! (best effort in real time, which matches Autoware's reliable depth-1 writers; reliable
//! in lockstep). Commands are relayed at every cycle and every tick (20 ms).

use std::process::ExitCode;
use std::time::Duration;

use riskmerge_autoware_adapter::{Adapter, AdapterConfig, control_from_ackermann};
use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::autoware_control_msgs::msg::Control;
use riskmerge_msgs::autoware_perception_msgs::msg::PredictedObjects;
use riskmerge_msgs::geometry_msgs::msg::AccelWithCovarianceStamped;
use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::riskmerge_msgs::msg::Surroundings;
use riskmerge_node::NodeError;
use riskmerge_node::cycles::{Inputs, Node, Pairing, spin};
use riskmerge_node::help::{self, Direction, NodeHelp, TopicDoc};
use riskmerge_node::params::{ClockMode, MAP_GROUP, load, serve_group, shipped_defaults};
use riskmerge_node::runtime::Runtime;
use riskmerge_node::topics;
use riskmerge_ros::{Check, NodeSetup, RosPublisher, RosSubscription};

const NAME: &str = "autoware_adapter";
/// Autoware's object list.
const OBJECTS: &str = "/perception/object_recognition/objects";
/// Autoware's ego state.
const KINEMATIC_STATE: &str = "/localization/kinematic_state";
/// Autoware's ego acceleration.
const ACCELERATION: &str = "/localization/acceleration";
/// Autoware's control command.
const CONTROL_CMD: &str = "/control/command/control_cmd";

struct Relay {
    commands: RosSubscription<AckermannDriveStamped>,
    output: RosPublisher<Control>,
}

struct AdapterNode {
    stage: Adapter,
    acceleration: RosSubscription<AccelWithCovarianceStamped>,
    newest_accel: Option<AccelWithCovarianceStamped>,
    output: RosPublisher<Surroundings>,
    relay: Option<Relay>,
}

impl AdapterNode {
    /// Takes every queued acceleration sample, keeping the newest by stamp.
    fn drain_acceleration(&mut self, rt: &mut Runtime) {
        loop {
            match self.acceleration.take() {
                Ok(Some((m, _))) => {
                    let newer = self.newest_accel.as_ref().is_none_or(|a| {
                        riskmerge_msgs::time::to_sec(&m.header.stamp)
                            >= riskmerge_msgs::time::to_sec(&a.header.stamp)
                    });
                    if newer {
                        self.newest_accel = Some(m);
                    }
                }
                Ok(None) => return,
                Err(e) => rt.read_error(&e),
            }
        }
    }

    /// Converts and publishes every queued command.
    fn relay(&mut self, rt: &mut Runtime) -> Result<(), NodeError> {
        let Some(r) = &self.relay else {
            return Ok(());
        };
        loop {
            match r.commands.take() {
                Ok(Some((cmd, _))) => match control_from_ackermann(&cmd) {
                    Ok(c) => r.output.publish(c)?,
                    Err(e) => {
                        rt.counters.rejected += 1;
                        rt.warn("command", &format!("{}: rejected: {e}", r.commands.topic()));
                    }
                },
                Ok(None) => return Ok(()),
                Err(e) => rt.read_error(&e),
            }
        }
    }
}

impl Node for AdapterNode {
    type Primary = PredictedObjects;
    type Secondary = Odometry;
    type Output = Surroundings;

    fn cycle(
        &mut self,
        rt: &mut Runtime,
        _ns: i64,
        objects: PredictedObjects,
        odometry: Option<Odometry>,
    ) -> Result<Surroundings, NodeError> {
        self.drain_acceleration(rt);
        let c = self
            .stage
            .step(&objects, odometry.as_ref(), self.newest_accel.as_ref());
        if let Some(first) = c.rejections.first() {
            rt.warn("rejected", &format!("input rejected: {first}"));
        }
        rt.counters.rejected = self.stage.rejected();
        let stale = &c.surroundings.stale_sensors;
        rt.check(if stale.is_empty() {
            Check::ok("autoware_inputs", "objects and odometry in use")
        } else {
            Check::error("autoware_inputs", format!("unusable: {}", stale.join(", ")))
        });
        self.output.publish(c.surroundings.clone())?;
        self.relay(rt)?;
        Ok(c.surroundings)
    }

    fn republish(&mut self, out: &Surroundings) -> Result<(), NodeError> {
        Ok(self.output.publish(out.clone())?)
    }

    fn tick(&mut self, rt: &mut Runtime, _last: Option<i64>) -> Result<(), NodeError> {
        self.relay(rt)
    }
}

fn run(mut ns: NodeSetup) -> Result<(), NodeError> {
    let (text, text_name) = shipped_defaults::<AdapterConfig>()?;
    let loaded = load::<AdapterConfig>(&ns.node, &ns.ros_args, (&text, &text_name))?;
    ns.node.set_qos_overrides(loaded.qos_overrides.clone());
    let fqn = ns.node.fully_qualified_name();
    let map = loaded.map(&fqn)?;
    let mut served = loaded.parameter_table(&fqn)?;
    serve_group(&mut served, &map, MAP_GROUP)?;
    ns.node.serve_parameters(served)?;
    let cfg = loaded.config;
    let publish_control = cfg.publish_control;
    let odometry_max_age_ns = (cfg.odometry_max_age_s * 1e9) as i64;
    let stage = Adapter::new(cfg, map).map_err(|e| NodeError::stage_config(NAME, e))?;
    let node = &mut ns.node;
    let mode = loaded.suite.clock_mode;
    let s = || topics::sensor_input(mode);
    let objects = node.subscription::<PredictedObjects>(OBJECTS, s())?;
    let odometry = node.subscription::<Odometry>(KINEMATIC_STATE, s())?;
    let acceleration = node.subscription::<AccelWithCovarianceStamped>(ACCELERATION, s())?;
    let output = node.publisher::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let relay = if publish_control {
        Some(Relay {
            commands: node.subscription(topics::COMMAND, topics::pipeline())?,
            output: node.publisher(CONTROL_CMD, topics::pipeline())?,
        })
    } else {
        None
    };
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    log::info!(
        "{} ready: {} + {} -> {}{}",
        node.fully_qualified_name(),
        objects.topic(),
        odometry.topic(),
        output.topic(),
        relay
            .as_ref()
            .map(|r| format!("; {} -> {}", r.commands.topic(), r.output.topic()))
            .unwrap_or_default()
    );
    let mut me = AdapterNode {
        stage,
        acceleration,
        newest_accel: None,
        output,
        relay,
    };
    let inputs = Inputs {
        primary: &objects,
        secondary: Some(&odometry),
        pairing: Pairing::for_mode(mode, None, Some(odometry_max_age_ns)),
        tick: Duration::from_millis(20),
        max_future_ns: (loaded.suite.max_future_s * 1e9) as i64,
    };
    let cycles = spin(&mut me, &mut rt, inputs, &ns.shutdown)?;
    log::info!("stopping after {cycles} cycles");
    Ok(())
}

fn help() -> Result<NodeHelp, String> {
    use Direction::{In, Out};
    let q = topics::pipeline;
    let s = || topics::sensor_input(ClockMode::Realtime);
    let rt = "real time; reliable in lockstep";
    let control = "with publish_control";
    let mut topics = vec![
        TopicDoc::of::<PredictedObjects>(In, OBJECTS, s()).only(rt),
        TopicDoc::of::<Odometry>(In, KINEMATIC_STATE, s()).only(rt),
        TopicDoc::of::<AccelWithCovarianceStamped>(In, ACCELERATION, s()).only(rt),
        TopicDoc::of::<Surroundings>(Out, topics::SURROUNDINGS, q()),
        TopicDoc::of::<AckermannDriveStamped>(In, topics::COMMAND, q()).only(control),
        TopicDoc::of::<Control>(Out, CONTROL_CMD, q()).only(control),
    ];
    topics.extend(help::standard_topics(true));
    Ok(NodeHelp {
        name: NAME,
        summary: "the AV's surroundings (lane, ego state, lead and lag) from Autoware's \
                  PredictedObjects and kinematic state on the map file's road, as \
                  /perception/surroundings; optionally the suite's command as Autoware's \
                  control_cmd",
        topics,
        params: vec![
            help::params_of::<AdapterConfig>()?,
            help::map_params()?,
            help::suite_params()?,
        ],
        notes: vec![
            "Shipped files: config/suite.param.yaml, config/autoware_adapter.param.yaml and the \
             road config/map/merge.param.yaml (or lane_change.param.yaml), which is required. \
             The map frame is taken to be the map file's road frame.",
        ],
    })
}

fn main() -> ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    riskmerge_node::error::main(NAME, run)
}
