//! Errors of the experiment harness (a collision or a failed merge is a result, not an error).

use std::path::PathBuf;

/// Why an experiment could not be run or written.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A run or a calibration pass could not be set up or run.
    #[error(transparent)]
    Run(#[from] riskmerge_run::RunError),
    /// Writing an output file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The `summary.json` to compare with could not be read.
    #[error("--compare {path}: {message}")]
    Compare {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// Drawing a plot failed.
    #[error("plot {path}: {message}")]
    Plot {
        /// The file.
        path: PathBuf,
        /// The cause.
        message: String,
    },
    /// A worker thread panicked (a defect, reported rather than hidden).
    #[error("a worker thread panicked while running {0}")]
    Worker(String),
}
