//! rclcpp's QoS override parameters: `qos_overrides.<topic>.publisher|subscription.<policy>`
//! (`reliability`, `durability`, `history`, `depth`), read from the node's parameters and
//! applied when the node creates the publisher or subscription of that topic.
//!
//! As in rclcpp, `<topic>` is the fully qualified topic name after remapping (`/risk/merge`,
//! `/av1/risk/merge`), the values are the policy names of `ros2 topic info -v`
//! (`reliable` / `best_effort`, `volatile` / `transient_local`, `keep_last` / `keep_all`) and a
//! depth is an integer; a parameter file writes them nested:
//!
//! ```yaml
//! /**:
//!   ros__parameters:
//!     qos_overrides:
//!       /risk/merge:
//!         publisher:
//!           reliability: best_effort
//!           depth: 20
//! ```
//!
//! or on the command line `-p qos_overrides./risk/merge.publisher.depth:=20`. Unlike
//! rclcpp, every publisher and subscription of a node accepts overrides (rclcpp's default is
//! none unless the node opts in), and what rclcpp would ignore silently is reported: an
//! unknown policy, `system_default` (it names no behaviour; say which), a bad value or type
//! is an error naming the key and where it was set; an override of a topic the node never
//! creates is a warning ([`QosOverrides::unused`]).
//!
//! RustDDS 0.15 trims a writer's history to its keep-last `depth` when it cleans its cache
//! (every 6 s), not at each write: a transient-local late joiner may get up to 6 s of samples
//! beyond `depth` (tests/python/test_qos_overrides.py measures the trimmed history).

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Mutex;

use riskmerge_params::{ParamError, ParamSet, ParamValue};
use ros2_client::QosProfile;
use ros2_client::qos::{Durability, History, Reliability, WhenFull};

/// The parameter group (`qos_overrides.…`).
pub const GROUP: &str = "qos_overrides";

/// The largest `depth` accepted (a keep-last depth is a buffer bound: 100 000 samples).
pub const MAX_DEPTH: i64 = 100_000;

/// Which end of a topic an override is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Endpoint {
    /// `…publisher.<policy>`.
    Publisher,
    /// `…subscription.<policy>`.
    Subscription,
}

impl Endpoint {
    fn name(self) -> &'static str {
        match self {
            Endpoint::Publisher => "publisher",
            Endpoint::Subscription => "subscription",
        }
    }
}

/// The policies overridden for one endpoint of one topic.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Override {
    /// `reliability`.
    pub reliability: Option<Reliability>,
    /// `durability`.
    pub durability: Option<Durability>,
    /// `history`: `Some(true)` keep all, `Some(false)` keep last.
    pub keep_all: Option<bool>,
    /// `depth` (the keep-last depth).
    pub depth: Option<usize>,
}

impl Override {
    /// `qos` with these policies replaced. A `depth` alone keeps the history kind (a depth
    /// given with keep-all history is meaningless and is ignored, as in rclcpp); `history:
    /// keep_last` without a depth keeps the profile's depth (1 when it was keep-all).
    pub fn apply(&self, mut qos: QosProfile) -> QosProfile {
        if let Some(r) = self.reliability {
            qos = qos.reliability(r);
        }
        if let Some(d) = self.durability {
            qos = qos.durability(d);
        }
        let old_depth = match qos.history {
            History::KeepLast { depth } => Some(depth),
            History::KeepAll => None,
        };
        let keep_all = self.keep_all.unwrap_or(old_depth.is_none());
        let history = if keep_all {
            History::KeepAll
        } else {
            History::KeepLast {
                depth: self.depth.or(old_depth).unwrap_or(1),
            }
        };
        qos.history(history)
    }
}

/// A node's QoS overrides by (resolved topic, endpoint); remembers which were used.
#[derive(Debug, Default)]
pub struct QosOverrides {
    entries: BTreeMap<(String, Endpoint), Override>,
    used: Mutex<BTreeSet<(String, Endpoint)>>,
}

impl Clone for QosOverrides {
    fn clone(&self) -> Self {
        Self {
            entries: self.entries.clone(),
            used: Mutex::new(self.used.lock().unwrap_or_else(|p| p.into_inner()).clone()),
        }
    }
}

impl PartialEq for QosOverrides {
    fn eq(&self, other: &Self) -> bool {
        self.entries == other.entries
    }
}

