//! `riskmerge experiment --risk-config FILE`: the file reaches the risk stage of every run
//! (prior intercepts of 60 make every seen side's conflict probability ~1, so the AV waits
//! until no vehicle is in range; the risk node's `merge.threshold` is the one threshold the
//! planner's risk rule applies, carried in each `MergeRisk`), and a
//! malformed file exits 2 naming the file and the key.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_riskmerge");

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "riskmerge_cli_experiment_{}_{name}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn experiment(out: &Path, extra: &[&str]) -> Output {
    Command::new(BIN)
        .args([
            "experiment",
            "--scenario",
            "merge",
            "--condition",
            "uncongested",
        ])
        .args([
            "--strategy",
            "risk",
            "--seeds",
            "1",
            "--jobs",
            "1",
            "--summary-only",
        ])
        .arg("--out")
        .arg(out)
        .args(extra)
        .env("RUST_LOG", "warn")
        .output()
        .expect("riskmerge runs")
}

fn summary(dir: &Path) -> (String, Vec<bool>) {
    let text = std::fs::read_to_string(dir.join("summary.json")).expect("summary.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("summary is JSON");
    let flags = v["runs"]
        .as_array()
        .expect("runs array")
        .iter()
        .map(|r| r["completed"].as_bool().expect("completed flag"))
        .collect();
    (text, flags)
}

#[test]
fn risk_config_file_changes_the_merge_decision() {
    let base = temp_dir("default");
    let o = experiment(&base, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (default_text, default_done) = summary(&base);
    assert!(!default_done.is_empty(), "no run in {default_text}");
    assert!(
        default_done.iter().all(|b| *b),
        "with the shipped threshold the uncongested merge completes: {default_text}"
    );

    let strict = temp_dir("strict");
    let file = strict.join("strict.param.yaml");
    std::fs::write(
        &file,
        "risk_assessment:\n  ros__parameters:\n    merge:\n      lead:\n        intercept: 60.0\n      lag:\n        intercept: 60.0\n",
    )
    .expect("write param file");
    let out = strict.join("out");
    let o = experiment(&out, &["--risk-config", file.to_str().expect("utf-8 path")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (strict_text, strict_done) = summary(&out);
    assert_ne!(default_text, strict_text);
    assert!(!strict_done.is_empty(), "no run in {strict_text}");
    // With prior log-odds of 60 every side with a vehicle has a posterior of ~1, so the AV
    // can merge only once neither side has a vehicle in radar range: much later, never
    // sooner, than with the shipped coefficients.
    let durations = |text: &str| -> Vec<Option<f64>> {
        let v: serde_json::Value = serde_json::from_str(text).expect("JSON");
        v["runs"]
            .as_array()
            .expect("runs array")
            .iter()
            .map(|r| r["duration_s"].as_f64())
            .collect()
    };
    let (d0, d1) = (durations(&default_text), durations(&strict_text));
    for (a, b) in d0.iter().zip(&d1) {
        let a = a.expect("the shipped configuration merges");
        assert!(b.is_none_or(|b| b > a + 5.0), "strict {b:?} vs default {a}");
    }
    let strict_json: serde_json::Value = serde_json::from_str(&strict_text).expect("JSON");
    for r in strict_json["runs"].as_array().expect("runs array") {
        assert_eq!(r["collisions"], 0, "waiting is not colliding: {r}");
    }

    // The risk node's threshold is the one the planner applies: at 0 no posterior is below it.
    let zero = temp_dir("zero");
    let file = zero.join("zero.param.yaml");
    std::fs::write(
        &file,
        "risk_assessment:\n  ros__parameters:\n    merge:\n      threshold: 0.0\n",
    )
    .expect("write param file");
    let out = zero.join("out");
    let o = experiment(&out, &["--risk-config", file.to_str().expect("utf-8 path")]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (zero_text, zero_done) = summary(&out);
    assert!(
        !zero_done.is_empty() && zero_done.iter().all(|b| !*b),
        "threshold 0: never safe, never merged: {zero_text}"
    );
}

#[test]
fn malformed_risk_config_exits_2_naming_file_and_key() {
    let dir = temp_dir("bad");
    let file = dir.join("bad.param.yaml");
    std::fs::write(
        &file,
        "risk_assessment:\n  ros__parameters:\n    merge:\n      threshold: 1.5\n",
    )
    .expect("write param file");
    let o = experiment(
        &dir.join("out"),
        &["--risk-config", file.to_str().expect("utf-8 path")],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("bad.param.yaml"), "{err}");
    assert!(err.contains("threshold"), "{err}");
    assert!(!dir.join("out").join("summary.json").exists());

    let unknown = dir.join("unknown.param.yaml");
    std::fs::write(
        &unknown,
        "risk_assessment:\n  ros__parameters:\n    merge:\n      treshold: 0.5\n",
    )
    .expect("write param file");
    let o = experiment(
        &dir.join("out2"),
        &["--risk-config", unknown.to_str().expect("utf-8 path")],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("treshold"), "{err}");
}
