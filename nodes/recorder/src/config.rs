//! The recorder's typed configuration (`config/recorder.param.yaml`, `recorder:
//! ros__parameters:`). The shipped file is the only place defaults are written:
//! [`RecorderConfig::default`] parses it (embedded at build time).

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Duration;

use riskmerge_params::{Checker, NodeConfig, ParamError, ParamFile, ParamSet, Range, from_params};
use serde::{Deserialize, Serialize};

use crate::writer::{ChunkCompression, WriterOptions};

/// How a bag is laid out on disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputForm {
    /// `<name>/<name>_0.mcap` plus `metadata.yaml` (what `ros2 bag record` writes).
    Directory,
    /// `<name>.mcap` alone.
    File,
}

/// The whole recorder configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecorderConfig {
    /// Record every discovered topic of a known type (else only `topics`).
    pub record_all: bool,
    /// Topics recorded when `record_all` is false.
    pub topics: Vec<String>,
    /// Topics never recorded.
    pub exclude_topics: Vec<String>,
    /// Record `/clock`.
    pub record_clock: bool,
    /// Directory the bags go into.
    pub output_dir: String,
    /// Bag name; empty: `riskmerge_YYYYmmdd_HHMMSS` (UTC).
    pub bag_name: String,
    /// Directory or bare file.
    pub form: OutputForm,
    /// Longest time a chunk stays open (s).
    pub chunk_interval_s: f64,
    /// Largest chunk (bytes, uncompressed).
    pub chunk_size_bytes: i64,
    /// Chunk compression.
    pub compression: ChunkCompression,
    /// Log time from `/clock` instead of the receive wall time.
    pub use_sim_time: bool,
    /// Graph polling period (s).
    pub discovery_period_s: f64,
    /// Idle sleep between reads (ms).
    pub poll_period_ms: i64,
}

/// The shipped parameter file, embedded.
pub const DEFAULT_PARAM_FILE: &str = include_str!("../../../config/recorder.param.yaml");
/// Name used for the embedded file in error messages.
pub const DEFAULT_PARAM_FILE_NAME: &str = "config/recorder.param.yaml";

impl Default for RecorderConfig {
    /// The shipped defaults, parsed once from the embedded parameter file.
    fn default() -> Self {
        static DEFAULT: OnceLock<RecorderConfig> = OnceLock::new();
        DEFAULT
            .get_or_init(|| {
                // The shipped file is part of the build and checked by a test.
                RecorderConfig::from_sets(ParamSet::new())
                    .unwrap_or_else(|e| panic!("shipped parameter file is invalid: {e}"))
            })
            .clone()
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
        let mut set = ParamFile::parse(DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME)?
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
        }
    }

    /// Whether `topic` is to be recorded.
    pub fn wants(&self, topic: &str) -> bool {
        if self.exclude_topics.iter().any(|t| t == topic) {
            return false;
        }
        if topic == "/clock" {
            return self.record_clock;
        }
        self.record_all || self.topics.iter().any(|t| t == topic)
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
