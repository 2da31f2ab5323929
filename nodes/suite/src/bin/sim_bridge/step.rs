//! The lockstep protocol of one step: after publishing the messages of step k (all stamped
//! t_k), wait for the `/control/command` and the `/planner/state` stamped t_k; resend the
//! step's messages after `resend_s` without an answer (heals samples lost at start-up:
//! the nodes re-publish their cached outputs for a stamp they have processed); give up after
//! `step_timeout_s`. Answers of other stamps are ignored.

use std::time::Instant;

use riskmerge_msgs::ackermann_msgs::msg::AckermannDriveStamped;
use riskmerge_msgs::riskmerge_msgs::msg::PlannerState;
use riskmerge_msgs::time::to_nanos;
use riskmerge_node::NodeError;
use riskmerge_node::wait::{Ticker, Woke, wait_two};
use riskmerge_ros::{RosSubscription, RosTime, Shutdown, Throttle};

/// The subscriptions and timing of the lockstep answers.
pub struct Answers<'a> {
    /// `/control/command`.
    pub command: &'a RosSubscription<AckermannDriveStamped>,
    /// `/planner/state`.
    pub state: &'a RosSubscription<PlannerState>,
    /// Resend after this long without an answer (s, wall clock).
    pub resend_s: f64,
    /// Give up after this long (s, wall clock).
    pub step_timeout_s: f64,
}

/// How waiting for a step's answers ended.
pub enum Answer {
    /// Both answers stamped t_k.
    Both(AckermannDriveStamped, PlannerState),
    /// Shutdown was requested.
    Shutdown,
}

/// Waits for the answers to the step stamped `at` (step `step` at `now` s); `resend`
/// re-publishes the step's messages. Counts malformed samples in `malformed` and resends
/// in `resends`.
#[allow(clippy::too_many_arguments)]
pub fn await_step(
    a: &Answers<'_>,
    at: RosTime,
    step: u64,
    now: f64,
    ticker: &mut Ticker,
    throttle: &mut Throttle,
    shutdown: &Shutdown,
    resend: &mut dyn FnMut() -> Result<(), NodeError>,
    malformed: &mut u64,
    resends: &mut u64,
) -> Result<Answer, NodeError> {
    let k_ns = at.nanos();
    let started = Instant::now();
    let mut sent = started;
    let mut cmd: Option<AckermannDriveStamped> = None;
    let mut state: Option<PlannerState> = None;
    loop {
        if let (Some(c), Some(s)) = (&cmd, &state) {
            return Ok(Answer::Both(c.clone(), s.clone()));
        }
        match wait_two(a.command, a.state, ticker, shutdown) {
            Woke::First(Ok((c, _))) if to_nanos(&c.header.stamp) == k_ns => cmd = Some(c),
            Woke::Second(Ok((s, _))) if to_nanos(&s.header.stamp) == k_ns => state = Some(s),
            Woke::First(Ok(_)) | Woke::Second(Ok(_)) => {}
            Woke::First(Err(e)) | Woke::Second(Err(e)) => {
                *malformed += 1;
                throttle.warn("sim_bridge", "input", Instant::now(), &e.to_string());
            }
            Woke::Shutdown => return Ok(Answer::Shutdown),
            Woke::Tick => {
                if started.elapsed().as_secs_f64() > a.step_timeout_s {
                    let missing = match (&cmd, &state) {
                        (None, None) => "/control/command and /planner/state",
                        (None, Some(_)) => "/control/command",
                        _ => "/planner/state",
                    };
                    return Err(NodeError::Run(format!(
                        "lockstep: step {step} (t = {now:.2} s) not answered within {} s: no {missing} stamped {at}",
                        a.step_timeout_s
                    )));
                }
                if sent.elapsed().as_secs_f64() > a.resend_s {
                    resend()?;
                    *resends += 1;
                    sent = Instant::now();
                }
            }
        }
    }
}
