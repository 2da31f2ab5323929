//! `sim_bridge`: the traffic simulator as a ROS 2 node.
//!
//! Publishes `/clock`, `/sim/ground_truth` (`TrafficState`, evaluation only), `/sim/events`
//! and, per `suite.perception`, either the AV's raw sensors (`riskmerge_sensors`: two lane
//! cameras, four radars, GPS, odometry) or the exact ground-truth `Surroundings` the
//! in-process runner uses; applies `/control/command`. Clock modes (`suite.clock_mode`):
//! `lockstep` (step k advances once `/control/command` and `/planner/state` stamped t_k have
//! arrived; resend after `suite.resend_s`, give up after `suite.step_timeout_s`) and
//! `realtime` (`suite.rate_hz` on the wall clock; missed steps counted).
//!
//! The traffic comes from the backend of parameter `backend` (`builtin`, the default, or
//! `sumo`: Eclipse SUMO as a child process over TraCI, parameters `sumo.*`), opened in the
//! thread that steps it; the SUMO child is killed when the run ends, when the node is
//! interrupted (SIGINT / SIGTERM end the loop, the backend is dropped) and, through
//! `PR_SET_PDEATHSIG`, when the node dies without unwinding.
//!
//! At the end it prints the run summary (JSON, one line, on stdout) computed as the
//! experiment runner computes it. `sim_bridge --in-process [--ros-args ...]` runs the same
//! scenario through `riskmerge_experiment::run_one` in this process instead (no DDS) and
//! prints the same summary, for comparison.
//!
//! Exit status: 0 the scenario ran to its end, 1 run-time failure (timeout, DDS), 2
//! configuration error.

mod outputs;

use outputs::Outputs;

use std::process::ExitCode;
use std::time::{Duration, Instant};

use riskmerge_control::ControllerConfig;
use riskmerge_experiment::source::GroundTruth;
use riskmerge_experiment::{ExperimentConfig, PerceptionKind, RunSpec};
use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::diagnostic_msgs::msg::DiagnosticArray;
use riskmerge_msgs::riskmerge_msgs::msg::{ManeuverEvent, PlannerState};
use riskmerge_node::NodeError;
use riskmerge_node::lockstep::stamp_ns;
use riskmerge_node::params::{ClockMode, Loaded, generated_defaults};
use riskmerge_node::topics;
use riskmerge_node::wait::{Ticker, Woke, wait_two};
use riskmerge_node::watchdog::NodeWatch;
use riskmerge_planner::PlannerConfig;
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_risk_assessment::stage::sec_to_stamp;
use riskmerge_ros::{
    Check, Diagnostics, NodeHandle, Rate, RosSubscription, RosTime, Shutdown, Throttle, Tick,
    setup_node,
};
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::{EgoCommand, ScenarioConfig, StepOutcome, open_backend};
use riskmerge_suite::monitor::{RunMonitor, summary_json};
use riskmerge_suite::run_params::{RunParams as SuiteParams, load, load_embedded};

/// Everything the node is configured with.
struct Setup {
    sim: ScenarioConfig,
    suite: SuiteParams,
    exp: ExperimentConfig,
    sensors: SensorsConfig,
}

fn spec(s: &SuiteParams) -> RunSpec {
    RunSpec {
        kind: s.scenario,
        condition: s.condition,
        strategy: s.strategy,
        seed: s.seed,
    }
}

