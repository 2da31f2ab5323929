//! `riskmerge gaps` and `riskmerge run`, the in-process counterparts of a DDS run:
//! - the gaps file holds exactly the critical gaps of the committed merge experiment
//!   (`docs/experiments/merge/summary.json`, `calibrations`) for its condition;
//! - `riskmerge run` prints the one-line summary whose `run` is the same run's row of
//!   `riskmerge experiment`'s `summary.json`;
//! - bad options exit 2 and name the option.

use std::path::PathBuf;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_riskmerge");

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("riskmerge_cli_run_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn riskmerge(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().expect("runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// `key: value` lines of a YAML file, by their indentation path (`a.b.c`).
fn yaml_leaves(yaml: &str) -> Vec<(String, String)> {
    let mut path: Vec<(usize, String)> = Vec::new();
    let mut out = Vec::new();
    for line in yaml.lines() {
        let body = line.trim_start();
        if body.is_empty() || body.starts_with('#') {
            continue;
        }
        let indent = line.len() - body.len();
        let (k, v) = body.split_once(':').expect("key: value");
        path.retain(|(i, _)| *i < indent);
        let v = v.trim();
        if v.is_empty() {
            path.push((indent, k.to_string()));
        } else {
            let mut full: Vec<&str> = path.iter().map(|(_, p)| p.as_str()).collect();
            full.push(k);
            out.push((full.join("."), v.to_string()));
        }
    }
    out
}

#[test]
fn gaps_file_holds_the_experiments_critical_gaps() {
    let dir = temp_dir("gaps");
    let file = dir.join("gaps.param.yaml");
    let o = riskmerge(&[
        "gaps",
        "--condition",
        "congested",
        "--params-out",
        file.to_str().expect("utf-8 path"),
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let yaml = std::fs::read_to_string(&file).expect("written");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/docs/experiments/merge/summary.json"
        ))
        .expect("committed summary"),
    )
    .expect("json");
    let cal = summary["calibrations"]
        .as_array()
        .expect("calibrations")
        .iter()
        .find(|c| c["condition"] == "congested")
        .expect("congested pass");
    let leaves = yaml_leaves(&yaml);
    assert_eq!(leaves.len(), 4, "{yaml}");
    for (key, value) in leaves {
        let rest = key
            .strip_prefix("/**/planner.ros__parameters.merge.critical_gaps.")
            .unwrap_or_else(|| panic!("unexpected key {key}"));
        let (gap, side) = rest.split_once('.').expect("gapNN.side");
        let want = cal["gaps"][gap][side].as_f64().expect("number");
        let got: f64 = value.parse().expect("double");
        assert_eq!(got.to_bits(), want.to_bits(), "{key}: {value} vs {want}");
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn run_prints_the_experiments_row_of_the_same_run() {
    let dir = temp_dir("run");
    let short = ["--warm-up", "20", "--duration", "30"];
    let mut args = vec![
        "run",
        "--scenario",
        "merge",
        "--condition",
        "uncongested",
        "--strategy",
        "risk",
        "--seed",
        "2",
    ];
    args.extend(short);
    let o = riskmerge(&args);
    assert!(o.status.success(), "{}", text(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 1, "{stdout}");
    let one: serde_json::Value = serde_json::from_str(lines[0]).expect("json line");
    assert_eq!(one["backend"], "builtin");
    assert_eq!(one["run"]["seed"], 2);
    assert!(one["steps"].as_u64().expect("steps") > 100, "{one}");
    // The same run through the experiment harness (no warm-up option there: compare the
    // default-length run instead).
    let o = riskmerge(&[
        "run",
        "--scenario",
        "merge",
        "--condition",
        "uncongested",
        "--strategy",
        "risk",
        "--seed",
        "2",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let full: serde_json::Value =
        serde_json::from_str(String::from_utf8_lossy(&o.stdout).trim()).expect("json");
    let out = dir.join("exp");
    let e = riskmerge(&[
        "experiment",
        "--scenario",
        "merge",
        "--condition",
        "uncongested",
        "--strategy",
        "risk",
        "--seeds",
        "1",
        "--first-seed",
        "2",
        "--jobs",
        "1",
        "--summary-only",
        "--out",
        out.to_str().expect("utf-8 path"),
    ]);
    assert!(e.status.success(), "{}", text(&e));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    assert_eq!(full["run"], summary["runs"][0]);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn bad_options_exit_2_naming_them() {
    for (args, needle) in [
        (
            vec!["run", "--scenario", "lane-change", "--strategy", "gap50"],
            "--strategy",
        ),
        (
            vec!["run", "--scenario", "merge", "--condition", "all"],
            "--condition",
        ),
        (
            vec![
                "run",
                "--scenario",
                "lane-change",
                "--condition",
                "congested",
            ],
            "--condition",
        ),
        (
            vec!["run", "--scenario", "merge", "--duration", "0"],
            "--duration",
        ),
        (
            vec!["gaps", "--condition", "all", "--params-out", "/tmp/never"],
            "--condition",
        ),
    ] {
        let o = riskmerge(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", text(&o));
        assert!(text(&o).contains(needle), "{args:?}: {}", text(&o));
    }
}
