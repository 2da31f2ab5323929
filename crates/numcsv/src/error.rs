//! Errors of [`crate::NumericCsv`], each naming `file:line` and, for a cell, the column.

/// Why a CSV input could not be read.
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    /// Reading the input failed.
    #[error("{at}: read error")]
    Io {
        /// `file:line` (`file` when the line is unknown).
        at: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A row's field count differs from the header's.
    #[error("{at}: row has {len} fields, the header has {expected}")]
    UnequalLengths {
        /// `file:line`.
        at: String,
        /// Fields in the row.
        len: u64,
        /// Fields in the header.
        expected: u64,
    },
    /// Malformed CSV (e.g. invalid UTF-8 where text is required).
    #[error("{at}: invalid CSV: {detail}")]
    Invalid {
        /// `file:line`.
        at: String,
        /// The CSV reader's description.
        detail: String,
    },
    /// A wanted column is not in the header.
    #[error("{at}: missing column `{column}` (the header has: {header})")]
    MissingColumn {
        /// `file:1`.
        at: String,
        /// The column looked for.
        column: String,
        /// The header's columns, comma-separated.
        header: String,
    },
    /// A wanted cell is not a number.
    #[error("{at}: column `{column}`: cannot parse `{cell}` as a number")]
    NotNumber {
        /// `file:line`.
        at: String,
        /// The column.
        column: String,
        /// The cell's text.
        cell: String,
    },
    /// A wanted cell is a non-finite number (`inf`, `nan`, `1e999`).
    #[error("{at}: column `{column}`: value {value} is not finite")]
    NotFinite {
        /// `file:line`.
        at: String,
        /// The column.
        column: String,
        /// The value read.
        value: f64,
    },
}

impl CsvError {
    /// True for a failure to read the input (not a fault of its content).
    pub fn is_io(&self) -> bool {
        matches!(self, CsvError::Io { .. })
    }

    pub(crate) fn from_csv(name: &str, e: csv::Error) -> CsvError {
        let at = match e.position() {
            Some(p) => format!("{name}:{}", p.line()),
            None => name.to_owned(),
        };
        match e.into_kind() {
            csv::ErrorKind::Io(source) => CsvError::Io { at, source },
            csv::ErrorKind::UnequalLengths {
                expected_len, len, ..
            } => CsvError::UnequalLengths {
                at,
                len,
                expected: expected_len,
            },
            other => CsvError::Invalid {
                at,
                detail: format!("{other:?}"),
            },
        }
    }
}
