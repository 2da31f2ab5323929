//! The shipped parameter file, overrides and rejected values.

use super::*;
use crate::distribution::GapDistribution;

#[test]
fn shipped_defaults_are_the_method_values() {
    let c = RiskConfig::default();
    assert_eq!(c.merge.threshold, 0.5);
    assert_eq!(c.merge.tau, 2.0);
    assert_eq!(c.lane_change.tau, 3.0);
    assert_eq!(c.likelihood.delta_gap, 0.5);
    assert_eq!(
        c.merge.lead,
        MergeLeadModel {
            intercept: 1.349326,
            acce_merge: -0.443147,
            remaining_distance: 0.051307,
            speed_lead: -0.634264,
            acce_lead: -0.496883,
            gap_lead: -0.574225,
        }
    );
    assert_eq!(
        c.merge.lag,
        MergeLagModel {
            intercept: -1.375914,
            speed_merge: 0.357079,
            acce_merge: -4.083407,
            acce_lag: 4.716775,
            remaining_distance: 0.030880,
            speed_dif: 5.674505,
            gap_lag: -3.256164,
        }
    );
    let l = c.likelihood;
    assert_eq!(
        l.lead.risky,
        GapDistribution::Uniform {
            min: -4.997,
            max: 52.100
        }
    );
    assert_eq!(
        l.lead.safe,
        GapDistribution::Weibull {
            shape: 1.610,
            scale: 49.766
        }
    );
    assert_eq!(
        l.lag.risky,
        GapDistribution::Weibull {
            shape: 1.178,
            scale: 15.061
        }
    );
    assert_eq!(
        l.lag.safe,
        GapDistribution::Gamma {
            shape: 3.821,
            rate: 0.067
        }
    );
    assert_eq!(
        c.metrics.gipps,
        Gipps {
            tau: 0.9,
            b_av: 4.6,
            b_lead: 4.2
        }
    );
    assert_eq!(
        (c.metrics.merge_step, c.metrics.lane_change_step),
        (0.2, 0.02)
    );
}

fn over(args: &[&str]) -> Result<RiskConfig, ParamError> {
    let o: Vec<ParamOverride> = args
        .iter()
        .map(|a| ParamOverride::parse(a))
        .collect::<Result<_, _>>()?;
    RiskConfig::from_param_files::<&str>(&[], &o)
}

#[test]
fn overrides_apply_and_family_can_be_swapped() {
    let c = over(&[
        "merge.threshold:=0.3",
        "likelihood.lag.safe.family:=lognormal",
        "likelihood.lag.safe.mu:=3.5",
        "likelihood.lag.safe.sigma:=0.6",
    ])
    .expect("valid");
    assert_eq!(c.merge.threshold, 0.3);
    assert_eq!(
        c.likelihood.lag.safe,
        GapDistribution::Lognormal {
            mu: 3.5,
            sigma: 0.6
        }
    );
    assert_eq!(
        c.likelihood.lag.risky,
        RiskConfig::default().likelihood.lag.risky
    );
}

#[test]
fn out_of_range_values_are_rejected_with_key_and_origin() {
    let e = over(&["likelihood.lead.safe.shape:=0"])
        .expect_err("shape 0")
        .to_string();
    assert!(
        e.contains("`likelihood.lead.safe.shape`") && e.contains("(0, inf)") && e.contains("= 0"),
        "{e}"
    );
    assert!(
        e.starts_with("command line `-p likelihood.lead.safe.shape:=0`"),
        "{e}"
    );
    let e = over(&["merge.threshold:=1.2"])
        .expect_err("threshold")
        .to_string();
    assert!(
        e.contains("`merge.threshold`") && e.contains("[0, 1]") && e.contains("1.2"),
        "{e}"
    );
    // The lane change's acceptance threshold is the planner's
    // (`lane_change.risk_threshold`); the risk node has none.
    let e = over(&["lane_change.threshold:=0.4"])
        .expect_err("unknown")
        .to_string();
    assert!(e.contains("lane_change.threshold"), "{e}");
    let e = over(&["likelihood.lead.risky.max:=-6.0"])
        .expect_err("max < min")
        .to_string();
    assert!(e.contains("`likelihood.lead.risky.max`"), "{e}");
    let e = over(&["merge.lead.gap_lead:=.nan"])
        .expect_err("nan")
        .to_string();
    assert!(e.contains("`merge.lead.gap_lead`"), "{e}");
}

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("riskmerge_risk_cfg_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write");
    p
}

#[test]
fn file_errors_name_file_and_line() {
    let bad = temp(
        "bad.yaml",
        "risk_assessment:\n  ros__parameters:\n    merge:\n      treshold: 0.5\n",
    );
    let e = RiskConfig::from_param_files(&[&bad], &[])
        .expect_err("unknown")
        .to_string();
    assert!(
        e.starts_with(&format!(
            "{}:4: unknown parameter `merge.treshold`",
            bad.display()
        )),
        "{e}"
    );
    let range = temp(
        "range.yaml",
        "/**:\n  ros__parameters:\n    merge:\n      tau: -2.0\n",
    );
    let e = RiskConfig::from_param_files(&[&range], &[])
        .expect_err("range")
        .to_string();
    assert!(
        e.starts_with(&format!("{}:4: parameter `merge.tau`", range.display())),
        "{e}"
    );
    assert!(e.contains("allowed (0, inf)"), "{e}");
    let syntax = temp(
        "syntax.yaml",
        "risk_assessment:\n  ros__parameters:\n    merge: [1,\n",
    );
    let e = RiskConfig::from_param_files(&[&syntax], &[])
        .expect_err("syntax")
        .to_string();
    assert!(
        e.contains("syntax.yaml:") && e.contains("YAML syntax error"),
        "{e}"
    );
    let other = temp(
        "other.yaml",
        "planner:\n  ros__parameters:\n    merge:\n      tau: -2.0\n",
    );
    assert_eq!(
        RiskConfig::from_param_files(&[&other], &[]).expect("other node ignored"),
        RiskConfig::default()
    );
}

#[test]
fn writer_round_trips_the_defaults() {
    let c = RiskConfig::default();
    let text = riskmerge_params::to_param_yaml("risk_assessment", &c).expect("writable");
    assert_eq!(
        riskmerge_params::from_param_text::<RiskConfig>(&text, "written").expect("reads back"),
        c
    );
}

#[test]
fn ros_args_layer_over_the_defaults() {
    let f = temp(
        "ros.yaml",
        "/**:\n  ros__parameters:\n    merge:\n      threshold: 0.45\n",
    );
    let f = f.to_str().expect("utf-8");
    let (ros, rest) = RosArgs::parse([
        "--ros-args",
        "-r",
        "__ns:=/sim",
        "--params-file",
        f,
        "-p",
        "lane_change.tau:=2.5",
        "--",
    ])
    .expect("valid");
    assert!(rest.is_empty());
    let c = RiskConfig::from_ros_args(&ros).expect("valid");
    assert_eq!((c.merge.threshold, c.lane_change.tau), (0.45, 2.5));
    assert_eq!(c.merge.lead, RiskConfig::default().merge.lead);
    let (bad, _) = RosArgs::parse(["--ros-args", "-p", "merge.tau:=0.0"]).expect("valid");
    let e = RiskConfig::from_ros_args(&bad)
        .expect_err("range")
        .to_string();
    assert!(e.contains("`merge.tau`") && e.contains("(0, inf)"), "{e}");
}
