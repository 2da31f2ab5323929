//! `riskmerge bag`: inspect, replay, export and repair MCAP bags (bare `.mcap` files or
//! rosbag2 directories), e.g. those the `recorder` node writes.
//!
//! - `bag info BAG [--json]`: topics, types, counts, start/end, duration; on a file cut short
//!   (`kill -9`) it reads every complete chunk and says the file is truncated.
//! - `bag play BAG [--rate R] [--topics T ...] [--loop] [--clock] [--delay S]
//!   [--wait-subscribers N]`: republishes the recorded CDR bytes over DDS with the recorded
//!   timing and each topic's recorded QoS.
//! - `bag rerisk BAG [--config FILE] [--tolerance T]`: the risk stage re-run offline on the
//!   perception topic, compared with the recorded `MergeRisk` (see [`rerisk`]).
//! - `bag export BAG --topic T [-o FILE]`: one topic, decoded and flattened to CSV columns.
//! - `bag recover BAG [-o OUT | --in-place]`: rewrites a truncated or damaged bag as a
//!   finished one, skipping damaged chunks: into a new file `NAME.recovered.mcap` (a directory
//!   into `DIR.recovered/` with its `metadata.yaml`), or over the original with `--in-place`.
//!
//! Every subcommand reads bags as untrusted input: `--max-record-bytes N` (default
//! [`DEFAULT_MAX_RECORD_BYTES`]) caps a record's and a chunk's size, besides the file's own
//! size; `metadata.yaml` may only name files inside the bag directory.

mod play;
mod rerisk;

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand};
use riskmerge_recorder::bag::{info_of, resolve_with};
use riskmerge_recorder::naming::utc_text;
use riskmerge_recorder::reader::{DEFAULT_MAX_RECORD_BYTES, ReadOptions};
use riskmerge_recorder::recover::RecoverOptions;
use riskmerge_recorder::{BagError, BagForm, BagInfo};

use super::UsageError;

/// Arguments of `riskmerge bag`.
#[derive(Debug, Args)]
pub struct BagArgs {
    /// The largest MCAP record (and chunk, compressed or not) read, in bytes.
    #[arg(long, global = true, default_value_t = DEFAULT_MAX_RECORD_BYTES)]
    max_record_bytes: u64,
    #[command(subcommand)]
    cmd: BagCmd,
}

