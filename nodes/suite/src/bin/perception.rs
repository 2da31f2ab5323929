//! `perception`: the AV's raw sensors (`/sensors/...`: two lane cameras, four radars, GPS,
//! wheel odometry; never ground truth) -> `/perception/surroundings`, with
//! `riskmerge_perception::Perception` (lane index, cross-track and heading error, remaining
//! distance, lead/lag/lag2/front/following with gap, speed and acceleration from tracks
//! associated over time). Its map (lane width, rightmost lane, merge end) is the road of
//! the scenario the `suite.*` parameters select, as in the in-process runner, whatever
//! the `map` group of the parameter file says.
//!
//! A cycle runs on every new `/clock` value t_k (reliable, so none is missed in lockstep):
//! sim_bridge writes the sensor messages of step k before `/clock` t_k, so every sensor
//! message of the step is in when the cycle runs. A repeated t_k (a lockstep resend)
//! re-publishes the cached output. Bad sensor messages are rejected by the stage (counted
//! per reason) and reported on `/diagnostics`; so are stale sensor streams (check
//! `sensors`: ERROR naming them while any is, `Surroundings.stale_sensors`).

use std::time::Duration;

use riskmerge_msgs::geometry_msgs::msg::TwistStamped;
use riskmerge_msgs::radar_msgs::msg::RadarTracks;
use riskmerge_msgs::riskmerge_msgs::msg::{LaneMarking, Surroundings};
use riskmerge_msgs::rosgraph_msgs::msg::Clock as ClockMsg;
use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
use riskmerge_perception::{Perception, PerceptionConfig, PerceptionInputs};
use riskmerge_ros::{Check, RosSubscription, setup_node};
use riskmerge_sim_bridge::{Road, ScenarioConfig};
use riskmerge_suite::lockstep::{Progress, Seen, stamp_ns};
use riskmerge_suite::runtime::{Fail, Runtime, exit_with};
use riskmerge_suite::suite_params::{generated_defaults, load, load_embedded};
use riskmerge_suite::topics;
use riskmerge_suite::wait::{Ticker, Woke, wait_one};
use serde::de::DeserializeOwned;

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

fn run(mut ns: riskmerge_ros::NodeSetup) -> Result<(), Fail> {
    let text = generated_defaults::<PerceptionConfig>()?;
    let loaded = load::<PerceptionConfig>(
        &ns.node,
        &ns.ros_args,
        (&text, "<PerceptionConfig::default()>"),
    )?;
    let suite = loaded.suite.clone();
    let sim_defaults = (
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE,
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE_NAME,
    );
    let mut sim = load_embedded::<ScenarioConfig>(&ns.ros_args, sim_defaults)?;
    sim.kind = suite.scenario;
    let (_, target_lane) = suite.mission_lanes(&sim);
    // The map of the scenario's road, as the in-process runner sets it
    // (`riskmerge_run::source::Sensors`): lane width, rightmost lane, merge end.
    let mut cfg = loaded.config;
    let road = Road::new(&sim);
    cfg.map.lane_width_m = road.lane_width;
    cfg.map.lowest_lane = road.rightmost_lane();
    cfg.map.merge_end_x_m = road.merge_end_x();
    let mut stage =
        Perception::new(cfg).map_err(|e| Fail(2, format!("perception configuration: {e}")))?;
    let node = &mut ns.node;
    let q = topics::pipeline;
    let clock = node.subscription::<ClockMsg>(riskmerge_ros::clock::CLOCK_TOPIC, q())?;
    let left = node.subscription::<LaneMarking>(topics::CAMERA_LEFT, q())?;
    let right = node.subscription::<LaneMarking>(topics::CAMERA_RIGHT, q())?;
    let mut radars = Vec::new();
    for t in topics::RADARS {
        radars.push(node.subscription::<RadarTracks>(t, q())?);
    }
    let gps = node.subscription::<NavSatFix>(topics::GPS, q())?;
    let odometry = node.subscription::<TwistStamped>(topics::ODOMETRY, q())?;
    let output = node.publisher::<Surroundings>(topics::SURROUNDINGS, q())?;
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    let mut ticker = Ticker::new(Duration::from_millis(100));
    let mut progress: Progress<Surroundings> = Progress::default();
    log::info!(
        "{} ready: sensors -> {}",
        node.fully_qualified_name(),
        output.topic()
    );
    loop {
        match wait_one(&clock, &mut ticker, &ns.shutdown) {
            Woke::Shutdown => break,
            Woke::Tick | Woke::Second(_) => {}
            Woke::First(Err(e)) => rt.read_error(&e),
            Woke::First(Ok((c, _))) => {
                let k = stamp_ns(&c.clock);
                match progress.seen(k) {
                    Seen::Old => rt.old_input("/clock"),
                    Seen::Repeat(s) => {
                        rt.counters.repeats += 1;
                        output.publish(s.clone())?;
                    }
                    Seen::Fresh => {
                        let mut inputs = PerceptionInputs {
                            target_lane: Some(target_lane),
                            ..PerceptionInputs::default()
                        };
                        drain(&left, &mut inputs.cameras, &mut rt);
                        drain(&right, &mut inputs.cameras, &mut rt);
                        for r in &radars {
                            drain(r, &mut inputs.radars, &mut rt);
                        }
                        drain(&gps, &mut inputs.gps, &mut rt);
                        drain(&odometry, &mut inputs.odometry, &mut rt);
                        let now = k as f64 * 1e-9;
                        let s = stage.step(&inputs, now);
                        rt.check(sensors_check(&s.stale_sensors));
                        if !s.stale_sensors.is_empty() {
                            let list = s.stale_sensors.join(", ");
                            rt.warn(
                                "stale",
                                &format!("stale sensor streams: {list}; no maneuver starts until they are back"),
                            );
                        }
                        let rejected = stage.rejections().total();
                        let (recent, more) = stage.rejections().recent();
                        if let Some(first) = recent.first() {
                            let n = recent.len() as u64 + more;
                            rt.warn(
                                "rejected",
                                &format!("{n} sensor input(s) rejected, e.g. {}", first.detail),
                            );
                        }
                        rt.counters.rejected = rejected;
                        rt.counters.processed += 1;
                        output.publish(s.clone())?;
                        progress.done(k, s);
                    }
                }
            }
        }
        rt.report(None)?;
    }
    rt.flush()?;
    log::info!("stopping after {} cycles", rt.counters.processed);
    Ok(())
}

fn main() -> std::process::ExitCode {
    match setup_node("perception", "/", std::env::args().skip(1)) {
        Ok(ns) => exit_with("perception", run(ns)),
        Err(e) => {
            eprintln!("perception: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
