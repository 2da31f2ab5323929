//! `sim_bridge`: the traffic simulator as a ROS 2 node.
//!
//! Publishes `/clock`, `/sim/ground_truth` (`TrafficState`, evaluation only), `/sim/events`,
//! the AV's frames and ego state as ROS expects them — `/tf` (`map` → `odom` → `base_link`,
//! every step), `/tf_static` (`base_link` → the sensor frames, once, transient local) and
//! `/odom` (`nav_msgs/Odometry`: with simulated sensors the wheel odometry's, whose twist
//! perception reads; in ground-truth runs the exact one, every step;
//! `riskmerge_sim_bridge::localization`) — and, per its parameter `perception`, either the
//! AV's raw sensors (`riskmerge_sensors`: two lane cameras, four radars, GPS) or the exact
//! ground-truth `Surroundings` the in-process runner uses; applies `/control/command`.
//! For RViz and Foxglove's 3D panel it publishes the scene as markers
//! (`riskmerge_sim_bridge::scene`): `/scene/road` once (transient local) and `/scene/markers`
//! at `scene.rate_hz`, whose text shows the newest `/risk/merge` / `/risk/lane_change` it read
//! (output only: the run does not depend on them).
//! Clock modes (`suite.clock_mode`):
//! `lockstep` (step k advances once `/control/command` and `/planner/state` stamped t_k have
//! arrived, [`step`]) and `realtime` (`suite.rate_hz` on the wall clock; missed steps
//! counted).
//!
//! The binary is wiring: [`params`] (its own parameters only), [`peers`] (start-up),
//! [`step`] (the lockstep protocol), [`outputs`] (the messages of a step); the run's
//! measurements and summary are `riskmerge_run`'s `RunMonitor` and `summary_json`, the same
//! code `riskmerge run` (the in-process run) prints, and the node watchdog is
//! `riskmerge_node::watchdog`.
//!
//! The traffic comes from the backend of parameter `backend` (`builtin`, the default, or
//! `sumo`: Eclipse SUMO as a child process over TraCI, parameters `sumo.*`), opened in the
//! thread that steps it; the SUMO child is killed when the run ends, when the node is
//! interrupted (SIGINT / SIGTERM end the loop, the backend is dropped) and, through
//! `PR_SET_PDEATHSIG`, when the node dies without unwinding.
//!
//! At the end it prints the run summary (JSON, one line, on stdout).
//!
//! Exit status: 0 the scenario ran to its end, 1 run-time failure (timeout, DDS), 2
//! configuration error.

mod outputs;
mod params;
mod peers;
mod step;

use outputs::{LatestRisk, Outputs};
use params::{Setup, check_map, configure_for};
use step::{Answer, Answers, await_step};

use std::io::Write as _;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::diagnostic_msgs::msg::DiagnosticArray;
use riskmerge_msgs::riskmerge_msgs::msg::{LaneChangeRisk, ManeuverEvent, MergeRisk, PlannerState};
use riskmerge_msgs::time::{from_sec, to_nanos};
use riskmerge_node::NodeError;
use riskmerge_node::help::{self, NodeHelp};
use riskmerge_node::params::ClockMode;
use riskmerge_node::topics;
use riskmerge_node::wait::Ticker;
use riskmerge_node::watchdog::NodeWatch;
use riskmerge_ros::{
    Check, Diagnostics, NodeHandle, Rate, RosSubscription, RosTime, Shutdown, Throttle, Tick,
    setup_node,
};
use riskmerge_run::monitor::{RunMonitor, summary_json};
use riskmerge_run::source::GroundTruth;
use riskmerge_sim_bridge::{EgoCommand, ScenarioKind, StepOutcome, open_backend};
use riskmerge_suite::command_watch::{CommandWatch, Received};
use riskmerge_suite::progress::{self, Progress, RiskView};

