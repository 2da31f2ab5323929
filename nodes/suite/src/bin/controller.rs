//! `controller`: `/perception/surroundings` + `/planner/state` -> `/control/command`
//! (`ackermann_msgs/AckermannDriveStamped`: acceleration, steering angle, speed one step
//! ahead), with the controller stage the in-process runner runs
//! (`riskmerge_control::stage::ControllerStage`, which holds the fail-safe policies).
//!
//! Lockstep: the command of stamp t_k is computed once both inputs stamped t_k are there.
//! Real time: every new `Surroundings` gives a command with the newest planner state.
//! **Fail-safe** (in the stage): with no planner state, or one older than
//! `fail_safe.planner_timeout_s` at the node's clock, the controller keeps its current lane
//! and decelerates at `fail_safe.safe_decel_mps2` (ERROR on `/diagnostics` until the planner
//! is back). An implausible `Surroundings` gets the hold command; a non-finite command is
//! never published: it is replaced by the safe command. With no `Surroundings` for
//! `fail_safe.planner_timeout_s` in real time (perception gone) it publishes the hold
//! command (straight wheels, the same deceleration) every period, stamped with the node
//! clock.

use std::time::Duration;

use riskmerge_control::ControllerConfig;
use riskmerge_control::stage::{ControllerStage, Fallback};
use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::riskmerge_msgs::msg::{PlannerState, Surroundings};
use riskmerge_ros::{RosTime, setup_node};
use riskmerge_sim_bridge::ScenarioConfig;
use riskmerge_suite::lockstep::{Join, Progress, Seen, stamp_ns};
use riskmerge_suite::runtime::{Fail, Runtime, exit_with};
use riskmerge_suite::suite_params::{ClockMode, generated_defaults, load, load_embedded};
use riskmerge_suite::topics;
use riskmerge_suite::wait::{Ticker, Woke, wait_two};

fn run(mut ns: riskmerge_ros::NodeSetup) -> Result<(), Fail> {
    let text = generated_defaults::<ControllerConfig>()?;
    let loaded = load::<ControllerConfig>(
        &ns.node,
        &ns.ros_args,
        (&text, "<ControllerConfig::default()>"),
    )?;
    let suite = loaded.suite.clone();
    let sim_defaults = (
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE,
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE_NAME,
    );
    let sim = load_embedded::<ScenarioConfig>(&ns.ros_args, sim_defaults)?;
    // TODO(map): `map.lane_width_m` once `riskmerge_map` is on this branch.
    let mut stage = ControllerStage::new(&loaded.config, sim.road.lane_width)
        .map_err(|e| Fail(2, format!("controller configuration: {e}")))?;
    let node = &mut ns.node;
    let surroundings =
        node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let planner = node.subscription::<PlannerState>(topics::PLANNER_STATE, topics::pipeline())?;
    let command = node.publisher::<AckermannDriveStamped>(topics::COMMAND, topics::pipeline())?;
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    let mut ticker = Ticker::new(Duration::from_millis(20));
    let mut join: Join<Surroundings, PlannerState> = Join::default();
    let mut progress: Progress<AckermannDriveStamped> = Progress::default();
    let mut fail_safe = false;
    let timeout_ns = (loaded.config.fail_safe.planner_timeout_s * 1e9) as i64;
    let tick_ns = (1e9 / suite.rate_hz) as i64;
    let mut last_hold_ns = i64::MIN / 2;
    let mut silent = false;
    log::info!(
        "{} ready ({:?})",
        node.fully_qualified_name(),
        suite.clock_mode
    );
    loop {
        match wait_two(&surroundings, &planner, &mut ticker, &ns.shutdown) {
            Woke::Shutdown => break,
            Woke::Tick => {
                // Real time, perception silent: nothing to steer by, so straight wheels and
                // comfortable braking, once per period, until surroundings come back.
                if suite.clock_mode == ClockMode::Realtime {
                    let now = rt.clock.now().nanos();
                    let hold =
                        stage.silence(&riskmerge_ros::clock::to_msg_time(RosTime::from_nanos(now)));
                    if let Some(hold) = hold.filter(|_| now > last_hold_ns + tick_ns) {
                        command.publish(hold)?;
                        last_hold_ns = now;
                        silent = true;
                        rt.warn(
                            "silent",
                            "no /perception/surroundings: holding straight wheels and braking",
                        );
                    }
                }
            }
            Woke::First(Err(e)) | Woke::Second(Err(e)) => rt.read_error(&e),
            Woke::First(Ok((s, _))) => {
                let k = stamp_ns(&s.header.stamp);
                match progress.seen(k) {
                    Seen::Old => rt.old_input(surroundings.topic()),
                    Seen::Repeat(c) => {
                        rt.counters.repeats += 1;
                        command.publish(c.clone())?;
                    }
                    Seen::Fresh => join.push_primary(k, s),
                }
            }
            Woke::Second(Ok((p, _))) => {
                if p.accel_override_mps2.is_finite() {
                    join.push_secondary(stamp_ns(&p.header.stamp), p);
                } else {
                    rt.counters.rejected += 1;
                    rt.warn(
                        "state",
                        "non-finite accel_override_mps2 in /planner/state rejected",
                    );
                }
            }
        }
        loop {
            let ready = match suite.clock_mode {
                ClockMode::Lockstep => join.next_matched().map(|(k, s, p)| (k, s, Some(p))),
                ClockMode::Realtime => join.next_latest().map(|(k, s, p)| {
                    let fresh = p.filter(|(pk, _)| k - pk <= timeout_ns).map(|(_, p)| p);
                    (k, s, fresh)
                }),
            };
            let Some((k, s, p)) = ready else { break };
            if !matches!(progress.seen(k), Seen::Fresh) {
                continue;
            }
            // The planner state's age is judged by the surroundings' stamp it answers
            // (lockstep: equal stamps; real time: the pairing above).
            let out = stage.step(&s, p.as_ref(), &s.header.stamp);
            fail_safe = out.planner_silent;
            if fail_safe {
                rt.counters.fail_safe += 1;
            }
            match &out.fallback {
                None => {}
                Some(Fallback::Implausible(e)) => {
                    rt.counters.rejected += 1;
                    rt.warn("input", &format!("{}: rejected: {e}", surroundings.topic()));
                }
                Some(f @ (Fallback::NonFiniteCommand | Fallback::NonFiniteSafeCommand)) => {
                    rt.counters.rejected += 1;
                    rt.warn("command", &f.to_string());
                }
            }
            let c = out.command;
            rt.counters.processed += 1;
            command.publish(c.clone())?;
            progress.done(k, c);
            if !matches!(out.fallback, Some(Fallback::Implausible(_))) {
                silent = false;
            }
        }
        let why = if silent {
            Some("perception silent: straight wheels and braking")
        } else {
            fail_safe.then_some("planner silent: holding the lane and decelerating")
        };
        rt.report(why)?;
    }
    rt.flush()?;
    log::info!("stopping after {} cycles", rt.counters.processed);
    Ok(())
}

fn main() -> std::process::ExitCode {
    match setup_node("controller", "/", std::env::args().skip(1)) {
        Ok(ns) => exit_with("controller", run(ns)),
        Err(e) => {
            eprintln!("controller: {e}");
            std::process::ExitCode::from(e.exit_code())
        }
    }
}
