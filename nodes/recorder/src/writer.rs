//! The MCAP writer of a bag: one schema per type (`ros2msg` text with dependency blocks), one
//! `cdr` channel per topic with `offered_qos_profiles` and `topic_type_hash` metadata, chunked
//! and indexed, finished with summary, statistics and a `rosbag2` metadata record.
//!
//! Durability: a chunk is closed and handed to the OS when it has been open for
//! [`WriterOptions::chunk_interval`] (checked on every write and on [`BagWriter::poll`]) or
//! holds [`WriterOptions::chunk_size`] bytes. A process killed with `kill -9` therefore loses
//! only the open chunk: at most one chunk interval of data. Each closed chunk is also
//! `fdatasync`ed, and the directory is fsynced when the file is created, so a power loss or
//! kernel crash loses no more than that either. Chunk CRCs are always computed (`mcap` 0.26
//! writes a wrong data-section CRC without them).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::time::Duration;

use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::error::BagError;
use crate::metadata::{BagSummary, TopicSummary, serialized_metadata};
use crate::qos::{OfferedQos, from_yaml, to_yaml};
use crate::reader::RecordedChannel;

/// MCAP profile of ROS 2 bags.
pub const PROFILE: &str = "ros2";
/// Schema encoding of `.msg` text.
pub const SCHEMA_ENCODING: &str = "ros2msg";
/// Message encoding: CDR with its 4-byte encapsulation header.
pub const MESSAGE_ENCODING: &str = "cdr";
/// Channel metadata key of the offered QoS YAML.
pub const QOS_KEY: &str = "offered_qos_profiles";
/// Channel metadata key of the RIHS01 type hash.
pub const TYPE_HASH_KEY: &str = "topic_type_hash";

/// Chunk compression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ChunkCompression {
    /// Stored as is.
    None,
    /// Zstandard (rosbag2's and the MCAP C++ writer's default).
    Zstd,
    /// LZ4 frames.
    Lz4,
}

/// How a bag file is written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WriterOptions {
    /// A chunk open this long is closed and flushed (the most data a kill -9 loses).
    pub chunk_interval: Duration,
    /// A chunk holding this many (uncompressed) bytes is closed.
    pub chunk_size: u64,
    /// Chunk compression.
    pub compression: ChunkCompression,
    /// `fdatasync` every closed chunk and fsync the directory on create (the recorder's
    /// setting; `false` only to measure what durability costs, `benches/write_throughput`).
    pub durable: bool,
}

impl Default for WriterOptions {
    fn default() -> Self {
        Self {
            chunk_interval: Duration::from_millis(500),
            chunk_size: 4 << 20,
            compression: ChunkCompression::Zstd,
            durable: true,
        }
    }
}

/// A topic to record.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    /// Topic name (`/risk/merge`).
    pub topic: String,
    /// ROS type (`riskmerge_msgs/msg/MergeRisk`); must be a `riskmerge_msgs` type.
    pub type_name: String,
    /// The publishers' offered QoS.
    pub offers: Vec<OfferedQos>,
}

/// Handle of an added channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ChannelId(u16);

/// Bytes a message record takes in a chunk besides its data (opcode, length, channel id,
/// sequence, log and publish time).
const MESSAGE_RECORD_OVERHEAD: u64 = 9 + 2 + 4 + 8 + 8;

/// Fsyncs the directory `dir` (what makes a created or renamed entry in it durable).
pub fn sync_dir(dir: &Path) -> Result<(), BagError> {
    File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(BagError::io(dir))
}

struct ChannelState {
    id: u16,
    spec: ChannelSpec,
    type_hash: String,
    count: u64,
    sequence: u32,
}

/// An open bag file.
pub struct BagWriter {
    path: PathBuf,
    inner: Writer<BufWriter<File>>,
    /// The same open file, for `fdatasync` (the writer owns the buffered one).
    sync: File,
    options: WriterOptions,
    /// Uncompressed bytes of messages in the open chunk.
    chunk_bytes: u64,
    schemas: BTreeMap<String, u16>,
    channels: Vec<ChannelState>,
    chunk_opened_ns: Option<u64>,
    bounds: Option<(u64, u64)>,
    chunks_flushed: u64,
}

