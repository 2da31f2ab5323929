//! `riskmerge fit`: JSON keys, closed-form figures, statuses, bad input (exit 2) and
//! `--write-config` files that load with `RiskConfig`.

use std::path::PathBuf;
use std::process::{Command, Output};

use riskmerge_risk_assessment::RiskConfig;
use serde_json::Value;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_riskmerge"))
}

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("riskmerge_cli_fit_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap()
}

fn json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// x = 0: 9 of 30 rows are 1; x = 1: 35 of 50. The MLE is the logit of each share.
fn binary_csv() -> String {
    let mut s = String::from("risk,x\n");
    for (n, k, x) in [(30, 9, 0), (50, 35, 1)] {
        for i in 0..n {
            s += &format!("{},{x}\n", u8::from(i < k));
        }
    }
    s
}

#[test]
fn logit_json_has_the_documented_keys_and_closed_form_values() {
    let f = temp("binary.csv", &binary_csv());
    let v = json(&run(&[
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "risk",
        "--terms",
        "x",
        "--format",
        "json",
    ]));
    for k in [
        "coefficients",
        "null_deviance",
        "residual_deviance",
        "df_null",
        "df_residual",
        "aic",
        "iterations",
        "status",
    ] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    assert_eq!(v["status"], "converged");
    let c = v["coefficients"].as_array().unwrap();
    assert_eq!(c[0]["term"], "(Intercept)");
    for k in ["term", "estimate", "std_error", "z", "p"] {
        assert!(c[1].get(k).is_some(), "coefficient key {k}");
    }
    let logit = |p: f64| (p / (1.0 - p)).ln();
    let b0 = c[0]["estimate"].as_f64().unwrap();
    let b1 = c[1]["estimate"].as_f64().unwrap();
    assert!((b0 - logit(0.3)).abs() < 1e-9 && (b1 - (logit(0.7) - logit(0.3))).abs() < 1e-9);
    let se0 = c[0]["std_error"].as_f64().unwrap();
    assert!((se0 - (1.0f64 / (30.0 * 0.3 * 0.7)).sqrt()).abs() < 1e-7);
    assert_eq!(
        (v["df_null"].as_u64(), v["df_residual"].as_u64()),
        (Some(79), Some(78))
    );
    let dev = v["residual_deviance"].as_f64().unwrap();
    assert!((v["aic"].as_f64().unwrap() - (dev + 4.0)).abs() < 1e-9);
}

#[test]
fn logit_holdout_reports_a_confusion_matrix() {
    let f = temp("binary_ho.csv", &binary_csv());
    let args = [
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "risk",
        "--terms",
        "x",
    ];
    let mut a = args.to_vec();
    a.extend(["--holdout", "0.2", "--seed", "3", "--format", "json"]);
    let v = json(&run(&a));
    let h = &v["holdout"];
    assert_eq!(h["n_test"], 16); // round(0.2·36) + round(0.2·44) = 7 + 9
    let c = &h["confusion"];
    let total: u64 = ["tn", "fp", "fn", "tp"]
        .iter()
        .map(|k| c[k].as_u64().unwrap())
        .sum();
    assert_eq!(total, 16);
    let mut t = args.to_vec();
    t.extend(["--holdout", "0.2"]);
    let text = String::from_utf8(run(&t).stdout).unwrap();
    assert!(
        text.contains("Confusion matrix") && text.contains("FN rate"),
        "{text}"
    );
}