/// Inputs from the other nodes.
struct Inputs {
    command: RosSubscription<AckermannDriveStamped>,
    state: RosSubscription<PlannerState>,
    events: RosSubscription<ManeuverEvent>,
    /// The AV's risk, only for the scene's text (never for the run).
    merge_risk: RosSubscription<MergeRisk>,
    lane_change_risk: RosSubscription<LaneChangeRisk>,
}

/// Takes every waiting risk message into `latest` (bounded, so a flood cannot stall the
/// step); the scene shows the newest by stamp.
fn take_risk(inputs: &Inputs, latest: &mut LatestRisk, counters: &mut Counters) {
    take_each(&inputs.merge_risk, RISK_PER_STEP, counters, |m| {
        latest.merge(m)
    });
    take_each(&inputs.lane_change_risk, RISK_PER_STEP, counters, |m| {
        latest.lane_change(m)
    });
}

/// At most this many risk messages of a topic are taken per step.
const RISK_PER_STEP: usize = 1000;

/// Takes every waiting sample of `sub` into `into`.
fn drain<T: serde::de::DeserializeOwned + 'static>(
    sub: &RosSubscription<T>,
    into: &mut Vec<T>,
    counters: &mut Counters,
) {
    take_each(sub, usize::MAX, counters, |m| into.push(m));
}

