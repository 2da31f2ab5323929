//! The DDS graph seen as ROS 2 topics: who publishes and subscribes what, with which type and
//! QoS (from DDS discovery), and the ROS <-> DDS name mappings
//! (`/a/b` <-> `rt/a/b`, `pkg/msg/T` <-> `pkg::msg::dds_::T_`).
//!
//! A recorder uses [`writers`] to find every topic and the QoS its publishers offer.
//! Discovery carries reliability, durability, deadline, lifespan and liveliness but not the
//! history depth, so `qos.history` of a discovered endpoint is `KeepLast { depth: 1 }`
//! (RustDDS's conversion), not the remote's real depth.

use ros2_client::QosProfile;

use crate::error::RosError;
use crate::node::RosContext;

/// `rt/a/b` -> `/a/b`; `None` for DDS topics that are not ROS topics (services, discovery).
pub fn ros_topic_name(dds_topic: &str) -> Option<String> {
    dds_topic.strip_prefix("rt/").map(|rest| format!("/{rest}"))
}

/// `pkg::msg::dds_::Type_` -> `pkg/msg/Type`; `None` for other type names.
pub fn ros_type_name(dds_type: &str) -> Option<String> {
    let (package, rest) = dds_type.split_once("::msg::dds_::")?;
    let name = rest.strip_suffix('_')?;
    if package.is_empty() || name.is_empty() || package.contains(':') || name.contains(':') {
        return None;
    }
    Some(format!("{package}/msg/{name}"))
}

/// `pkg/msg/Type` (or `pkg/Type`) -> `pkg::msg::dds_::Type_`.
pub fn dds_type_name(ros_type: &str) -> Result<String, RosError> {
    let bad = || RosError::TypeName {
        type_name: ros_type.to_owned(),
    };
    let parts: Vec<&str> = ros_type.split('/').collect();
    let (package, name) = match parts.as_slice() {
        [p, "msg", n] | [p, n] => (*p, *n),
        _ => return Err(bad()),
    };
    let ident = |s: &str| {
        s.chars().next().is_some_and(|c| c.is_ascii_alphabetic())
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    if !ident(package) || !ident(name) {
        return Err(bad());
    }
    Ok(format!("{package}::msg::dds_::{name}_"))
}

/// Which side of a topic an endpoint is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndpointKind {
    /// A DataWriter (ROS publisher).
    Writer,
    /// A DataReader (ROS subscription).
    Reader,
}

/// One discovered endpoint of a ROS topic.
#[derive(Debug, Clone, PartialEq)]
pub struct Endpoint {
    /// Writer or reader.
    pub kind: EndpointKind,
    /// ROS topic name (`/risk/merge`).
    pub topic: String,
    /// ROS type name (`riskmerge_msgs/msg/MergeRisk`).
    pub type_name: String,
    /// DDS type name as announced.
    pub dds_type_name: String,
    /// QoS as announced (history depth not included, see the module docs).
    pub qos: QosProfile,
    /// Endpoint GUID, as text.
    pub guid: String,
}

/// Every writer of another participant on a ROS topic (`rt/...` with a ROS type name),
/// sorted by topic (this participant's own writers are not in the discovery data).
pub fn writers(ctx: &RosContext) -> Vec<Endpoint> {
    let mut out: Vec<Endpoint> = ctx
        .inner()
        .domain_participant()
        .discovered_writers()
        .iter()
        .filter_map(|w| {
            let d = &w.publication_topic_data;
            Some(Endpoint {
                kind: EndpointKind::Writer,
                topic: ros_topic_name(&d.topic_name)?,
                type_name: ros_type_name(&d.type_name)?,
                dds_type_name: d.type_name.clone(),
                qos: QosProfile::from(&d.qos()),
                guid: format!("{:?}", d.key),
            })
        })
        .collect();
    out.sort_by(|a, b| a.topic.cmp(&b.topic).then(a.guid.cmp(&b.guid)));
    out
}

