//! Offered QoS profiles as rosbag2 stores them: the `offered_qos_profiles` YAML text of an MCAP
//! channel's metadata and of `metadata.yaml`.
//!
//! rosbag2 writes a YAML sequence, one entry per publisher, with the policies as integers
//! (bag format version <= 8, what Humble writes and what Jazzy reads back as integers):
//!
//! ```yaml
//! - history: 3
//!   depth: 0
//!   reliability: 1
//!   durability: 2
//!   deadline:
//!     sec: 9223372036
//!     nsec: 854775807
//!   lifespan: { sec: 9223372036, nsec: 854775807 }
//!   liveliness: 1
//!   liveliness_lease_duration: { sec: 9223372036, nsec: 854775807 }
//!   avoid_ros_namespace_conventions: false
//! ```
//!
//! Enum values are rmw's: history 0 system default, 1 keep last, 2 keep all, 3 unknown;
//! reliability 0 system default, 1 reliable, 2 best effort, 3 unknown; durability 0 system
//! default, 1 transient local, 2 volatile, 3 unknown; liveliness 0 system default,
//! 1 automatic, 3 manual by topic, 4 unknown. "Infinite" is `RMW_DURATION_INFINITE`
//! (9223372036 s + 854775807 ns). Jazzy's version-9 strings (`reliable`, `keep_last`, ...) are
//! accepted when reading.
//!
//! DDS discovery does not carry the history depth, so a recorded offer says history
//! *unknown*, depth 0 — as rosbag2 records it; `bag play` then uses its own depth.

use std::time::Duration;

use ros2_client::QosProfile;
use ros2_client::qos::{Durability, History, Liveliness, Reliability, WhenFull};
use yaml_rust2::{Yaml, YamlLoader};

use crate::error::BagError;

/// `RMW_DURATION_INFINITE` seconds part.
pub const INFINITE_SEC: u64 = 9_223_372_036;
/// `RMW_DURATION_INFINITE` nanoseconds part.
pub const INFINITE_NSEC: u64 = 854_775_807;

/// One publisher's offered QoS, as stored in a bag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OfferedQos {
    /// rmw history enum (see the module docs).
    pub history: i64,
    /// History depth (0 when unknown).
    pub depth: u64,
    /// `true` for reliable, `false` for best effort.
    pub reliable: bool,
    /// `true` for transient local, `false` for volatile.
    pub transient_local: bool,
    /// `None` = infinite.
    pub deadline: Option<Duration>,
    /// `None` = infinite.
    pub lifespan: Option<Duration>,
    /// `true` for manual-by-topic liveliness, `false` for automatic.
    pub manual_liveliness: bool,
    /// `None` = infinite.
    pub liveliness_lease: Option<Duration>,
}

/// rmw history: unknown.
pub const HISTORY_UNKNOWN: i64 = 3;
const HISTORY_KEEP_LAST: i64 = 1;
const HISTORY_KEEP_ALL: i64 = 2;

impl OfferedQos {
    /// The offer of a discovered writer (history unknown: discovery does not carry it).
    pub fn from_profile(q: &QosProfile) -> Self {
        let (history, depth) = match q.history {
            // RustDDS reports KeepLast(1) for remote writers: not their real depth.
            History::KeepLast { .. } => (HISTORY_UNKNOWN, 0),
            History::KeepAll => (HISTORY_KEEP_ALL, 0),
        };
        Self {
            history,
            depth,
            reliable: matches!(q.reliability, Reliability::Reliable { .. }),
            transient_local: q.durability == Durability::TransientLocal,
            deadline: q.deadline,
            lifespan: q.lifespan,
            manual_liveliness: q.liveliness == Liveliness::ManualByTopic,
            liveliness_lease: q.liveliness_lease,
        }
    }

    /// A profile that re-offers this recording (`default_depth` when the depth is unknown).
    pub fn to_profile(&self, default_depth: usize) -> QosProfile {
        let history = match (self.history, self.depth) {
            (HISTORY_KEEP_ALL, _) => History::KeepAll,
            (HISTORY_KEEP_LAST, d) if d > 0 => History::KeepLast {
                depth: usize::try_from(d).unwrap_or(default_depth),
            },
            _ => History::KeepLast {
                depth: default_depth.max(1),
            },
        };
        let mut q = QosProfile::subscription_default()
            .reliability(if self.reliable {
                Reliability::Reliable {
                    when_full: WhenFull::DEFAULT,
                }
            } else {
                Reliability::BestEffort
            })
            .durability(if self.transient_local {
                Durability::TransientLocal
            } else {
                Durability::Volatile
            })
            .history(history);
        q.deadline = self.deadline;
        q.lifespan = self.lifespan;
        q.liveliness_lease = self.liveliness_lease;
        q.liveliness = if self.manual_liveliness {
            Liveliness::ManualByTopic
        } else {
            Liveliness::Automatic
        };
        q
    }
}

