//! `/diagnostics` (`diagnostic_msgs/msg/DiagnosticArray`), the way `diagnostic_updater` does
//! it: one [`DiagnosticStatus`] per check, named `"<node>: <check>"`, published periodically.
//!
//! Rate limit: the whole array goes out every `period` (default 1 s, as `diagnostic_updater`)
//! and additionally as soon as some check changes level, but never more often than
//! `min_interval` (default 100 ms), so a flapping input cannot flood the topic. Time is the
//! node clock passed in (`now`), so lockstep runs publish at the same simulated instants
//! every time. A time jump backwards restarts the schedule.
//!
//! [`DiagnosticsState`] is the pure part; [`Diagnostics`] adds the publisher.

use std::collections::BTreeMap;
use std::fmt::Display;
use std::time::Duration;

use riskmerge_msgs::diagnostic_msgs::msg::{DiagnosticArray, DiagnosticStatus, KeyValue};
use riskmerge_msgs::std_msgs::msg::Header;

use crate::clock::to_msg_time;
use crate::error::RosError;
use crate::node::NodeHandle;
use crate::pubsub::RosPublisher;
use crate::qos;
use crate::time::RosTime;

/// The `/diagnostics` topic.
pub const DIAGNOSTICS_TOPIC: &str = "/diagnostics";
/// Default publishing period.
pub const DEFAULT_PERIOD: Duration = Duration::from_secs(1);
/// Default shortest gap between two arrays.
pub const DEFAULT_MIN_INTERVAL: Duration = Duration::from_millis(100);

/// `diagnostic_msgs/msg/DiagnosticStatus` level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Level {
    /// `OK = 0`.
    Ok,
    /// `WARN = 1`.
    Warn,
    /// `ERROR = 2`.
    Error,
    /// `STALE = 3`: no recent data.
    Stale,
}

impl Level {
    /// Wire value.
    pub fn as_byte(self) -> u8 {
        match self {
            Self::Ok => 0,
            Self::Warn => 1,
            Self::Error => 2,
            Self::Stale => 3,
        }
    }
}

/// One check's current result.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Check {
    /// Check name (the part after `"<node>: "`).
    pub name: String,
    /// Level.
    pub level: Level,
    /// Short human-readable summary.
    pub message: String,
    /// Key/value details.
    pub values: Vec<(String, String)>,
}

impl Check {
    /// A check with a level and message.
    pub fn new(name: impl Into<String>, level: Level, message: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            level,
            message: message.into(),
            values: Vec::new(),
        }
    }

    /// Level OK.
    pub fn ok(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self::new(name, Level::Ok, message)
    }

    /// Level WARN.
    pub fn warn(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self::new(name, Level::Warn, message)
    }

    /// Level ERROR.
    pub fn error(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self::new(name, Level::Error, message)
    }

    /// Level STALE.
    pub fn stale(name: impl Into<String>, message: impl Into<String>) -> Self {
        Self::new(name, Level::Stale, message)
    }

    /// Adds a key/value pair.
    #[must_use]
    pub fn with(mut self, key: impl Into<String>, value: impl Display) -> Self {
        self.values.push((key.into(), value.to_string()));
        self
    }
}

/// Current checks and the publishing schedule, without DDS.
#[derive(Debug, Clone)]
pub struct DiagnosticsState {
    node_name: String,
    hardware_id: String,
    period: Duration,
    min_interval: Duration,
    checks: BTreeMap<String, Check>,
    published_levels: BTreeMap<String, Level>,
    last_publish: Option<RosTime>,
}

impl DiagnosticsState {
    /// Checks of node `node_name` (status names become `"<node_name>: <check>"`).
    pub fn new(node_name: impl Into<String>, hardware_id: impl Into<String>) -> Self {
        Self {
            node_name: node_name.into(),
            hardware_id: hardware_id.into(),
            period: DEFAULT_PERIOD,
            min_interval: DEFAULT_MIN_INTERVAL,
            checks: BTreeMap::new(),
            published_levels: BTreeMap::new(),
            last_publish: None,
        }
    }

    /// Sets the period and the shortest gap (clamped to at most the period).
    #[must_use]
    pub fn with_rates(mut self, period: Duration, min_interval: Duration) -> Self {
        self.period = period;
        self.min_interval = min_interval.min(period);
        self
    }

    /// Replaces the check of the same name.
    pub fn update(&mut self, check: Check) {
        self.checks.insert(check.name.clone(), check);
    }

    /// Removes a check.
    pub fn remove(&mut self, name: &str) {
        self.checks.remove(name);
    }

    /// The current check of that name.
    pub fn get(&self, name: &str) -> Option<&Check> {
        self.checks.get(name)
    }

    /// The worst level over all checks (OK when there are none).
    pub fn worst_level(&self) -> Level {
        self.checks
            .values()
            .map(|c| c.level)
            .max()
            .unwrap_or(Level::Ok)
    }

    fn level_changed(&self) -> bool {
        self.checks.len() != self.published_levels.len()
            || self
                .checks
                .iter()
                .any(|(k, c)| self.published_levels.get(k) != Some(&c.level))
    }

    /// Whether an array is due at `now` (does not change the schedule).
    pub fn is_due(&self, now: RosTime) -> bool {
        let Some(last) = self.last_publish else {
            return true;
        };
        let Some(since) = now.checked_since(last) else {
            return true; // time went backwards
        };
        since >= self.period || (since >= self.min_interval && self.level_changed())
    }

