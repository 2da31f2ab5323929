//! Numeric CSV rows by column name: the reader of `riskmerge risk prior|posterior`.
//!
//! The problem: the CLI evaluates the risk models on every row of a CSV file (such as
//! `tests/vectors/*.csv`) whose header names the model inputs, in any order and among
//! other columns. A missing column, a row of the wrong width, an unparsable or non-finite
//! cell must be an error that names the file, the 1-based line and the column, and no
//! input — however malformed — may panic or make the reader use more than one row's worth
//! of memory. [`NumericCsv`] reads the header, finds the wanted columns, then yields each
//! row's raw record (to copy through) and its wanted values as `f64`, in the wanted order.
#![warn(missing_docs)]

mod error;

use std::io::Read;

pub use csv::ByteRecord;
pub use error::CsvError;

/// A CSV source with a header, read row by row; the wanted columns are parsed as finite
/// numbers (surrounding spaces allowed).
pub struct NumericCsv<R> {
    name: String,
    rdr: csv::Reader<R>,
    header: ByteRecord,
    columns: Vec<String>,
    wanted: Vec<String>,
    index: Vec<usize>,
}

impl<R: Read> NumericCsv<R> {
    /// Reads the header of `input` (called `name` in errors) and finds each of `wanted`
    /// (header names are compared after trimming spaces; the first match is used).
    pub fn new(name: &str, input: R, wanted: &[&str]) -> Result<Self, CsvError> {
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .from_reader(input);
        let header = rdr
            .byte_headers()
            .map_err(|e| CsvError::from_csv(name, e))?
            .clone();
        let columns: Vec<String> = header
            .iter()
            .map(|h| String::from_utf8_lossy(h).trim().to_owned())
            .collect();
        let mut index = Vec::with_capacity(wanted.len());
        for want in wanted {
            match columns.iter().position(|c| c == want) {
                Some(i) => index.push(i),
                None => {
                    return Err(CsvError::MissingColumn {
                        at: format!("{name}:1"),
                        column: (*want).to_owned(),
                        header: columns.join(", "),
                    });
                }
            }
        }
        Ok(NumericCsv {
            name: name.to_owned(),
            rdr,
            header,
            columns,
            wanted: wanted.iter().map(|w| (*w).to_owned()).collect(),
            index,
        })
    }

    /// The header as read.
    pub fn header(&self) -> &ByteRecord {
        &self.header
    }

    /// The header's column names, trimmed.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Reads the next row into `record` and its wanted values, in the order given to
    /// [`NumericCsv::new`], into `values` (which must have that length). Returns the row's
    /// 1-based line, or `None` at the end of the input. Blank lines are skipped; a record
    /// that follows blank lines is reported at the first of them (the `csv` crate's
    /// position, which is taken before the skip).
    pub fn read_row(
        &mut self,
        record: &mut ByteRecord,
        values: &mut [f64],
    ) -> Result<Option<u64>, CsvError> {
        match self.rdr.read_byte_record(record) {
            Ok(true) => {}
            Ok(false) => return Ok(None),
            Err(e) => return Err(CsvError::from_csv(&self.name, e)),
        }
        let line = record.position().map_or(0, |p| p.line());
        for (slot, (&i, col)) in values.iter_mut().zip(self.index.iter().zip(&self.wanted)) {
            // The reader enforces equal row lengths, so column `i` exists.
            let cell = record.get(i).unwrap_or_default();
            *slot = parse_cell(cell).map_err(|bad| match bad {
                Some(value) => CsvError::NotFinite {
                    at: format!("{}:{line}", self.name),
                    column: col.clone(),
                    value,
                },
                None => CsvError::NotNumber {
                    at: format!("{}:{line}", self.name),
                    column: col.clone(),
                    cell: String::from_utf8_lossy(cell).into_owned(),
                },
            })?;
        }
        Ok(Some(line))
    }
}

/// A cell as a finite number; `Err(Some(v))` for a non-finite number, `Err(None)` for
/// text that is not a number.
fn parse_cell(cell: &[u8]) -> Result<f64, Option<f64>> {
    let parsed = std::str::from_utf8(cell)
        .ok()
        .and_then(|s| s.trim().parse::<f64>().ok());
    match parsed {
        Some(v) if v.is_finite() => Ok(v),
        Some(v) => Err(Some(v)),
        None => Err(None),
    }
}

#[cfg(test)]
mod tests;
