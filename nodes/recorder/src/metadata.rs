//! `metadata.yaml` of a bag directory, as rosbag2 writes it (`rosbag2_bagfile_information`,
//! format version 8), and the same text for the `rosbag2` metadata record inside the MCAP file.
//!
//! Version 8 is chosen for both ROS 2 readers: Humble ignores the keys it does not know
//! (`type_description_hash`, `custom_data`, `ros_distro`) and reads the integer QoS enums;
//! Jazzy reads integer enums for versions <= 8 (its version 9 switched to strings, which Humble
//! cannot read). PyPI `rosbags` reads versions up to 9.

use crate::qos::{OfferedQos, to_yaml};

/// The `metadata.yaml` format version written.
pub const METADATA_VERSION: u32 = 8;
/// `ros_distro` written (the message definitions are Jazzy's field lists).
pub const ROS_DISTRO: &str = "jazzy";

/// One topic of a bag.
#[derive(Debug, Clone, PartialEq)]
pub struct TopicSummary {
    /// Topic name.
    pub topic: String,
    /// ROS type name.
    pub type_name: String,
    /// RIHS01 hash (empty if unknown).
    pub type_hash: String,
    /// Offered QoS of its publishers.
    pub offers: Vec<OfferedQos>,
    /// Messages recorded.
    pub count: u64,
}

/// What a bag file holds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BagSummary {
    /// Earliest log time (ns since the epoch; 0 for an empty bag).
    pub start_ns: u64,
    /// Latest log time (ns).
    pub end_ns: u64,
    /// Topics in channel order.
    pub topics: Vec<TopicSummary>,
}

impl BagSummary {
    /// Total message count.
    pub fn message_count(&self) -> u64 {
        self.topics.iter().map(|t| t.count).sum()
    }

    /// `end - start` (ns).
    pub fn duration_ns(&self) -> u64 {
        self.end_ns.saturating_sub(self.start_ns)
    }
}

/// A YAML double-quoted scalar (JSON string syntax is valid YAML).
fn quoted(s: &str) -> String {
    serde_json::Value::String(s.to_owned()).to_string()
}

/// The body of `rosbag2_bagfile_information`, each line prefixed by `indent`.
fn body(summary: &BagSummary, files: &[(&str, &BagSummary)], indent: &str) -> String {
    let mut lines: Vec<String> = vec![
        format!("version: {METADATA_VERSION}"),
        "storage_identifier: mcap".to_owned(),
        "duration:".to_owned(),
        format!("  nanoseconds: {}", summary.duration_ns()),
        "starting_time:".to_owned(),
        format!("  nanoseconds_since_epoch: {}", summary.start_ns),
        format!("message_count: {}", summary.message_count()),
    ];
    if summary.topics.is_empty() {
        lines.push("topics_with_message_count: []".to_owned());
    } else {
        lines.push("topics_with_message_count:".to_owned());
    }
    for t in &summary.topics {
        lines.push("  - topic_metadata:".to_owned());
        lines.push(format!("      name: {}", quoted(&t.topic)));
        lines.push(format!("      type: {}", quoted(&t.type_name)));
        lines.push("      serialization_format: cdr".to_owned());
        lines.push(format!(
            "      offered_qos_profiles: {}",
            quoted(&to_yaml(&t.offers))
        ));
        lines.push(format!(
            "      type_description_hash: {}",
            quoted(&t.type_hash)
        ));
        lines.push(format!("    message_count: {}", t.count));
    }
    lines.push("compression_format: \"\"".to_owned());
    lines.push("compression_mode: \"\"".to_owned());
    lines.push("relative_file_paths:".to_owned());
    for (name, _) in files {
        lines.push(format!("  - {}", quoted(name)));
    }
    lines.push("files:".to_owned());
    for (name, f) in files {
        lines.extend([
            format!("  - path: {}", quoted(name)),
            "    starting_time:".to_owned(),
            format!("      nanoseconds_since_epoch: {}", f.start_ns),
            "    duration:".to_owned(),
            format!("      nanoseconds: {}", f.duration_ns()),
            format!("    message_count: {}", f.message_count()),
        ]);
    }
    lines.push("custom_data: ~".to_owned());
    lines.push(format!("ros_distro: {ROS_DISTRO}"));
    lines
        .iter()
        .map(|l| format!("{indent}{l}\n"))
        .collect::<String>()
}

/// `metadata.yaml` of a bag directory whose single file is `file_name` (relative).
pub fn metadata_yaml(summary: &BagSummary, file_name: &str) -> String {
    metadata_yaml_files(summary, &[(file_name, summary)])
}

/// `metadata.yaml` of a directory of several files: `merged` for the whole bag, then each
/// file's name (relative) and summary in play order.
pub fn metadata_yaml_files(merged: &BagSummary, files: &[(&str, &BagSummary)]) -> String {
    format!(
        "rosbag2_bagfile_information:\n{}",
        body(merged, files, "  ")
    )
}

/// The text of the `serialized_metadata` entry of the MCAP `rosbag2` metadata record.
pub fn serialized_metadata(summary: &BagSummary, file_name: &str) -> String {
    body(summary, &[(file_name, summary)], "")
}

#[cfg(test)]
mod tests {
    use super::*;
    use yaml_rust2::YamlLoader;

    #[test]
    fn metadata_parses_as_yaml_with_the_rosbag2_keys() {
        let s = BagSummary {
            start_ns: 1_000,
            end_ns: 4_500,
            topics: vec![TopicSummary {
                topic: "/risk/merge".into(),
                type_name: "riskmerge_msgs/msg/MergeRisk".into(),
                type_hash: "RIHS01_ab".into(),
                offers: vec![],
                count: 3,
            }],
        };
        let text = metadata_yaml(&s, "b_0.mcap");
        let doc = &YamlLoader::load_from_str(&text).unwrap()[0]["rosbag2_bagfile_information"];
        assert_eq!(doc["version"].as_i64(), Some(8));
        assert_eq!(doc["storage_identifier"].as_str(), Some("mcap"));
        assert_eq!(doc["duration"]["nanoseconds"].as_i64(), Some(3_500));
        assert_eq!(
            doc["starting_time"]["nanoseconds_since_epoch"].as_i64(),
            Some(1_000)
        );
        assert_eq!(doc["message_count"].as_i64(), Some(3));
        let t = &doc["topics_with_message_count"][0];
        assert_eq!(t["topic_metadata"]["name"].as_str(), Some("/risk/merge"));
        assert_eq!(
            t["topic_metadata"]["offered_qos_profiles"].as_str(),
            Some("")
        );
        assert_eq!(t["message_count"].as_i64(), Some(3));
        assert_eq!(doc["relative_file_paths"][0].as_str(), Some("b_0.mcap"));
        assert_eq!(doc["files"][0]["message_count"].as_i64(), Some(3));
        let inner = &YamlLoader::load_from_str(&serialized_metadata(&s, "x.mcap")).unwrap()[0];
        assert_eq!(inner["version"].as_i64(), Some(8));
    }
}
