//! A bag on disk: a bare `.mcap` file or a rosbag2 directory (`metadata.yaml` + `.mcap`
//! files), and what it holds ([`BagInfo`], computed by reading every message, so it is exact
//! also for a file without summary).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use yaml_rust2::YamlLoader;

use crate::error::BagError;
use crate::metadata::{BagSummary, TopicSummary};
use crate::qos::from_yaml;
use crate::reader::{FileScan, Flow, ReadOptions, RecordedChannel, read_file_with};

/// Name of a bag directory's metadata file.
pub const METADATA_FILE: &str = "metadata.yaml";

/// The largest `metadata.yaml` read (rosbag2 writes a few KB).
pub const MAX_METADATA_BYTES: u64 = 16 << 20;

/// The two forms of a bag.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BagForm {
    /// One `.mcap` file.
    File,
    /// A directory with `metadata.yaml` and its `.mcap` files.
    Directory,
}

/// A bag's files, in play order.
#[derive(Debug, Clone, PartialEq)]
pub struct BagFiles {
    /// What was given.
    pub root: PathBuf,
    /// File or directory.
    pub form: BagForm,
    /// The MCAP files.
    pub files: Vec<PathBuf>,
    /// Whether the directory has a `metadata.yaml`.
    pub has_metadata: bool,
    /// How its files are read (size limits).
    pub read_options: ReadOptions,
}

/// A `relative_file_paths` entry of `metadata.yaml`, confined to the bag directory: relative,
/// and made only of plain names (no `..`, no root, no `.`-only path).
fn confined(dir: &Path, name: &str) -> Result<PathBuf, String> {
    use std::path::Component;
    let rel = Path::new(name);
    let mut plain = 0;
    for c in rel.components() {
        match c {
            Component::Normal(_) => plain += 1,
            Component::CurDir => {}
            Component::ParentDir => return Err(format!("`{name}`: `..` leaves the bag directory")),
            Component::RootDir | Component::Prefix(_) => {
                return Err(format!(
                    "`{name}`: an absolute path leaves the bag directory"
                ));
            }
        }
    }
    if plain == 0 {
        return Err(format!("`{name}`: not a file name"));
    }
    let file = dir.join(rel);
    // A symbolic link inside the directory must not lead out of it either.
    if let (Ok(d), Ok(f)) = (dir.canonicalize(), file.canonicalize())
        && !f.starts_with(&d)
    {
        return Err(format!(
            "`{name}`: leads out of the bag directory (symbolic link)"
        ));
    }
    Ok(file)
}

/// Finds the MCAP files of the bag at `path`: the file itself, or a directory's
/// `relative_file_paths` from `metadata.yaml` (all `*.mcap` files, sorted, without one).
pub fn resolve(path: &Path) -> Result<BagFiles, BagError> {
    let meta = std::fs::metadata(path).map_err(BagError::io(path))?;
    if meta.is_file() {
        return Ok(BagFiles {
            root: path.to_owned(),
            form: BagForm::File,
            files: vec![path.to_owned()],
            has_metadata: false,
            read_options: ReadOptions::default(),
        });
    }
    let yaml_path = path.join(METADATA_FILE);
    let mut files = Vec::new();
    let has_metadata = yaml_path.is_file();
    if has_metadata {
        let len = std::fs::metadata(&yaml_path)
            .map_err(BagError::io(&yaml_path))?
            .len();
        if len > MAX_METADATA_BYTES {
            return Err(BagError::NotABag {
                path: yaml_path,
                reason: format!("{len} bytes, above the limit of {MAX_METADATA_BYTES}"),
            });
        }
        let text = std::fs::read_to_string(&yaml_path).map_err(BagError::io(&yaml_path))?;
        let docs = YamlLoader::load_from_str(&text).map_err(|e| BagError::NotABag {
            path: yaml_path.clone(),
            reason: e.to_string(),
        })?;
        let info = docs.first().map(|d| &d["rosbag2_bagfile_information"]);
        if let Some(list) = info.and_then(|i| i["relative_file_paths"].as_vec()) {
            for f in list {
                let name = f.as_str().ok_or_else(|| BagError::NotABag {
                    path: yaml_path.clone(),
                    reason: "relative_file_paths: not a list of strings".to_owned(),
                })?;
                let file = confined(path, name).map_err(|reason| BagError::NotABag {
                    path: yaml_path.clone(),
                    reason: format!("relative_file_paths: {reason}"),
                })?;
                files.push(file);
            }
        }
    }
    if files.is_empty() {
        let entries = std::fs::read_dir(path).map_err(BagError::io(path))?;
        for e in entries {
            let p = e.map_err(BagError::io(path))?.path();
            if p.extension().is_some_and(|x| x == "mcap") {
                files.push(p);
            }
        }
        files.sort();
    }
    if files.is_empty() {
        return Err(BagError::NotABag {
            path: path.to_owned(),
            reason: "no .mcap file in this directory".to_owned(),
        });
    }
    Ok(BagFiles {
        root: path.to_owned(),
        form: BagForm::Directory,
        files,
        has_metadata,
        read_options: ReadOptions::default(),
    })
}

