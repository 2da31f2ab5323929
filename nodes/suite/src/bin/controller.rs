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
//! **Fail-safe**: with no planner state, or one older than `fail_safe.planner_timeout_s`,
//! the controller keeps its current lane and decelerates at `fail_safe.safe_decel_mps2`
//! (ERROR on `/diagnostics` until the planner is back). A non-finite command is never
//! published: it is replaced by the same safe command. With no `Surroundings` for
//! `fail_safe.planner_timeout_s` in real time (perception gone) it publishes the hold
//! command (straight wheels, the same deceleration) every `1 / suite.rate_hz`, stamped with
//! the node clock. The receive loop is the shared one (`riskmerge_node::cycles`).

use std::process::ExitCode;
use std::time::Duration;

use riskmerge_control::ControllerConfig;
use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::riskmerge_msgs::msg::{PlannerState, Surroundings};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_node::NodeError;
use riskmerge_node::cycles::{Inputs, Node, Pairing, spin};
use riskmerge_node::params::{ClockMode, generated_defaults, load_extra};
use riskmerge_node::runtime::Runtime;
use riskmerge_node::topics;
use riskmerge_params::{Checker, NodeConfig, Range};
use riskmerge_perception::OUTPUT_FRAME_ID;
use riskmerge_ros::{NodeSetup, RosPublisher, RosTime};
use riskmerge_run::controller::ControllerStage;
use riskmerge_suite::boundary::check_surroundings;
use serde::{Deserialize, Serialize};

const NAME: &str = "controller";

/// `fail_safe.*` (transitional here: the controller library's `FailSafeConfig`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct FailSafe {
    planner_timeout_s: f64,
    safe_decel_mps2: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct FailSafeParams {
    fail_safe: FailSafe,
}

impl Default for FailSafe {
    fn default() -> Self {
        FailSafe {
            planner_timeout_s: 0.1,
            safe_decel_mps2: 1.7,
        }
    }
}

impl NodeConfig for FailSafeParams {
    const NODE_NAME: &'static str = "controller";
    fn validate(&self, c: &mut Checker) {
        c.group("fail_safe", |c| {
            let f = &self.fail_safe;
            c.range("planner_timeout_s", f.planner_timeout_s, Range::positive());
            c.range(
                "safe_decel_mps2",
                f.safe_decel_mps2,
                Range::closed(0.1, 9.0),
            );
        });
    }
}

/// The planner state the controller uses when the planner is silent: keep the lane,
/// decelerate comfortably.
fn safe_state(s: &Surroundings, f: &FailSafe) -> PlannerState {
    PlannerState {
        header: s.header.clone(),
        target_lane: s.lane_index,
        current_lane: s.lane_index,
        has_accel_override: true,
        accel_override_mps2: -f.safe_decel_mps2,
        reason: "controller fail-safe: planner silent".to_owned(),
        ..PlannerState::default()
    }
}

/// The last-resort command: straight wheels, comfortable braking, stamped `header`.
fn hold(header: Header, f: &FailSafe) -> AckermannDriveStamped {
    let mut c = AckermannDriveStamped {
        header,
        ..AckermannDriveStamped::default()
    };
    c.drive.acceleration = -f.safe_decel_mps2 as f32;
    c
}

fn finite(c: &AckermannDriveStamped) -> bool {
    let d = &c.drive;
    d.acceleration.is_finite() && d.steering_angle.is_finite() && d.speed.is_finite()
}

struct ControllerNode {
    stage: ControllerStage,
    fail_safe: FailSafe,
    clock_mode: ControllerClock,
    input_topic: String,
    command: RosPublisher<AckermannDriveStamped>,
    /// The last cycle ran on the safe planner state.
    planner_silent: bool,
    /// Real time: perception silent, hold commands going out.
    perception_silent: bool,
    last_hold_ns: i64,
}

