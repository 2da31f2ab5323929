//! `bag export`: one topic's messages decoded with the generated `riskmerge_msgs` types
//! and flattened to columns (see [`crate::flatten`]). The recorded `topic_type_hash` must equal
//! the type's hash in this build, so a bag recorded with other definitions is refused rather
//! than decoded wrongly.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::sync::OnceLock;

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, TypeVisitor, from_cdr, visit_all_types};

use crate::bag::{BagFiles, for_each_message, resolve};
use crate::error::BagError;
use crate::flatten::flatten;
use crate::reader::Flow;

/// Decodes CDR bytes of one type into flat columns.
pub type FlattenFn = fn(&[u8]) -> Result<Vec<(String, String)>, String>;

fn flatten_as<T: RosMessage>(bytes: &[u8]) -> Result<Vec<(String, String)>, String> {
    let value: T = from_cdr(bytes).map_err(|e| e.to_string())?;
    flatten(&value).map_err(|e| e.to_string())
}

struct Registry(BTreeMap<&'static str, FlattenFn>);

impl TypeVisitor for Registry {
    fn visit<T: RosMessage + Sample>(&mut self) {
        self.0.insert(T::TYPE_NAME, flatten_as::<T>);
    }
}

/// The flattener of ROS type `type_name` (`pkg/msg/Type`), if it is a generated type.
pub fn flattener(type_name: &str) -> Option<FlattenFn> {
    static REGISTRY: OnceLock<BTreeMap<&'static str, FlattenFn>> = OnceLock::new();
    let map = REGISTRY.get_or_init(|| {
        let mut r = Registry(BTreeMap::new());
        visit_all_types(&mut r);
        r.0
    });
    let info = riskmerge_msgs::find_type(type_name)?;
    map.get(info.type_name).copied()
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportReport {
    /// Rows written (messages).
    pub rows: u64,
    /// Columns written, the three time/sequence columns included.
    pub columns: usize,
}

/// One message: log time, publish time, sequence, then its flat columns.
type Row = ([u64; 3], Vec<(String, String)>);

/// The fixed leading columns.
pub const TIME_COLUMNS: [&str; 3] = ["log_time_ns", "publish_time_ns", "sequence"];

/// Writes `topic` of the bag at `path` as CSV to `out`: a header row, then one row per
/// message in play order; a column absent from a message (a shorter sequence) is empty.
pub fn export_csv<W: Write>(path: &Path, topic: &str, out: W) -> Result<ExportReport, BagError> {
    export_csv_of(&resolve(path)?, topic, out)
}

/// [`export_csv`] of the bag `files` (resolved with their read options).
pub fn export_csv_of<W: Write>(
    files: &BagFiles,
    topic: &str,
    out: W,
) -> Result<ExportReport, BagError> {
    let mut rows: Vec<Row> = Vec::new();
    let mut columns: Vec<String> = Vec::new();
    let mut column_index: BTreeMap<String, usize> = BTreeMap::new();
    let mut seen_topic = false;
    let path = files.root.as_path();
    for_each_message(files, |c, h, d| {
        if c.topic != topic {
            return Ok(Flow::Continue);
        }
        seen_topic = true;
        let unknown = || BagError::UnknownType {
            topic: topic.to_owned(),
            type_name: c.type_name().to_owned(),
        };
        let info = riskmerge_msgs::find_type(c.type_name()).ok_or_else(unknown)?;
        if !c.type_hash().is_empty() && c.type_hash() != info.type_hash {
            return Err(BagError::Decode {
                topic: topic.to_owned(),
                index: rows.len() as u64,
                reason: format!(
                    "recorded type hash {} differs from this build's {} for {}",
                    c.type_hash(),
                    info.type_hash,
                    info.type_name
                ),
            });
        }
        let f = flattener(c.type_name()).ok_or_else(unknown)?;
        let cols = f(d).map_err(|reason| BagError::Decode {
            topic: topic.to_owned(),
            index: rows.len() as u64,
            reason,
        })?;
        for (name, _) in &cols {
            if !column_index.contains_key(name) {
                column_index.insert(name.clone(), columns.len());
                columns.push(name.clone());
            }
        }
        rows.push(([h.log_time, h.publish_time, u64::from(h.sequence)], cols));
        Ok(Flow::Continue)
    })?;
    if !seen_topic {
        return Err(BagError::NotABag {
            path: path.to_owned(),
            reason: format!("no message on topic `{topic}`"),
        });
    }
    let mut w = csv::Writer::from_writer(out);
    let header: Vec<&str> = TIME_COLUMNS
        .iter()
        .copied()
        .chain(columns.iter().map(String::as_str))
        .collect();
    w.write_record(&header)?;
    for (times, cols) in &rows {
        let mut record = vec![String::new(); header.len()];
        for (i, t) in times.iter().enumerate() {
            record[i] = t.to_string();
        }
        for (name, value) in cols {
            if let Some(&i) = column_index.get(name) {
                record[TIME_COLUMNS.len() + i] = value.clone();
            }
        }
        w.write_record(&record)?;
    }
    w.flush().map_err(BagError::io(path))?;
    Ok(ExportReport {
        rows: rows.len() as u64,
        columns: header.len(),
    })
}