fn push_duration(out: &mut String, key: &str, d: Option<Duration>) {
    let (sec, nsec) = match d {
        Some(d) => (d.as_secs(), u64::from(d.subsec_nanos())),
        None => (INFINITE_SEC, INFINITE_NSEC),
    };
    out.push_str(&format!("  {key}:\n    sec: {sec}\n    nsec: {nsec}\n"));
}

/// The YAML text of a list of offers (rosbag2's block style; `""` for an empty list, as
/// rosbag2 writes for a topic without publishers).
pub fn to_yaml(offers: &[OfferedQos]) -> String {
    let mut out = String::new();
    for q in offers {
        out.push_str(&format!("- history: {}\n  depth: {}\n", q.history, q.depth));
        out.push_str(&format!(
            "  reliability: {}\n  durability: {}\n",
            if q.reliable { 1 } else { 2 },
            if q.transient_local { 1 } else { 2 }
        ));
        push_duration(&mut out, "deadline", q.deadline);
        push_duration(&mut out, "lifespan", q.lifespan);
        out.push_str(&format!(
            "  liveliness: {}\n",
            if q.manual_liveliness { 3 } else { 1 }
        ));
        push_duration(&mut out, "liveliness_lease_duration", q.liveliness_lease);
        out.push_str("  avoid_ros_namespace_conventions: false\n");
    }
    out
}

fn bad(what: &str) -> BagError {
    BagError::Qos(what.to_owned())
}

fn enum_value(item: &Yaml, key: &str, names: &[(&str, i64)]) -> Result<i64, BagError> {
    match &item[key] {
        Yaml::Integer(i) => Ok(*i),
        Yaml::String(s) => names
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(s))
            .map(|(_, v)| *v)
            .ok_or_else(|| bad(&format!("`{key}`: unknown value `{s}`"))),
        Yaml::BadValue => Err(bad(&format!("`{key}` missing"))),
        other => Err(bad(&format!("`{key}`: not an integer or name: {other:?}"))),
    }
}

fn duration_value(item: &Yaml, key: &str) -> Result<Option<Duration>, BagError> {
    let field = |sub: &str| match &item[key][sub] {
        Yaml::Integer(i) => u64::try_from(*i).map_err(|_| bad(&format!("`{key}.{sub}` < 0"))),
        _ => Err(bad(&format!("`{key}.{sub}` missing or not an integer"))),
    };
    let (sec, nsec) = (field("sec")?, field("nsec")?);
    // RMW_DURATION_INFINITE and the Foxy-era "infinite" encodings.
    let infinite = (sec == INFINITE_SEC && nsec == INFINITE_NSEC)
        || (sec == 0x7FFF_FFFF && (nsec == 0xFFFF_FFFF || nsec == 0x7FFF_FFFF))
        || sec >= INFINITE_SEC;
    if infinite {
        return Ok(None);
    }
    Ok(Some(Duration::from_secs(sec) + Duration::from_nanos(nsec)))
}

