//! Which discovered topics the live view serves, and how each is described to a Foxglove
//! client.
//!
//! A served topic becomes one Foxglove channel: the ROS 2 topic name, message encoding
//! `cdr` (the samples are forwarded as received, encapsulation header included, as
//! `foxglove_bridge` and rosbag2 pass them), schema encoding `ros2msg`, the schema named by
//! the ROS 2 type (`riskmerge_msgs/msg/MergeRisk`) and its text with dependency blocks from
//! `riskmerge_msgs` — the very text the recorder writes into a bag's schema record, so a
//! Foxglove layout reads a live run and a bag of it alike.

use thiserror::Error;

use crate::config::LiveViewConfig;

/// Message encoding of every channel: CDR as on the wire.
pub const MESSAGE_ENCODING: &str = "cdr";
/// Schema encoding of every channel: ROS 2 `.msg` text with dependency blocks.
pub const SCHEMA_ENCODING: &str = "ros2msg";

/// Where the live view runs: its namespace and its clock topic (`/clock` as remapped).
pub use riskmerge_params::Scope;

/// Whether `config` serves `topic` in `scope`: not excluded; the clock always (it times the
/// samples); with `serve_all`, every topic of the namespace (another suite on the domain
/// has its own names; the shared `/diagnostics` and `/rosout` are served only in the root
/// namespace), else those `topics` names.
pub fn wants(config: &LiveViewConfig, topic: &str, scope: &Scope) -> bool {
    if config.exclude_topics.iter().any(|t| t == topic) {
        return false;
    }
    if topic == scope.clock_topic {
        return true;
    }
    if config.serve_all {
        scope.contains(topic)
    } else {
        config.topics.iter().any(|t| t == topic)
    }
}

/// A topic that cannot be served.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SelectError {
    /// The type is not one of the generated `riskmerge_msgs` types: no schema to give.
    #[error("topic `{topic}`: type `{type_name}` has no known schema")]
    UnknownType {
        /// Topic name.
        topic: String,
        /// ROS 2 type name as discovered.
        type_name: String,
    },
}

/// One Foxglove channel: what the server advertises for a topic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelDescription {
    /// ROS 2 topic name (`/risk/merge`).
    pub topic: String,
    /// Message encoding ([`MESSAGE_ENCODING`]).
    pub message_encoding: &'static str,
    /// Schema name: the ROS 2 type (`riskmerge_msgs/msg/MergeRisk`).
    pub schema_name: &'static str,
    /// Schema encoding ([`SCHEMA_ENCODING`]).
    pub schema_encoding: &'static str,
    /// `ros2msg` text with dependency blocks (the recorder's schema record).
    pub schema_text: &'static str,
    /// RIHS01 type hash (channel metadata `topic_type_hash`, as in the bag).
    pub type_hash: &'static str,
}

/// The channel of `topic` carrying ROS 2 type `type_name` (`pkg/msg/Type` or `pkg/Type`).
pub fn describe(topic: &str, type_name: &str) -> Result<ChannelDescription, SelectError> {
    let info = riskmerge_msgs::find_type(type_name).ok_or_else(|| SelectError::UnknownType {
        topic: topic.to_owned(),
        type_name: type_name.to_owned(),
    })?;
    Ok(ChannelDescription {
        topic: topic.to_owned(),
        message_encoding: MESSAGE_ENCODING,
        schema_name: info.type_name,
        schema_encoding: SCHEMA_ENCODING,
        schema_text: info.schema_text,
        type_hash: info.type_hash,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_msgs::RosMessage;
    use riskmerge_msgs::riskmerge_msgs::msg::MergeRisk;

    #[test]
    fn every_topic_of_the_namespace_and_its_clock() {
        let c = LiveViewConfig::default();
        let root = Scope::root();
        assert!(wants(&c, "/risk/merge", &root));
        assert!(wants(&c, "/clock", &root));
        assert!(wants(&c, "/diagnostics", &root));
        assert!(!wants(&c, "/parameter_events", &root));
        let av1 = Scope {
            namespace: "/av1".to_owned(),
            clock_topic: "/av1/clock".to_owned(),
        };
        assert!(wants(&c, "/av1/risk/merge", &av1));
        assert!(wants(&c, "/av1/clock", &av1));
        for other in [
            "/av10/risk/merge",
            "/av2/risk/merge",
            "/clock",
            "/diagnostics",
        ] {
            assert!(!wants(&c, other, &av1), "{other}");
        }
        let mut only = c.clone();
        only.serve_all = false;
        only.topics = vec!["/risk/merge".to_owned()];
        assert!(wants(&only, "/risk/merge", &root));
        assert!(wants(&only, "/clock", &root));
        assert!(!wants(&only, "/planner/state", &root));
        only.exclude_topics.push("/clock".to_owned());
        assert!(!wants(&only, "/clock", &root));
    }

    #[test]
    fn a_channel_carries_the_recorders_schema_text() {
        let d = describe("/risk/merge", "riskmerge_msgs/msg/MergeRisk").unwrap();
        assert_eq!(d.schema_name, "riskmerge_msgs/msg/MergeRisk");
        assert_eq!(d.schema_text, MergeRisk::SCHEMA_TEXT);
        assert_eq!(d.type_hash, MergeRisk::TYPE_HASH);
        assert_eq!((d.message_encoding, d.schema_encoding), ("cdr", "ros2msg"));
        // The dependency blocks of the nested types are in it.
        assert!(d.schema_text.contains("MSG: riskmerge_msgs/SideRisk"));
        assert!(d.schema_text.contains("MSG: std_msgs/Header"));
        // The short form names the same type.
        let short = describe("/risk/merge", "riskmerge_msgs/MergeRisk").unwrap();
        assert_eq!(short.schema_name, d.schema_name);
        let e = describe("/x", "pkg/msg/Nope").unwrap_err().to_string();
        assert!(e.contains("/x") && e.contains("pkg/msg/Nope"), "{e}");
    }
}