    /// Records that the current checks were published at `now`.
    pub fn mark_published(&mut self, now: RosTime) {
        self.last_publish = Some(now);
        self.published_levels = self
            .checks
            .iter()
            .map(|(k, c)| (k.clone(), c.level))
            .collect();
    }

    /// The array message for the current checks.
    pub fn to_message(&self, stamp: RosTime) -> DiagnosticArray {
        DiagnosticArray {
            header: Header {
                stamp: to_msg_time(stamp),
                frame_id: String::new(),
            },
            status: self
                .checks
                .values()
                .map(|c| DiagnosticStatus {
                    level: c.level.as_byte(),
                    name: format!("{}: {}", self.node_name, c.name),
                    message: c.message.clone(),
                    hardware_id: self.hardware_id.clone(),
                    values: c
                        .values
                        .iter()
                        .map(|(k, v)| KeyValue {
                            key: k.clone(),
                            value: v.clone(),
                        })
                        .collect(),
                })
                .collect(),
        }
    }
}

/// Checks plus the `/diagnostics` publisher.
pub struct Diagnostics {
    state: DiagnosticsState,
    publisher: RosPublisher<DiagnosticArray>,
}

impl Diagnostics {
    /// Publishes on `/diagnostics` for `node` with the default rates; statuses named
    /// `"<node>: <check>"` with [`NodeHandle::status_name`], hardware id = node name.
    pub fn new(node: &mut NodeHandle) -> Result<Self, RosError> {
        let state = DiagnosticsState::new(node.status_name(), node.name());
        Ok(Self {
            state,
            publisher: node.publisher(DIAGNOSTICS_TOPIC, qos::diagnostics())?,
        })
    }

    /// Changes the rates (see [`DiagnosticsState::with_rates`]).
    #[must_use]
    pub fn with_rates(mut self, period: Duration, min_interval: Duration) -> Self {
        self.state = self.state.with_rates(period, min_interval);
        self
    }

    /// Replaces the check of the same name.
    pub fn update(&mut self, check: Check) {
        self.state.update(check);
    }

    /// The checks and schedule.
    pub fn state(&self) -> &DiagnosticsState {
        &self.state
    }

    /// Publishes if due at `now`; returns whether it published.
    pub fn publish_if_due(&mut self, now: RosTime) -> Result<bool, RosError> {
        if !self.state.is_due(now) {
            return Ok(false);
        }
        self.publish_now(now)?;
        Ok(true)
    }

    /// Publishes the current checks now, whatever the schedule.
    pub fn publish_now(&mut self, now: RosTime) -> Result<(), RosError> {
        self.publisher.publish(self.state.to_message(now))?;
        self.state.mark_published(now);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ms(m: i64) -> RosTime {
        RosTime::from_nanos(m * 1_000_000)
    }

    #[test]
    fn message_has_named_statuses_with_levels_and_values() {
        let mut s = DiagnosticsState::new("planner", "av");
        s.update(Check::ok("inputs", "fresh").with("age_cycles", 1));
        s.update(
            Check::error("posterior", "stale")
                .with("age_s", 0.5)
                .with("limit_s", 0.3),
        );
        let m = s.to_message(RosTime::from_sec_nanosec(3, 5));
        assert_eq!((m.header.stamp.sec, m.header.stamp.nanosec), (3, 5));
        assert_eq!(m.status.len(), 2);
        // BTreeMap order: "inputs" < "posterior".
        assert_eq!(m.status[0].name, "planner: inputs");
        assert_eq!(m.status[0].level, 0);
        assert_eq!(m.status[0].values[0].key, "age_cycles");
        assert_eq!(m.status[0].values[0].value, "1");
        assert_eq!(m.status[1].name, "planner: posterior");
        assert_eq!(m.status[1].level, 2);
        assert_eq!(m.status[1].hardware_id, "av");
        assert_eq!(m.status[1].values.len(), 2);
        assert_eq!(s.worst_level(), Level::Error);
        assert_eq!(Level::Stale.as_byte(), 3);
        assert_eq!(Level::Warn.as_byte(), 1);
    }

    #[test]
    fn schedule_is_periodic_with_prompt_but_limited_level_changes() {
        let mut s = DiagnosticsState::new("n", "n");
        s.update(Check::ok("a", ""));
        assert!(s.is_due(ms(0)));
        s.mark_published(ms(0));
        assert!(!s.is_due(ms(500)));
        assert!(s.is_due(ms(1000)));
        // A level change is due after min_interval, not before.
        s.update(Check::warn("a", "slow"));
        assert!(!s.is_due(ms(50)));
        assert!(s.is_due(ms(100)));
        s.mark_published(ms(100));
        // Same level again: back to the period.
        s.update(Check::warn("a", "still slow"));
        assert!(!s.is_due(ms(300)));
        // A new check counts as a change.
        s.update(Check::ok("b", ""));
        assert!(s.is_due(ms(200)));
        s.mark_published(ms(200));
        // Time going backwards restarts the schedule.
        assert!(s.is_due(ms(150)));
    }

    #[test]
    fn rates_are_configurable_and_min_interval_clamped() {
        let mut s = DiagnosticsState::new("n", "n")
            .with_rates(Duration::from_millis(200), Duration::from_secs(5));
        s.update(Check::ok("a", ""));
        s.mark_published(ms(0));
        s.update(Check::error("a", ""));
        assert!(!s.is_due(ms(199)));
        assert!(s.is_due(ms(200)));
    }
}
