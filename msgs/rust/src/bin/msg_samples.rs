//! `riskmerge-msg-samples`: prints, as JSON lines, for every generated message type and a few
//! sample values: type name, DDS name, RIHS01 hash, ros2msg schema text, the sample as JSON
//! and its CDR bytes in hex. `tests/python/test_msgs.py` rebuilds each value with PyPI
//! `rosbags` from the JSON and compares hashes and bytes.
//!
//! Usage: `riskmerge-msg-samples [--test-types] [--seeds K1,K2,...]` (default seeds 1,2);
//! `--test-types` prints the test-only types of `msgs/rust/testdata` instead.

use std::io::Write;

use riskmerge_msgs::samples::Sample;
use riskmerge_msgs::{RosMessage, TypeVisitor, from_cdr, to_cdr, visit_all_types};

struct Printer {
    seeds: Vec<u32>,
    lines: Vec<String>,
    errors: Vec<String>,
}

impl TypeVisitor for Printer {
    fn visit<T: RosMessage + Sample>(&mut self) {
        for &k in &self.seeds {
            let value = T::sample(k);
            let cdr = to_cdr(&value);
            match from_cdr::<T>(&cdr) {
                Ok(back) if back == value => {}
                Ok(_) => self
                    .errors
                    .push(format!("{}: decoded value differs", T::TYPE_NAME)),
                Err(e) => self.errors.push(e.to_string()),
            }
            let sample = match serde_json::to_value(&value) {
                Ok(v) => v,
                Err(e) => {
                    self.errors.push(format!("{}: JSON: {e}", T::TYPE_NAME));
                    continue;
                }
            };
            let hex: String = cdr.iter().map(|b| format!("{b:02x}")).collect();
            let line = serde_json::json!({
                "type_name": T::TYPE_NAME,
                "dds_type_name": T::DDS_TYPE_NAME,
                "type_hash": T::TYPE_HASH,
                "schema_text": T::SCHEMA_TEXT,
                "seed": k,
                "sample": sample,
                "cdr_hex": hex,
            });
            self.lines.push(line.to_string());
        }
    }
}

struct Args {
    seeds: Vec<u32>,
    test_types: bool,
}

fn parse_args(args: &[String]) -> Result<Args, String> {
    let usage = "usage: riskmerge-msg-samples [--test-types] [--seeds K1,K2,...]";
    let mut parsed = Args {
        seeds: vec![1, 2],
        test_types: false,
    };
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--test-types" => parsed.test_types = true,
            "--seeds" => {
                let list = it.next().ok_or(usage)?;
                parsed.seeds = list
                    .split(',')
                    .map(|s| {
                        s.trim()
                            .parse::<u32>()
                            .map_err(|e| format!("--seeds: `{s}`: {e}"))
                    })
                    .collect::<Result<_, _>>()?;
            }
            _ => return Err(usage.to_string()),
        }
    }
    Ok(parsed)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args = match parse_args(&args) {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    let mut printer = Printer {
        seeds: args.seeds,
        lines: Vec::new(),
        errors: Vec::new(),
    };
    if args.test_types {
        riskmerge_msgs::test_types::visit_all_types(&mut printer);
    } else {
        visit_all_types(&mut printer);
    }
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for line in &printer.lines {
        if writeln!(out, "{line}").is_err() {
            std::process::exit(1);
        }
    }
    for e in &printer.errors {
        eprintln!("error: {e}");
    }
    if !printer.errors.is_empty() {
        std::process::exit(1);
    }
}
