//! `bag recover`: rewrites a bag file cut short (`kill -9`, full disk, power loss) into a
//! finished one with summary, statistics and indexes. Every chunk that was complete before
//! the cut is kept (each is CRC-checked); the partial record at the end is dropped. For a bag
//! directory each file is rewritten in place and `metadata.yaml` is (re)written.

use std::path::{Path, PathBuf};

use crate::bag::{BagForm, METADATA_FILE, resolve};
use crate::error::BagError;
use crate::metadata::{BagSummary, metadata_yaml_files};
use crate::reader::{Flow, read_file};
use crate::writer::{BagWriter, ChannelId, WriterOptions};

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
    /// What the output holds.
    pub summary: BagSummary,
}

/// Copies every readable message of `input` into a new finished file `output`.
pub fn recover_file(input: &Path, output: &Path) -> Result<Recovered, BagError> {
    // The same file for input and output would truncate the input before reading it.
    if input == output {
        return Err(BagError::NotABag {
            path: input.to_owned(),
            reason: "recover needs an output different from its input".to_owned(),
        });
    }
    let options = WriterOptions {
        // A large interval: chunks close by size only (nothing is "live" here).
        chunk_interval: std::time::Duration::from_secs(3600),
        ..WriterOptions::default()
    };
    let mut writer = BagWriter::create(output, options)?;
    let mut ids: std::collections::BTreeMap<u16, ChannelId> = Default::default();
    let scan = read_file(input, |c, h, d| {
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
    })?;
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
        summary,
    })
}

/// `x.mcap` -> `x.recovered.mcap`.
pub fn default_output(input: &Path) -> PathBuf {
    let stem = input
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "bag".to_owned());
    input.with_file_name(format!("{stem}.recovered.mcap"))
}

/// Recovers the bag at `path`. A bare file goes to `output` (default
/// [`default_output`]); a directory's files are rewritten in place (through a temporary
/// file and a rename) and its `metadata.yaml` written.
pub fn recover(path: &Path, output: Option<&Path>) -> Result<Vec<Recovered>, BagError> {
    let files = resolve(path)?;
    match files.form {
        BagForm::File => {
            let out = output.map_or_else(|| default_output(path), Path::to_owned);
            Ok(vec![recover_file(path, &out)?])
        }
        BagForm::Directory => {
            let mut done = Vec::new();
            for f in &files.files {
                let tmp = f.with_extension("mcap.recovering");
                let mut r = recover_file(f, &tmp)?;
                std::fs::rename(&tmp, f).map_err(BagError::io(f))?;
                r.output = f.clone();
                done.push(r);
            }
            // Topics of several files are merged into one entry per topic.
            let merged = merge(&done);
            let names: Vec<String> = done
                .iter()
                .map(|r| {
                    r.output
                        .file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_default()
                })
                .collect();
            let per_file: Vec<(&str, &BagSummary)> = names
                .iter()
                .zip(&done)
                .map(|(n, r)| (n.as_str(), &r.summary))
                .collect();
            let text = metadata_yaml_files(&merged, &per_file);
            let yaml = path.join(METADATA_FILE);
            std::fs::write(&yaml, text).map_err(BagError::io(&yaml))?;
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
