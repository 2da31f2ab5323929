//! What every event-driven node binary shares: the node clock, `/diagnostics` with input
//! counters and rate-limited warnings.

use std::time::{Duration, Instant};

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_ros::{Check, Clock, Diagnostics, NodeHandle, RosError, RosTime, Throttle};

use crate::params::ClockMode;

/// Input counters reported on `/diagnostics`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Counters {
    /// Inputs processed (stage runs).
    pub processed: u64,
    /// Resent inputs answered from the cache.
    pub repeats: u64,
    /// Inputs older than the last processed one (ignored).
    pub old: u64,
    /// Inputs rejected at the boundary (non-finite, absurd).
    pub rejected: u64,
    /// Samples that could not be decoded.
    pub malformed: u64,
    /// Cycles run on a fail-safe input.
    pub fail_safe: u64,
    /// Inputs stamped beyond the node's clock + `suite.max_future_s` (rejected).
    pub future: u64,
}

/// How long (monotonic) the `inputs` check stays WARN after an input was rejected or could
/// not be decoded: the level says what is happening now, the counters what happened so far.
pub const REJECTED_WARN_HOLD: Duration = Duration::from_secs(2);

/// Whether a WARN for bad inputs is due: `bad` is the running count of rejected and
/// malformed inputs, `state` (count at the last change, when it changed) is updated here.
fn bad_inputs_recently(bad: u64, state: &mut (u64, Option<Instant>), now: Instant) -> bool {
    if bad > state.0 {
        *state = (bad, Some(now));
    }
    state
        .1
        .is_some_and(|t| now.saturating_duration_since(t) < REJECTED_WARN_HOLD)
}

/// Clock, diagnostics and warnings of one node.
pub struct Runtime {
    /// The node clock (`use_sim_time`).
    pub clock: Clock,
    diagnostics: Diagnostics,
    throttle: Throttle,
    /// Input counters.
    pub counters: Counters,
    target: String,
    last_cycle: Option<Instant>,
    /// Rejected + malformed inputs counted at the last change, and when it changed.
    bad_inputs: (u64, Option<Instant>),
}

/// Logs a warning for each `qos_overrides.<topic>.<endpoint>` no publisher or subscription
/// of `node` has used: it names a topic the node does not have (call once every endpoint is
/// created; [`Runtime::new`] does).
pub fn warn_unused_qos_overrides(node: &NodeHandle) {
    for key in node.unused_qos_overrides() {
        log::warn!(
            "{key}.*: {} has no such endpoint (the override names the resolved topic, after remapping); ignored",
            node.fully_qualified_name()
        );
    }
}

impl Runtime {
    /// The runtime of `node`.
    pub fn new(node: &mut NodeHandle, use_sim_time: bool) -> Result<Self, RosError> {
        let clock = Clock::from_use_sim_time(node, use_sim_time)?;
        let diagnostics = Diagnostics::new(node)?;
        // The node's last endpoints: a QoS override still unused names no topic it has.
        warn_unused_qos_overrides(node);
        Ok(Runtime {
            clock,
            diagnostics,
            throttle: Throttle::new(Duration::from_secs(1)),
            counters: Counters::default(),
            target: node.name().to_owned(),
            last_cycle: None,
            bad_inputs: (0, None),
        })
    }

    /// The time a cycle of stamp `stamp` judges its inputs at: in real time the node's
    /// clock now (a late input is old however it is stamped); in lockstep the stamp itself,
    /// which is the node's time for that cycle (sim_bridge advances only once every output
    /// of the step is in), so the in-process runner and a lockstep run decide alike.
    pub fn judge_at(&self, mode: ClockMode, stamp: &Time) -> Time {
        match mode {
            ClockMode::Lockstep => stamp.clone(),
            ClockMode::Realtime => riskmerge_ros::clock::to_msg_time(self.clock.now()),
        }
    }

    /// The node clock now (ns), `None` while a simulated clock has received no `/clock`.
    pub fn clock_ns(&self) -> Option<i64> {
        match self.clock.sim() {
            Some(sim) => {
                sim.poll();
                sim.latest().map(|t| t.nanos())
            }
            None => Some(self.clock.now().nanos()),
        }
    }

