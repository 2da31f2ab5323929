//! Reading a bag file record by record, in file order, without needing its summary: works on
//! a finished file and on one cut short by `kill -9` (reading stops at the first record that
//! is incomplete; every chunk before it is read, each checked against its CRC before any of
//! its messages is handed out).

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, Read};
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Metadata, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use crate::error::BagError;
use crate::writer::{QOS_KEY, TYPE_HASH_KEY};

/// A channel as recorded, with its schema.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedChannel {
    /// Channel id in the file.
    pub id: u16,
    /// Topic name.
    pub topic: String,
    /// Message encoding (`cdr`).
    pub message_encoding: String,
    /// Channel metadata (`offered_qos_profiles`, `topic_type_hash`).
    pub metadata: BTreeMap<String, String>,
    /// Schema name, the ROS type (`pkg/msg/Type`); empty without schema.
    pub type_name: String,
    /// Schema encoding (`ros2msg`).
    pub schema_encoding: String,
    /// Schema text.
    pub schema_data: Vec<u8>,
}

impl RecordedChannel {
    /// The `topic_type_hash` metadata, or `""`.
    pub fn type_hash(&self) -> &str {
        self.metadata.get(TYPE_HASH_KEY).map_or("", String::as_str)
    }

    /// The `offered_qos_profiles` metadata, or `""`.
    pub fn qos_yaml(&self) -> &str {
        self.metadata.get(QOS_KEY).map_or("", String::as_str)
    }
}

/// Whether to keep reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Next message.
    Continue,
    /// Stop reading (the caller has what it needs).
    Stop,
}

/// How reading a file ended.
#[derive(Debug, Clone, PartialEq)]
pub struct FileScan {
    /// The file.
    pub path: PathBuf,
    /// Channels seen, by id.
    pub channels: BTreeMap<u16, RecordedChannel>,
    /// Metadata records seen.
    pub metadata: Vec<Metadata>,
    /// The data section ended with its Data End record (the file was finished).
    pub finished: bool,
    /// Why reading stopped early (truncation, corruption), if it did.
    pub stopped: Option<String>,
    /// Messages handed to the callback.
    pub messages: u64,
    /// The file ends with the MCAP magic (its summary and footer were written).
    pub has_footer: bool,
}

/// Whether the file at `path` ends with the MCAP magic.
fn ends_with_magic(path: &Path) -> bool {
    use std::io::{Seek, SeekFrom};
    let Ok(mut f) = File::open(path) else {
        return false;
    };
    let mut tail = [0u8; 8];
    f.seek(SeekFrom::End(-8)).is_ok() && f.read_exact(&mut tail).is_ok() && tail[..] == *mcap::MAGIC
}

/// Reads `path`, calling `on_message` for every message in file order.
pub fn read_file<F>(path: &Path, mut on_message: F) -> Result<FileScan, BagError>
where
    F: FnMut(&RecordedChannel, &MessageHeader, &[u8]) -> Result<Flow, BagError>,
{
    let file = File::open(path).map_err(BagError::io(path))?;
    let mut source = BufReader::with_capacity(1 << 16, file);
    let options = LinearReaderOptions::default()
        .with_skip_end_magic(true)
        .with_prevalidate_chunk_crcs(true);
    let mut reader = LinearReader::new_with_options(options);
    let mut schemas: BTreeMap<u16, (String, String, Vec<u8>)> = BTreeMap::new();
    let mut scan = FileScan {
        path: path.to_owned(),
        channels: BTreeMap::new(),
        metadata: Vec::new(),
        finished: false,
        stopped: None,
        messages: 0,
        has_footer: ends_with_magic(path),
    };
    let mut records = 0u64;
    while let Some(event) = reader.next_event() {
        let record = match event {
            Ok(LinearReadEvent::ReadRequest(need)) => {
                let n = loop {
                    match source.read(reader.insert(need)) {
                        Ok(n) => break n,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        Err(e) => return Err(BagError::io(path)(e)),
                    }
                };
                reader.notify_read(n);
                continue;
            }
            Ok(LinearReadEvent::Record { opcode, data }) => mcap::parse_record(opcode, data),
            Err(e) => Err(e),
        };
        let record = match record {
            Ok(r) => r,
            Err(e) if records == 0 => return Err(BagError::mcap(path)(e)),
            Err(e) => {
                scan.stopped = Some(e.to_string());
                break;
            }
        };
        records += 1;
        match record {
            Record::Schema { header, data } => {
                schemas.insert(header.id, (header.name, header.encoding, data.into_owned()));
            }
            Record::Channel(c) => {
                let (type_name, schema_encoding, schema_data) =
                    schemas.get(&c.schema_id).cloned().unwrap_or_default();
                scan.channels.insert(
                    c.id,
                    RecordedChannel {
                        id: c.id,
                        topic: c.topic,
                        message_encoding: c.message_encoding,
                        metadata: c.metadata,
                        type_name,
                        schema_encoding,
                        schema_data,
                    },
                );
            }
            Record::Message { header, data } => {
                let Some(channel) = scan.channels.get(&header.channel_id) else {
                    scan.stopped = Some(format!(
                        "message for channel {} before its channel record",
                        header.channel_id
                    ));
                    break;
                };
                scan.messages += 1;
                if on_message(channel, &header, &data)? == Flow::Stop {
                    break;
                }
            }
            Record::Metadata(m) => scan.metadata.push(m),
            Record::DataEnd(_) => {
                scan.finished = true;
                break;
            }
            _ => {}
        }
    }
    Ok(scan)
}