impl QosOverrides {
    /// No override.
    pub fn none() -> Self {
        Self::default()
    }

    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Removes the `qos_overrides.*` keys from `set` (node `node`'s parameters) and reads
    /// them.
    pub fn take_from(set: &mut ParamSet, node: &str) -> Result<Self, ParamError> {
        let prefix = format!("{GROUP}.");
        let keys: Vec<String> = set
            .iter()
            .filter(|(k, _)| *k == GROUP || k.starts_with(&prefix))
            .map(|(k, _)| k.to_owned())
            .collect();
        let mut out = Self::default();
        for key in keys {
            let Some(p) = set.remove(&key) else { continue };
            let invalid = |msg: String| ParamError::Invalid {
                key: key.clone(),
                origin: p.origin.to_string(),
                node: node.to_owned(),
                msg,
            };
            // <topic>.<endpoint>.<policy>; a topic name holds no dot.
            let rest = key.strip_prefix(&prefix).unwrap_or("");
            let parts: Vec<&str> = rest.split('.').collect();
            let [topic, endpoint, policy] = parts[..] else {
                return Err(invalid(
                    "expected qos_overrides.<topic>.publisher|subscription.<policy> \
                     (a topic name holds no dot)"
                        .to_owned(),
                ));
            };
            if !topic.starts_with('/') || topic.len() < 2 {
                return Err(invalid(format!(
                    "`{topic}` is not a fully qualified topic name (the override names the \
                     topic as resolved, after remapping: `/{}`)",
                    topic.trim_start_matches(['/', '~'])
                )));
            }
            let endpoint = match endpoint {
                "publisher" => Endpoint::Publisher,
                "subscription" => Endpoint::Subscription,
                other => {
                    return Err(invalid(format!(
                        "`{other}`: expected `publisher` or `subscription`"
                    )));
                }
            };
            let entry = out.entries.entry((topic.to_owned(), endpoint)).or_default();
            match policy {
                "reliability" => {
                    let reliable = Reliability::Reliable {
                        when_full: WhenFull::DEFAULT,
                    };
                    let choices = [
                        ("reliable", reliable),
                        ("best_effort", Reliability::BestEffort),
                    ];
                    entry.reliability = Some(pick(&p.value, &choices).map_err(invalid)?);
                }
                "durability" => {
                    let choices = [
                        ("volatile", Durability::Volatile),
                        ("transient_local", Durability::TransientLocal),
                    ];
                    entry.durability = Some(pick(&p.value, &choices).map_err(invalid)?);
                }
                "history" => {
                    let choices = [("keep_last", false), ("keep_all", true)];
                    entry.keep_all = Some(pick(&p.value, &choices).map_err(invalid)?);
                }
                "depth" => match p.value {
                    ParamValue::Integer(d) if (1..=MAX_DEPTH).contains(&d) => {
                        entry.depth = Some(d as usize);
                    }
                    ParamValue::Integer(d) => {
                        return Err(invalid(format!(
                            "depth {d} is out of range: allowed 1 ..= {MAX_DEPTH}"
                        )));
                    }
                    ref v => {
                        return Err(invalid(format!(
                            "expected an integer depth, got {}",
                            v.type_name()
                        )));
                    }
                },
                other => {
                    return Err(invalid(format!(
                        "unsupported QoS policy `{other}`: supported reliability, durability, \
                         history, depth"
                    )));
                }
            }
        }
        Ok(out)
    }

    /// The profile of `endpoint` on the resolved `topic`: `qos` with its overrides, if any
    /// (and the override marked used).
    pub fn apply(&self, topic: &str, endpoint: Endpoint, qos: QosProfile) -> QosProfile {
        let key = (topic.to_owned(), endpoint);
        match self.entries.get(&key) {
            None => qos,
            Some(o) => {
                let out = o.apply(qos);
                self.used
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .insert(key);
                log::info!(
                    "qos_overrides.{topic}.{}: {}",
                    endpoint.name(),
                    crate::qos::describe(&out)
                );
                out
            }
        }
    }

    /// The overrides no publisher or subscription has used so far, as parameter prefixes
    /// (`qos_overrides./x.publisher`).
    pub fn unused(&self) -> Vec<String> {
        let used = self.used.lock().unwrap_or_else(|p| p.into_inner());
        self.entries
            .keys()
            .filter(|k| !used.contains(*k))
            .map(|(t, e)| format!("{GROUP}.{t}.{}", e.name()))
            .collect()
    }
}

fn bad_value(got: &str, allowed: &str) -> String {
    if got == "system_default" {
        format!("`system_default` names no behaviour here: give one of {allowed}")
    } else {
        format!("`{got}`: expected one of {allowed}")
    }
}

/// The value of `choices` that a string parameter names (the policy names as rclcpp
/// spells them), or why not.
fn pick<T: Copy>(value: &ParamValue, choices: &[(&str, T)]) -> Result<T, String> {
    let allowed = choices
        .iter()
        .map(|(name, _)| *name)
        .collect::<Vec<_>>()
        .join(", ");
    let ParamValue::String(s) = value else {
        return Err(format!(
            "expected a string ({allowed}), got {}",
            value.type_name()
        ));
    };
    choices
        .iter()
        .find(|(name, _)| name == s)
        .map(|(_, v)| *v)
        .ok_or_else(|| bad_value(s, &allowed))
}

#[cfg(test)]
mod tests {
    use riskmerge_params::Origin;

    use super::*;

    fn set(entries: &[(&str, ParamValue)]) -> ParamSet {
        let mut s = ParamSet::new();
        for (k, v) in entries {
            s.insert(*k, v.clone(), Origin::CommandLine(format!("-p {k}")));
        }
        s
    }

    fn s(v: &str) -> ParamValue {
        ParamValue::String(v.to_owned())
    }