#[derive(Debug, Subcommand)]
enum BagCmd {
    /// Topics, types, counts, duration and start/end of a bag (file or directory).
    ///
    /// Needs: a bag, an .mcap file or a rosbag2 directory (metadata.yaml + .mcap files); a
    /// truncated one is read up to its damage (`bag recover` rewrites it).
    Info {
        /// The bag: a .mcap file or a bag directory.
        bag: PathBuf,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Republish a bag over DDS with its recorded timing and QoS.
    ///
    /// Needs: a bag (.mcap file or bag directory) and the DDS domain of its readers
    /// (ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE as for the nodes); --clock republishes
    /// /clock from the log times for nodes with use_sim_time.
    Play(play::PlayArgs),
    /// Re-run the risk stage on the perception topic; print where it differs from the
    /// recorded MergeRisk.
    ///
    /// Needs: a bag holding riskmerge_msgs/msg/Surroundings and MergeRisk (a suite
    /// recording; the topics default to the bag's), with this build's type hashes; --config
    /// a risk_assessment parameter file applied over the shipped defaults.
    Rerisk(rerisk::ReriskArgs),
    /// Export one topic as CSV (decoded with the riskmerge_msgs types).
    ///
    /// Needs: a bag (.mcap file or bag directory) holding TOPIC with a type of
    /// riskmerge_msgs' generated types (and the recorded type hash equal to this build's).
    /// Output: a header row `log_time_ns,publish_time_ns,sequence` then the flattened field
    /// names (`lead.posterior`, `header.stamp.sec`, array elements `tracks.0.position.x`),
    /// then one row per message.
    Export {
        /// The bag.
        bag: PathBuf,
        /// Topic to export.
        #[arg(long)]
        topic: String,
        /// Output file (default: stdout).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Rewrite a truncated or damaged bag (kill -9, full disk) into a finished one with
    /// summary and indexes, skipping damaged chunks. Never overwrites without --in-place.
    ///
    /// Needs: an .mcap file or a bag directory, starting with the MCAP magic; writes a new
    /// file (NAME.recovered.mcap) or directory (DIR.recovered) beside it, or --output, unless
    /// --in-place.
    Recover {
        /// The bag.
        bag: PathBuf,
        /// Output: a file for a bare .mcap (default NAME.recovered.mcap beside it), a new
        /// directory for a bag directory (default DIR.recovered). Must not exist.
        #[arg(short, long, conflicts_with = "in_place")]
        output: Option<PathBuf>,
        /// Replace the original (temporary file, fsync, rename) instead of writing a new one.
        #[arg(long)]
        in_place: bool,
    },
}

/// Writes `text` and a newline to stdout; a closed pipe (`| head`) is not an error.
fn print_out(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// Bag errors the user can fix (wrong path, not a bag) exit with 2.
fn classify(e: BagError) -> anyhow::Error {
    match e {
        BagError::NotABag { .. }
        | BagError::Io { .. }
        | BagError::UnknownType { .. }
        | BagError::Damaged { .. } => anyhow::Error::new(UsageError(e.to_string())),
        other => anyhow::Error::new(other),
    }
}

/// Runs `riskmerge bag ...`.
pub fn run(args: BagArgs) -> anyhow::Result<()> {
    if args.max_record_bytes < 64 {
        return Err(UsageError(format!(
            "--max-record-bytes {}: must be at least 64",
            args.max_record_bytes
        ))
        .into());
    }
    let read = ReadOptions {
        max_record_bytes: args.max_record_bytes,
        ..ReadOptions::default()
    };
    match args.cmd {
        BagCmd::Info { bag, json } => {
            let info = resolve_with(&bag, read)
                .and_then(info_of)
                .map_err(classify)?;
            let text = if json {
                info_json(&info).to_string()
            } else {
                info_text(&info)
            };
            print_out(&text)
        }
        BagCmd::Play(a) => play::run(a, read),
        BagCmd::Rerisk(a) => rerisk::run(a, read),
        BagCmd::Export { bag, topic, output } => {
            let files = resolve_with(&bag, read).map_err(classify)?;
            let report = match &output {
                Some(p) => {
                    let f = std::fs::File::create(p)
                        .with_context(|| format!("cannot create {}", p.display()))?;
                    riskmerge_recorder::export::export_csv_of(
                        &files,
                        &topic,
                        std::io::BufWriter::new(f),
                    )
                }
                None => riskmerge_recorder::export::export_csv_of(
                    &files,
                    &topic,
                    std::io::stdout().lock(),
                ),
            }
            .map_err(classify)?;
            log::info!(
                "exported {} row(s), {} column(s) of {topic}",
                report.rows,
                report.columns
            );
            Ok(())
        }
        BagCmd::Recover {
            bag,
            output,
            in_place,
        } => {
            let options = RecoverOptions {
                output,
                in_place,
                read,
            };
            let done = riskmerge_recorder::recover(&bag, &options).map_err(classify)?;
            let mut out = std::io::stdout().lock();
            for r in done {
                let mut state = match (&r.stopped, r.was_finished) {
                    (Some(why), _) => format!("truncated ({why})"),
                    (None, true) => "finished".to_owned(),
                    (None, false) => "truncated (no Data End record)".to_owned(),
                };
                if r.orphans > 0 {
                    state.push_str(&format!(
                        "; dropped {} message(s) whose channel record was damaged",
                        r.orphans
                    ));
                }
                for s in &r.skipped {
                    state.push_str(&format!(
                        "; skipped {} damaged byte(s) at offset {} ({})",
                        s.bytes, s.offset, s.reason
                    ));
                }
                writeln!(
                    out,
                    "{} [{state}] -> {}: {} message(s) on {} topic(s)",
                    r.input.display(),
                    r.output.display(),
                    r.summary.message_count(),
                    r.summary.topics.len()
                )?;
            }
            Ok(())
        }
    }
}

fn status(info: &BagInfo) -> String {
    if info.finished() {
        if info.scans.iter().all(|s| s.has_footer) {
            return "finished".to_owned();
        }
        return "data complete, summary missing; `riskmerge bag recover` rewrites it".to_owned();
    }
    let why: Vec<String> = info
        .scans
        .iter()
        .filter(|s| !s.finished)
        .map(|s| {
            format!(
                "{}: {}",
                s.path.display(),
                s.stopped
                    .as_deref()
                    .unwrap_or("ends before its Data End record")
            )
        })
        .collect();
    format!(
        "truncated ({}); `riskmerge bag recover` rewrites it",
        why.join("; ")
    )
}

fn qos_text(t: &riskmerge_recorder::TopicInfo) -> String {
    if let Some(e) = &t.qos_error {
        return format!("qos unreadable: {e}");
    }
    match t.summary.offers.first() {
        None => "no qos recorded".to_owned(),
        Some(q) => format!(
            "{} publisher(s), {}, {}",
            t.summary.offers.len(),
            if q.reliable {
                "reliable"
            } else {
                "best effort"
            },
            if q.transient_local {
                "transient local"
            } else {
                "volatile"
            }
        ),
    }
}

fn info_text(info: &BagInfo) -> String {
    let s = &info.summary;
    let form = match info.files.form {
        BagForm::File => "file".to_owned(),
        BagForm::Directory => format!("directory, {} file(s)", info.files.files.len()),
    };
    let mut out = format!(
        "bag:       {} ({form})\nstatus:    {}\nstart:     {} UTC ({} ns)\nend:       {} UTC ({} ns)\nduration:  {:.3} s\nmessages:  {}\ntopics:    {}\n",
        info.files.root.display(),
        status(info),
        utc_text(s.start_ns),
        s.start_ns,
        utc_text(s.end_ns),
        s.end_ns,
        s.duration_ns() as f64 * 1e-9,
        s.message_count(),
        s.topics.len()
    );
    let w = s.topics.iter().map(|t| t.topic.len()).max().unwrap_or(0);
    let tw = s
        .topics
        .iter()
        .map(|t| t.type_name.len())
        .max()
        .unwrap_or(0);
    for t in &info.topics {
        out.push_str(&format!(
            "  {:w$}  {:tw$}  {:>8} msgs  [{}]\n",
            t.summary.topic,
            t.summary.type_name,
            t.summary.count,
            qos_text(t)
        ));
    }
    out.trim_end().to_owned()
}

fn info_json(info: &BagInfo) -> serde_json::Value {
    let s = &info.summary;
    let topics: Vec<serde_json::Value> = info
        .topics
        .iter()
        .map(|t| {
            serde_json::json!({
                "topic": t.summary.topic,
                "type": t.summary.type_name,
                "type_hash": t.summary.type_hash,
                "count": t.summary.count,
                "encoding": t.message_encoding,
                "publishers": t.summary.offers.len(),
                "reliable": t.summary.offers.first().map(|q| q.reliable),
                "transient_local": t.summary.offers.first().map(|q| q.transient_local),
            })
        })
        .collect();
    serde_json::json!({
        "bag": info.files.root.display().to_string(),
        "form": match info.files.form { BagForm::File => "file", BagForm::Directory => "directory" },
        "files": info.files.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        "finished": info.finished(),
        "has_footer": info.scans.iter().all(|s| s.has_footer),
        "status": status(info),
        "start_ns": s.start_ns,
        "end_ns": s.end_ns,
        "duration_ns": s.duration_ns(),
        "message_count": s.message_count(),
        "topics": topics,
    })
}
