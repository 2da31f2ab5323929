//! Reading a bag file record by record, in file order, without needing its summary: works on
//! a finished file and on one cut short by `kill -9` (reading stops at the first record that
//! is incomplete; every chunk before it is read, each checked against its CRC before any of
//! its messages is handed out).
//!
//! The file is hostile input. Every top-level record's length is checked against the bytes
//! left in the file and against [`ReadOptions::max_record_bytes`] *before* anything is
//! allocated for it, and a chunk's compressed and uncompressed sizes against the same cap
//! (`mcap` 0.26 would otherwise turn a length field into an allocation: a 20-byte file
//! claiming an 8 EiB record aborts the process). A schema is stored once and shared by every
//! channel that names it. With [`ReadOptions::skip_damage`] (what `bag recover` uses) a
//! damaged record does not end the reading: the reader looks for the next chunk whose CRC
//! checks and resumes there, and reports what it skipped.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::os::unix::fs::FileExt;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use mcap::records::{MessageHeader, Metadata, Record, op};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use crate::error::BagError;
use crate::writer::{QOS_KEY, TYPE_HASH_KEY};

/// Default of [`ReadOptions::max_record_bytes`]: 256 MiB (the recorder's chunks are 4 MiB).
pub const DEFAULT_MAX_RECORD_BYTES: u64 = 256 << 20;

/// Opcode + length prefix of every MCAP record.
const RECORD_PREFIX: u64 = 9;
/// Fixed part of a chunk header (start, end, uncompressed size, CRC, compression length,
/// compressed size), before the compression name.
const CHUNK_HEADER_MIN: u64 = 8 + 8 + 8 + 4 + 4 + 8;
/// Longest compression name accepted when looking for a chunk to resume at.
const MAX_COMPRESSION_NAME: u64 = 16;

/// How a file is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadOptions {
    /// The largest record accepted, in bytes: a record's length field, and a chunk's
    /// compressed and uncompressed size. Records are further limited to the bytes left in the
    /// file.
    pub max_record_bytes: u64,
    /// On a damaged record, skip to the next chunk whose CRC checks instead of stopping
    /// (what `bag recover` does); every skip is listed in [`FileScan::skipped`].
    pub skip_damage: bool,
}

impl Default for ReadOptions {
    fn default() -> Self {
        Self {
            max_record_bytes: DEFAULT_MAX_RECORD_BYTES,
            skip_damage: false,
        }
    }
}

/// A schema as recorded; shared (not copied) by the channels that use it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecordedSchema {
    /// Schema name, the ROS type (`pkg/msg/Type`).
    pub name: String,
    /// Schema encoding (`ros2msg`).
    pub encoding: String,
    /// Schema text.
    pub data: Vec<u8>,
}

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
    /// The channel's schema (empty name, encoding and data without one).
    pub schema: Arc<RecordedSchema>,
}

impl RecordedChannel {
    /// Schema name, the ROS type (`pkg/msg/Type`); empty without schema.
    pub fn type_name(&self) -> &str {
        &self.schema.name
    }

    /// Schema encoding (`ros2msg`); empty without schema.
    pub fn schema_encoding(&self) -> &str {
        &self.schema.encoding
    }

    /// Schema text; empty without schema.
    pub fn schema_data(&self) -> &[u8] {
        &self.schema.data
    }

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

/// A stretch of a file skipped as damaged (with [`ReadOptions::skip_damage`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Skipped {
    /// File offset of the damaged record.
    pub offset: u64,
    /// Bytes skipped (up to the chunk reading resumed at, or to the end of the file).
    pub bytes: u64,
    /// What was wrong.
    pub reason: String,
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
    /// Damaged stretches skipped (only with [`ReadOptions::skip_damage`]).
    pub skipped: Vec<Skipped>,
    /// Messages handed to the callback.
    pub messages: u64,
    /// Messages dropped (with [`ReadOptions::skip_damage`]) because their channel is known
    /// neither from an intact record before them nor from the file's summary.
    pub orphans: u64,
    /// The file ends with the MCAP magic (its summary and footer were written).
    pub has_footer: bool,
}

/// Reads `path` with [`ReadOptions::default`], calling `on_message` for every message in
/// file order.
pub fn read_file<F>(path: &Path, on_message: F) -> Result<FileScan, BagError>
where
    F: FnMut(&RecordedChannel, &MessageHeader, &[u8]) -> Result<Flow, BagError>,
{
    read_file_with(path, &ReadOptions::default(), on_message)
}

