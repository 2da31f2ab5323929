//! The CSV engine of `riskmerge risk prior|posterior`: constant memory, two threads (one
//! reads, parses and evaluates chunks of rows; the caller's thread formats and writes
//! them, in order).

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

use anyhow::{Context, Result, anyhow};
use riskmerge_numcsv::{ByteRecord, CsvError, NumericCsv};
use riskmerge_risk_assessment::RiskModel;

use super::{Job, usage};

/// Rows per chunk handed between the threads.
const CHUNK: usize = 2048;

/// Shortest round-trip text of a double, as Python's `repr` writes it (the style of
/// tests/vectors): plain from 1e-4 to below 1e16 (`2.0`, `0.5`), else `d.ddde±XX`;
/// `inf`, `-inf`, `nan` for non-finite values. Reads back exactly.
pub(crate) fn push_f64(s: &mut String, x: f64) {
    if !x.is_finite() {
        s.push_str(if x.is_nan() {
            "nan"
        } else if x > 0.0 {
            "inf"
        } else {
            "-inf"
        });
        return;
    }
    let a = x.abs();
    let mut buf = ryu::Buffer::new();
    // ryu writes 1e-5 <= |x| < 1e-4 plain; Python uses an exponent there.
    let text: std::borrow::Cow<'_, str> = if (1e-5..1e-4).contains(&a) {
        format!("{x:e}").into()
    } else {
        buf.format_finite(x).into()
    };
    match text.split_once('e') {
        None => s.push_str(&text),
        Some((mantissa, exp)) => {
            let exp: i32 = exp.parse().unwrap_or(0);
            let _ = write!(
                s,
                "{mantissa}e{}{:02}",
                if exp < 0 { '-' } else { '+' },
                exp.abs()
            );
        }
    }
}

/// Append one CSV field, quoted only when it must be.
fn push_field(out: &mut Vec<u8>, field: &[u8]) {
    if field
        .iter()
        .any(|&b| matches!(b, b',' | b'"' | b'\n' | b'\r'))
    {
        out.push(b'"');
        for &b in field {
            if b == b'"' {
                out.push(b'"');
            }
            out.push(b);
        }
        out.push(b'"');
    } else {
        out.extend_from_slice(field);
    }
}

/// A reader error as the CLI reports it: a read failure is an I/O error (exit 1), any
/// fault of the input's content a usage error (exit 2).
fn csv_error(e: CsvError) -> anyhow::Error {
    if e.is_io() {
        anyhow::Error::new(e)
    } else {
        usage(e.to_string())
    }
}

/// Rows read and evaluated, waiting to be written.
struct Chunk {
    records: Vec<ByteRecord>,
    results: Vec<f64>,
    len: usize,
}

impl Chunk {
    fn new(outputs: usize) -> Self {
        Self {
            records: vec![ByteRecord::new(); CHUNK],
            results: vec![0.0; CHUNK * outputs],
            len: 0,
        }
    }
}

/// Stream `input` to `output`: the header plus computed column names, then each row with
/// its computed values. Errors name the file, the 1-based line and the column.
pub(super) fn stream<R: Read + Send>(
    job: Job,
    model: &RiskModel,
    name: &str,
    input: R,
    mut output: impl Write,
) -> Result<()> {
    let rdr = NumericCsv::new(name, input, job.inputs()).map_err(csv_error)?;
    let header = rdr.header().clone();
    let columns = rdr.columns().to_vec();
    let mut out: Vec<u8> = Vec::with_capacity(256);
    for (i, h) in header.iter().enumerate() {
        if i > 0 {
            out.push(b',');
        }
        push_field(&mut out, h);
    }
    let mut renamed = Vec::new();
    for computed in job.outputs() {
        out.push(b',');
        if columns.iter().any(|c| c == computed) {
            renamed.push(format!("{computed}_computed"));
            out.extend_from_slice(format!("{computed}_computed").as_bytes());
        } else {
            out.extend_from_slice(computed.as_bytes());
        }
    }
    if !renamed.is_empty() {
        log::warn!(
            "{name}: the input already has columns of the computed names; kept them and wrote the computed ones as {}",
            renamed.join(", ")
        );
    }
    out.push(b'\n');
    output.write_all(&out)?;

    let (full_tx, full_rx) = sync_channel::<Result<Chunk>>(4);
    let (empty_tx, empty_rx) = sync_channel::<Chunk>(8);
    std::thread::scope(|s| {
        let producer = s.spawn(move || produce(job, model, name, rdr, &full_tx, &empty_rx));
        let written = consume(job, full_rx, &empty_tx, &mut output);
        let produced = producer
            .join()
            .map_err(|_| anyhow!("{name}: the reading thread panicked"));
        written.and(produced)
    })?;
    output.flush().context("writing output")?;
    Ok(())
}

