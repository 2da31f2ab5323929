//! `perception`: the AV's raw sensors (`/sensors/...`: two lane cameras, four radars, GPS)
//! and the odometry's twist (`/odom`, `nav_msgs/Odometry`: the ego speed and yaw rate; its
//! pose is not read; never ground truth) -> `/perception/surroundings`, with
//! [`riskmerge_perception::Perception`] (lane index, cross-track and heading error,
//! remaining distance, lead/lag/lag2/front/following with gap, speed and acceleration from
//! tracks associated over time).
//!
//! Parameters: its own section (`perception: ros__parameters:`, defaults
//! `PerceptionConfig::default()`), including `target_lane` (the mission's target lane);
//! the road from the shared `map.*` group (`config/map/<scenario>.param.yaml`, required:
//! lane width, rightmost and leftmost lane, merge end); `suite.*` and `use_sim_time`.
//!
//! A cycle runs on every new `/clock` value t_k (reliable, so none is missed in lockstep):
//! sim_bridge writes the sensor messages of step k before `/clock` t_k, so every sensor
//! message of the step is in when the cycle runs. A repeated t_k (a lockstep resend)
//! re-publishes the cached output (the shared loop, `riskmerge_node::cycles`). Bad sensor
//! messages are rejected by the stage (counted per reason) and reported on `/diagnostics`;
//! so are stale sensor streams (check `sensors`: ERROR naming them while any is,
//! `Surroundings.stale_sensors`).

use std::process::ExitCode;
use std::time::Duration;

use riskmerge_msgs::nav_msgs::msg::Odometry;
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::{LaneMarking, Surroundings};
use riskmerge_msgs::rosgraph_msgs::msg::Clock as ClockMsg;
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use riskmerge_node::NodeError;
use riskmerge_node::cycles::{Inputs, NoSecondary, Node, Pairing, spin};
use riskmerge_node::help::{self, Direction, NodeHelp, TopicDoc};

use riskmerge_node::params::{MAP_GROUP, load, serve_group, shipped_defaults};
use riskmerge_node::runtime::Runtime;
use riskmerge_node::topics;
use riskmerge_perception::{Perception, PerceptionConfig, PerceptionInputs};
use riskmerge_ros::{Check, NodeSetup, RosPublisher, RosSubscription};
use serde::de::DeserializeOwned;

const NAME: &str = "perception";

/// Takes every queued sample of `sub` into `into` (unreadable ones counted).
fn drain<T: DeserializeOwned + 'static>(
    sub: &RosSubscription<T>,
    into: &mut Vec<T>,
    rt: &mut Runtime,
) {
    loop {
        match sub.take() {
            Ok(Some((m, _))) => into.push(m),
            Ok(None) => return,
            Err(e) => rt.read_error(&e),
        }
    }
}

/// The `sensors` check: ERROR naming the stale streams (the planner starts no maneuver
/// on such surroundings), OK when every stream is fresh.
fn sensors_check(stale: &[String]) -> Check {
    if stale.is_empty() {
        Check::ok("sensors", "every sensor stream fresh")
    } else {
        Check::error("sensors", format!("stale: {}", stale.join(", ")))
            .with("stale_streams", stale.len())
    }
}

/// The sensor subscriptions read at each cycle.
struct Sensors {
    left: RosSubscription<LaneMarking>,
    right: RosSubscription<LaneMarking>,
    radars: Vec<RosSubscription<RadarTracks>>,
    gps: RosSubscription<NavSatFix>,
    odometry: RosSubscription<Odometry>,
}

struct PerceptionNode {
    stage: Perception,
    target_lane: u8,
    sensors: Sensors,
    output: RosPublisher<Surroundings>,
}

impl Node for PerceptionNode {
    type Primary = ClockMsg;
    type Secondary = NoSecondary;
    type Output = Surroundings;

    fn cycle(
        &mut self,
        rt: &mut Runtime,
        ns: i64,
        _clock: ClockMsg,
        _: Option<NoSecondary>,
    ) -> Result<Surroundings, NodeError> {
        let mut inputs = PerceptionInputs {
            target_lane: Some(self.target_lane),
            ..PerceptionInputs::default()
        };
        let s = &self.sensors;
        drain(&s.left, &mut inputs.cameras, rt);
        drain(&s.right, &mut inputs.cameras, rt);
        for r in &s.radars {
            drain(r, &mut inputs.radars, rt);
        }
        drain(&s.gps, &mut inputs.gps, rt);
        drain(&s.odometry, &mut inputs.odometry, rt);
        // The in-process runner's conversion of the same stamp (riskmerge_msgs::time).
        let out = self
            .stage
            .step(&inputs, riskmerge_msgs::time::nanos_to_sec(ns));
        rt.check(sensors_check(&out.stale_sensors));
        if !out.stale_sensors.is_empty() {
            let list = out.stale_sensors.join(", ");
            rt.warn(
                "stale",
                &format!("stale sensor streams: {list}; no maneuver starts until they are back"),
            );
        }
        let (recent, more) = self.stage.rejections().recent();
        if let Some(first) = recent.first() {
            let n = recent.len() as u64 + more;
            rt.warn(
                "rejected",
                &format!("{n} sensor input(s) rejected, e.g. {}", first.detail),
            );
        }
        rt.counters.rejected = self.stage.rejections().total();
        self.output.publish(out.clone())?;
        Ok(out)
    }

