//! `riskmerge soak`: a handful of seeds writes soak.json, runs.csv and report.md; the
//! bytes do not depend on `--jobs`; the per-strategy figures of soak.json agree with the
//! rows of runs.csv (counted here independently); bad arguments exit 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_riskmerge");

fn temp_dir(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("riskmerge_cli_soak_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn soak(out: &Path, extra: &[&str]) -> Output {
    Command::new(BIN)
        .args(["soak", "--seeds", "4", "--first-seed", "30"])
        .arg("--out")
        .arg(out)
        .args(extra)
        .env("RUST_LOG", "warn")
        .output()
        .expect("riskmerge runs")
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn soak_outputs_are_consistent_and_independent_of_jobs() {
    let one = temp_dir("jobs1");
    let o = soak(&one, &["--jobs", "1", "--strategy", "all"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains("risk: ") && stderr.contains("AV collisions"),
        "{stderr}"
    );
    let two = temp_dir("jobs2");
    let o = soak(&two, &["--jobs", "2", "--strategy", "all"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["soak.json", "runs.csv", "report.md"] {
        assert_eq!(
            read(&one, f),
            read(&two, f),
            "{f} differs between --jobs 1 and 2"
        );
    }

    let csv = read(&one, "runs.csv");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 4 seeds × 3 strategies, seeds 30..34 in order, each seed's strategies together.
    assert_eq!(rows.len(), 12);
    let seeds: Vec<&str> = rows.iter().map(|r| r[col("seed")]).collect();
    assert_eq!(seeds[0..3], ["30", "30", "30"]);
    assert_eq!(seeds[11], "33");
    // Seed 30 → condition 30 mod 3 = 0 (uncongested); 31 → near-congested.
    assert_eq!(rows[0][col("condition")], "uncongested");
    assert_eq!(rows[3][col("condition")], "near-congested");
    // The same draws for every strategy of a seed; draws in their ranges.
    for r in &rows {
        let f = |c: &str| r[col(c)].parse::<f64>().expect("number");
        assert!((0.9..1.1).contains(&f("demand_factor")));
        assert!((0.25..0.75).contains(&f("yielding_share")));
        assert!((0.5..2.0).contains(&f("noise_scale")));
    }
    for k in 0..4 {
        for c in ["demand_factor", "yielding_share", "noise_scale"] {
            assert_eq!(rows[3 * k][col(c)], rows[3 * k + 1][col(c)]);
            assert_eq!(rows[3 * k][col(c)], rows[3 * k + 2][col(c)]);
        }
    }

    let json: serde_json::Value = serde_json::from_str(&read(&one, "soak.json")).expect("JSON");
    let strategies = json["strategies"].as_array().expect("strategies");
    assert_eq!(strategies.len(), 3);
    for s in strategies {
        let name = s["strategy"].as_str().expect("name");
        let mine: Vec<&Vec<&str>> = rows.iter().filter(|r| r[col("strategy")] == name).collect();
        let count = |c: &str| mine.iter().filter(|r| r[col(c)] == "true").count() as u64;
        assert_eq!(s["runs"], mine.len() as u64, "{name}");
        assert_eq!(s["completed"], count("completed"), "{name}");
        assert_eq!(s["av_collisions"], count("av_collision"), "{name}");
        assert_eq!(s["collisions"], count("collision"), "{name}");
        assert_eq!(s["off_road"], count("off_road"), "{name}");
        let timeouts = mine
            .iter()
            .filter(|r| r[col("outcome")] == "time_limit")
            .count();
        assert_eq!(s["timeouts"], timeouts as u64, "{name}");
        let cycles: Vec<u64> = mine
            .iter()
            .map(|r| r[col("fail_safe_cycles")].parse().expect("cycles"))
            .collect();
        assert_eq!(s["fail_safe_cycles"], cycles.iter().sum::<u64>(), "{name}");
        let fs_runs = cycles.iter().filter(|c| **c > 0).count() as u64;
        assert_eq!(s["fail_safe_runs"], fs_runs, "{name}");
        let late: Vec<u64> = mine
            .iter()
            .map(|r| {
                r[col("fail_safe_after_start_cycles")]
                    .parse()
                    .expect("cycles")
            })
            .collect();
        assert!(late.iter().zip(&cycles).all(|(l, c)| l <= c), "{name}");
        assert_eq!(
            s["fail_safe_cycles_after_start"],
            late.iter().sum::<u64>(),
            "{name}"
        );
        let tets: Vec<f64> = mine
            .iter()
            .map(|r| r[col("tet_s")].parse().expect("tet"))
            .collect();
        let max_tet = tets.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(s["max_tet_s"]["value"].as_f64(), Some(max_tet), "{name}");
        let margins: Vec<f64> = mine
            .iter()
            .filter_map(|r| r[col("min_lead_gap_margin_m")].parse().ok())
            .collect();
        if let Some(m) = margins.iter().copied().reduce(f64::min) {
            assert_eq!(
                s["min_lead_gap_margin_m"]["value"].as_f64(),
                Some(m),
                "{name}"
            );
        } else {
            assert!(s["min_lead_gap_margin_m"].is_null(), "{name}");
        }
    }
    // The gap strategies ran with calibrated critical gaps of the conditions of seeds 30..34.
    assert_eq!(json["calibrations"].as_array().map(Vec::len), Some(3));
    let report = read(&one, "report.md");
    assert!(
        report.contains("## risk") && report.contains("## gap85"),
        "{report}"
    );
}

#[test]
fn bad_arguments_exit_2() {
    let dir = temp_dir("bad");
    let o = soak(&dir, &["--jobs", "0"]);
    assert_eq!(o.status.code(), Some(2));
    let o = Command::new(BIN)
        .args(["soak", "--seeds", "0", "--out"])
        .arg(&dir)
        .output()
        .expect("riskmerge runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--seeds"));
}