/// What one damaged record looked like.
struct Damage {
    offset: u64,
    reason: String,
}

/// The state of one file's reading.
struct Scan<'p, F> {
    path: &'p Path,
    options: ReadOptions,
    size: u64,
    schemas: BTreeMap<u16, Arc<RecordedSchema>>,
    /// Channels of the summary section, for messages whose channel record was in a skipped
    /// chunk (only with `skip_damage`).
    summary_channels: BTreeMap<u16, RecordedChannel>,
    scan: FileScan,
    on_message: F,
}

/// Reads `path`, calling `on_message` for every message in file order.
///
/// Errors: the file cannot be opened or read, it does not start with the MCAP magic, or its
/// first record is damaged and `options.skip_damage` is off ([`BagError::Damaged`], naming
/// the offset). Later damage ends the reading with [`FileScan::stopped`] set, or is skipped.
pub fn read_file_with<F>(
    path: &Path,
    options: &ReadOptions,
    on_message: F,
) -> Result<FileScan, BagError>
where
    F: FnMut(&RecordedChannel, &MessageHeader, &[u8]) -> Result<Flow, BagError>,
{
    let file = File::open(path).map_err(BagError::io(path))?;
    let size = file.metadata().map_err(BagError::io(path))?.len();
    let mut head = [0u8; 8];
    if size < 8 || file.read_exact_at(&mut head, 0).is_err() || head[..] != *mcap::MAGIC {
        return Err(BagError::NotABag {
            path: path.to_owned(),
            reason: "not an MCAP file (it does not start with the MCAP magic)".to_owned(),
        });
    }
    let mut tail = [0u8; 8];
    let has_footer =
        size >= 16 && file.read_exact_at(&mut tail, size - 8).is_ok() && tail[..] == *mcap::MAGIC;
    let mut state = Scan {
        path,
        options: *options,
        size,
        schemas: BTreeMap::new(),
        summary_channels: BTreeMap::new(),
        scan: FileScan {
            path: path.to_owned(),
            channels: BTreeMap::new(),
            metadata: Vec::new(),
            finished: false,
            stopped: None,
            skipped: Vec::new(),
            messages: 0,
            orphans: 0,
            has_footer,
        },
        on_message,
    };
    if options.skip_damage && has_footer {
        state.summary_channels = summary_channels(&file, size, options);
    }
    state.run(file)?;
    Ok(state.scan)
}

/// What to do after a record.
enum Next {
    Continue,
    Stop,
    Damaged(String),
}