/// A topic as its publishers offer it: the type they agree on and each one's QoS.
#[derive(Debug, Clone, PartialEq)]
pub struct OfferedTopic {
    /// ROS topic name.
    pub topic: String,
    /// ROS type name (the first publisher's, when they disagree).
    pub type_name: String,
    /// The QoS each publisher of that type offers.
    pub offers: Vec<QosProfile>,
}

/// The topics of [`writers`] (those `skip` does not reject), each with its type and the QoS
/// every publisher offers, sorted by topic: what a recorder or a bridge subscribes to. A
/// publisher of another type than the topic's first one is left out, with a warning.
pub fn offered_topics(ctx: &RosContext, skip: impl Fn(&str) -> bool) -> Vec<OfferedTopic> {
    let mut out: Vec<OfferedTopic> = Vec::new();
    for w in writers(ctx) {
        if skip(&w.topic) {
            continue;
        }
        // `writers` is sorted by topic: a topic's publishers are adjacent.
        match out.last_mut() {
            Some(t) if t.topic == w.topic => {
                if t.type_name == w.type_name {
                    t.offers.push(w.qos);
                } else {
                    log::warn!(
                        "topic {}: publishers disagree on the type ({} vs {}); using {}",
                        w.topic,
                        t.type_name,
                        w.type_name,
                        t.type_name
                    );
                }
            }
            _ => out.push(OfferedTopic {
                topic: w.topic,
                type_name: w.type_name,
                offers: vec![w.qos],
            }),
        }
    }
    out
}

/// Every reader of another participant on a ROS topic, sorted by topic.
pub fn readers(ctx: &RosContext) -> Vec<Endpoint> {
    let mut out: Vec<Endpoint> = ctx
        .inner()
        .domain_participant()
        .discovered_readers()
        .iter()
        .filter_map(|r| {
            let d = &r.subscription_topic_data;
            Some(Endpoint {
                kind: EndpointKind::Reader,
                topic: ros_topic_name(d.topic_name())?,
                type_name: ros_type_name(d.type_name())?,
                dds_type_name: d.type_name().clone(),
                qos: QosProfile::from(&d.qos()),
                guid: format!("{:?}", d.key()),
            })
        })
        .collect();
    out.sort_by(|a, b| a.topic.cmp(&b.topic).then(a.guid.cmp(&b.guid)));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn name_mappings() {
        assert_eq!(
            ros_topic_name("rt/risk/merge").as_deref(),
            Some("/risk/merge")
        );
        assert_eq!(ros_topic_name("rq/node/get_parametersRequest"), None);
        assert_eq!(ros_topic_name("ros_discovery_info"), None);
        assert_eq!(
            ros_type_name("riskmerge_msgs::msg::dds_::MergeRisk_").as_deref(),
            Some("riskmerge_msgs/msg/MergeRisk")
        );
        assert_eq!(
            ros_type_name("rcl_interfaces::srv::dds_::GetParameters_Request_"),
            None
        );
        assert_eq!(ros_type_name("DCPSParticipant"), None);
        assert_eq!(
            dds_type_name("rosgraph_msgs/msg/Clock").unwrap(),
            "rosgraph_msgs::msg::dds_::Clock_"
        );
        assert_eq!(
            dds_type_name("std_msgs/Header").unwrap(),
            "std_msgs::msg::dds_::Header_"
        );
        for bad in [
            "Clock",
            "a/b/c/d",
            "pkg/srv/X",
            "1pkg/msg/X",
            "pkg/msg/X-1",
            "/msg/X",
        ] {
            assert!(dds_type_name(bad).is_err(), "{bad}");
        }
        // Round trip.
        let dds = dds_type_name("diagnostic_msgs/msg/DiagnosticArray").unwrap();
        assert_eq!(
            ros_type_name(&dds).as_deref(),
            Some("diagnostic_msgs/msg/DiagnosticArray")
        );
    }
}