fn configure(node: &NodeHandle, ros_args: &riskmerge_params::RosArgs) -> Result<Setup, NodeError> {
    let defaults = (
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE,
        riskmerge_sim_bridge::DEFAULT_PARAM_FILE_NAME,
    );
    let Loaded {
        config: mut sim,
        suite,
        ..
    } = load::<ScenarioConfig>(node, ros_args, defaults)?;
    // The shared suite parameters choose the scenario for every node.
    sim.kind = suite.scenario;
    sim.condition = suite.condition;
    let risk = load_embedded::<RiskConfig>(
        ros_args,
        (
            riskmerge_risk_assessment::config::DEFAULT_PARAM_FILE,
            riskmerge_risk_assessment::config::DEFAULT_PARAM_FILE_NAME,
        ),
    )?;
    let planner = load_embedded::<PlannerConfig>(
        ros_args,
        (
            riskmerge_planner::config::DEFAULT_PARAM_FILE,
            riskmerge_planner::config::DEFAULT_PARAM_FILE_NAME,
        ),
    )?;
    let controller_text = generated_defaults::<ControllerConfig>()?;
    let controller = load_embedded::<ControllerConfig>(
        ros_args,
        (&controller_text, "<ControllerConfig::default()>"),
    )?;
    let sensors_text = generated_defaults::<SensorsConfig>()?;
    let sensors =
        load_embedded::<SensorsConfig>(ros_args, (&sensors_text, "<SensorsConfig::default()>"))?;
    let exp = ExperimentConfig {
        risk,
        planner,
        controller,
        perception: suite.perception,
        warm_up_s: Some(sim.warm_up_s),
        max_run_s: Some(sim.max_run_s),
        backend: sim.backend,
        sumo: sim.sumo.clone(),
        ..ExperimentConfig::default()
    };
    Ok(Setup {
        sim,
        suite,
        exp,
        sensors,
    })
}

/// Inputs from the other nodes.
struct Inputs {
    command: RosSubscription<AckermannDriveStamped>,
    state: RosSubscription<PlannerState>,
    events: RosSubscription<ManeuverEvent>,
}

/// Waits until the other nodes are discovered.
fn wait_for_peers(
    node: &NodeHandle,
    suite: &SuiteParams,
    shutdown: &Shutdown,
) -> Result<(), NodeError> {
    let timeout = Duration::from_secs_f64(suite.start_timeout_s);
    let resolve = |t: &str| node.resolve_topic(t);
    let command = resolve(topics::COMMAND)?;
    let state = resolve(topics::PLANNER_STATE)?;
    let events = resolve(topics::PLANNER_EVENTS)?;
    let (input_topic, readers) = match suite.perception {
        // risk_assessment, planner and controller read the surroundings.
        PerceptionKind::GroundTruth => (resolve(topics::SURROUNDINGS)?, 3),
        PerceptionKind::Sensors => (resolve(topics::GPS)?, 1),
    };
    let mut ok = node.wait_until(|n| n.publisher_count(&command), 1, timeout, shutdown)
        && node.wait_until(|n| n.publisher_count(&state), 1, timeout, shutdown)
        && node.wait_until(|n| n.publisher_count(&events), 1, timeout, shutdown)
        && node.wait_until(
            |n| n.subscription_count(&input_topic),
            readers,
            timeout,
            shutdown,
        );
    if ok && suite.record {
        // Readers besides the suite's own: the recorder's (it subscribes as it discovers).
        let mut wanted = vec![
            (resolve(topics::GROUND_TRUTH)?, 1),
            (resolve(topics::SIM_EVENTS)?, 1),
            (command.clone(), 1),
            (events.clone(), 1),
            (resolve(topics::MERGE_RISK)?, 2),
            (state.clone(), 2),
            (resolve(riskmerge_ros::clock::CLOCK_TOPIC)?, 1),
        ];
        if suite.perception == PerceptionKind::GroundTruth {
            wanted.push((input_topic.clone(), readers + 1));
        }
        for (topic, n) in &wanted {
            ok = ok && node.wait_until(|h| h.subscription_count(topic), *n, timeout, shutdown);
        }
        if !ok {
            return Err(NodeError::Run(format!(
                "suite.record is true but the recorder did not subscribe to every topic within {} s",
                suite.start_timeout_s
            )));
        }
    }
    if ok || shutdown.is_requested() {
        Ok(())
    } else {
        Err(NodeError::Run(format!(
            "the other nodes were not discovered within {} s (need writers of {command}, {state}, {events} and {readers} reader(s) of {input_topic})",
            suite.start_timeout_s
        )))
    }
}

