//! MCAP bags for the riskmerge suite, written the way `ros2 bag record` writes them, and the
//! tools that read them back.
//!
//! The problem: every topic of a run must land in a bag that ROS 2 (`ros2 bag play`, Humble
//! and Jazzy), Foxglove and PyPI `rosbags` / `mcap-ros2-support` open — profile `ros2`,
//! `ros2msg` schemas with their dependency blocks, `cdr` channels carrying the publishers'
//! `offered_qos_profiles` and the RIHS01 `topic_type_hash`, chunked and indexed with summary
//! and statistics, `metadata.yaml` beside a bag directory — and a recorder killed with
//! `kill -9` must lose at most one chunk interval of data. Messages are stored as the raw CDR
//! bytes received (4-byte encapsulation header included), never decoded and re-encoded.
//!
//! Pieces, one concept per module (all pure file I/O; the DDS side is the `recorder` binary
//! and `riskmerge bag play`):
//! - [`writer`]: [`BagWriter`] — schemas, channels, time-bounded chunks, counts, finish.
//! - [`qos`]: [`OfferedQos`] and rosbag2's `offered_qos_profiles` YAML (integer enums).
//! - [`metadata`]: `metadata.yaml` (rosbag2 format version 8) and the in-file `rosbag2` record.
//! - [`reader`]: record-by-record reading that survives truncation; [`bag`]: file or
//!   directory, and [`bag::info`] (topics, types, counts, start/end).
//! - [`recover`]: rewrite a truncated or damaged file into a finished one (a new file unless
//!   asked to replace the original), skipping damaged chunks.
//! - [`export`] + [`flatten`]: one topic to CSV via the generated `riskmerge_msgs` types.
//! - [`config`]: the recorder node's parameters; [`naming`]: timestamped bag names.
//! - [`sequence`]: loss accounting from the DDS writers' sequence numbers.
//!
//! # Writing and reading back
//!
//! ```no_run
//! use riskmerge_recorder::{BagWriter, ChannelSpec, WriterOptions, bag};
//! # fn main() -> Result<(), riskmerge_recorder::BagError> {
//! let mut w = BagWriter::create("run.mcap".as_ref(), WriterOptions::default())?;
//! let ch = w.add_channel(ChannelSpec {
//!     topic: "/clock".into(),
//!     type_name: "rosgraph_msgs/msg/Clock".into(),
//!     offers: vec![],
//! })?;
//! let cdr = [0u8, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0]; // header + sec=1, nanosec=2
//! w.write(ch, 1_000, 1_000, &cdr, 1_000)?;
//! w.finish()?;
//! let info = bag::info("run.mcap".as_ref())?;
//! assert_eq!(info.summary.topics[0].count, 1);
//! # Ok(()) }
//! ```
#![warn(missing_docs)]

pub mod bag;
pub mod config;
pub mod error;
pub mod export;
pub mod flatten;
pub mod metadata;
pub mod naming;
pub mod qos;
pub mod reader;
pub mod recover;
pub mod sequence;
pub mod writer;

pub use bag::{BagForm, BagInfo, TopicInfo, info};
pub use config::{OutputForm, RecorderConfig};
pub use error::BagError;
pub use metadata::{BagSummary, TopicSummary, metadata_yaml};
pub use qos::OfferedQos;
pub use reader::{FileScan, Flow, ReadOptions, RecordedChannel, RecordedSchema, Skipped};
pub use recover::{RecoverOptions, Recovered, recover, recover_file};
pub use writer::{BagWriter, ChannelId, ChannelSpec, ChunkCompression, WriterOptions};