impl<F> Scan<'_, F>
where
    F: FnMut(&RecordedChannel, &MessageHeader, &[u8]) -> Result<Flow, BagError>,
{
    fn run(&mut self, file: File) -> Result<(), BagError> {
        let path = self.path;
        let mut source = BufReader::with_capacity(1 << 16, file);
        source
            .seek(SeekFrom::Start(8))
            .map_err(BagError::io(path))?;
        let mut offset = 8u64;
        let mut records = 0u64;
        loop {
            if offset >= self.size {
                return Ok(());
            }
            let next = match self.read_record(&mut source, offset) {
                Ok((len, next)) => match next {
                    Next::Continue => {
                        records += 1;
                        offset += RECORD_PREFIX + len;
                        continue;
                    }
                    Next::Stop => return Ok(()),
                    Next::Damaged(reason) => Damage { offset, reason },
                },
                Err(Ok(damage)) => damage,
                Err(Err(e)) => return Err(e),
            };
            // Damage: an error on the first record (nothing read yet) unless skipping.
            if !self.options.skip_damage {
                if records == 0 && self.scan.messages == 0 {
                    return Err(BagError::Damaged {
                        path: path.to_owned(),
                        offset: next.offset,
                        reason: next.reason,
                    });
                }
                self.scan.stopped = Some(format!("offset {}: {}", next.offset, next.reason));
                return Ok(());
            }
            let file = source.get_ref();
            match find_next_chunk(file, next.offset + 1, self.size, &self.options)
                .map_err(BagError::io(path))?
            {
                Some(resume) => {
                    self.scan.skipped.push(Skipped {
                        offset: next.offset,
                        bytes: resume - next.offset,
                        reason: next.reason,
                    });
                    source
                        .seek(SeekFrom::Start(resume))
                        .map_err(BagError::io(path))?;
                    offset = resume;
                }
                None => {
                    self.scan.skipped.push(Skipped {
                        offset: next.offset,
                        bytes: self.size - next.offset,
                        reason: next.reason.clone(),
                    });
                    self.scan.stopped = Some(format!(
                        "offset {}: {}; no intact chunk after it",
                        next.offset, next.reason
                    ));
                    return Ok(());
                }
            }
        }
    }

    /// Reads the record at `offset` (where `source` is) and hands out what it holds. Returns
    /// its length, or the damage (`Err(Ok)`), or an I/O or callback error (`Err(Err)`).
    #[allow(clippy::type_complexity)]
    fn read_record(
        &mut self,
        source: &mut BufReader<File>,
        offset: u64,
    ) -> Result<(u64, Next), Result<Damage, BagError>> {
        let damage = |reason: String| Err(Ok(Damage { offset, reason }));
        let left = self.size - offset;
        if left < RECORD_PREFIX {
            return damage(format!(
                "incomplete record header ({left} byte(s) left; file cut short)"
            ));
        }
        let mut prefix = [0u8; RECORD_PREFIX as usize];
        source
            .read_exact(&mut prefix)
            .map_err(|e| Err(BagError::io(self.path)(e)))?;
        let opcode = prefix[0];
        let mut len_bytes = [0u8; 8];
        len_bytes.copy_from_slice(&prefix[1..]);
        let len = u64::from_le_bytes(len_bytes);
        if let Err(reason) = check_record_len(opcode, len, left - RECORD_PREFIX, &self.options) {
            return damage(reason);
        }
        // Within the cap and the file: the allocation is bounded.
        let mut body = vec![0u8; len as usize];
        source
            .read_exact(&mut body)
            .map_err(|e| Err(BagError::io(self.path)(e)))?;
        let next = match opcode {
            op::CHUNK => match chunk_records(&prefix, &body, &self.options) {
                Ok(inner) => {
                    let mut next = Next::Continue;
                    for r in inner {
                        next = self.handle(r).map_err(Err)?;
                        if !matches!(next, Next::Continue) {
                            break;
                        }
                    }
                    next
                }
                Err(e) => Next::Damaged(format!("chunk: {e}")),
            },
            op::SCHEMA | op::CHANNEL | op::MESSAGE | op::METADATA | op::DATA_END => {
                match parse_bounded(opcode, &body) {
                    Ok(r) => self.handle(r).map_err(Err)?,
                    Err(e) => Next::Damaged(format!("record (opcode 0x{opcode:02x}): {e}")),
                }
            }
            // Indexes, statistics, attachments, private records: not needed here.
            _ => Next::Continue,
        };
        Ok((len, next))
    }

    fn handle(&mut self, record: Record<'_>) -> Result<Next, BagError> {
        match record {
            Record::Schema { header, data } => {
                self.schemas.insert(
                    header.id,
                    Arc::new(RecordedSchema {
                        name: header.name,
                        encoding: header.encoding,
                        data: data.into_owned(),
                    }),
                );
            }
            Record::Channel(c) => {
                let schema = self.schemas.get(&c.schema_id).cloned().unwrap_or_default();
                self.scan.channels.insert(
                    c.id,
                    RecordedChannel {
                        id: c.id,
                        topic: c.topic,
                        message_encoding: c.message_encoding,
                        metadata: c.metadata,
                        schema,
                    },
                );
            }
            Record::Message { header, data } => {
                if !self.scan.channels.contains_key(&header.channel_id) {
                    if let Some(c) = self.summary_channels.get(&header.channel_id) {
                        self.scan.channels.insert(c.id, c.clone());
                    } else if self.options.skip_damage {
                        self.scan.orphans += 1;
                        return Ok(Next::Continue);
                    }
                }
                let Some(channel) = self.scan.channels.get(&header.channel_id) else {
                    return Ok(Next::Damaged(format!(
                        "message for channel {} before its channel record",
                        header.channel_id
                    )));
                };
                self.scan.messages += 1;
                if (self.on_message)(channel, &header, &data)? == Flow::Stop {
                    return Ok(Next::Stop);
                }
            }
            Record::Metadata(m) => self.scan.metadata.push(m),
            Record::DataEnd(_) => {
                self.scan.finished = true;
                return Ok(Next::Stop);
            }
            _ => {}
        }
        Ok(Next::Continue)
    }
}