/// Takes every waiting sample of `sub` into `into`.
fn drain<T: serde::de::DeserializeOwned + 'static>(
    sub: &RosSubscription<T>,
    into: &mut Vec<T>,
    counters: &mut Counters,
) {
    loop {
        match sub.take() {
            Ok(Some((m, _))) => into.push(m),
            Ok(None) => return,
            Err(e) => {
                counters.malformed += 1;
                log::debug!("{e}");
            }
        }
    }
}

fn command_of(c: &AckermannDriveStamped) -> EgoCommand {
    EgoCommand {
        accel: f64::from(c.drive.acceleration),
        steer: f64::from(c.drive.steering_angle),
    }
}

/// Counters for diagnostics and the summary.
#[derive(Default)]
struct Counters {
    resends: u64,
    missed: u64,
    rejected_commands: u64,
    malformed: u64,
}

fn run(
    node: &mut NodeHandle,
    setup: &Setup,
    shutdown: &Shutdown,
) -> Result<serde_json::Value, NodeError> {
    let suite = &setup.suite;
    let mut sim = open_backend(setup.sim.backend, &setup.sim, suite.seed, &setup.sim.sumo)
        .map_err(|e| {
            NodeError::Config(format!(
                "traffic backend `{}`: {e}",
                setup.sim.backend.name()
            ))
        })?;
    match sim.process_id() {
        Some(pid) => log::info!(
            "traffic backend {} (process {pid}), warmed up to t = {:.2} s",
            sim.kind().name(),
            sim.time()
        ),
        None => log::info!("traffic backend {}", sim.kind().name()),
    }
    let mission = sim.mission();
    let mut out = Outputs::new(node, setup)?;
    let inputs = Inputs {
        command: node.subscription(topics::COMMAND, topics::pipeline())?,
        state: node.subscription(topics::PLANNER_STATE, topics::pipeline())?,
        events: node.subscription(topics::PLANNER_EVENTS, topics::events())?,
    };
    let diag_in = node.subscription::<DiagnosticArray>(
        riskmerge_ros::diagnostics::DIAGNOSTICS_TOPIC,
        riskmerge_ros::qos::diagnostics(),
    )?;
    let mut watch = NodeWatch::new(
        Duration::from_secs_f64(suite.node_silence_s),
        node.name().to_owned(),
    );
    let mut diagnostics = Diagnostics::new(node)?;
    let mut monitor = RunMonitor::new(spec(suite), &setup.exp, &setup.sim, &mission);
    let mut source = GroundTruth;
    let mut ticker = Ticker::new(Duration::from_millis(20));
    let mut throttle = Throttle::new(Duration::from_secs(1));
    let mut counters = Counters::default();
    log::info!(
        "{}: {} {} strategy {} seed {} ({:?}, {:?} perception); waiting for the other nodes",
        node.fully_qualified_name(),
        riskmerge_experiment::spec::scenario_name(suite.scenario),
        suite.condition.name(),
        suite.strategy.name(),
        suite.seed,
        suite.clock_mode,
        suite.perception
    );
    wait_for_peers(node, suite, shutdown)?;
    out.event(
        sim.as_ref(),
        suite,
        ManeuverEvent::EVENT_SCENARIO_START,
        String::new(),
    )?;
    let wall0 = Instant::now();
    let mut rate = Rate::from_hz(suite.rate_hz, wall0);
    let mut step: u64 = 0;
    let mut last_state: u8 = 0;
    let mut command = EgoCommand {
        accel: 0.0,
        steer: 0.0,
    };
    let mut pending_events: Vec<ManeuverEvent> = Vec::new();
    let ended = loop {
        if shutdown.is_requested() {
            monitor.set_outcome("interrupted");
            break false;
        }
        let now = sim.time();
        let ros_now = RosTime::from_nanos(stamp_ns(&sec_to_stamp(now)));
        let msgs = out.build(sim.as_ref(), step, &mut source)?;
        out.publish(&msgs, ros_now)?;
        match suite.clock_mode {
            ClockMode::Lockstep => {
                let k = ros_now.nanos();
                let started = Instant::now();
                let mut sent = started;
                let (mut cmd, mut state) = (None, None);
                while cmd.is_none() || state.is_none() {
                    match wait_two(&inputs.command, &inputs.state, &mut ticker, shutdown) {
                        Woke::First(Ok((c, _))) if stamp_ns(&c.header.stamp) == k => cmd = Some(c),
                        Woke::Second(Ok((s, _))) if stamp_ns(&s.header.stamp) == k => {
                            state = Some(s)
                        }
                        Woke::First(Ok(_)) | Woke::Second(Ok(_)) => {}
                        Woke::First(Err(e)) | Woke::Second(Err(e)) => {
                            counters.malformed += 1;
                            throttle.warn("sim_bridge", "input", Instant::now(), &e.to_string());
                        }
                        Woke::Shutdown => break,
                        Woke::Tick => {
                            if started.elapsed().as_secs_f64() > suite.step_timeout_s {
                                let missing = match (&cmd, &state) {
                                    (None, None) => "/control/command and /planner/state",
                                    (None, Some(_)) => "/control/command",
                                    _ => "/planner/state",
                                };
                                return Err(NodeError::Run(format!(
                                    "lockstep: step {step} (t = {now:.2} s) not answered within {} s: no {missing} stamped {}",
                                    suite.step_timeout_s, ros_now
                                )));
                            }
                            if sent.elapsed().as_secs_f64() > suite.resend_s {
                                out.publish(&msgs, ros_now)?;
                                counters.resends += 1;
                                sent = Instant::now();
                            }
                        }
                    }
                }
                let (Some(c), Some(s)) = (cmd, state) else {
                    continue; // shutdown: the loop head ends the run
                };
                last_state = s.state;
                command = command_of(&c);
                // The planner wrote its events of step k before its state of step k.
                drain(&inputs.events, &mut pending_events, &mut counters);
                let evs: Vec<ManeuverEvent> = std::mem::take(&mut pending_events);
                monitor.events(step, now, &evs);
            }
            ClockMode::Realtime => {
                // The newest command and state, whatever their stamps (zero-order hold).
                if let Some((c, _)) = inputs.command.take_latest() {
                    let cand = command_of(&c);
                    if cand.accel.is_finite() && cand.steer.is_finite() {
                        command = cand;
                    } else {
                        counters.rejected_commands += 1;
                        throttle.warn(
                            "sim_bridge",
                            "command",
                            Instant::now(),
                            "non-finite /control/command rejected",
                        );
                    }
                }
                if let Some((s, _)) = inputs.state.take_latest() {
                    last_state = s.state;
                }
                drain(&inputs.events, &mut pending_events, &mut counters);
                let evs: Vec<ManeuverEvent> = std::mem::take(&mut pending_events);
                monitor.events(step, now, &evs);
            }
        }
        monitor.sample(sim.as_ref(), step);
        // Every waiting array (bounded, so a flood cannot stall the step).
        for _ in 0..1000 {
            match diag_in.take() {
                Ok(Some((a, _))) => {
                    for st in &a.status {
                        watch.heard(&st.name, Instant::now());
                    }
                }
                Ok(None) => break,
                Err(e) => {
                    counters.malformed += 1;
                    throttle.warn("sim_bridge", "diagnostics", Instant::now(), &e.to_string());
                }
            }
        }
        diagnostics.update(watch.check(Instant::now()));
        diagnostics.update(
            Check::ok("simulation", format!("step {step}"))
                .with("sim_time_s", format!("{now:.2}"))
                .with("resends", counters.resends)
                .with("missed_steps", counters.missed)
                .with("rejected_commands", counters.rejected_commands)
                .with("malformed_inputs", counters.malformed),
        );
        diagnostics.publish_if_due(ros_now)?;
        if monitor.finished(now) {
            break true;
        }
        let outcome = sim.step(&command).map_err(|e| {
            NodeError::Run(format!(
                "traffic backend `{}` failed at step {step}: {e}",
                sim.kind().name()
            ))
        })?;
        step += 1;
        if outcome.is_terminal() || outcome == StepOutcome::InvalidCommand {
            monitor.terminal(&outcome);
            let code = match outcome {
                StepOutcome::Collision(_) => Some(ManeuverEvent::EVENT_COLLISION),
                StepOutcome::EgoOffRoad { .. } => Some(ManeuverEvent::EVENT_MERGE_FAILED),
                _ => None,
            };
            if let Some(code) = code {
                out.event(sim.as_ref(), suite, code, format!("{outcome:?}"))?;
            }
            break true;
        }
        if suite.clock_mode == ClockMode::Realtime {
            match rate.sleep(shutdown) {
                Tick::Missed(n) => {
                    counters.missed += n;
                    throttle.warn(
                        "sim_bridge",
                        "missed",
                        Instant::now(),
                        &format!("missed {n} step deadline(s)"),
                    );
                }
                Tick::OnTime | Tick::Shutdown => {}
            }
        }
    };
    let wall = wall0.elapsed().as_secs_f64();
    let result = monitor.finish(sim.as_ref(), last_state, step);
    out.event(
        sim.as_ref(),
        suite,
        ManeuverEvent::EVENT_SCENARIO_END,
        result.detail.outcome.clone(),
    )?;
    let mut summary = summary_json(&result);
    summary["clock_mode"] = serde_json::json!(suite.clock_mode);
    summary["wall_s"] = serde_json::json!(wall);
    summary["real_time_factor"] = serde_json::json!(if wall > 0.0 {
        result.detail.sim_time_s / wall
    } else {
        0.0
    });
    summary["missed_steps"] = serde_json::json!(counters.missed);
    summary["resends"] = serde_json::json!(counters.resends);
    summary["rejected_commands"] = serde_json::json!(counters.rejected_commands);
    summary["completed_run"] = serde_json::json!(ended);
    summary["backend"] = serde_json::json!(sim.kind().name());
    summary["silent_nodes"] = serde_json::json!(watch.ever_silent());
    // Let the last events and diagnostics reach the recorder before the participant goes.
    diagnostics.publish_now(RosTime::from_nanos(stamp_ns(&sec_to_stamp(sim.time()))))?;
    shutdown.wait_timeout(Duration::from_millis(200));
    if !ended {
        return Err(NodeError::Run(format!(
            "interrupted at step {step}; partial summary: {summary}"
        )));
    }
    Ok(summary)
}

