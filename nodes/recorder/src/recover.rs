//! `bag recover`: rewrites a bag file cut short (`kill -9`, full disk, power loss) or damaged
//! into a finished one with summary, statistics and indexes. Every chunk that was complete
//! before the cut is kept (each is CRC-checked); the partial record at the end is dropped; a
//! damaged chunk in the middle is skipped and reading resumes at the next chunk whose CRC
//! checks ([`ReadOptions::skip_damage`]).
//!
//! The original is never overwritten unless asked ([`RecoverOptions::in_place`]): by default
//! a file `x.mcap` goes to `x.recovered.mcap` and a directory `b/` to `b.recovered/` (with its
//! own `metadata.yaml`); an existing output is refused. Every file written is fsynced, and so
//! is the directory holding it, after it is created and after a rename.

use std::fs::File;
use std::path::{Path, PathBuf};

use crate::bag::{BagForm, METADATA_FILE, resolve};
use crate::error::BagError;
use crate::metadata::{BagSummary, metadata_yaml_files};
use crate::reader::{Flow, ReadOptions, Skipped, read_file_with};
use crate::writer::{BagWriter, ChannelId, WriterOptions, sync_dir};

/// What recovery did to one file.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovered {
    /// The damaged (or intact) input.
    pub input: PathBuf,
    /// The file written.
    pub output: PathBuf,
    /// Whether the input already ended with its Data End record.
    pub was_finished: bool,
    /// Why reading the input stopped early, if it did.
    pub stopped: Option<String>,
    /// Damaged stretches of the input that were skipped.
    pub skipped: Vec<Skipped>,
    /// Messages dropped because their channel record was in a damaged stretch (and the
    /// file has no summary repeating it).
    pub orphans: u64,
    /// What the output holds.
    pub summary: BagSummary,
}

/// How [`recover`] works.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecoverOptions {
    /// Where to write (a file for a bare `.mcap`, a new directory for a bag directory);
    /// default [`default_output`]. Must not exist.
    pub output: Option<PathBuf>,
    /// Replace the original (through a temporary file, fsync and rename) instead.
    pub in_place: bool,
    /// Size limits of the reading (`skip_damage` is always on).
    pub read: ReadOptions,
}

/// Copies every readable message of `input` into a new finished file `output`, skipping
/// damaged chunks; `output` is fsynced (and its directory when it is created).
pub fn recover_file(input: &Path, output: &Path) -> Result<Recovered, BagError> {
    recover_file_with(input, output, &ReadOptions::default())
}

/// [`recover_file`] with the size limits of `read`.
pub fn recover_file_with(
    input: &Path,
    output: &Path,
    read: &ReadOptions,
) -> Result<Recovered, BagError> {
    // The same file for input and output would truncate the input before reading it.
    let same = input == output
        || matches!((input.canonicalize(), output.canonicalize()), (Ok(a), Ok(b)) if a == b);
    if same {
        return Err(BagError::NotABag {
            path: input.to_owned(),
            reason: "recover needs an output different from its input".to_owned(),
        });
    }
    let read = ReadOptions {
        skip_damage: true,
        ..*read
    };
    // Open the input before creating the output: a missing input creates nothing.
    File::open(input).map_err(BagError::io(input))?;
    let options = WriterOptions {
        // A large interval: chunks close by size only (nothing is "live" here).
        chunk_interval: std::time::Duration::from_secs(3600),
        ..WriterOptions::default()
    };
    let mut writer = BagWriter::create(output, options)?;
    let mut ids: std::collections::BTreeMap<u16, ChannelId> = Default::default();
    let scan = read_file_with(input, &read, |c, h, d| {
        let id = match ids.get(&c.id) {
            Some(&id) => id,
            None => {
                let id = writer.add_recorded_channel(c)?;
                ids.insert(c.id, id);
                id
            }
        };
        writer.write_recorded(id, h, d, 0)?;
        Ok(Flow::Continue)
    });
    let scan = match scan {
        Ok(s) => s,
        Err(e) => {
            // Nothing usable: leave no half-written output behind.
            drop(writer);
            let _ = std::fs::remove_file(output);
            return Err(e);
        }
    };
    // Channels that had no message before the cut are kept too.
    for c in scan.channels.values() {
        if !ids.contains_key(&c.id) {
            writer.add_recorded_channel(c)?;
        }
    }
    let summary = writer.finish()?;
    Ok(Recovered {
        input: input.to_owned(),
        output: output.to_owned(),
        was_finished: scan.finished,
        stopped: scan.stopped,
        skipped: scan.skipped,
        orphans: scan.orphans,
        summary,
    })
}