#[test]
fn separation_is_a_status_with_exit_zero() {
    let f = temp("sep.csv", "y,x\n0,1\n0,2\n0,3\n1,4\n1,5\n1,6\n");
    let v = json(&run(&[
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "y",
        "--terms",
        "x",
        "--format",
        "json",
    ]));
    assert_eq!(v["status"], "complete_separation");
    assert!(v["coefficients"].is_null() && v["aic"].is_null());
    // ... and no config can be written from it.
    let out_cfg =
        std::env::temp_dir().join(format!("riskmerge_cli_fit_sep_{}.yaml", std::process::id()));
    let f2 = temp(
        "sep2.csv",
        "y,Speed_LC_veh,Speed_front,Speed_lead\n0,1,0,3\n0,2,1,1\n0,3,0,2\n1,4,1,1\n1,5,0,3\n1,6,1,2\n",
    );
    let out = run(&[
        "fit",
        "logit",
        "--input",
        f2.to_str().unwrap(),
        "--response",
        "y",
        "--terms",
        "Speed_LC_veh,Speed_front,Speed_lead",
        "--write-config",
        out_cfg.to_str().unwrap(),
        "--model",
        "lc-t1",
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out_cfg.exists());
}

#[test]
fn bad_input_names_line_and_column_with_exit_2() {
    let f = temp("bad.csv", "y,x\n0,1\n1,abc\n");
    let out = run(&[
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "y",
        "--terms",
        "x",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("line 3, column `x`: `abc` is not a number"),
        "{err}"
    );

    let f = temp("bad_y.csv", "y,x\n0,1\n2,2\n1,3\n");
    let out = run(&[
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "y",
        "--terms",
        "x",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 3, column `y`: `2` is not 0 or 1"));

    let f = temp("good.csv", "y,x\n0,1\n1,2\n0,3\n1,4\n");
    let out = run(&[
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "y",
        "--terms",
        "nope",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no column named `nope`"));

    let out = run(&["fit", "gaps", "--input", "/nonexistent/gaps.csv"]);
    assert_eq!(out.status.code(), Some(2));

    let f = temp("gaps_bad.csv", "side,gap,risk_status\nlead,3,0\nleft,4,1\n");
    let out = run(&["fit", "gaps", "--input", f.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 3, column `side`"));

    // The simulation's options on a table read from a file would do nothing: refused.
    let f = temp("gaps_ok.csv", "side,gap,risk_status\nlead,3,0\nlag,4,1\n");
    for opt in [
        ["--hours", "2"],
        ["--seed", "3"],
        ["--conditions", "congested"],
    ] {
        let out = run(&[
            "fit",
            "gaps",
            "--input",
            f.to_str().unwrap(),
            opt[0],
            opt[1],
        ]);
        assert_eq!(out.status.code(), Some(2), "{opt:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!("{} applies to --simulate only", opt[0])),
            "{err}"
        );
    }
}

#[test]
fn write_config_replaces_the_model_and_loads_with_risk_config() {
    let mut csv = String::from("risk,Speed_LC_veh,Speed_front,Speed_lead\n");
    // Deterministic, overlapping classes.
    for i in 0..120u32 {
        let a = f64::from(i % 7) * 0.9;
        let b = f64::from((i * 5) % 11) * 0.4;
        let c = f64::from((i * 3) % 13) * 0.3;
        let y = u8::from((a - b + 0.5 * c + f64::from(i % 3)) > 3.0);
        csv += &format!("{y},{a},{b},{c}\n");
    }
    let f = temp("lc.csv", &csv);
    let cfg =
        std::env::temp_dir().join(format!("riskmerge_cli_fit_lc_{}.yaml", std::process::id()));
    let out = run(&[
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "risk",
        "--terms",
        "Speed_LC_veh,Speed_front,Speed_lead",
        "--write-config",
        cfg.to_str().unwrap(),
        "--model",
        "lc-t1",
        "--format",
        "json",
    ]);
    let v = json(&out);
    assert_eq!(v["status"], "converged");
    let loaded = RiskConfig::from_param_files(&[&cfg], &[]).unwrap();
    let c = v["coefficients"].as_array().unwrap();
    let est = |i: usize| c[i]["estimate"].as_f64().unwrap();
    let t1 = &loaded.lane_change.t1;
    assert_eq!(
        [t1.intercept, t1.speed_lc_veh, t1.speed_front, t1.speed_lead],
        [est(0), est(1), est(2), est(3)]
    );
    // Everything else is the shipped default.
    let d = RiskConfig::default();
    assert_eq!(
        (loaded.merge, loaded.likelihood, loaded.lane_change.t2),
        (d.merge, d.likelihood, d.lane_change.t2)
    );

    // Terms that are not the model's inputs are refused before fitting.
    let out = run(&[
        "fit",
        "logit",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "risk",
        "--terms",
        "Speed_LC_veh,Speed_front",
        "--write-config",
        cfg.to_str().unwrap(),
        "--model",
        "lc-t1",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("speed_front,speed_lc_veh,speed_lead"));
}

#[test]
fn gaps_fits_four_types_and_writes_their_distributions() {
    let mut csv = String::from("side,gap,risk_status,time\n");
    for i in 0..40u32 {
        let u = (f64::from(i) + 0.5) / 40.0;
        // Quantiles of known shapes: exponential-like for lag/1, spread for the others.
        csv += &format!("lead,{},0,{i}\n", 5.0 + 60.0 * u * u);
        csv += &format!("lead,{},1,{i}\n", -4.0 + 50.0 * u);
        csv += &format!("lag,{},0,{i}\n", 10.0 + 80.0 * u.sqrt());
        csv += &format!("lag,{},1,{i}\n", -12.0 * (1.0 - u).ln() + 0.1);
    }
    let f = temp("gaps.csv", &csv);
    let cfg = std::env::temp_dir().join(format!(
        "riskmerge_cli_fit_gaps_{}.yaml",
        std::process::id()
    ));
    let v = json(&run(&[
        "fit",
        "gaps",
        "--input",
        f.to_str().unwrap(),
        "--format",
        "json",
        "--write-config",
        cfg.to_str().unwrap(),
    ]));
    let types = v["types"].as_array().unwrap();
    assert_eq!(types.len(), 4);
    assert!(
        types
            .iter()
            .all(|t| t["n"] == 40 && t["fits"].as_array().unwrap().len() == 5)
    );
    // lead/1 has negative gaps: the positive families do not apply.
    let lead1 = &types[1]["fits"].as_array().unwrap();
    assert_eq!(
        lead1
            .iter()
            .filter(|f| f["status"] == "not_applicable")
            .count(),
        3
    );
    let loaded = RiskConfig::from_param_files(&[&cfg], &[]).unwrap();
    let lead_risky = serde_json::to_value(loaded.likelihood.lead.risky).unwrap();
    assert_eq!(lead_risky["family"], types[1]["best"]["family"]);
    let text =
        String::from_utf8(run(&["fit", "gaps", "--input", f.to_str().unwrap()]).stdout).unwrap();
    assert!(
        text.contains("Table 3.3:  weibull (shape 1.610, scale 49.766)"),
        "{text}"
    );
}

#[test]
fn glmm_reports_lme4_figures() {
    let mut csv = String::from("conflict,Gap_lag,VehicleID\n");
    for g in 0..12u32 {
        let shift = f64::from(g % 4) - 1.5;
        for j in 0..15u32 {
            let gap = f64::from((j * 7 + g) % 15) * 0.5;
            let y = u8::from(1.5 * shift - gap + 3.0 + f64::from((j * 3 + g) % 5) * 0.6 > 1.5);
            csv += &format!("{y},{gap},veh{g}\n");
        }
    }
    let f = temp("glmm.csv", &csv);
    let v = json(&run(&[
        "fit",
        "glmm",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "conflict",
        "--terms",
        "Gap_lag",
        "--group",
        "VehicleID",
        "--format",
        "json",
    ]));
    assert_eq!(
        (
            v["n_obs"].as_u64(),
            v["n_groups"].as_u64(),
            v["df_resid"].as_u64()
        ),
        (Some(180), Some(12), Some(177))
    );
    // The groups' intercepts differ strongly by construction: an interior maximum.
    assert_eq!(v["status"], "converged");
    let ll = v["log_lik"].as_f64().unwrap();
    assert!((v["aic"].as_f64().unwrap() - (-2.0 * ll + 6.0)).abs() < 1e-9);
    assert!((v["bic"].as_f64().unwrap() - (-2.0 * ll + 3.0 * 180f64.ln())).abs() < 1e-9);
    let var = v["random_intercept_variance"].as_f64().unwrap();
    let sd = v["random_intercept_sd"].as_f64().unwrap();
    assert!(var > 1.0 && (sd * sd - var).abs() < 1e-12);
    assert_eq!(v["fixed_effects"][1]["term"], "Gap_lag");
    assert!(v["fixed_effects"][1]["estimate"].as_f64().unwrap() < 0.0);
    let out = run(&[
        "fit",
        "glmm",
        "--input",
        f.to_str().unwrap(),
        "--response",
        "conflict",
        "--terms",
        "Gap_lag",
        "--group",
        "nope",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn gaps_from_the_simulator_are_recorded_saved_and_fitted() {
    let saved = std::env::temp_dir().join(format!(
        "riskmerge_cli_fit_simgaps_{}.csv",
        std::process::id()
    ));
    let out = run(&[
        "fit",
        "gaps",
        "--simulate",
        "--hours",
        "0.02",
        "--conditions",
        "near-congested",
        "--seed",
        "4",
        "--save-gaps",
        saved.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let v = json(&out);
    assert_eq!(v["source"]["simulated"][0]["condition"], "near-congested");
    assert!((v["source"]["simulated"][0]["hours"].as_f64().unwrap() - 0.02).abs() < 1e-6);
    let n: u64 = v["types"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["n"].as_u64().unwrap())
        .sum();
    assert!(n > 100, "only {n} gaps in 72 s of near-congested traffic");
    // The saved table is valid input and gives the same fits.
    let text = std::fs::read_to_string(&saved).unwrap();
    assert!(text.starts_with("side,gap,risk_status,condition\n"));
    assert_eq!(text.lines().count() as u64, n + 1);
    let again = json(&run(&[
        "fit",
        "gaps",
        "--input",
        saved.to_str().unwrap(),
        "--format",
        "json",
    ]));
    assert_eq!(again["types"], v["types"]);
    // --simulate and --input exclude each other.
    let out = run(&[
        "fit",
        "gaps",
        "--simulate",
        "--input",
        saved.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
}