/// Parses `offered_qos_profiles` text (integer or Jazzy string enums).
pub fn from_yaml(text: &str) -> Result<Vec<OfferedQos>, BagError> {
    if text.trim().is_empty() {
        return Ok(Vec::new());
    }
    let docs = YamlLoader::load_from_str(text).map_err(|e| bad(&e.to_string()))?;
    let Some(Yaml::Array(items)) = docs.first() else {
        return Err(bad("not a YAML sequence"));
    };
    items
        .iter()
        .map(|item| {
            let history = enum_value(
                item,
                "history",
                &[
                    ("system_default", 0),
                    ("keep_last", 1),
                    ("keep_all", 2),
                    ("unknown", 3),
                ],
            )?;
            let depth = match &item["depth"] {
                Yaml::Integer(i) => u64::try_from(*i).map_err(|_| bad("`depth` < 0"))?,
                _ => return Err(bad("`depth` missing or not an integer")),
            };
            let reliability = enum_value(
                item,
                "reliability",
                &[
                    ("system_default", 0),
                    ("reliable", 1),
                    ("best_effort", 2),
                    ("unknown", 3),
                    ("best_available", 4),
                ],
            )?;
            let durability = enum_value(
                item,
                "durability",
                &[
                    ("system_default", 0),
                    ("transient_local", 1),
                    ("volatile", 2),
                    ("unknown", 3),
                    ("best_available", 4),
                ],
            )?;
            let liveliness = enum_value(
                item,
                "liveliness",
                &[
                    ("system_default", 0),
                    ("automatic", 1),
                    ("manual_by_topic", 3),
                    ("unknown", 4),
                    ("best_available", 5),
                ],
            )?;
            Ok(OfferedQos {
                history,
                depth,
                reliable: reliability == 1,
                transient_local: durability == 1,
                deadline: duration_value(item, "deadline")?,
                lifespan: duration_value(item, "lifespan")?,
                manual_liveliness: liveliness == 3,
                liveliness_lease: duration_value(item, "liveliness_lease_duration")?,
            })
        })
        .collect()
}

/// The QoS a recorder requests to match every offer (rosbag2's rule): reliable only if every
/// publisher offers reliable, transient local only if every one offers it; keep all samples.
pub fn adapt_request(offers: &[QosProfile]) -> QosProfile {
    let all_reliable = !offers.is_empty()
        && offers
            .iter()
            .all(|q| matches!(q.reliability, Reliability::Reliable { .. }));
    let all_tl = !offers.is_empty()
        && offers
            .iter()
            .all(|q| q.durability == Durability::TransientLocal);
    OfferedQos {
        history: HISTORY_KEEP_ALL,
        depth: 0,
        reliable: all_reliable,
        transient_local: all_tl,
        deadline: None,
        lifespan: None,
        manual_liveliness: false,
        liveliness_lease: None,
    }
    .to_profile(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn offer(reliable: bool, tl: bool) -> OfferedQos {
        OfferedQos {
            history: HISTORY_UNKNOWN,
            depth: 0,
            reliable,
            transient_local: tl,
            deadline: None,
            lifespan: Some(Duration::from_millis(10_500)),
            manual_liveliness: false,
            liveliness_lease: None,
        }
    }

    #[test]
    fn yaml_is_rosbag2_integer_form_and_round_trips() {
        let offers = vec![offer(true, false), offer(false, true)];
        let text = to_yaml(&offers);
        // Hand-written expectation of the first entry (rosbag2 v8 layout).
        let first = "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 10\n    nsec: 500000000\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n  avoid_ros_namespace_conventions: false\n";
        assert!(text.starts_with(first), "{text}");
        assert_eq!(from_yaml(&text).unwrap(), offers);
        assert_eq!(from_yaml("").unwrap(), vec![]);
    }

    #[test]
    fn reads_jazzy_strings_and_foxy_infinity() {
        let text = "- history: keep_last\n  depth: 7\n  reliability: best_effort\n  durability: transient_local\n  deadline: {sec: 2147483647, nsec: 4294967295}\n  lifespan: {sec: 0, nsec: 0}\n  liveliness: automatic\n  liveliness_lease_duration: {sec: 1, nsec: 5}\n  avoid_ros_namespace_conventions: false\n";
        let q = &from_yaml(text).unwrap()[0];
        assert_eq!((q.history, q.depth), (1, 7));
        assert!(!q.reliable && q.transient_local);
        assert_eq!(q.deadline, None);
        assert_eq!(q.lifespan, Some(Duration::ZERO));
        assert_eq!(q.liveliness_lease, Some(Duration::new(1, 5)));
        let p = q.to_profile(10);
        assert_eq!(p.history, History::KeepLast { depth: 7 });
        assert!(from_yaml("- history: 1\n").is_err());
        assert!(from_yaml("{a: 1}").is_err());
    }

    #[test]
    fn request_matches_the_weakest_offer() {
        let rel = offer(true, true).to_profile(1);
        let be = offer(false, false).to_profile(1);
        let r = adapt_request(&[rel.clone(), rel.clone()]);
        assert!(matches!(r.reliability, Reliability::Reliable { .. }));
        assert_eq!(r.durability, Durability::TransientLocal);
        let r = adapt_request(&[rel, be]);
        assert_eq!(r.reliability, Reliability::BestEffort);
        assert_eq!(r.durability, Durability::Volatile);
        assert_eq!(r.history, History::KeepAll);
    }
}