/// The channels (with their schemas) of the summary section of a finished file, found from
/// its footer; empty when the footer or summary is unusable (best effort: only used to
/// place messages whose channel record was in a damaged chunk).
fn summary_channels(
    file: &File,
    size: u64,
    options: &ReadOptions,
) -> BTreeMap<u16, RecordedChannel> {
    // Footer record: opcode, length 20, summary start, summary offset start, CRC; then magic.
    const FOOTER: u64 = RECORD_PREFIX + 20;
    let mut out = BTreeMap::new();
    if size < 8 + FOOTER + 8 {
        return out;
    }
    let footer_at = size - 8 - FOOTER;
    let mut footer = [0u8; FOOTER as usize];
    if file.read_exact_at(&mut footer, footer_at).is_err() || footer[0] != op::FOOTER {
        return out;
    }
    let mut b = [0u8; 8];
    b.copy_from_slice(&footer[9..17]);
    let summary_start = u64::from_le_bytes(b);
    if summary_start < 8 || summary_start >= footer_at {
        return out;
    }
    let mut schemas: BTreeMap<u16, Arc<RecordedSchema>> = BTreeMap::new();
    let mut at = summary_start;
    while at + RECORD_PREFIX <= footer_at {
        let mut prefix = [0u8; RECORD_PREFIX as usize];
        if file.read_exact_at(&mut prefix, at).is_err() {
            break;
        }
        b.copy_from_slice(&prefix[1..]);
        let len = u64::from_le_bytes(b);
        if check_record_len(prefix[0], len, footer_at - at - RECORD_PREFIX, options).is_err() {
            break;
        }
        if matches!(prefix[0], op::SCHEMA | op::CHANNEL) {
            let mut body = vec![0u8; len as usize];
            if file.read_exact_at(&mut body, at + RECORD_PREFIX).is_err() {
                break;
            }
            match parse_bounded(prefix[0], &body) {
                Ok(Record::Schema { header, data }) => {
                    schemas.insert(
                        header.id,
                        Arc::new(RecordedSchema {
                            name: header.name,
                            encoding: header.encoding,
                            data: data.into_owned(),
                        }),
                    );
                }
                Ok(Record::Channel(c)) => {
                    let schema = schemas.get(&c.schema_id).cloned().unwrap_or_default();
                    out.insert(
                        c.id,
                        RecordedChannel {
                            id: c.id,
                            topic: c.topic,
                            message_encoding: c.message_encoding,
                            metadata: c.metadata,
                            schema,
                        },
                    );
                }
                _ => break,
            }
        }
        at += RECORD_PREFIX + len;
    }
    out
}

/// Checks a record's length field against what follows it in the file and the cap.
fn check_record_len(opcode: u8, len: u64, after: u64, options: &ReadOptions) -> Result<(), String> {
    if len > after {
        return Err(format!(
            "record (opcode 0x{opcode:02x}) claims {len} bytes but only {after} follow \
             (file cut short or corrupt)"
        ));
    }
    if len > options.max_record_bytes {
        return Err(format!(
            "record (opcode 0x{opcode:02x}) claims {len} bytes, above the limit of {} \
             (--max-record-bytes)",
            options.max_record_bytes
        ));
    }
    Ok(())
}