/// What the tick does in each clock mode.
#[derive(Debug, Clone, Copy)]
struct ControllerClock {
    mode: ClockMode,
    timeout_ns: i64,
    tick_ns: i64,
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
        let f = self.fail_safe;
        self.planner_silent = p.is_none();
        if self.planner_silent {
            rt.counters.fail_safe += 1;
        }
        let state = p.unwrap_or_else(|| safe_state(&s, &f));
        let c = if let Err(e) = check_surroundings(&s) {
            // Nothing of it can be trusted: straight wheels, comfortable braking.
            rt.counters.rejected += 1;
            rt.warn("input", &format!("{}: rejected: {e}", self.input_topic));
            hold(s.header.clone(), &f)
        } else {
            let mut c = self.stage.step(&s, &state, &s.header.stamp);
            if !finite(&c) {
                rt.counters.rejected += 1;
                rt.warn("command", "non-finite command replaced by the safe command");
                c = self.stage.step(&s, &safe_state(&s, &f), &s.header.stamp);
                if !finite(&c) {
                    c = hold(s.header.clone(), &f);
                }
            }
            self.perception_silent = false;
            c
        };
        self.command.publish(c.clone())?;
        Ok(c)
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

    fn tick(&mut self, rt: &mut Runtime, last: Option<i64>) -> Result<(), NodeError> {
        // Real time, perception silent: nothing to steer by, so straight wheels and
        // comfortable braking, once per period, until surroundings come back.
        let k = self.clock_mode;
        if k.mode != ClockMode::Realtime {
            return Ok(());
        }
        let now = rt.clock.now().nanos();
        let quiet = last.map(|l| now - l);
        if quiet.is_some_and(|q| q > k.timeout_ns) && now > self.last_hold_ns + k.tick_ns {
            let header = Header {
                stamp: riskmerge_ros::clock::to_msg_time(RosTime::from_nanos(now)),
                frame_id: OUTPUT_FRAME_ID.to_owned(),
            };
            self.command.publish(hold(header, &self.fail_safe))?;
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
        } else {
            self.planner_silent
                .then(|| "planner silent: holding the lane and decelerating".to_owned())
        }
    }
}

fn run(mut ns: NodeSetup) -> Result<(), NodeError> {
    let fqn = ns.node.fully_qualified_name();
    let text = generated_defaults::<ControllerConfig>()?;
    let (loaded, own) = load_extra::<ControllerConfig, FailSafeParams>(
        &fqn,
        ns.node.name(),
        &ns.ros_args,
        (&text, "<ControllerConfig::default()>"),
    )?;
    let map = loaded.map(&fqn)?;
    let stage = ControllerStage::new(&loaded.config, map.lane_width_m)
        .map_err(|e| NodeError::stage_config(NAME, e))?;
    let f = own.fail_safe;
    let timeout_ns = (f.planner_timeout_s * 1e9) as i64;
    let node = &mut ns.node;
    let surroundings =
        node.subscription::<Surroundings>(topics::SURROUNDINGS, topics::pipeline())?;
    let planner = node.subscription::<PlannerState>(topics::PLANNER_STATE, topics::pipeline())?;
    let mut me = ControllerNode {
        stage,
        fail_safe: f,
        clock_mode: ControllerClock {
            mode: loaded.suite.clock_mode,
            timeout_ns,
            tick_ns: (1e9 / loaded.suite.rate_hz) as i64,
        },
        input_topic: surroundings.topic().to_owned(),
        command: node.publisher(topics::COMMAND, topics::pipeline())?,
        planner_silent: false,
        perception_silent: false,
        last_hold_ns: i64::MIN / 2,
    };
    let mut rt = Runtime::new(node, loaded.use_sim_time)?;
    log::info!(
        "{} ready ({:?})",
        node.fully_qualified_name(),
        loaded.suite.clock_mode
    );
    let inputs = Inputs {
        primary: &surroundings,
        secondary: Some(&planner),
        pairing: Pairing::for_mode(loaded.suite.clock_mode, None, Some(timeout_ns)),
        tick: Duration::from_millis(20),
    };
    let cycles = spin(&mut me, &mut rt, inputs, &ns.shutdown)?;
    log::info!("stopping after {cycles} cycles");
    Ok(())
}

fn main() -> ExitCode {
    riskmerge_node::error::main(NAME, run)
}