/// Hands up to `limit` waiting samples of `sub` to `each`; a sample that does not decode is
/// counted as malformed (and logged at debug level).
fn take_each<T: serde::de::DeserializeOwned + 'static>(
    sub: &RosSubscription<T>,
    limit: usize,
    counters: &mut Counters,
    mut each: impl FnMut(T),
) {
    for _ in 0..limit {
        match sub.take() {
            Ok(Some((m, _))) => each(m),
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
    held_steps: u64,
}

fn run(
    node: &mut NodeHandle,
    setup: &Setup,
    shutdown: &Shutdown,
) -> Result<serde_json::Value, NodeError> {
    let suite = &setup.suite;
    let run = &setup.run;
    let spec = setup.spec();
    node.set_qos_overrides(setup.qos_overrides.clone());
    // The road is the map the nodes were given (`map.*`), else the scenario's shipped map.
    let map = setup.map.clone().unwrap_or_else(|| setup.sim.kind.map());
    node.serve_parameters(setup.parameter_table(&node.fully_qualified_name(), &map)?)?;
    let mut sim = open_backend(
        setup.sim.backend,
        &setup.sim,
        &map,
        run.seed,
        &setup.sim.sumo,
    )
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
    if let Some(map) = &setup.map {
        check_map(&node.fully_qualified_name(), map, sim.road())?;
    }
    let mission = sim.mission();
    let mut out = Outputs::new(node, setup)?;
    // Transient local: readers that join later (the recorder, RViz) still get it.
    out.publish_static(sim.as_ref(), sim.time())?;
    let inputs = Inputs {
        command: node.subscription(topics::COMMAND, topics::pipeline())?,
        state: node.subscription(topics::PLANNER_STATE, topics::pipeline())?,
        events: node.subscription(topics::PLANNER_EVENTS, topics::events())?,
        merge_risk: node.subscription(topics::MERGE_RISK, topics::pipeline())?,
        lane_change_risk: node.subscription(topics::LANE_CHANGE_RISK, topics::pipeline())?,
    };
    // The progress line and the scene's text read the same subscriptions (Inputs).
    let mut progress = Progress::new(run.progress_s);
    let mut latest_risk = LatestRisk::default();
    let diag_in = node.subscription::<DiagnosticArray>(
        riskmerge_ros::diagnostics::DIAGNOSTICS_TOPIC,
        riskmerge_ros::qos::diagnostics(),
    )?;
    let mut watch = NodeWatch::new(
        Duration::from_secs_f64(run.node_silence_s),
        node.status_name(),
    );
    let mut diagnostics = Diagnostics::new(node)?;
    riskmerge_node::runtime::warn_unused_qos_overrides(node);
    let mut monitor = RunMonitor::new(spec, &run.monitor, setup.sim.dt, &mission);
    let mut source = GroundTruth;
    let mut ticker = Ticker::new(Duration::from_millis(20));
    let mut throttle = Throttle::new(Duration::from_secs(1));
    let mut counters = Counters::default();
    log::info!(
        "{}: {} {} strategy {} seed {} ({:?}, {:?} perception); waiting for the other nodes",
        node.fully_qualified_name(),
        riskmerge_run::spec::scenario_name(spec.kind),
        spec.condition.name(),
        spec.strategy.name(),
        spec.seed,
        suite.clock_mode,
        run.perception
    );
    peers::wait_for_peers(
        node,
        run.perception,
        run.record,
        run.live,
        run.start_timeout_s,
        shutdown,
    )?;
    if suite.clock_mode == ClockMode::Lockstep {
        peers::refuse_foreign_writers(node, run.perception, shutdown)?;
    }
    out.event(
        sim.as_ref(),
        &spec,
        ManeuverEvent::EVENT_SCENARIO_START,
        String::new(),
    )?;
    let answers = Answers {
        command: &inputs.command,
        state: &inputs.state,
        resend_s: run.resend_s,
        step_timeout_s: run.step_timeout_s,
    };
    let wall0 = Instant::now();
    let mut rate = Rate::from_hz(suite.rate_hz, wall0);
    let mut step: u64 = 0;
    let mut last_state: u8 = 0;
    // Set each step: lockstep the step's own command, real time the watchdog's.
    let mut command: EgoCommand;
    let mut pending_events: Vec<ManeuverEvent> = Vec::new();
    let mut watch_cmd = CommandWatch::new(
        run.command_timeout_s,
        suite.max_future_s,
        run.hold_decel_mps2,
        sim.time(),
    );
    let ended = loop {
        if shutdown.is_requested() {
            monitor.set_outcome("interrupted");
            break false;
        }
        let now = sim.time();
        let ros_now = RosTime::from_nanos(to_nanos(&from_sec(now)));
        take_risk(&inputs, &mut latest_risk, &mut counters);
        let msgs = out.build(sim.as_ref(), step, &mut source, &latest_risk)?;
        out.publish(&msgs, ros_now)?;
        // After the pipeline's messages (and /clock): the scene is output only.
        out.publish_scene(&msgs)?;
        match suite.clock_mode {
            ClockMode::Lockstep => {
                let answer = await_step(
                    &answers,
                    ros_now,
                    step,
                    now,
                    &mut ticker,
                    &mut throttle,
                    shutdown,
                    &mut || out.publish(&msgs, ros_now),
                    &mut counters.malformed,
                    &mut counters.resends,
                )?;
                let Answer::Both(c, s) = answer else {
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
                // The newest command (zero-order hold) while it is recent by the simulation
                // clock; stale, the hold command; far-future or non-finite, rejected.
                if let Some((c, _)) = inputs.command.take_latest() {
                    let stamp = riskmerge_msgs::time::to_sec(&c.header.stamp);
                    let why = match watch_cmd.received(now, stamp, command_of(&c)) {
                        Received::Taken => None,
                        Received::NonFinite => {
                            Some("non-finite /control/command rejected".to_owned())
                        }
                        Received::Future(s) => Some(format!(
                            "/control/command stamped {s:.3} s beyond the clock + suite.max_future_s rejected"
                        )),
                    };
                    if let Some(why) = why {
                        counters.rejected_commands += 1;
                        throttle.warn("sim_bridge", "command", Instant::now(), &why);
                    }
                }
                let (c, held) = watch_cmd.command(now);
                command = c;
                if held {
                    counters.held_steps += 1;
                    throttle.warn(
                        "sim_bridge",
                        "hold",
                        Instant::now(),
                        &format!(
                            "no /control/command within run.command_timeout_s ({} s): holding (straight wheels, braking)",
                            run.command_timeout_s
                        ),
                    );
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
        if progress.due(now) {
            // The scenario's risk message: the newest read (take_risk, every step).
            let risk_view = match spec.kind {
                ScenarioKind::Merge => latest_risk.merge.as_ref().map(RiskView::from),
                ScenarioKind::LaneChange => latest_risk.lane_change.as_ref().map(RiskView::from),
            }
            .unwrap_or(RiskView::None);
            // A closed stdout (a reader gone) must not end the run: the line is only shown.
            let _ = writeln!(
                std::io::stdout().lock(),
                "{}",
                progress::line(now, last_state, risk_view)
            );
        }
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
                .with("held_steps", counters.held_steps)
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
                out.event(sim.as_ref(), &spec, code, format!("{outcome:?}"))?;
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
        &spec,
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
    summary["held_steps"] = serde_json::json!(counters.held_steps);
    summary["completed_run"] = serde_json::json!(ended);
    summary["backend"] = serde_json::json!(sim.kind().name());
    summary["silent_nodes"] = serde_json::json!(watch.ever_silent());
    // Let the last events and diagnostics reach the recorder before the participant goes.
    diagnostics.publish_now(RosTime::from_nanos(to_nanos(&from_sec(sim.time()))))?;
    shutdown.wait_timeout(Duration::from_millis(200));
    if !ended {
        return Err(NodeError::Run(format!(
            "interrupted at step {step}; partial summary: {summary}"
        )));
    }
    Ok(summary)
}

fn help() -> Result<NodeHelp, String> {
    use riskmerge_msgs::nav_msgs::msg::Odometry;
    use riskmerge_msgs::radar_msgs::msg::RadarTracks;
    use riskmerge_msgs::riskmerge_msgs::msg::{LaneMarking, Surroundings, TrafficState};
    use riskmerge_msgs::rosgraph_msgs::msg::Clock;
    use riskmerge_msgs::sensor_msgs::msg::NavSatFix;
    use riskmerge_msgs::tf2_msgs::msg::TFMessage;
    use riskmerge_msgs::visualization_msgs::msg::MarkerArray;
    use riskmerge_node::help::{Direction::In, Direction::Out, TopicDoc};
    let q = topics::pipeline;
    let sensors = "perception: sensors";
    let mut t = vec![
        TopicDoc::of::<Clock>(Out, "/clock", riskmerge_ros::qos::clock_publisher()),
        TopicDoc::of::<TrafficState>(Out, topics::GROUND_TRUTH, q()),
        TopicDoc::of::<ManeuverEvent>(Out, topics::SIM_EVENTS, topics::events()),
        TopicDoc::of::<TFMessage>(Out, topics::TF, topics::tf()),
        TopicDoc::of::<TFMessage>(Out, topics::TF_STATIC, topics::tf_static()),
        TopicDoc::of::<Odometry>(Out, topics::ODOMETRY, q()),
        TopicDoc::of::<MarkerArray>(Out, topics::SCENE_ROAD, topics::scene_road()),
        TopicDoc::of::<MarkerArray>(Out, topics::SCENE_MARKERS, topics::scene()),
        TopicDoc::of::<Surroundings>(Out, topics::SURROUNDINGS, q())
            .only("perception: ground-truth"),
    ];
    for r in topics::RADARS {
        t.push(TopicDoc::of::<RadarTracks>(Out, r, q()).only(sensors));
    }
    t.push(TopicDoc::of::<LaneMarking>(Out, topics::CAMERA_LEFT, q()).only(sensors));
    t.push(TopicDoc::of::<LaneMarking>(Out, topics::CAMERA_RIGHT, q()).only(sensors));
    t.push(TopicDoc::of::<NavSatFix>(Out, topics::GPS, q()).only(sensors));
    t.push(TopicDoc::of::<AckermannDriveStamped>(
        In,
        topics::COMMAND,
        q(),
    ));
    t.push(TopicDoc::of::<PlannerState>(In, topics::PLANNER_STATE, q()));
    t.push(TopicDoc::of::<ManeuverEvent>(
        In,
        topics::PLANNER_EVENTS,
        topics::events(),
    ));
    t.push(
        TopicDoc::of::<MergeRisk>(In, topics::MERGE_RISK, q())
            .only("the scene's text; merge: the progress line"),
    );
    t.push(
        TopicDoc::of::<LaneChangeRisk>(In, topics::LANE_CHANGE_RISK, q())
            .only("the scene's text; lane change: the progress line"),
    );
    t.push(TopicDoc::of::<DiagnosticArray>(
        In,
        riskmerge_ros::diagnostics::DIAGNOSTICS_TOPIC,
        riskmerge_ros::qos::diagnostics(),
    ));
    t.extend(help::standard_topics(false));
    let own = help::params_of::<riskmerge_sim_bridge::ScenarioConfig>()?
        .with_extra(help::params_of::<
            riskmerge_suite::bridge_params::BridgeParams,
        >()?)
        .map_err(|e| e.to_string())?;
    Ok(NodeHelp {
        name: "sim_bridge",
        summary: "the simulator as a node: synthetic traffic (builtin or SUMO), the AV driven \
                  by /control/command, sensors or ground-truth surroundings, the AV's /odom and \
                  frames (/tf, /tf_static), /clock; prints the run summary and exits at the end \
                  of the scenario",
        topics: t,
        params: vec![
            own,
            help::params_of::<riskmerge_sensors::SensorsConfig>()?,
            help::map_params()?,
            help::suite_params()?,
        ],
        notes: vec![
            "Shipped files: config/suite.param.yaml, config/sim_bridge.param.yaml, the road \
             config/map/merge.param.yaml (or lane_change.param.yaml); sensors from \
             config/sensors.param.yaml's defaults. Stdout: a progress line every progress_s of sim time \
             (`progress: t=… s  state  posteriors`), then the run summary (one JSON line, the \
             last). \
             The in-process run is `riskmerge run`.",
            "Frames (REP 105): /tf carries map -> odom (sensors' odometry.odom_origin, identity \
             by default) and odom -> base_link (the AV's pose) every step; /tf_static \
             base_link -> camera_left, camera_right, radar_*, gps as mounted. /odom \
             (frame odom, child base_link) every step (with sensors at odometry.rate_hz): \
             its pose the AV's (exact, covariance \
             0); its twist the speed (linear.x) and yaw rate (angular.z) of the wheel odometry \
             with its noise variances (perception: sensors), or exact with variance 0 \
             (ground-truth); linear.y is not measured (variance 1e6).",
            "Scene (RViz, Foxglove's 3D panel; config/foxglove/riskmerge_layout.json): \
             /scene/road (transient local, once) the road in frame map (surfaces, lane lines \
             solid or dashed as painted, the merge area); /scene/markers every \
             scene.rate_hz (sim time) DELETEALL then every vehicle's footprint (ns vehicles, \
             id = simulator id), the AV's (ns av), the AV's newest /risk/merge and \
             /risk/lane_change as text and labels on its ground-truth lead and lag in the \
             target lane (ns risk). /risk/* are read for that text only.",
        ],
    })
}

fn main() -> ExitCode {
    if help::asked(std::env::args().skip(1)) {
        return help::print(help);
    }
    let mut ns = match setup_node("sim_bridge", "/", std::env::args().skip(1)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("sim_bridge: {e}");
            return ExitCode::from(e.exit_code());
        }
    };
    if !ns.args.is_empty() {
        eprintln!(
            "sim_bridge: unknown arguments {:?}\nusage: sim_bridge [--ros-args ...] (the in-process run is `riskmerge run`)",
            ns.args
        );
        return ExitCode::from(2);
    }
    let fqn = ns.node.fully_qualified_name();
    let name = ns.node.name().to_owned();
    let result = configure_for(&fqn, &name, &ns.ros_args)
        .and_then(|setup| run(&mut ns.node, &setup, &ns.shutdown));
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