/// Where [`recover`] writes by default: `x.mcap` -> `x.recovered.mcap`, directory `b` ->
/// `b.recovered`.
pub fn default_output(input: &Path) -> PathBuf {
    let name = input
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "bag".to_owned());
    if input.is_dir() {
        return input.with_file_name(format!("{name}.recovered"));
    }
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "bag".to_owned());
    input.with_file_name(format!("{stem}.recovered.mcap"))
}

fn refuse_existing(out: &Path) -> Result<(), BagError> {
    if out.exists() {
        return Err(BagError::NotABag {
            path: out.to_owned(),
            reason: "the recovery output exists already (remove it, give another -o, or \
                     --in-place)"
                .to_owned(),
        });
    }
    Ok(())
}

/// The directory holding `path` (`.` for a bare name).
fn parent_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Recovers `input` through `input.recovering`, fsync and a rename over `input`.
fn recover_in_place(input: &Path, read: &ReadOptions) -> Result<Recovered, BagError> {
    let mut tmp = input.as_os_str().to_owned();
    tmp.push(".recovering");
    let tmp = PathBuf::from(tmp);
    let mut r = recover_file_with(input, &tmp, read)?;
    std::fs::rename(&tmp, input).map_err(BagError::io(input))?;
    sync_dir(parent_of(input))?;
    r.output = input.to_owned();
    Ok(r)
}

/// Writes `text` to `path` durably (temporary file, fsync, rename, directory fsync).
fn write_durably(path: &Path, text: &str) -> Result<(), BagError> {
    use std::io::Write;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let mut f = File::create(&tmp).map_err(BagError::io(&tmp))?;
    f.write_all(text.as_bytes()).map_err(BagError::io(&tmp))?;
    f.sync_all().map_err(BagError::io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(BagError::io(path))?;
    sync_dir(parent_of(path))
}

/// Recovers the bag at `path` (see the module documentation for where it goes).
pub fn recover(path: &Path, options: &RecoverOptions) -> Result<Vec<Recovered>, BagError> {
    let files = resolve(path)?;
    if options.in_place && options.output.is_some() {
        return Err(BagError::NotABag {
            path: path.to_owned(),
            reason: "give either an output or --in-place, not both".to_owned(),
        });
    }
    match files.form {
        BagForm::File if options.in_place => Ok(vec![recover_in_place(path, &options.read)?]),
        BagForm::File => {
            let out = options
                .output
                .clone()
                .unwrap_or_else(|| default_output(path));
            refuse_existing(&out)?;
            Ok(vec![recover_file_with(path, &out, &options.read)?])
        }
        BagForm::Directory => {
            let out_dir = if options.in_place {
                path.to_owned()
            } else {
                let out = options
                    .output
                    .clone()
                    .unwrap_or_else(|| default_output(path));
                refuse_existing(&out)?;
                std::fs::create_dir_all(&out).map_err(BagError::io(&out))?;
                sync_dir(parent_of(&out))?;
                out
            };
            let mut done = Vec::new();
            let mut names = Vec::new();
            for f in &files.files {
                let name = f
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let r = if options.in_place {
                    recover_in_place(f, &options.read)?
                } else {
                    recover_file_with(f, &out_dir.join(&name), &options.read)?
                };
                names.push(name);
                done.push(r);
            }
            // Topics of several files are merged into one entry per topic.
            let merged = merge(&done);
            let per_file: Vec<(&str, &BagSummary)> = names
                .iter()
                .zip(&done)
                .map(|(n, r)| (n.as_str(), &r.summary))
                .collect();
            let text = metadata_yaml_files(&merged, &per_file);
            write_durably(&out_dir.join(METADATA_FILE), &text)?;
            Ok(done)
        }
    }
}

fn merge(done: &[Recovered]) -> BagSummary {
    let mut out = BagSummary::default();
    let mut bounds: Option<(u64, u64)> = None;
    for r in done {
        let s = &r.summary;
        if s.message_count() > 0 {
            bounds = Some(match bounds {
                None => (s.start_ns, s.end_ns),
                Some((a, b)) => (a.min(s.start_ns), b.max(s.end_ns)),
            });
        }
        for t in &s.topics {
            match out.topics.iter_mut().find(|o| o.topic == t.topic) {
                Some(o) => o.count += t.count,
                None => out.topics.push(t.clone()),
            }
        }
    }
    (out.start_ns, out.end_ns) = bounds.unwrap_or((0, 0));
    out
}