    /// Notes that a cycle starts now (monotonic clock).
    pub fn cycle_started(&mut self) {
        self.last_cycle = Some(Instant::now());
    }

    /// Seconds on the monotonic clock since the last cycle started (`None` before the
    /// first): real-time silence is judged by it, so a `/clock` that stops does not hide a
    /// silent input.
    pub fn quiet_s(&self) -> Option<f64> {
        self.last_cycle.map(|t| t.elapsed().as_secs_f64())
    }

    /// Counts and reports an input stamped `ahead_ns` beyond the node's clock + the bound.
    pub fn future_input(&mut self, what: &str, ahead_ns: i64) {
        self.counters.future += 1;
        self.counters.rejected += 1;
        self.warn(
            "future",
            &format!(
                "{what}: stamp {:.3} s ahead of the node clock (beyond suite.max_future_s); rejected",
                ahead_ns as f64 * 1e-9
            ),
        );
    }

    /// A rate-limited WARN (one per second per `key`).
    pub fn warn(&mut self, key: &str, message: &str) {
        self.throttle
            .warn(&self.target, key, Instant::now(), message);
    }

    /// Counts and reports a sample that could not be read.
    pub fn read_error(&mut self, e: &RosError) {
        self.counters.malformed += 1;
        self.warn("read", &e.to_string());
    }

    /// Counts an input older than the last processed one.
    pub fn old_input(&mut self, what: &str) {
        self.counters.old += 1;
        self.warn(
            "old",
            &format!("{what}: stamp older than the last one processed; ignored"),
        );
    }

    /// Replaces one more check of this node (published with the next report).
    pub fn check(&mut self, check: Check) {
        self.diagnostics.update(check);
    }

    /// Updates the `inputs` check (ERROR while `fail_safe` says why) and publishes
    /// `/diagnostics` when due.
    pub fn report(&mut self, fail_safe: Option<&str>) -> Result<(), RosError> {
        let c = self.counters;
        let recent = bad_inputs_recently(
            c.rejected + c.malformed,
            &mut self.bad_inputs,
            Instant::now(),
        );
        let check = match fail_safe {
            Some(why) => Check::error("inputs", why.to_owned()),
            None if recent => Check::warn(
                "inputs",
                format!(
                    "inputs rejected in the last {} s",
                    REJECTED_WARN_HOLD.as_secs()
                ),
            ),
            None => Check::ok("inputs", "ok"),
        };
        self.diagnostics.update(
            check
                .with("processed", c.processed)
                .with("repeats", c.repeats)
                .with("old", c.old)
                .with("rejected", c.rejected)
                .with("future", c.future)
                .with("malformed", c.malformed)
                .with("fail_safe_cycles", c.fail_safe),
        );
        let now = self.clock.now();
        self.diagnostics.publish_if_due(now)?;
        Ok(())
    }

    /// Publishes `/diagnostics` now (at shutdown).
    pub fn flush(&mut self) -> Result<(), RosError> {
        let now: RosTime = self.clock.now();
        self.diagnostics.publish_now(now)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bad_inputs_warning_lasts_the_hold_after_the_last_one() {
        let t0 = Instant::now();
        let mut state = (0, None);
        assert!(!bad_inputs_recently(0, &mut state, t0), "nothing bad yet");
        assert!(bad_inputs_recently(3, &mut state, t0));
        let almost = t0 + REJECTED_WARN_HOLD - Duration::from_millis(1);
        assert!(bad_inputs_recently(3, &mut state, almost));
        assert!(
            !bad_inputs_recently(3, &mut state, t0 + REJECTED_WARN_HOLD),
            "cleared"
        );
        // A new rejection starts the hold again.
        let later = t0 + 3 * REJECTED_WARN_HOLD;
        assert!(bad_inputs_recently(4, &mut state, later));
        assert!(!bad_inputs_recently(
            4,
            &mut state,
            later + REJECTED_WARN_HOLD
        ));
    }
}