fn produce<R: Read>(
    job: Job,
    model: &RiskModel,
    name: &str,
    mut rdr: NumericCsv<R>,
    full: &SyncSender<Result<Chunk>>,
    empty: &Receiver<Chunk>,
) {
    let n_out = job.outputs().len();
    let mut values = vec![0.0; job.inputs().len()];
    loop {
        let mut chunk = empty.try_recv().unwrap_or_else(|_| Chunk::new(n_out));
        chunk.len = 0;
        let mut failure = None;
        while chunk.len < CHUNK {
            let i = chunk.len;
            let line = match rdr.read_row(&mut chunk.records[i], &mut values) {
                Ok(Some(line)) => line,
                Ok(None) => break,
                Err(e) => {
                    failure = Some(csv_error(e));
                    break;
                }
            };
            let results = &mut chunk.results[i * n_out..(i + 1) * n_out];
            if let Err(e) = job.eval(model, &values, results) {
                failure = Some(usage(format!("{name}:{line}: {e}")));
                break;
            }
            chunk.len += 1;
        }
        let done = chunk.len < CHUNK;
        if chunk.len > 0 && full.send(Ok(chunk)).is_err() {
            return; // the writer stopped (e.g. broken pipe)
        }
        if let Some(e) = failure {
            let _ = full.send(Err(e));
            return;
        }
        if done {
            return;
        }
    }
}

fn consume(
    job: Job,
    full: Receiver<Result<Chunk>>,
    empty: &SyncSender<Chunk>,
    output: &mut impl Write,
) -> Result<()> {
    let n_out = job.outputs().len();
    let mut out: Vec<u8> = Vec::with_capacity(CHUNK * 160);
    let mut text = String::with_capacity(32);
    for msg in full {
        let chunk = msg?;
        out.clear();
        for r in 0..chunk.len {
            for (i, f) in chunk.records[r].iter().enumerate() {
                if i > 0 {
                    out.push(b',');
                }
                push_field(&mut out, f);
            }
            for x in &chunk.results[r * n_out..(r + 1) * n_out] {
                text.clear();
                push_f64(&mut text, *x);
                out.push(b',');
                out.extend_from_slice(text.as_bytes());
            }
            out.push(b'\n');
        }
        output.write_all(&out)?;
        let _ = empty.try_send(chunk);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::push_f64;

    #[test]
    fn floats_round_trip_in_python_repr_style() {
        for (x, want) in [
            (0.0, "0.0"),
            (2.0, "2.0"),
            (1.5e-5, "1.5e-05"),
            (0.0001, "0.0001"),
            (0.5, "0.5"),
            (5.336431414530571e-16, "5.336431414530571e-16"),
            (0.02819718858906618, "0.02819718858906618"),
            (1e16, "1e+16"),
            (9.50194187454596e-05, "9.50194187454596e-05"),
            (-1.5e-300, "-1.5e-300"),
            (12345.678, "12345.678"),
        ] {
            let mut s = String::new();
            push_f64(&mut s, x);
            assert_eq!(s, want);
            assert_eq!(s.parse::<f64>().ok(), Some(x));
        }
    }
}
