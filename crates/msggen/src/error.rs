//! Errors of the parser, the resolver and the code generator.

use std::path::PathBuf;

/// A `.msg` syntax or semantic error, located by file and line.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}:{line}: {message}", path.display())]
pub struct ParseError {
    /// The file.
    pub path: PathBuf,
    /// 1-based line number (0 when the error concerns the whole file).
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl ParseError {
    /// Builds an error.
    pub fn new(path: impl Into<PathBuf>, line: usize, message: impl Into<String>) -> Self {
        ParseError {
            path: path.into(),
            line,
            message: message.into(),
        }
    }
}

/// An error while loading a set of interface packages.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// A file or directory could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A `.msg` file is malformed, or refers to a type that does not exist.
    #[error(transparent)]
    Parse(#[from] ParseError),
    /// Two files define the same type.
    #[error("{name} is defined twice: {} and {}", first.display(), second.display())]
    Duplicate {
        /// `pkg/msg/Type`.
        name: String,
        /// First definition.
        first: PathBuf,
        /// Second definition.
        second: PathBuf,
    },
    /// Types refer to each other in a cycle (not representable in ROS 2).
    #[error("recursive type definition: {0}")]
    Cycle(String),
}

/// A message that cannot be turned into Rust code.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}:{line}: {message}", path.display())]
pub struct CodegenError {
    /// The file.
    pub path: PathBuf,
    /// 1-based line number.
    pub line: usize,
    /// What is unsupported.
    pub message: String,
}
