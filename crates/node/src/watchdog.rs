//! Node liveness from `/diagnostics`: every suite node (and the recorder) publishes its
//! checks at least once a second, named `"<node>: <check>"` (`diagnostic_updater`'s
//! convention). A node heard once and then silent for longer than the bound has died or
//! hung; [`NodeWatch::check`] says which, as `diagnostic_aggregator` marks silent items
//! stale. Pure: the caller passes the (monotonic) time.

use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

use riskmerge_ros::Check;

/// When each node was last heard, and which have ever gone silent.
#[derive(Debug, Clone)]
pub struct NodeWatch {
    silence: Duration,
    own: String,
    namespace: String,
    last: BTreeMap<String, Instant>,
    ever_silent: BTreeSet<String>,
}

/// The node a status belongs to: the part of its name before `": "`.
pub fn node_of(status_name: &str) -> Option<&str> {
    status_name
        .split_once(": ")
        .map(|(n, _)| n)
        .filter(|n| !n.is_empty())
}

impl NodeWatch {
    /// A watch calling a node silent after `silence` without a status; `own` (the
    /// watching node's status name, `sim_bridge` or `av1/sim_bridge`) is ignored, and so is
    /// every node outside its namespace (another suite sharing `/diagnostics`).
    pub fn new(silence: Duration, own: impl Into<String>) -> Self {
        let own = own.into();
        let namespace = own
            .rsplit_once('/')
            .map(|(ns, _)| format!("{ns}/"))
            .unwrap_or_default();
        NodeWatch {
            silence,
            own,
            namespace,
            last: BTreeMap::new(),
            ever_silent: BTreeSet::new(),
        }
    }

    /// A status named `status_name` arrived at `at`.
    pub fn heard(&mut self, status_name: &str, at: Instant) {
        let mine = |n: &&str| {
            n.strip_prefix(self.namespace.as_str())
                .is_some_and(|base| !base.contains('/'))
        };
        if let Some(n) = node_of(status_name).filter(|n| *n != self.own).filter(mine) {
            self.last.insert(n.to_owned(), at);
        }
    }

    /// The nodes silent at `now`, with how long (s), in name order.
    pub fn silent(&self, now: Instant) -> Vec<(String, f64)> {
        self.last
            .iter()
            .filter_map(|(n, at)| {
                let quiet = now.saturating_duration_since(*at);
                (quiet > self.silence).then(|| (n.clone(), quiet.as_secs_f64()))
            })
            .collect()
    }

    /// The `nodes` check at `now`: ERROR naming the silent nodes, OK otherwise. Also
    /// remembers them for [`NodeWatch::ever_silent`].
    pub fn check(&mut self, now: Instant) -> Check {
        let silent = self.silent(now);
        for (n, _) in &silent {
            self.ever_silent.insert(n.clone());
        }
        if silent.is_empty() {
            Check::ok("nodes", format!("{} node(s) reporting", self.last.len()))
        } else {
            let list: Vec<String> = silent
                .iter()
                .map(|(n, s)| format!("{n} ({s:.1} s)"))
                .collect();
            Check::error("nodes", format!("silent: {}", list.join(", ")))
                .with("silent_nodes", silent.len())
        }
        .with("reporting", self.last.len() - silent.len())
    }

    /// Every node that was silent at some [`NodeWatch::check`].
    pub fn ever_silent(&self) -> Vec<String> {
        self.ever_silent.iter().cloned().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_ros::Level;

    #[test]
    fn node_names_come_before_the_colon() {
        assert_eq!(node_of("planner: inputs"), Some("planner"));
        assert_eq!(node_of("recorder: recording"), Some("recorder"));
        assert_eq!(node_of("no colon"), None);
        assert_eq!(node_of(": x"), None);
    }

    #[test]
    fn silent_after_the_bound_and_back_when_heard() {
        let t0 = Instant::now();
        let s = |x: f64| t0 + Duration::from_secs_f64(x);
        let mut w = NodeWatch::new(Duration::from_secs(3), "sim_bridge");
        w.heard("planner: inputs", s(0.0));
        w.heard("recorder: recording", s(0.0));
        w.heard("sim_bridge: simulation", s(0.0)); // its own: ignored
        assert_eq!(w.check(s(1.0)).level, Level::Ok);
        w.heard("planner: inputs", s(2.5));
        assert_eq!(
            w.check(s(3.0)).level,
            Level::Ok,
            "exactly 3 s is not yet silent"
        );
        let c = w.check(s(4.0));
        assert_eq!(c.level, Level::Error);
        assert_eq!(c.message, "silent: recorder (4.0 s)");
        w.heard("recorder: recording", s(4.5));
        assert_eq!(w.check(s(5.0)).level, Level::Ok);
        assert_eq!(w.ever_silent(), ["recorder"]);
        assert!(w.silent(s(9.0)).iter().any(|(n, _)| n == "planner"));
    }

    #[test]
    fn a_watch_hears_only_its_own_namespace() {
        let t0 = Instant::now();
        let s = |x: f64| t0 + Duration::from_secs_f64(x);
        let mut av1 = NodeWatch::new(Duration::from_secs(3), "av1/sim_bridge");
        let mut root = NodeWatch::new(Duration::from_secs(3), "sim_bridge");
        for name in [
            "av1/planner: inputs",
            "av2/planner: inputs",
            "planner: inputs",
            "av1/sub/planner: inputs",
            "av1/sim_bridge: simulation",
        ] {
            av1.heard(name, s(0.0));
            root.heard(name, s(0.0));
        }
        let names = |w: &NodeWatch| {
            w.silent(s(9.0))
                .into_iter()
                .map(|(n, _)| n)
                .collect::<Vec<_>>()
        };
        assert_eq!(names(&av1), ["av1/planner"]);
        assert_eq!(names(&root), ["planner"]);
    }
}