/// [`resolve`], reading with `options`.
pub fn resolve_with(path: &Path, options: ReadOptions) -> Result<BagFiles, BagError> {
    Ok(BagFiles {
        read_options: options,
        ..resolve(path)?
    })
}

/// One topic of a bag.
#[derive(Debug, Clone, PartialEq)]
pub struct TopicInfo {
    /// Topic, type, hash, offers and count.
    pub summary: TopicSummary,
    /// Message encoding.
    pub message_encoding: String,
    /// Why its `offered_qos_profiles` could not be read, if so.
    pub qos_error: Option<String>,
}

/// What a bag holds.
#[derive(Debug, Clone, PartialEq)]
pub struct BagInfo {
    /// The files.
    pub files: BagFiles,
    /// Start, end and topics (in first-seen order).
    pub summary: BagSummary,
    /// Per topic extras, same order as `summary.topics`.
    pub topics: Vec<TopicInfo>,
    /// Per file: how reading ended.
    pub scans: Vec<FileScan>,
}

impl BagInfo {
    /// Every file ended with its Data End record.
    pub fn finished(&self) -> bool {
        self.scans.iter().all(|s| s.finished)
    }
}

/// Reads every message of the bag at `path` in play order.
pub fn for_each_message<F>(files: &BagFiles, mut f: F) -> Result<Vec<FileScan>, BagError>
where
    F: FnMut(&RecordedChannel, &mcap::records::MessageHeader, &[u8]) -> Result<Flow, BagError>,
{
    let mut scans = Vec::new();
    let mut stop = false;
    for file in &files.files {
        let scan = read_file_with(file, &files.read_options, |c, h, d| {
            let flow = f(c, h, d)?;
            stop = flow == Flow::Stop;
            Ok(flow)
        })?;
        scans.push(scan);
        if stop {
            break;
        }
    }
    Ok(scans)
}

/// Topics, counts and time range of the bag at `path` (file or directory).
pub fn info(path: &Path) -> Result<BagInfo, BagError> {
    info_of(resolve(path)?)
}

/// Topics, counts and time range of the bag `files`.
pub fn info_of(files: BagFiles) -> Result<BagInfo, BagError> {
    let mut counts: BTreeMap<String, u64> = BTreeMap::new();
    let mut bounds: Option<(u64, u64)> = None;
    let scans = for_each_message(&files, |c, h, _| {
        *counts.entry(c.topic.clone()).or_default() += 1;
        bounds = Some(match bounds {
            None => (h.log_time, h.log_time),
            Some((a, b)) => (a.min(h.log_time), b.max(h.log_time)),
        });
        Ok(Flow::Continue)
    })?;
    let mut topics: Vec<TopicInfo> = Vec::new();
    for scan in &scans {
        for c in scan.channels.values() {
            if topics.iter().any(|t| t.summary.topic == c.topic) {
                continue;
            }
            let (offers, qos_error) = match from_yaml(c.qos_yaml()) {
                Ok(o) => (o, None),
                Err(e) => (Vec::new(), Some(e.to_string())),
            };
            topics.push(TopicInfo {
                summary: TopicSummary {
                    topic: c.topic.clone(),
                    type_name: c.type_name().to_owned(),
                    type_hash: c.type_hash().to_owned(),
                    offers,
                    count: counts.get(&c.topic).copied().unwrap_or(0),
                },
                message_encoding: c.message_encoding.clone(),
                qos_error,
            });
        }
    }
    let (start_ns, end_ns) = bounds.unwrap_or((0, 0));
    Ok(BagInfo {
        files,
        summary: BagSummary {
            start_ns,
            end_ns,
            topics: topics.iter().map(|t| t.summary.clone()).collect(),
        },
        topics,
        scans,
    })
}