fn in_process(setup: &Setup) -> Result<serde_json::Value, NodeError> {
    // The gap strategies' critical gaps: the same calibration pass the planner node runs.
    let gaps = riskmerge_suite::gaps::calibration_for(&setup.suite, &setup.sim)
        .map_err(|e| NodeError::Run(format!("critical-gap calibration: {e}")))?
        .map(|c| c.gaps);
    let r = riskmerge_experiment::run_one(&spec(&setup.suite), &setup.exp, gaps)
        .map_err(|e| NodeError::Run(format!("in-process run: {e}")))?;
    let mut summary = summary_json(&r);
    summary["backend"] = serde_json::json!(setup.sim.backend.name());
    Ok(summary)
}

fn main() -> ExitCode {
    let mut ns = match setup_node("sim_bridge", "/", std::env::args().skip(1)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("sim_bridge: {e}");
            return ExitCode::from(e.exit_code());
        }
    };
    let in_proc = match ns.args.as_slice() {
        [] => false,
        [a] if a == "--in-process" => true,
        other => {
            eprintln!(
                "sim_bridge: unknown arguments {other:?}\nusage: sim_bridge [--in-process] [--ros-args ...]"
            );
            return ExitCode::from(2);
        }
    };
    let result = configure(&ns.node, &ns.ros_args).and_then(|setup| {
        if in_proc {
            in_process(&setup)
        } else {
            run(&mut ns.node, &setup, &ns.shutdown)
        }
    });
    match result {
        Ok(summary) => {
            println!("{summary}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            log::error!("{e}");
            eprintln!("sim_bridge: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
