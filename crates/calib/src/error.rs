//! Errors: one enum for reading a table, one for building a model from it.
//!
//! A fit that runs but has no finite answer (separation, non-convergence, a variance on the
//! boundary) is *not* an error: it is a status in the fit's result.

use thiserror::Error;

/// Reading a CSV table or one of its columns failed. Every variant names the file and, where
/// there is one, the line (1-based, the header is line 1) and the column.
#[derive(Debug, Error)]
pub enum TableError {
    /// The file could not be opened or read.
    #[error("{path}: cannot read: {source}")]
    Io {
        /// File name as given.
        path: String,
        /// Underlying error.
        source: std::io::Error,
    },
    /// The CSV itself is malformed (e.g. a row with the wrong number of fields).
    #[error("{path}: line {line}: {message}")]
    Csv {
        /// File name as given.
        path: String,
        /// Line of the offending record (0 if unknown).
        line: u64,
        /// What the CSV reader reported.
        message: String,
    },
    /// A column named on the command line is not in the header.
    #[error("{path}: no column named `{column}` (the header has: {available})")]
    MissingColumn {
        /// File name as given.
        path: String,
        /// The column asked for.
        column: String,
        /// The header's column names, comma separated.
        available: String,
    },
    /// A column name appears twice in the header.
    #[error("{path}: column `{column}` appears more than once in the header")]
    DuplicateColumn {
        /// File name as given.
        path: String,
        /// The repeated name.
        column: String,
    },
    /// A cell does not hold what its column must hold.
    #[error("{path}: line {line}, column `{column}`: {message}")]
    BadValue {
        /// File name as given.
        path: String,
        /// Line of the cell.
        line: u64,
        /// Column of the cell.
        column: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The file has a header but no data rows.
    #[error("{path}: no data rows")]
    Empty {
        /// File name as given.
        path: String,
    },
}

/// The data read cannot define the model asked for.
#[derive(Debug, Error, PartialEq)]
pub enum ModelError {
    /// The response has only one of the two classes.
    #[error("response `{response}` is {value} on every row: both 0 and 1 are needed")]
    OneClass {
        /// Response column.
        response: String,
        /// The only value seen.
        value: u8,
    },
    /// A term is (numerically) a linear combination of the intercept and the terms before it.
    #[error("term `{term}` is a linear combination of the intercept and the terms before it")]
    Aliased {
        /// The aliased term.
        term: String,
    },
    /// A term is named twice.
    #[error("term `{term}` is given more than once")]
    DuplicateTerm {
        /// The repeated term.
        term: String,
    },
    /// Fewer observations than coefficients (plus one for a GLMM's variance).
    #[error("{n} observations are too few to estimate {k} parameters")]
    TooFew {
        /// Observations.
        n: usize,
        /// Parameters.
        k: usize,
    },
    /// A GLMM needs at least two groups.
    #[error("grouping column `{group}` has {groups} distinct value(s): at least 2 are needed")]
    TooFewGroups {
        /// Grouping column.
        group: String,
        /// Distinct values seen.
        groups: usize,
    },
    /// The hold-out fraction is outside (0, 1) or leaves a class without members.
    #[error("hold-out: {0}")]
    Holdout(String),
    /// A value outside what the model accepts (documented at the call).
    #[error("{0}")]
    Invalid(String),
}
