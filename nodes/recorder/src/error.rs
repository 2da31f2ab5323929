//! Errors of bag writing and reading; each names the file or topic concerned.

use std::path::PathBuf;

use thiserror::Error;

/// What went wrong with a bag.
#[derive(Debug, Error)]
pub enum BagError {
    /// File system error on `path`.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The MCAP library refused a record or the file is not MCAP.
    #[error("{path}: MCAP: {source}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// The library's error.
        source: mcap::McapError,
    },
    /// A topic's type is not one of the generated `riskmerge_msgs` types (no schema known).
    #[error("topic `{topic}`: type `{type_name}` has no known schema")]
    UnknownType {
        /// Topic name.
        topic: String,
        /// ROS type name.
        type_name: String,
    },
    /// A message for a channel that was never added.
    #[error("no channel {0} in this bag")]
    UnknownChannel(u16),
    /// A bad `offered_qos_profiles` text.
    #[error("offered_qos_profiles: {0}")]
    Qos(String),
    /// A bag directory without a usable `metadata.yaml` or `.mcap` file.
    #[error("{path}: {reason}")]
    NotABag {
        /// The path given.
        path: PathBuf,
        /// Why it is not a bag.
        reason: String,
    },
    /// A damaged record where reading had to stop (the first record of a file, or with
    /// nothing to resume at).
    #[error("{path}: offset {offset}: {reason}")]
    Damaged {
        /// The file.
        path: PathBuf,
        /// File offset of the record.
        offset: u64,
        /// What is wrong with it.
        reason: String,
    },
    /// A message could not be decoded for export.
    #[error("topic `{topic}` message {index}: {reason}")]
    Decode {
        /// Topic name.
        topic: String,
        /// Message index on the topic (0-based).
        index: u64,
        /// What failed.
        reason: String,
    },
    /// CSV output failed.
    #[error("CSV: {0}")]
    Csv(#[from] csv::Error),
}

/// `ENOSPC` and `EDQUOT` on Linux.
const NO_SPACE_ERRNOS: [i32; 2] = [28, 122];

fn io_is_no_space(e: &std::io::Error) -> bool {
    e.kind() == std::io::ErrorKind::StorageFull
        || e.raw_os_error()
            .is_some_and(|n| NO_SPACE_ERRNOS.contains(&n))
}

impl BagError {
    /// Whether this is a full file system (no space left, or quota exceeded).
    pub fn is_no_space(&self) -> bool {
        match self {
            BagError::Io { source, .. } => io_is_no_space(source),
            BagError::Mcap {
                source: mcap::McapError::Io(e),
                ..
            } => io_is_no_space(e),
            _ => false,
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> BagError {
        let path = path.into();
        move |source| BagError::Io { path, source }
    }

    pub(crate) fn mcap(path: impl Into<PathBuf>) -> impl FnOnce(mcap::McapError) -> BagError {
        let path = path.into();
        move |source| BagError::Mcap { path, source }
    }
}
