//! The recorder's typed configuration (`recorder: ros__parameters:`). The defaults are
//! written only in [`RecorderConfig::default`]; `config/recorder.param.yaml`, the schema and
//! the README table are generated from it (`cargo run -- params gen`).

use std::path::PathBuf;
use std::time::Duration;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamFile, ParamSet, Range, default_param_text, from_params,
};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::writer::{ChunkCompression, WriterOptions};

/// How a bag is laid out on disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OutputForm {
    /// `<name>/<name>_0.mcap` plus `metadata.yaml` (what `ros2 bag record` writes).
    Directory,
    /// `<name>.mcap` alone.
    File,
}

/// The whole recorder configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RecorderConfig {
    /// true: record every topic seen in the DDS graph whose type is a riskmerge_msgs type
    /// (standard or custom); false: only `topics`.
    pub record_all: bool,
    /// Topics recorded when `record_all` is false.
    pub topics: Vec<String>,
    /// Topics never recorded.
    pub exclude_topics: Vec<String>,
    /// Record `/clock` (rosgraph_msgs/msg/Clock) like any topic.
    pub record_clock: bool,
    /// Directory the bags are written into (created if missing).
    pub output_dir: String,
    /// Bag name; empty: `riskmerge_YYYYmmdd_HHMMSS` (UTC).
    pub bag_name: String,
    /// `directory`: `<name>/<name>_0.mcap` + `metadata.yaml`; `file`: `<name>.mcap`.
    pub form: OutputForm,
    /// Longest time a chunk stays open (s): `kill -9` loses at most this.
    pub chunk_interval_s: f64,
    /// Largest chunk (bytes, uncompressed): a chunk this large is written out earlier.
    pub chunk_size_bytes: i64,
    /// Chunk compression.
    pub compression: ChunkCompression,
    /// Log time = the last `/clock` time received (else the receive wall time).
    pub use_sim_time: bool,
    /// How often the DDS graph is polled for new topics (s).
    pub discovery_period_s: f64,
    /// Sleep between reads when no sample is waiting (ms).
    pub poll_period_ms: i64,
}

/// Where a recorder runs: its namespace and its clock topic (`/clock` as remapped).
pub use riskmerge_params::Scope;

/// Name of the defaults layer in messages.
pub const DEFAULTS_NAME: &str = "<defaults of recorder>";

impl Default for RecorderConfig {
    /// The shipped defaults, written only here (`config/recorder.param.yaml` is generated
    /// from them).
    fn default() -> Self {
        RecorderConfig {
            record_all: true,
            topics: vec!["/clock".into(), "/risk/merge".into()],
            exclude_topics: vec!["/parameter_events".into()],
            record_clock: true,
            output_dir: "bags".into(),
            bag_name: String::new(),
            form: OutputForm::Directory,
            chunk_interval_s: 0.5,
            chunk_size_bytes: 4194304,
            compression: ChunkCompression::Zstd,
            use_sim_time: false,
            discovery_period_s: 0.2,
            poll_period_ms: 2,
        }
    }
}

impl NodeConfig for RecorderConfig {
    const NODE_NAME: &'static str = "recorder";

    fn validate(&self, check: &mut Checker) {
        check.range(
            "chunk_interval_s",
            self.chunk_interval_s,
            Range::open(0.0, 3600.0),
        );
        check.range(
            "chunk_size_bytes",
            self.chunk_size_bytes as f64,
            Range::closed(1024.0, 1073741824.0),
        );
        check.range(
            "discovery_period_s",
            self.discovery_period_s,
            Range::open(0.0, 60.0),
        );
        check.range(
            "poll_period_ms",
            self.poll_period_ms as f64,
            Range::closed(0.0, 1000.0),
        );
        check.rule(
            "output_dir",
            &self.output_dir,
            !self.output_dir.is_empty(),
            "a non-empty path",
        );
        check.rule(
            "bag_name",
            &self.bag_name,
            !self.bag_name.contains('/'),
            "a name without '/' (or empty)",
        );
        for t in self.topics.iter().chain(&self.exclude_topics) {
            check.rule(
                "topics",
                t,
                t.starts_with('/'),
                "absolute topic names (/a/b)",
            );
        }
    }
}