    fn reliable(depth: usize) -> QosProfile {
        QosProfile::subscription_default()
            .reliability(Reliability::Reliable {
                when_full: WhenFull::DEFAULT,
            })
            .durability(Durability::Volatile)
            .history(History::KeepLast { depth })
    }

    #[test]
    fn overrides_are_split_off_and_applied_per_topic_and_endpoint() {
        let mut params = set(&[
            (
                "qos_overrides./risk/merge.publisher.reliability",
                s("best_effort"),
            ),
            (
                "qos_overrides./risk/merge.publisher.durability",
                s("transient_local"),
            ),
            (
                "qos_overrides./risk/merge.publisher.depth",
                ParamValue::Integer(20),
            ),
            ("qos_overrides./clock.subscription.history", s("keep_all")),
            ("threshold", ParamValue::Double(0.1)),
        ]);
        let o = QosOverrides::take_from(&mut params, "/risk_assessment").unwrap();
        // Only the node's own parameter is left.
        assert_eq!(
            params.iter().map(|(k, _)| k).collect::<Vec<_>>(),
            ["threshold"]
        );
        let p = o.apply("/risk/merge", Endpoint::Publisher, reliable(10));
        assert_eq!(p.reliability, Reliability::BestEffort);
        assert_eq!(p.durability, Durability::TransientLocal);
        assert_eq!(p.history, History::KeepLast { depth: 20 });
        // The subscription of the same topic, and other topics, are untouched.
        assert_eq!(
            o.apply("/risk/merge", Endpoint::Subscription, reliable(10)),
            reliable(10)
        );
        assert_eq!(
            o.apply("/planner/state", Endpoint::Publisher, reliable(10)),
            reliable(10)
        );
        let c = o.apply("/clock", Endpoint::Subscription, reliable(1));
        assert_eq!(c.history, History::KeepAll);
        assert_eq!(
            c.reliability,
            Reliability::Reliable {
                when_full: WhenFull::DEFAULT
            }
        );
        assert!(o.unused().is_empty());
    }

    #[test]
    fn history_and_depth_combine_as_in_rclcpp() {
        let keep_last_no_depth = Override {
            keep_all: Some(false),
            ..Override::default()
        };
        let keep_all = QosProfile::subscription_default().history(History::KeepAll);
        assert_eq!(
            keep_last_no_depth.apply(keep_all.clone()).history,
            History::KeepLast { depth: 1 }
        );
        assert_eq!(
            keep_last_no_depth.apply(reliable(7)).history,
            History::KeepLast { depth: 7 }
        );
        let depth_only = Override {
            depth: Some(3),
            ..Override::default()
        };
        assert_eq!(
            depth_only.apply(reliable(7)).history,
            History::KeepLast { depth: 3 }
        );
        assert_eq!(depth_only.apply(keep_all).history, History::KeepAll);
    }

    #[test]
    fn an_override_no_endpoint_used_is_reported() {
        let mut params = set(&[(
            "qos_overrides./no/such/topic.subscription.depth",
            ParamValue::Integer(4),
        )]);
        let o = QosOverrides::take_from(&mut params, "/n").unwrap();
        o.apply("/other", Endpoint::Subscription, reliable(1));
        assert_eq!(o.unused(), ["qos_overrides./no/such/topic.subscription"]);
    }

    #[test]
    fn bad_overrides_name_the_key_where_it_was_set_and_why() {
        let cases: &[(&str, ParamValue, &str)] = &[
            (
                "qos_overrides./a.publisher.reliability",
                s("sometimes"),
                "`sometimes`: expected one of reliable, best_effort",
            ),
            (
                "qos_overrides./a.publisher.reliability",
                s("system_default"),
                "`system_default` names no behaviour",
            ),
            (
                "qos_overrides./a.publisher.durability",
                ParamValue::Integer(1),
                "expected a string (volatile, transient_local), got integer",
            ),
            (
                "qos_overrides./a.subscription.depth",
                ParamValue::Integer(0),
                "depth 0 is out of range",
            ),
            (
                "qos_overrides./a.subscription.depth",
                ParamValue::Integer(MAX_DEPTH + 1),
                "out of range",
            ),
            (
                "qos_overrides./a.subscription.deadline",
                ParamValue::Integer(5),
                "unsupported QoS policy `deadline`",
            ),
            (
                "qos_overrides./a.writer.depth",
                ParamValue::Integer(5),
                "`writer`: expected `publisher` or `subscription`",
            ),
            (
                "qos_overrides.a.publisher.depth",
                ParamValue::Integer(5),
                "not a fully qualified topic name",
            ),
            (
                "qos_overrides./a.publisher",
                ParamValue::Integer(5),
                "expected qos_overrides.<topic>.publisher|subscription.<policy>",
            ),
        ];
        for (key, value, want) in cases {
            let mut params = set(&[(key, value.clone())]);
            let e = QosOverrides::take_from(&mut params, "/risk_assessment")
                .unwrap_err()
                .to_string();
            assert!(e.contains(want), "{key}: {e}");
            assert!(e.contains(key) && e.contains("/risk_assessment"), "{e}");
            assert!(e.contains(&format!("-p {key}")), "origin: {e}");
        }
    }
}