impl BagWriter {
    /// Creates (truncates) `path` and fsyncs its directory.
    pub fn create(path: &Path, options: WriterOptions) -> Result<Self, BagError> {
        let file = File::create(path).map_err(BagError::io(path))?;
        let sync = file.try_clone().map_err(BagError::io(path))?;
        match path.parent() {
            Some(p) if !p.as_os_str().is_empty() && options.durable => sync_dir(p)?,
            _ if options.durable => sync_dir(Path::new("."))?,
            _ => {}
        }
        let compression = match options.compression {
            ChunkCompression::None => None,
            ChunkCompression::Zstd => Some(Compression::Zstd),
            ChunkCompression::Lz4 => Some(Compression::Lz4),
        };
        let inner = WriteOptions::new()
            .profile(PROFILE)
            .library(concat!("riskmerge_recorder ", env!("CARGO_PKG_VERSION")))
            .compression(compression)
            // Chunks are closed here (by size and time), so that each is fdatasynced.
            .chunk_size(None)
            .calculate_chunk_crcs(true)
            .create(BufWriter::new(file))
            .map_err(BagError::mcap(path))?;
        Ok(Self {
            path: path.to_owned(),
            inner,
            sync,
            options,
            chunk_bytes: 0,
            schemas: BTreeMap::new(),
            channels: Vec::new(),
            chunk_opened_ns: None,
            bounds: None,
            chunks_flushed: 0,
        })
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Adds a topic (schema and hash from `riskmerge_msgs`). Adding the same topic twice
    /// returns the first channel.
    pub fn add_channel(&mut self, spec: ChannelSpec) -> Result<ChannelId, BagError> {
        if let Some(c) = self.channels.iter().find(|c| c.spec.topic == spec.topic) {
            return Ok(ChannelId(c.id));
        }
        let info =
            riskmerge_msgs::find_type(&spec.type_name).ok_or_else(|| BagError::UnknownType {
                topic: spec.topic.clone(),
                type_name: spec.type_name.clone(),
            })?;
        let metadata = BTreeMap::from([
            (QOS_KEY.to_owned(), to_yaml(&spec.offers)),
            (TYPE_HASH_KEY.to_owned(), info.type_hash.to_owned()),
        ]);
        let schema = (info.type_name, SCHEMA_ENCODING, info.schema_text.as_bytes());
        let spec = ChannelSpec {
            type_name: info.type_name.to_owned(),
            ..spec
        };
        self.add_raw(spec, schema, MESSAGE_ENCODING, &metadata, info.type_hash)
    }

    /// Adds a channel copied from another bag: its schema, encoding and metadata verbatim
    /// (any type, known to `riskmerge_msgs` or not).
    pub fn add_recorded_channel(&mut self, c: &RecordedChannel) -> Result<ChannelId, BagError> {
        if let Some(s) = self.channels.iter().find(|s| s.spec.topic == c.topic) {
            return Ok(ChannelId(s.id));
        }
        let spec = ChannelSpec {
            topic: c.topic.clone(),
            type_name: c.type_name().to_owned(),
            offers: from_yaml(c.qos_yaml()).unwrap_or_default(),
        };
        let schema = (c.type_name(), c.schema_encoding(), c.schema_data());
        self.add_raw(
            spec,
            schema,
            &c.message_encoding,
            &c.metadata,
            c.type_hash(),
        )
    }

    fn add_raw(
        &mut self,
        spec: ChannelSpec,
        (schema_name, schema_encoding, schema_data): (&str, &str, &[u8]),
        message_encoding: &str,
        metadata: &BTreeMap<String, String>,
        type_hash: &str,
    ) -> Result<ChannelId, BagError> {
        let schema_id = if schema_name.is_empty() {
            0
        } else {
            match self.schemas.get(schema_name) {
                Some(&id) => id,
                None => {
                    let id = self
                        .inner
                        .add_schema(schema_name, schema_encoding, schema_data)
                        .map_err(BagError::mcap(&self.path))?;
                    self.schemas.insert(schema_name.to_owned(), id);
                    id
                }
            }
        };
        let id = self
            .inner
            .add_channel(schema_id, &spec.topic, message_encoding, metadata)
            .map_err(BagError::mcap(&self.path))?;
        self.channels.push(ChannelState {
            id,
            spec,
            type_hash: type_hash.to_owned(),
            count: 0,
            sequence: 0,
        });
        Ok(ChannelId(id))
    }

    /// Writes a message copied from another bag, keeping its sequence number and times.
    pub fn write_recorded(
        &mut self,
        channel: ChannelId,
        header: &MessageHeader,
        data: &[u8],
        now_ns: u64,
    ) -> Result<(), BagError> {
        self.write_with_sequence(
            channel,
            Some(header.sequence),
            header.log_time,
            header.publish_time,
            data,
            now_ns,
        )
    }

    /// Writes one message (`data`: CDR with its encapsulation header, as received). Times
    /// are ns since the epoch; `now_ns` is the caller's clock for the chunk interval.
    pub fn write(
        &mut self,
        channel: ChannelId,
        log_time: u64,
        publish_time: u64,
        data: &[u8],
        now_ns: u64,
    ) -> Result<(), BagError> {
        self.write_with_sequence(channel, None, log_time, publish_time, data, now_ns)
    }

    fn write_with_sequence(
        &mut self,
        channel: ChannelId,
        sequence: Option<u32>,
        log_time: u64,
        publish_time: u64,
        data: &[u8],
        now_ns: u64,
    ) -> Result<(), BagError> {
        let state = self
            .channels
            .iter_mut()
            .find(|c| c.id == channel.0)
            .ok_or(BagError::UnknownChannel(channel.0))?;
        let header = MessageHeader {
            channel_id: channel.0,
            sequence: sequence.unwrap_or(state.sequence),
            log_time,
            publish_time,
        };
        self.inner
            .write_to_known_channel(&header, data)
            .map_err(BagError::mcap(&self.path))?;
        state.sequence = state.sequence.wrapping_add(1);
        state.count += 1;
        self.bounds = Some(match self.bounds {
            None => (log_time, log_time),
            Some((a, b)) => (a.min(log_time), b.max(log_time)),
        });
        self.chunk_opened_ns.get_or_insert(now_ns);
        self.chunk_bytes += MESSAGE_RECORD_OVERHEAD + data.len() as u64;
        if self.chunk_bytes >= self.options.chunk_size.max(1) {
            self.flush()?;
        } else {
            self.poll(now_ns)?;
        }
        Ok(())
    }

    /// Closes and flushes the open chunk if it has been open for the chunk interval.
    /// Returns whether it did.
    pub fn poll(&mut self, now_ns: u64) -> Result<bool, BagError> {
        let interval = u64::try_from(self.options.chunk_interval.as_nanos()).unwrap_or(u64::MAX);
        match self.chunk_opened_ns {
            Some(t0) if now_ns.saturating_sub(t0) >= interval => {
                self.flush()?;
                Ok(true)
            }
            _ => Ok(false),
        }
    }

    /// Closes the open chunk (if any), flushes the file to the OS and, if a chunk was closed,
    /// `fdatasync`s it.
    pub fn flush(&mut self) -> Result<(), BagError> {
        let closed = self.chunk_opened_ns.take().is_some();
        self.chunk_bytes = 0;
        self.inner.flush().map_err(BagError::mcap(&self.path))?;
        if closed {
            self.chunks_flushed += 1;
            if self.options.durable {
                self.sync.sync_data().map_err(BagError::io(&self.path))?;
            }
        }
        Ok(())
    }

    /// Chunks closed (by time, size or on request) so far.
    pub fn chunks_flushed(&self) -> u64 {
        self.chunks_flushed
    }

    /// Messages written per topic, in the order the channels were added.
    pub fn counts(&self) -> Vec<(String, u64)> {
        self.channels
            .iter()
            .map(|c| (c.spec.topic.clone(), c.count))
            .collect()
    }

    /// What has been written so far.
    pub fn summary(&self) -> BagSummary {
        let (start_ns, end_ns) = self.bounds.unwrap_or((0, 0));
        BagSummary {
            start_ns,
            end_ns,
            topics: self
                .channels
                .iter()
                .map(|c| TopicSummary {
                    topic: c.spec.topic.clone(),
                    type_name: c.spec.type_name.clone(),
                    type_hash: c.type_hash.clone(),
                    offers: c.spec.offers.clone(),
                    count: c.count,
                })
                .collect(),
        }
    }

    /// Writes the `rosbag2` metadata record, the summary (schemas, channels, statistics,
    /// chunk indexes) and the footer; flushes and closes the file.
    pub fn finish(mut self) -> Result<BagSummary, BagError> {
        let summary = self.summary();
        let file_name = self
            .path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let record = mcap::records::Metadata {
            name: "rosbag2".to_owned(),
            metadata: BTreeMap::from([
                (
                    "serialized_metadata".to_owned(),
                    serialized_metadata(&summary, &file_name),
                ),
                (
                    "ROS_DISTRO".to_owned(),
                    crate::metadata::ROS_DISTRO.to_owned(),
                ),
            ]),
        };
        self.inner
            .write_metadata(&record)
            .map_err(BagError::mcap(&self.path))?;
        self.inner.finish().map_err(BagError::mcap(&self.path))?;
        let mut out = self.inner.into_inner();
        std::io::Write::flush(&mut out).map_err(BagError::io(&self.path))?;
        if self.options.durable {
            out.get_ref().sync_all().map_err(BagError::io(&self.path))?;
        }
        Ok(summary)
    }
}
