//! Errors of the SUMO backend (process, connection, protocol, network files).

use std::path::PathBuf;

use thiserror::Error;

/// Why the SUMO backend could not start or continue.
#[derive(Debug, Error)]
pub enum SumoError {
    /// No `sumo` / `netconvert` executable was found.
    #[error(
        "{tool} not found (looked at: {looked}). Install SUMO with `pip install eclipse-sumo` \
         (or run tests/python/setup-venv.sh, which installs it into <repo>/.venv), set \
         SUMO_HOME, or set the `sumo.{tool}_binary` parameter"
    )]
    BinaryNotFound {
        /// `sumo` or `netconvert`.
        tool: &'static str,
        /// The places searched.
        looked: String,
    },
    /// Starting or talking to a child process failed.
    #[error("{what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// SUMO did not accept a TraCI connection in time.
    #[error("sumo did not accept a TraCI connection on port {port} within {waited_s} s{stderr}")]
    ConnectTimeout {
        /// The port.
        port: u16,
        /// Seconds waited.
        waited_s: f64,
        /// The tail of sumo's output, if any.
        stderr: String,
    },
    /// A malformed or unexpected message.
    #[error("TraCI protocol error: {0}")]
    Protocol(String),
    /// SUMO answered a command with an error status.
    #[error("TraCI command 0x{command:02x} failed: {message}")]
    Command {
        /// The command id.
        command: u8,
        /// SUMO's description.
        message: String,
    },
    /// A tool (netconvert) failed.
    #[error("{tool} failed ({status}): {stderr}")]
    ToolFailed {
        /// The tool.
        tool: &'static str,
        /// Its exit status.
        status: String,
        /// Its error output.
        stderr: String,
    },
    /// A network file is missing or unreadable.
    #[error("SUMO network file {path}: {reason}")]
    NetworkFile {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// An earlier step failed; the run cannot continue.
    #[error("the SUMO run stopped after an earlier error: {0}")]
    Stopped(String),
    /// The scenario cannot be run on SUMO.
    #[error("scenario config: {0}")]
    Config(#[from] crate::error::ConfigError),
}

impl SumoError {
    pub(crate) fn io(what: impl Into<String>, source: std::io::Error) -> SumoError {
        SumoError::Io {
            what: what.into(),
            source,
        }
    }
}
