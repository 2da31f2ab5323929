//! A CSV table read by column name, with line numbers kept for error messages.
//!
//! The first row is the header. Cells are trimmed. Missing values are not allowed: a model
//! fitted on silently dropped rows is not the model the user asked for.

use std::io::Read;
use std::path::Path;

use crate::error::TableError;

/// A CSV file held in memory: the header, the records and each record's line number.
#[derive(Debug, Clone)]
pub struct Table {
    path: String,
    headers: Vec<String>,
    rows: Vec<Vec<String>>,
    lines: Vec<u64>,
}

impl Table {
    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Table, TableError> {
        let name = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|source| TableError::Io {
            path: name.clone(),
            source,
        })?;
        Table::from_reader(&name, file)
    }

    /// Reads CSV text from `reader`; `name` is used in error messages.
    pub fn from_reader<R: Read>(name: &str, reader: R) -> Result<Table, TableError> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(reader);
        let csv_err = |e: csv::Error| TableError::Csv {
            path: name.to_string(),
            line: e.position().map(|p| p.line()).unwrap_or(0),
            message: e.to_string(),
        };
        let headers: Vec<String> = rdr
            .headers()
            .map_err(csv_err)?
            .iter()
            .map(str::to_string)
            .collect();
        for (i, h) in headers.iter().enumerate() {
            if headers[..i].contains(h) {
                return Err(TableError::DuplicateColumn {
                    path: name.to_string(),
                    column: h.clone(),
                });
            }
        }
        let mut rows = Vec::new();
        let mut lines = Vec::new();
        for rec in rdr.records() {
            let rec = rec.map_err(csv_err)?;
            lines.push(rec.position().map(|p| p.line()).unwrap_or(0));
            rows.push(rec.iter().map(str::to_string).collect());
        }
        if rows.is_empty() {
            return Err(TableError::Empty {
                path: name.to_string(),
            });
        }
        Ok(Table {
            path: name.to_string(),
            headers,
            rows,
            lines,
        })
    }

    /// File name used in messages.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// True if there are no data rows (never, for a table that was read successfully).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The header's column names.
    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// Line number (1-based, header = 1) of data row `row`.
    pub fn line(&self, row: usize) -> u64 {
        self.lines.get(row).copied().unwrap_or(0)
    }

    fn index(&self, column: &str) -> Result<usize, TableError> {
        self.headers
            .iter()
            .position(|h| h == column)
            .ok_or_else(|| TableError::MissingColumn {
                path: self.path.clone(),
                column: column.to_string(),
                available: self.headers.join(", "),
            })
    }

    fn bad(&self, row: usize, column: &str, message: String) -> TableError {
        TableError::BadValue {
            path: self.path.clone(),
            line: self.line(row),
            column: column.to_string(),
            message,
        }
    }

    /// The non-empty text cells of `column`.
    pub fn labels(&self, column: &str) -> Result<Vec<String>, TableError> {
        let j = self.index(column)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(i, r)| match r[j].as_str() {
                "" | "NA" | "NaN" => Err(self.bad(i, column, "missing value".into())),
                s => Ok(s.to_string()),
            })
            .collect()
    }

    /// The cells of `column` as finite numbers.
    pub fn numeric(&self, column: &str) -> Result<Vec<f64>, TableError> {
        let j = self.index(column)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let s = r[j].as_str();
                match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(v),
                    Ok(_) => Err(self.bad(i, column, format!("`{s}` is not a finite number"))),
                    Err(_) if s.is_empty() || s == "NA" => {
                        Err(self.bad(i, column, "missing value".into()))
                    }
                    Err(_) => Err(self.bad(i, column, format!("`{s}` is not a number"))),
                }
            })
            .collect()
    }

    /// The cells of `column` as a binary response: `0` or `1` (also `0.0`/`1.0`,
    /// `false`/`true`).
    pub fn binary(&self, column: &str) -> Result<Vec<f64>, TableError> {
        let j = self.index(column)?;
        self.rows
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let s = r[j].as_str();
                match s {
                    "true" | "TRUE" => return Ok(1.0),
                    "false" | "FALSE" => return Ok(0.0),
                    _ => {}
                }
                match s.parse::<f64>() {
                    Ok(v) if v == 0.0 || v == 1.0 => Ok(v),
                    _ => Err(self.bad(i, column, format!("`{s}` is not 0 or 1"))),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_line_and_column() {
        let t = Table::from_reader("t.csv", "y,x\n0,1.5\n1,abc\n".as_bytes()).unwrap();
        assert_eq!(t.numeric("y").unwrap(), vec![0.0, 1.0]);
        let e = t.numeric("x").unwrap_err().to_string();
        assert_eq!(e, "t.csv: line 3, column `x`: `abc` is not a number");
        let e = t.numeric("z").unwrap_err().to_string();
        assert!(
            e.contains("no column named `z`") && e.contains("y, x"),
            "{e}"
        );
        let t = Table::from_reader("t.csv", "y,x\n2,1\n".as_bytes()).unwrap();
        assert!(
            t.binary("y")
                .unwrap_err()
                .to_string()
                .contains("line 2, column `y`: `2` is not 0 or 1")
        );
    }

    #[test]
    fn ragged_rows_missing_values_and_empty_files_are_errors() {
        let e = Table::from_reader("t.csv", "y,x\n0,1\n1\n".as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("t.csv: line 3"), "{e}");
        let t = Table::from_reader("t.csv", "y,x\n0,\n".as_bytes()).unwrap();
        assert!(
            t.numeric("x")
                .unwrap_err()
                .to_string()
                .contains("missing value")
        );
        assert!(matches!(
            Table::from_reader("t.csv", "y,x\n".as_bytes()),
            Err(TableError::Empty { .. })
        ));
        assert!(matches!(
            Table::from_reader("t.csv", "y,y\n1,2\n".as_bytes()),
            Err(TableError::DuplicateColumn { .. })
        ));
        let t = Table::from_reader("t.csv", "y\ninf\n".as_bytes()).unwrap();
        assert!(
            t.numeric("y")
                .unwrap_err()
                .to_string()
                .contains("not a finite number")
        );
    }
}