/// Why a length prefix inside record `body` (opcode `opcode`) claims more bytes than the
/// body holds, if one does. mcap 0.26 allocates a string's or a map's buffer from its
/// length field before reading it, so a 4 GiB claim inside a 100-byte record would be a
/// 4 GiB allocation (found by the `mcap_reader` fuzz target): every prefix of the records
/// this reader parses (schema, channel, metadata) is checked against the bytes left first.
fn inner_lengths_unfit(opcode: u8, body: &[u8]) -> Option<String> {
    struct Cur<'a>(&'a [u8]);
    impl Cur<'_> {
        fn skip(&mut self, n: usize, what: &str) -> Result<(), String> {
            if n > self.0.len() {
                return Err(format!(
                    "{what}: {n} byte(s) claimed, {} left",
                    self.0.len()
                ));
            }
            self.0 = &self.0[n..];
            Ok(())
        }
        fn prefixed(&mut self, what: &str) -> Result<usize, String> {
            let Some((len, rest)) = self.0.split_first_chunk::<4>() else {
                return Err(format!("{what}: no length"));
            };
            let n = u32::from_le_bytes(*len) as usize;
            self.0 = rest;
            if n > self.0.len() {
                return Err(format!(
                    "{what}: {n} byte(s) claimed, {} left",
                    self.0.len()
                ));
            }
            Ok(n)
        }
        fn string(&mut self, what: &str) -> Result<(), String> {
            let n = self.prefixed(what)?;
            self.skip(n, what)
        }
        fn map(&mut self, what: &str) -> Result<(), String> {
            let n = self.prefixed(what)?;
            let mut inner = Cur(&self.0[..n]);
            while !inner.0.is_empty() {
                inner.string(what)?;
                inner.string(what)?;
            }
            self.skip(n, what)
        }
    }
    let mut c = Cur(body);
    let checked = match opcode {
        op::SCHEMA => c
            .skip(2, "schema id")
            .and_then(|()| c.string("schema name"))
            .and_then(|()| c.string("schema encoding"))
            .and_then(|()| c.string("schema data")),
        op::CHANNEL => c
            .skip(4, "channel ids")
            .and_then(|()| c.string("channel topic"))
            .and_then(|()| c.string("channel message encoding"))
            .and_then(|()| c.map("channel metadata")),
        op::METADATA => c
            .string("metadata name")
            .and_then(|()| c.map("metadata entries")),
        _ => Ok(()),
    };
    checked.err()
}

/// `mcap::parse_record` once every inner length prefix fits the body
/// ([`inner_lengths_unfit`]).
fn parse_bounded(opcode: u8, body: &[u8]) -> Result<Record<'_>, String> {
    if let Some(why) = inner_lengths_unfit(opcode, body) {
        return Err(why);
    }
    mcap::parse_record(opcode, body).map_err(|e| e.to_string())
}

/// Decodes one chunk record (`prefix` + `body`) into its records, CRC-checked, every size
/// within `options.max_record_bytes`. Nothing is handed out from a chunk that fails.
fn chunk_records(
    prefix: &[u8],
    body: &[u8],
    options: &ReadOptions,
) -> Result<Vec<Record<'static>>, String> {
    let limit = usize::try_from(options.max_record_bytes).unwrap_or(usize::MAX);
    let reader_options = LinearReaderOptions::default()
        .with_skip_start_magic(true)
        .with_skip_end_magic(true)
        .with_prevalidate_chunk_crcs(true)
        .with_record_length_limit(limit);
    let mut reader = LinearReader::new_with_options(reader_options);
    let mut fed = false;
    let mut out = Vec::new();
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| e.to_string())? {
            LinearReadEvent::ReadRequest(_) if fed => reader.notify_read(0),
            LinearReadEvent::ReadRequest(_) => {
                let n = prefix.len() + body.len();
                let buf = reader.insert(n);
                buf[..prefix.len()].copy_from_slice(prefix);
                buf[prefix.len()..].copy_from_slice(body);
                reader.notify_read(n);
                fed = true;
            }
            LinearReadEvent::Record { opcode, data } => {
                out.push(parse_bounded(opcode, data)?.into_owned());
            }
        }
    }
    Ok(out)
}

/// The offset of the first chunk at or after `from` that decodes with a non-zero CRC that
/// checks (the only record that proves itself intact), or `None`.
fn find_next_chunk(
    file: &File,
    from: u64,
    size: u64,
    options: &ReadOptions,
) -> std::io::Result<Option<u64>> {
    const BLOCK: usize = 1 << 20;
    let mut block = vec![0u8; BLOCK];
    let mut start = from;
    while start < size {
        let n = usize::try_from((size - start).min(BLOCK as u64)).unwrap_or(BLOCK);
        file.read_exact_at(&mut block[..n], start)?;
        for (i, &b) in block[..n].iter().enumerate() {
            if b != op::CHUNK {
                continue;
            }
            let at = start + i as u64;
            if chunk_is_intact(file, at, size, options)? {
                return Ok(Some(at));
            }
        }
        start += n as u64;
    }
    Ok(None)
}