    fn republish(&mut self, out: &Surroundings) -> Result<(), NodeError> {
        Ok(self.output.publish(out.clone())?)
    }
}

fn run(mut ns: NodeSetup) -> Result<(), NodeError> {
    let (text, text_name) = shipped_defaults::<PerceptionConfig>()?;
    let loaded = load::<PerceptionConfig>(&ns.node, &ns.ros_args, (&text, &text_name))?;
    ns.node.set_qos_overrides(loaded.qos_overrides.clone());
    let fqn = ns.node.fully_qualified_name();
    let map = loaded.map(&fqn)?;
    let mut served = loaded.parameter_table(&fqn)?;
    serve_group(&mut served, &map, MAP_GROUP)?;
    ns.node.serve_parameters(served)?;
    let cfg = loaded.config;
    let target_lane = cfg.target_lane;
    let stage = Perception::new(cfg, map).map_err(|e| NodeError::stage_config(NAME, e))?;
    let node = &mut ns.node;
    let q = topics::pipeline;
    // Sensors and /clock: best effort in real time, so standard drivers match (topics.rs).
    let mode = loaded.suite.clock_mode;
    let s = || topics::sensor_input(mode);
    let clock = node.subscription::<ClockMsg>(riskmerge_ros::clock::CLOCK_TOPIC, s())?;
    let mut radars = Vec::new();
    for t in topics::RADARS {
        radars.push(node.subscription::<RadarTracks>(t, s())?);
    }
    let sensors = Sensors {
        left: node.subscription(topics::CAMERA_LEFT, s())?,
        right: node.subscription(topics::CAMERA_RIGHT, s())?,
        radars,
        gps: node.subscription(topics::GPS, s())?,
        odometry: node.subscription(topics::ODOMETRY, s())?,
    };
    let output = node.publisher::<Surroundings>(topics::SURROUNDINGS, q())?;
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    log::info!(
        "{} ready: sensors -> {}",
        node.fully_qualified_name(),
        output.topic()
    );
    let mut me = PerceptionNode {
        stage,
        target_lane,
        sensors,
        output,
    };
    let inputs = Inputs {
        primary: &clock,
        secondary: None,
        pairing: Pairing::Single,
        tick: Duration::from_millis(100),
        max_future_ns: (loaded.suite.max_future_s * 1e9) as i64,
    };
    let cycles = spin(&mut me, &mut rt, inputs, &ns.shutdown)?;
    log::info!("stopping after {cycles} cycles");
    Ok(())
}

fn help() -> Result<NodeHelp, String> {
    use Direction::{In, Out};
    let q = topics::pipeline;
    let s = || topics::sensor_input(riskmerge_node::params::ClockMode::Realtime);
    let rt = "real time; reliable in lockstep";
    let clock = riskmerge_ros::clock::CLOCK_TOPIC;
    let mut topics = vec![TopicDoc::of::<ClockMsg>(In, clock, s()).only(rt)];
    for t in topics::RADARS {
        topics.push(TopicDoc::of::<RadarTracks>(In, t, s()).only(rt));
    }
    topics.push(TopicDoc::of::<LaneMarking>(In, topics::CAMERA_LEFT, s()).only(rt));
    topics.push(TopicDoc::of::<LaneMarking>(In, topics::CAMERA_RIGHT, s()).only(rt));
    topics.push(TopicDoc::of::<NavSatFix>(In, topics::GPS, s()).only(rt));
    topics.push(TopicDoc::of::<Odometry>(In, topics::ODOMETRY, s()).only(rt));
    topics.push(TopicDoc::of::<Surroundings>(Out, topics::SURROUNDINGS, q()));
    topics.extend(help::standard_topics(false));
    Ok(NodeHelp {
        name: NAME,
        summary: "the AV's surroundings (lanes, ego state, tracked lead and lag) from the \
                  cameras' lane markings, four radars, GPS and the twist of /odom, every /clock \
                  step, as /perception/surroundings",
        topics,
        params: vec![
            help::params_of::<PerceptionConfig>()?,
            help::map_params()?,
            help::suite_params()?,
        ],
        notes: vec![
            "Shipped files: config/suite.param.yaml, config/perception.param.yaml and the road \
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
