//! Typed configs end to end: files + overrides -> struct, errors, validation, writer.

use riskmerge_params::{
    Checker, NodeConfig, Origin, ParamError, ParamFile, ParamOverride, Range, from_params,
    load_node_config, to_param_yaml,
};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Cfg {
    rate: i64,
    mode: Mode,
    lead: Lead,
    dist: Dist,
    weights: Vec<f64>,
    label: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Mode {
    Fast,
    Careful,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Lead {
    intercept: f64,
    threshold: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "family", rename_all = "snake_case", deny_unknown_fields)]
enum Dist {
    Weibull { shape: f64, scale: f64 },
    Gamma { shape: f64, rate: f64 },
}

impl NodeConfig for Cfg {
    const NODE_NAME: &'static str = "demo";
    fn validate(&self, c: &mut Checker) {
        c.group("lead", |c| {
            c.range("threshold", self.lead.threshold, Range::unit())
        });
        c.group("dist", |c| {
            let shape = match self.dist {
                Dist::Weibull { shape, .. } | Dist::Gamma { shape, .. } => shape,
            };
            c.range("shape", shape, Range::positive());
        });
    }
}

const DEFAULTS: &str = "\
demo:
  ros__parameters:
    rate: 10            # Hz
    mode: fast
    lead:
      intercept: 1.349326
      threshold: 0.5    # probability
    dist:
      family: weibull
      shape: 1.61
      scale: 49.766
    weights: [1.0, 2.5]
";

fn load(text: &str) -> Result<Cfg, ParamError> {
    let f = ParamFile::parse(text, "demo.yaml")?;
    from_params(&f.params_for("/demo"))
}

fn cfg() -> Cfg {
    load(DEFAULTS).expect("defaults are valid")
}

#[test]
fn deserializes_nested_groups_enums_and_lists() {
    let c = cfg();
    assert_eq!(c.rate, 10);
    assert_eq!(c.mode, Mode::Fast);
    assert_eq!(
        c.lead,
        Lead {
            intercept: 1.349326,
            threshold: 0.5
        }
    );
    assert_eq!(
        c.dist,
        Dist::Weibull {
            shape: 1.61,
            scale: 49.766
        }
    );
    assert_eq!(c.weights, [1.0, 2.5]);
    assert_eq!(c.label, None);
}

#[test]
fn integers_are_accepted_for_doubles_but_not_reverse() {
    let c = load(&DEFAULTS.replace("threshold: 0.5", "threshold: 1")).expect("1 is a fine double");
    assert_eq!(c.lead.threshold, 1.0);
    let e = load(&DEFAULTS.replace("rate: 10", "rate: 10.5")).expect_err("not an integer");
    let msg = e.to_string();
    assert!(msg.starts_with("demo.yaml:3: parameter `rate`"), "{msg}");
    assert!(msg.contains("floating point"), "{msg}");
}

#[test]
fn unknown_key_names_key_file_and_line() {
    let e = load(&DEFAULTS.replace(
        "      threshold: 0.5",
        "      threshold: 0.5\n      treshold: 0.4",
    ))
    .expect_err("unknown key");
    let msg = e.to_string();
    assert!(
        msg.starts_with("demo.yaml:8: unknown parameter `lead.treshold` for node `demo`"),
        "{msg}"
    );
    assert!(msg.contains("`threshold`"), "{msg}");
    let e = load(&DEFAULTS.replace("    rate: 10", "    extra:\n      deep: 1\n    rate: 10"))
        .expect_err("unknown group");
    assert!(e.to_string().contains("unknown parameter `extra`"), "{e}");
}

#[test]
fn unknown_key_inside_tagged_group() {
    let e = load(&DEFAULTS.replace("scale: 49.766", "scale: 49.766\n      rate: 2.0"))
        .expect_err("unknown");
    let msg = e.to_string();
    assert!(msg.contains("`dist.rate`"), "{msg}");
    assert!(msg.starts_with("demo.yaml:12:"), "{msg}");
}

#[test]
fn missing_key_is_named() {
    let e = load(&DEFAULTS.replace("      intercept: 1.349326\n", "")).expect_err("missing");
    let msg = e.to_string();
    assert!(
        msg.contains("parameter `lead.intercept` of node `demo` is not set"),
        "{msg}"
    );
    assert!(msg.contains("demo.yaml:6"), "{msg}");
}

#[test]
fn wrong_type_and_bad_enum() {
    let e = load(&DEFAULTS.replace("intercept: 1.349326", "intercept: \"x\"")).expect_err("type");
    assert!(
        e.to_string()
            .starts_with("demo.yaml:6: parameter `lead.intercept`"),
        "{e}"
    );
    let e = load(&DEFAULTS.replace("mode: fast", "mode: quick")).expect_err("variant");
    assert!(
        e.to_string().starts_with("demo.yaml:4: parameter `mode`"),
        "{e}"
    );
    assert!(e.to_string().contains("quick"), "{e}");
    let e = load(&DEFAULTS.replace("family: weibull", "family: cauchy")).expect_err("family");
    assert!(
        e.to_string()
            .starts_with("demo.yaml:9: parameter `dist.family`"),
        "{e}"
    );
    assert!(e.to_string().contains("cauchy"), "{e}");
}

#[test]
fn range_errors_give_key_range_value_and_origin() {
    let e = load(&DEFAULTS.replace("threshold: 0.5", "threshold: 1.5")).expect_err("range");
    assert_eq!(
        e.to_string(),
        "demo.yaml:7: parameter `lead.threshold` of node `demo` = 1.5 is out of range: allowed [0, 1]"
    );
    let e = load(&DEFAULTS.replace("shape: 1.61", "shape: 0.0")).expect_err("range");
    assert_eq!(
        e.to_string(),
        "demo.yaml:10: parameter `dist.shape` of node `demo` = 0 is out of range: allowed (0, inf)"
    );
}

#[test]
fn a_value_that_is_also_a_group_is_an_error() {
    let f = ParamFile::parse(DEFAULTS, "demo.yaml").expect("valid");
    let mut set = f.params_for("/demo");
    set.insert(
        "lead",
        riskmerge_params::ParamValue::Double(1.0),
        Origin::CommandLine("lead:=1.0".into()),
    );
    let e = from_params::<Cfg>(&set).expect_err("conflict");
    assert!(e.to_string().contains("`lead`"), "{e}");
}

fn temp(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("riskmerge_params_cfg_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write temp file");
    p
}

#[test]
fn layers_files_and_overrides() {
    let user = temp(
        "user.yaml",
        "/**:\n  ros__parameters:\n    dist:\n      family: gamma\n      shape: 3.821\n      rate: 0.067\nother:\n  ros__parameters:\n    rate: 99\n",
    );
    let overrides = [
        ParamOverride::parse("lead.threshold:=0.4").expect("valid"),
        ParamOverride::parse("other:rate:=77").expect("valid"),
        ParamOverride::parse("label:=run 1").expect("valid"),
    ];
    let (c, set) = load_node_config::<Cfg, _>(Some((DEFAULTS, "<defaults>")), &[&user], &overrides)
        .expect("valid layers");
    assert_eq!(
        c.dist,
        Dist::Gamma {
            shape: 3.821,
            rate: 0.067
        },
        "family switched, scale dropped"
    );
    assert_eq!(c.lead.threshold, 0.4);
    assert_eq!(c.rate, 10, "entry and override for another node ignored");
    assert_eq!(c.label.as_deref(), Some("run 1"));
    assert_eq!(
        set.origin("lead.threshold"),
        Some(&Origin::CommandLine("lead.threshold:=0.4".into()))
    );
    assert_eq!(
        set.origin("rate"),
        Some(&Origin::File {
            file: "<defaults>".into(),
            line: 3
        })
    );

    let bad = [ParamOverride::parse("lead.threshold:=-0.1").expect("valid")];
    let e = load_node_config::<Cfg, &str>(Some((DEFAULTS, "<defaults>")), &[], &bad)
        .expect_err("range");
    assert!(
        e.to_string()
            .starts_with("command line `-p lead.threshold:=-0.1`: parameter `lead.threshold`"),
        "{e}"
    );
}

#[test]
fn writer_round_trips() {
    let mut c = cfg();
    c.label = Some("say \"hi\"".into());
    c.lead.intercept = 0.1 + 0.2;
    c.weights = vec![3.0, -1e-300];
    c.dist = Dist::Gamma {
        shape: 3.821,
        rate: 0.067,
    };
    let text = to_param_yaml("demo", &c).expect("writable");
    assert!(
        text.starts_with("demo:\n  ros__parameters:\n    rate: 10\n    mode: \"fast\"\n"),
        "{text}"
    );
    assert!(text.contains("      family: \"gamma\"\n"), "{text}");
    assert!(text.contains("weights: [3.0, -1.0e-300]"), "{text}");
    let back = load(&text).expect("written text reads back");
    assert_eq!(back, c);
    c.label = None;
    let text = to_param_yaml("demo", &c).expect("writable");
    assert!(!text.contains("label"), "{text}");
    assert_eq!(load(&text).expect("reads back"), c);
}

#[test]
fn writer_rejects_what_ros_cannot_hold() {
    #[derive(Serialize)]
    struct Bad {
        empty: Vec<f64>,
    }
    let e = to_param_yaml("n", &Bad { empty: vec![] }).expect_err("empty list");
    assert!(e.to_string().contains("`empty`"), "{e}");
}