/// Whether a chunk record starts at `at`: a plausible header, then a full CRC-checked decode.
fn chunk_is_intact(
    file: &File,
    at: u64,
    size: u64,
    options: &ReadOptions,
) -> std::io::Result<bool> {
    let head_len = RECORD_PREFIX + CHUNK_HEADER_MIN + MAX_COMPRESSION_NAME;
    let avail = size - at;
    if avail < RECORD_PREFIX + CHUNK_HEADER_MIN {
        return Ok(false);
    }
    let mut head = vec![0u8; usize::try_from(head_len.min(avail)).unwrap_or(0)];
    file.read_exact_at(&mut head, at)?;
    let u64_at = |k: usize| {
        let mut b = [0u8; 8];
        b.copy_from_slice(&head[k..k + 8]);
        u64::from_le_bytes(b)
    };
    let u32_at = |k: usize| {
        let mut b = [0u8; 4];
        b.copy_from_slice(&head[k..k + 4]);
        u32::from_le_bytes(b)
    };
    let len = u64_at(1);
    if check_record_len(op::CHUNK, len, avail - RECORD_PREFIX, options).is_err() {
        return Ok(false);
    }
    let p = RECORD_PREFIX as usize;
    let uncompressed = u64_at(p + 16);
    let crc = u32_at(p + 24);
    let name_len = u64::from(u32_at(p + 28));
    if crc == 0 || uncompressed > options.max_record_bytes || name_len > MAX_COMPRESSION_NAME {
        return Ok(false);
    }
    let header = CHUNK_HEADER_MIN + name_len;
    if header > len || (head.len() as u64) < RECORD_PREFIX + header {
        return Ok(false);
    }
    let name = &head[p + 32..p + 32 + name_len as usize];
    if !matches!(name, b"" | b"zstd" | b"lz4") {
        return Ok(false);
    }
    let compressed = u64_at(p + 32 + name_len as usize);
    if compressed > len - header {
        return Ok(false);
    }
    let mut body = vec![0u8; len as usize];
    file.read_exact_at(&mut body, at + RECORD_PREFIX)?;
    Ok(chunk_records(&head[..p], &body, options).is_ok())
}

#[cfg(test)]
mod inner_length_tests {
    use super::*;

    fn string(s: &[u8]) -> Vec<u8> {
        let mut v = u32::try_from(s.len())
            .expect("short")
            .to_le_bytes()
            .to_vec();
        v.extend_from_slice(s);
        v
    }

    #[test]
    fn a_length_inside_a_record_beyond_its_body_is_refused_before_any_allocation() {
        // Metadata: name, then a map of one (key, value): well formed.
        let mut map = string(b"k");
        map.extend(string(b"v"));
        let mut ok = string(b"name");
        ok.extend(string(&map));
        assert_eq!(inner_lengths_unfit(op::METADATA, &ok), None);
        assert!(parse_bounded(op::METADATA, &ok).is_ok());
        // The fuzz finding: a metadata name claiming 4 GiB in a 20-byte record.
        let mut huge = 0xFFFF_FFF0u32.to_le_bytes().to_vec();
        huge.extend_from_slice(&[0u8; 16]);
        let why = inner_lengths_unfit(op::METADATA, &huge).expect("refused");
        assert!(
            why.contains("metadata name") && why.contains("4294967280"),
            "{why}"
        );
        assert!(parse_bounded(op::METADATA, &huge).is_err());
        // A map entry claiming more than the map holds.
        let mut bad_map = 100u32.to_le_bytes().to_vec();
        bad_map.extend_from_slice(b"k");
        let mut m = string(b"name");
        m.extend(string(&bad_map));
        assert!(inner_lengths_unfit(op::METADATA, &m).is_some());
        // Schema: id, name, encoding, then data claiming 1 GiB.
        let mut schema = 1u16.to_le_bytes().to_vec();
        schema.extend(string(b"pkg/msg/T"));
        schema.extend(string(b"ros2msg"));
        schema.extend(0x4000_0000u32.to_le_bytes());
        let why = inner_lengths_unfit(op::SCHEMA, &schema).expect("refused");
        assert!(why.contains("schema data"), "{why}");
        // Channel: ids, topic claiming more than is left.
        let mut channel = vec![1, 0, 1, 0];
        channel.extend(1000u32.to_le_bytes());
        channel.extend_from_slice(b"/t");
        assert!(inner_lengths_unfit(op::CHANNEL, &channel).is_some());
        // Message records have no inner length prefix.
        assert_eq!(inner_lengths_unfit(op::MESSAGE, &[0u8; 22]), None);
    }
}
