//! `riskmerge risk ...` end to end: columns, values against tests/vectors (the reference rows), errors with
//! column and line, exit code 2.

use std::path::PathBuf;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_riskmerge");
const VECTORS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/vectors/");

fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("riskmerge runs")
}

fn stdout(o: &Output) -> String {
    assert!(
        o.status.success(),
        "failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout.clone()).expect("utf-8 output")
}

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("riskmerge_cli_risk_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write temp file");
    p
}

/// Parse CSV text (no quoting in these files) into header + rows.
fn table(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows)
}

fn rel(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        ((a - b) / b).abs()
    }
}

fn check_against_reference(file: &str, args: &[&str], computed: &[&str]) {
    let path = format!("{VECTORS}{file}");
    let input = std::fs::read_to_string(&path).expect("tests/vectors");
    let mut all = args.to_vec();
    all.extend(["--input", &path]);
    let out = stdout(&run(&all));
    let (in_header, in_rows) = table(&input);
    let (header, rows) = table(&out);
    // Input columns as they are, then the computed ones, suffixed where the name exists.
    assert_eq!(header[..in_header.len()], in_header[..]);
    let names: Vec<String> = computed.iter().map(|c| format!("{c}_computed")).collect();
    assert_eq!(header[in_header.len()..], names[..], "{file}");
    assert_eq!(rows.len(), in_rows.len());
    for (r, (row, in_row)) in rows.iter().zip(&in_rows).enumerate() {
        assert_eq!(row[..in_row.len()], in_row[..], "row {r} carried through");
        for c in computed {
            let want: f64 = row[in_header.iter().position(|h| h == c).expect("ref column")]
                .parse()
                .expect("num");
            let got_at = header
                .iter()
                .position(|h| *h == format!("{c}_computed"))
                .expect("computed column");
            let got: f64 = row[got_at].parse().expect("num");
            assert!(
                rel(got, want) <= 1e-9,
                "{file} row {r} {c}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn posterior_lead_and_lag_match_the_vectors() {
    check_against_reference(
        "merge_lead.csv",
        &["risk", "posterior", "--side", "lead"],
        &["prior", "lik_risky", "lik_safe", "posterior"],
    );
    check_against_reference(
        "merge_lag.csv",
        &["risk", "posterior", "--side", "lag"],
        &["prior", "lik_risky", "lik_safe", "posterior"],
    );
}

#[test]
fn priors_match_the_vectors() {
    check_against_reference(
        "merge_lead.csv",
        &["risk", "prior", "--model", "merge-lead"],
        &["prior"],
    );
    check_against_reference(
        "merge_lag.csv",
        &["risk", "prior", "--model", "merge-lag"],
        &["prior"],
    );
    check_against_reference(
        "lc_t1.csv",
        &["risk", "prior", "--model", "lc-t1"],
        &["risk"],
    );
    check_against_reference(
        "lc_t2.csv",
        &["risk", "prior", "--model", "lc-t2"],
        &["risk"],
    );
}

#[test]
fn extra_columns_are_carried_and_names_are_plain_without_collision() {
    let p = temp(
        "extra.csv",
        "note,speed_lead,acce_lag,gap_lag,id\n\"a, quoted\",10.06627,-1.35169,7.43864,7\nb,0,0,0,8\n",
    );
    let out = stdout(&run(&[
        "risk",
        "prior",
        "--model",
        "lc-t2",
        "--input",
        p.to_str().expect("utf-8"),
    ]));
    let mut lines = out.lines();
    assert_eq!(
        lines.next(),
        Some("note,speed_lead,acce_lag,gap_lag,id,risk")
    );
    assert_eq!(
        lines.next(),
        Some("\"a, quoted\",10.06627,-1.35169,7.43864,7,0.5320886159807061")
    );
    // logistic(0.780909) by hand: 1 / (1 + e^−0.780909).
    let second = lines.next().expect("second row");
    let risk: f64 = second
        .rsplit(',')
        .next()
        .expect("risk")
        .parse()
        .expect("num");
    assert!(
        rel(risk, 1.0 / (1.0 + (-0.780909_f64).exp())) < 1e-15,
        "{second}"
    );
}

#[test]
fn config_overrides_change_the_result() {
    let p = temp("t2.csv", "speed_lead,acce_lag,gap_lag\n0,0,0\n");
    let cfg = temp(
        "cfg.yaml",
        "risk_assessment:\n  ros__parameters:\n    lane_change:\n      t2:\n        intercept: 0.0\n",
    );
    let out = stdout(&run(&[
        "risk",
        "prior",
        "--model",
        "lc-t2",
        "--input",
        p.to_str().expect("utf-8"),
        "--config",
        cfg.to_str().expect("utf-8"),
    ]));
    assert_eq!(out.lines().nth(1), Some("0,0,0,0.5"));
    let out = stdout(&run(&[
        "risk",
        "prior",
        "--model",
        "lc-t2",
        "--input",
        p.to_str().expect("utf-8"),
        "-p",
        "lane_change.t2.intercept:=0.0",
    ]));
    assert_eq!(out.lines().nth(1), Some("0,0,0,0.5"));
}

fn fails_with(args: &[&str], needles: &[&str]) {
    let o = run(args);
    assert_eq!(
        o.status.code(),
        Some(2),
        "stderr: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

#[test]
fn missing_column_names_it() {
    let p = temp("missing.csv", "speed_lead,acce_lag\n1,2\n");
    let s = p.to_str().expect("utf-8");
    fails_with(
        &["risk", "prior", "--model", "lc-t2", "--input", s],
        &["missing.csv:1:", "missing column `gap_lag`"],
    );
}

#[test]
fn bad_cells_name_column_and_line() {
    let p = temp(
        "bad.csv",
        "speed_lead,acce_lag,gap_lag\n1,2,3\n1,2,3\n1,x2,3\n",
    );
    let s = p.to_str().expect("utf-8");
    fails_with(
        &["risk", "prior", "--model", "lc-t2", "--input", s],
        &["bad.csv:4:", "column `acce_lag`", "`x2`"],
    );
    let p = temp(
        "nan.csv",
        "acce_merge,remaining_distance,speed_lead,acce_lead,gap_lead\n0,1,2,3,NaN\n",
    );
    let s = p.to_str().expect("utf-8");
    fails_with(
        &["risk", "posterior", "--side", "lead", "--input", s],
        &["nan.csv:2:", "column `gap_lead`", "not finite"],
    );
    let p = temp("empty.csv", "speed_lead,acce_lag,gap_lag\n1,,3\n");
    let s = p.to_str().expect("utf-8");
    fails_with(
        &["risk", "prior", "--model", "lc-t2", "--input", s],
        &["empty.csv:2:", "column `acce_lag`"],
    );
    let p = temp("short.csv", "speed_lead,acce_lag,gap_lag\n1,2,3\n1,2\n");
    let s = p.to_str().expect("utf-8");
    fails_with(
        &["risk", "prior", "--model", "lc-t2", "--input", s],
        &["short.csv:3:", "2 fields"],
    );
}

#[test]
fn bad_config_and_missing_file_exit_2() {
    let p = temp("ok.csv", "speed_lead,acce_lag,gap_lag\n1,2,3\n");
    let s = p.to_str().expect("utf-8");
    fails_with(
        &[
            "risk",
            "prior",
            "--model",
            "lc-t2",
            "--input",
            s,
            "-p",
            "lane_change.tau:=-2.0",
        ],
        &["lane_change.tau", "(0, inf)"],
    );
    let cfg = temp(
        "bad_cfg.yaml",
        "risk_assessment:\n  ros__parameters:\n    likelihood:\n      lead:\n        safe:\n          shape: -1.0\n",
    );
    fails_with(
        &[
            "risk",
            "prior",
            "--model",
            "lc-t2",
            "--input",
            s,
            "--config",
            cfg.to_str().expect("utf-8"),
        ],
        &["bad_cfg.yaml:6:", "likelihood.lead.safe.shape", "(0, inf)"],
    );
    fails_with(
        &[
            "risk",
            "prior",
            "--model",
            "lc-t2",
            "--input",
            "/nonexistent/x.csv",
        ],
        &["/nonexistent/x.csv"],
    );
}

#[test]
fn ttc_command() {
    let ttc = |d: &str, v: &str, a: &str| {
        stdout(&run(&[
            "risk",
            "ttc",
            "--gap",
            d,
            "--closing-speed",
            v,
            "--closing-accel",
            a,
        ]))
        .trim()
        .to_owned()
    };
    assert_eq!(ttc("10", "5", "0"), "2.0");
    assert_eq!(ttc("10", "-1", "0"), "inf");
    assert_eq!(ttc("4", "5", "-2"), "1.0");
    assert_eq!(ttc("-1", "5", "0"), "0.0");
    fails_with(
        &[
            "risk",
            "ttc",
            "--gap",
            "nan",
            "--closing-speed",
            "1",
            "--closing-accel",
            "0",
        ],
        &["--gap"],
    );
}

#[test]
fn errors_after_many_rows_keep_the_right_line() {
    // Rows cross several internal chunks; the bad cell is on file line 4501.
    let mut text = String::from("speed_lead,acce_lag,gap_lag\n");
    for i in 0..5000 {
        text.push_str(if i == 4499 { "1,2,oops\n" } else { "1,2,3\n" });
    }
    let p = temp("long.csv", &text);
    let s = p.to_str().expect("utf-8");
    fails_with(
        &["risk", "prior", "--model", "lc-t2", "--input", s],
        &["long.csv:4501:", "column `gap_lag`", "`oops`"],
    );
    let ok = temp("long_ok.csv", &text.replace("oops", "3"));
    let out = stdout(&run(&[
        "risk",
        "prior",
        "--model",
        "lc-t2",
        "--input",
        ok.to_str().expect("utf-8"),
    ]));
    assert_eq!(out.lines().count(), 5001);
    assert!(
        out.lines()
            .skip(1)
            .all(|l| l == out.lines().nth(1).unwrap_or_default())
    );
}

/// `--help` of `risk prior` / `risk posterior` lists the columns each model needs: a CSV with
/// exactly those columns is enough, and one without any of them is refused naming it.
#[test]
fn help_lists_the_columns_each_model_needs() {
    for (cmd, select) in [
        ("prior", vec!["--model", "merge-lead"]),
        ("prior", vec!["--model", "merge-lag"]),
        ("prior", vec!["--model", "lc-t1"]),
        ("prior", vec!["--model", "lc-t2"]),
        ("posterior", vec!["--side", "lead"]),
        ("posterior", vec!["--side", "lag"]),
    ] {
        let help = stdout(&run(&["risk", cmd, "--help"]));
        let label = if cmd == "prior" {
            select[1].to_owned()
        } else {
            select.join(" ")
        };
        let line = help
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{label}: needs ")))
            .unwrap_or_else(|| panic!("no columns line for {label} in:\n{help}"));
        let needs: Vec<&str> = line
            .split_once(": needs ")
            .and_then(|(_, rest)| rest.split_once("; adds"))
            .map(|(cols, _)| cols.split(", ").collect())
            .expect("`needs A, B; adds C`");
        assert!(!needs.is_empty(), "{line}");
        let row = vec!["1.5"; needs.len()].join(",");
        let f = temp(
            &format!("needs_{cmd}_{}.csv", select[1]),
            &format!("{}\n{row}\n", needs.join(",")),
        );
        let mut args = vec!["risk", cmd, "--input", f.to_str().unwrap()];
        args.extend(&select);
        stdout(&run(&args));
        // Without the last listed column: exit 2 naming it.
        let f = temp(
            &format!("missing_{cmd}_{}.csv", select[1]),
            &format!(
                "{}\n{}\n",
                needs[..needs.len() - 1].join(","),
                vec!["1.5"; needs.len() - 1].join(",")
            ),
        );
        let mut args = vec!["risk", cmd, "--input", f.to_str().unwrap()];
        args.extend(&select);
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{label}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needs[needs.len() - 1]), "{label}: {err}");
    }
}
