//! Errors of parameter loading. Each names the file (and line) or command-line argument,
//! and the full dotted key where there is one.

use crate::value::Origin;

/// Why parameters could not be read or turned into a config.
#[derive(Debug, thiserror::Error)]
pub enum ParamError {
    /// The file could not be read.
    #[error("{file}: cannot read parameter file: {source}")]
    Io {
        /// The file as given.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not valid YAML.
    #[error("{file}:{line}:{col}: YAML syntax error: {msg}")]
    Syntax {
        /// The file as given.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// The parser's message.
        msg: String,
    },
    /// Valid YAML but not a ROS 2 parameter file (no `ros__parameters`, a null value, a
    /// mixed list, a duplicate key, ...).
    #[error("{file}:{line}: {msg}")]
    Structure {
        /// The file as given.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        msg: String,
    },
    /// A bad `--ros-args` command line.
    #[error("command-line argument `{arg}`: {msg}")]
    Argument {
        /// The argument.
        arg: String,
        /// What is wrong.
        msg: String,
    },
    /// A parameter that the node's config does not have (`deny_unknown_fields`).
    #[error("{origin}: unknown parameter `{key}` for node `{node}`{hint}")]
    Unknown {
        /// Full dotted key.
        key: String,
        /// Where it was set.
        origin: Origin,
        /// The node.
        node: String,
        /// `: expected one of ...`, or empty.
        hint: String,
    },
    /// A parameter the config needs is set nowhere.
    #[error("parameter `{key}` of node `{node}` is not set{near}")]
    Missing {
        /// Full dotted key.
        key: String,
        /// The node.
        node: String,
        /// ` (group set at file:line)`, or empty.
        near: String,
    },
    /// A parameter of the wrong type or an unacceptable value.
    #[error("{origin}: parameter `{key}` of node `{node}`: {msg}")]
    Invalid {
        /// Full dotted key (or group).
        key: String,
        /// Where it was set (`<unknown origin>` if nowhere).
        origin: String,
        /// The node.
        node: String,
        /// What is wrong.
        msg: String,
    },
    /// A value outside its allowed range (after deserialization, in the config's
    /// validation).
    #[error(
        "{origin}: parameter `{key}` of node `{node}` = {value} is out of range: allowed {allowed}"
    )]
    OutOfRange {
        /// Full dotted key.
        key: String,
        /// Where it was set (`<unknown origin>` if nowhere).
        origin: String,
        /// The node.
        node: String,
        /// The value found.
        value: String,
        /// The allowed range or rule, e.g. `(0, inf)` or `[0, 1]`.
        allowed: String,
    },
    /// The config could not be written as a parameter file.
    #[error("cannot write parameter `{key}`: {msg}")]
    Write {
        /// Full dotted key.
        key: String,
        /// What is wrong.
        msg: String,
    },
}
