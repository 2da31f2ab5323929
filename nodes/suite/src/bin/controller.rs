//! `controller`: `/perception/surroundings` + `/planner/state` -> `/control/command`
//! (`ackermann_msgs/AckermannDriveStamped`: acceleration, steering angle, speed one step
//! ahead), with the IDM + lateral MPC controller stage of the in-process runner
//! (`riskmerge_run::controller::ControllerStage`, on `riskmerge_control`).
//!
//! Lockstep: the command of stamp t_k is computed once both inputs stamped t_k are there.
//! Real time: every new `Surroundings` gives a command with the newest planner state.
//! **Fail-safe**: with no planner state, or one older than `suite.planner_timeout_s`, the
//! controller keeps its current lane and decelerates at `suite.safe_decel_mps2` (ERROR on
//! `/diagnostics` until the planner is back). A non-finite command is never published: it
//! is replaced by the same safe command. With no `Surroundings` for
//! `suite.planner_timeout_s` in real time (perception gone) it publishes the hold command
//! (straight wheels, the same deceleration) every period, stamped with the node clock.

use std::time::Duration;

use riskmerge_control::ControllerConfig;
use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::riskmerge_msgs::msg::{PlannerState, Surroundings};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_perception::OUTPUT_FRAME_ID;
use riskmerge_ros::{RosTime, setup_node};
use riskmerge_run::controller::ControllerStage;
use riskmerge_sim_bridge::ScenarioConfig;
use riskmerge_suite::boundary::check_surroundings;
use riskmerge_suite::lockstep::{Join, Progress, Seen, stamp_ns};
use riskmerge_suite::runtime::{Fail, Runtime, exit_with};
use riskmerge_suite::suite_params::{
    ClockMode, SuiteParams, generated_defaults, load, load_embedded,
};
use riskmerge_suite::topics;
use riskmerge_suite::wait::{Ticker, Woke, wait_two};

/// The planner state the controller uses when the planner is silent: keep the lane,
/// decelerate comfortably.
fn safe_state(s: &Surroundings, suite: &SuiteParams) -> PlannerState {
    PlannerState {
        header: s.header.clone(),
        target_lane: s.lane_index,
        current_lane: s.lane_index,
        has_accel_override: true,
        accel_override_mps2: -suite.safe_decel_mps2,
        reason: "controller fail-safe: planner silent".to_owned(),
        ..PlannerState::default()
    }
}

/// The last-resort command: straight wheels, comfortable braking, stamped `header`.
fn hold(header: Header, suite: &SuiteParams) -> AckermannDriveStamped {
    let mut c = AckermannDriveStamped {
        header,
        ..AckermannDriveStamped::default()
    };
    c.drive.acceleration = -suite.safe_decel_mps2 as f32;
    c
}

fn finite(c: &AckermannDriveStamped) -> bool {
    let d = &c.drive;
    d.acceleration.is_finite() && d.steering_angle.is_finite() && d.speed.is_finite()
}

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
    let timeout_ns = (suite.planner_timeout_s * 1e9) as i64;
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
                    let quiet = progress.last_stamp().map(|l| now - l);
                    if quiet.is_some_and(|q| q > timeout_ns) && now > last_hold_ns + tick_ns {
                        let header = Header {
                            stamp: riskmerge_ros::clock::to_msg_time(RosTime::from_nanos(now)),
                            frame_id: OUTPUT_FRAME_ID.to_owned(),
                        };
                        command.publish(hold(header, &suite))?;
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
            fail_safe = p.is_none();
            let state = p.unwrap_or_else(|| safe_state(&s, &suite));
            if fail_safe {
                rt.counters.fail_safe += 1;
            }
            if let Err(e) = check_surroundings(&s) {
                // Nothing of it can be trusted: straight wheels, comfortable braking.
                rt.counters.rejected += 1;
                rt.warn("input", &format!("{}: rejected: {e}", surroundings.topic()));
                let c = hold(s.header.clone(), &suite);
                rt.counters.processed += 1;
                command.publish(c.clone())?;
                progress.done(k, c);
                continue;
            }
            let mut c = stage.step(&s, &state, &s.header.stamp);
            if !finite(&c) {
                rt.counters.rejected += 1;
                rt.warn("command", "non-finite command replaced by the safe command");
                c = stage.step(&s, &safe_state(&s, &suite), &s.header.stamp);
                if !finite(&c) {
                    c = hold(s.header.clone(), &suite);
                }
            }
            rt.counters.processed += 1;
            command.publish(c.clone())?;
            progress.done(k, c);
            silent = false;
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