impl RecorderConfig {
    /// The shipped defaults with `later` (from `--params-file` and `-p`) applied on top.
    pub fn from_sets(later: ParamSet) -> Result<Self, ParamError> {
        let mut set = ParamFile::parse(&default_param_text::<Self>()?, DEFAULTS_NAME)?
            .params_for(&format!("/{}", Self::NODE_NAME));
        set.merge(later);
        from_params(&set)
    }

    /// Writer settings.
    pub fn writer_options(&self) -> WriterOptions {
        WriterOptions {
            chunk_interval: Duration::from_secs_f64(self.chunk_interval_s),
            chunk_size: u64::try_from(self.chunk_size_bytes).unwrap_or(1024),
            compression: self.compression,
            ..WriterOptions::default()
        }
    }

    /// Whether `topic` is to be recorded by a recorder in the root namespace whose clock is
    /// `/clock`.
    pub fn wants(&self, topic: &str) -> bool {
        self.wants_in(topic, &Scope::root())
    }

    /// Whether `topic` is to be recorded by a recorder in `scope`: in a namespace other than
    /// the root, `record_all` takes only the topics under it (another suite on the domain
    /// publishes the same names in its own namespace; the shared `/diagnostics` and
    /// `/rosout` hold every suite's nodes); with `record_all` false, `topics` names any
    /// topic, inside the namespace or not.
    pub fn wants_in(&self, topic: &str, scope: &Scope) -> bool {
        if self.exclude_topics.iter().any(|t| t == topic) {
            return false;
        }
        if topic == scope.clock_topic {
            return self.record_clock;
        }
        let in_scope = scope.namespace == "/"
            || topic
                .strip_prefix(scope.namespace.as_str())
                .is_some_and(|rest| rest.starts_with('/'));
        if self.record_all {
            in_scope
        } else {
            self.topics.iter().any(|t| t == topic)
        }
    }

    /// The output directory.
    pub fn output_dir(&self) -> PathBuf {
        PathBuf::from(&self.output_dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_a_namespace_record_all_takes_only_its_topics_and_its_clock() {
        let c = RecorderConfig::default();
        let av1 = Scope {
            namespace: "/av1".to_owned(),
            clock_topic: "/av1/clock".to_owned(),
        };
        assert!(c.wants_in("/av1/risk/merge", &av1));
        assert!(c.wants_in("/av1/clock", &av1) == c.record_clock);
        for other in [
            "/av2/risk/merge",
            "/av10/risk/merge",
            "/risk/merge",
            "/diagnostics",
        ] {
            assert!(!c.wants_in(other, &av1), "{other}");
        }
        // /clock is a topic like any other there (another suite's clock).
        assert!(!c.wants_in("/clock", &av1));
        let mut named = c.clone();
        named.record_all = false;
        named.topics = vec!["/diagnostics".to_owned()];
        assert!(named.wants_in("/diagnostics", &av1) && !named.wants_in("/av1/risk/merge", &av1));
    }

    #[test]
    fn shipped_defaults_parse_and_select_topics() {
        let c = RecorderConfig::default();
        assert!(c.record_all);
        assert_eq!(c.form, OutputForm::Directory);
        assert!(c.chunk_interval_s <= 1.0);
        assert!(c.wants("/risk/merge"));
        assert!(c.wants("/clock"));
        assert!(!c.wants("/parameter_events"));
        let mut only = c.clone();
        only.record_all = false;
        only.topics = vec!["/a".into()];
        only.record_clock = false;
        assert!(only.wants("/a") && !only.wants("/b") && !only.wants("/clock"));
    }

    #[test]
    fn out_of_range_values_are_named() {
        let text = "recorder:\n  ros__parameters:\n    chunk_interval_s: 0.0\n";
        let set = ParamFile::parse(text, "x.yaml")
            .unwrap()
            .params_for("/recorder");
        let e = RecorderConfig::from_sets(set).unwrap_err().to_string();
        assert!(e.contains("chunk_interval_s"), "{e}");
        let text = "recorder:\n  ros__parameters:\n    form: tape\n";
        let set = ParamFile::parse(text, "x.yaml")
            .unwrap()
            .params_for("/recorder");
        assert!(RecorderConfig::from_sets(set).is_err());
    }
}
