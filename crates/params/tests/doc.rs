//! The generator end to end on a small config: descriptions from doc comments, units from
//! suffixes and descriptions, ranges from `validate`, enum and tag choices, and the three
//! renderings (parameter file that reads back, JSON schema, README table).

use riskmerge_params::doc::{self, Output, TABLE_BEGIN, TABLE_END};
use riskmerge_params::{Allowed, Checker, NodeConfig, ParamValue, Range, from_param_text};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A demo node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct Demo {
    /// Loop rate.
    rate_hz: f64,
    /// How careful.
    mode: Mode,
    /// The lead model.
    lead: Lead,
    /// Gap distribution.
    dist: Dist,
    /// Steps to plan.
    steps: u32,
}

/// The mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
enum Mode {
    /// Quick.
    Fast,
    /// Slow.
    Careful,
}

/// Lead vehicle parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct Lead {
    /// Headway (s).
    headway: f64,
    /// Gap to keep, m.
    gap: f64,
    /// Speed coefficient, per m/s.
    speed: f64,
}

/// A distribution.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "family", rename_all = "snake_case", deny_unknown_fields)]
enum Dist {
    /// Weibull.
    Weibull {
        /// Shape k.
        shape: f64,
        /// Scale λ (m).
        scale: f64,
    },
    /// Gamma.
    Gamma {
        /// Shape k.
        shape: f64,
        /// Rate (1/m).
        rate: f64,
    },
}

impl Default for Demo {
    fn default() -> Self {
        Demo {
            rate_hz: 50.0,
            mode: Mode::Careful,
            lead: Lead {
                headway: 1.5,
                gap: 2.0,
                speed: -0.25,
            },
            dist: Dist::Gamma {
                shape: 3.821,
                rate: 0.067,
            },
            steps: 4,
        }
    }
}

impl NodeConfig for Demo {
    const NODE_NAME: &'static str = "demo";
    fn validate(&self, c: &mut Checker) {
        c.range("rate_hz", self.rate_hz, Range::closed(1.0, 1000.0));
        c.group("lead", |c| {
            c.range("headway", self.lead.headway, Range::positive());
            c.rule("gap", self.lead.gap, self.lead.gap < 10.0, "below 10");
        });
    }
}

fn param<'a>(d: &'a doc::NodeDoc, key: &str) -> &'a doc::ParamDoc {
    d.params
        .iter()
        .find(|p| p.key == key)
        .unwrap_or_else(|| panic!("{key} not documented: {:?}", d.params))
}

#[test]
fn every_parameter_is_documented_from_its_field() {
    let d = doc::describe(&Demo::default()).unwrap();
    let keys: Vec<&str> = d.params.iter().map(|p| p.key.as_str()).collect();
    assert_eq!(
        keys,
        [
            "rate_hz",
            "mode",
            "lead.headway",
            "lead.gap",
            "lead.speed",
            "dist.family",
            "dist.shape",
            "dist.rate",
            "steps"
        ]
    );
    let rate = param(&d, "rate_hz");
    assert_eq!(rate.description, "Loop rate.");
    assert_eq!(rate.unit.as_deref(), Some("Hz"));
    assert_eq!(rate.allowed, [Allowed::Range(Range::closed(1.0, 1000.0))]);
    assert_eq!(rate.value, ParamValue::Double(50.0));
    let mode = param(&d, "mode");
    assert_eq!(mode.choices, ["fast", "careful"]);
    assert_eq!(mode.value, ParamValue::String("careful".into()));
    assert_eq!(param(&d, "lead.headway").unit.as_deref(), Some("s"));
    assert_eq!(param(&d, "lead.gap").unit.as_deref(), Some("m"));
    assert_eq!(
        param(&d, "lead.gap").allowed,
        [Allowed::Rule("below 10".into())]
    );
    assert_eq!(param(&d, "lead.speed").unit, None, "per m/s is no unit");
    assert_eq!(param(&d, "dist.family").choices, ["weibull", "gamma"]);
    // The default variant's fields, described from that variant.
    assert_eq!(param(&d, "dist.rate").unit.as_deref(), Some("1/m"));
    assert_eq!(param(&d, "dist.rate").description, "Rate (1/m).");
    assert_eq!(param(&d, "steps").value, ParamValue::Integer(4));
    let lead = d.groups.iter().find(|g| g.key == "lead").unwrap();
    assert_eq!(lead.description, "The lead model.");
    assert_eq!(d.summary, "A demo node.");
}

#[test]
fn the_parameter_file_reads_back_and_carries_the_descriptions() {
    let d = doc::describe(&Demo::default()).unwrap();
    let text = d.param_yaml();
    let back: Demo = from_param_text(&text, "gen.yaml").unwrap();
    assert_eq!(back, Demo::default());
    assert!(
        text.contains("    # Loop rate. Allowed: [1, 1000].\n    rate_hz: 50.0\n"),
        "{text}"
    );
    assert!(
        text.contains("    # The lead model.\n    lead:\n      # Headway (s)."),
        "{text}"
    );
    assert!(text.contains(doc::REGENERATE));
    for line in text.lines() {
        assert!(line.chars().count() <= 96, "long line: {line}");
    }
}

#[test]
fn the_schema_has_type_default_unit_and_range() {
    let d = doc::describe(&Demo::default()).unwrap();
    let s: serde_json::Value = serde_json::from_str(&d.json_schema()).unwrap();
    let p = &s["definitions"]["demo"]["properties"];
    assert_eq!(p["rate_hz"]["type"], "number");
    assert_eq!(p["rate_hz"]["default"], 50.0);
    assert_eq!(p["rate_hz"]["minimum"], 1.0);
    assert_eq!(p["rate_hz"]["maximum"], 1000.0);
    assert_eq!(p["rate_hz"]["unit"], "Hz");
    assert_eq!(p["lead"]["properties"]["headway"]["exclusiveMinimum"], 0.0);
    assert!(p["lead"]["properties"]["headway"].get("maximum").is_none());
    assert_eq!(p["lead"]["description"], "The lead model.");
    assert_eq!(p["mode"]["enum"], serde_json::json!(["fast", "careful"]));
    assert_eq!(p["steps"]["type"], "integer");
    assert_eq!(
        s["properties"]["demo"]["properties"]["ros__parameters"]["$ref"],
        "#/definitions/demo"
    );
}

#[test]
fn an_invalid_documented_value_is_refused() {
    let bad = Demo {
        rate_hz: 0.0,
        ..Demo::default()
    };
    let e = doc::describe(&bad).unwrap_err().to_string();
    assert!(e.contains("rate_hz") && e.contains("[1, 1000]"), "{e}");
}

#[test]
fn the_readme_table_replaces_only_the_marked_part() {
    let d = doc::describe_shared(&Demo::default(), "demo").unwrap();
    assert_eq!(d.entry, "/**");
    assert_eq!(param(&d, "demo.rate_hz").unit.as_deref(), Some("Hz"));
    let readme = format!("# X\n\nbefore\n{TABLE_BEGIN}\nold\n{TABLE_END}\nafter\n");
    let out = doc::replace_table(&readme, "README.md", &d.markdown_table()).unwrap();
    assert!(out.starts_with("# X\n\nbefore\n<!-- params:begin -->\n"));
    assert!(out.ends_with("<!-- params:end -->\nafter\n"));
    assert!(
        out.contains("| `demo.rate_hz` | double | `50.0` | Hz | [1, 1000] | Loop rate. |"),
        "{out}"
    );
    assert!(
        out.contains(
            "| `demo.mode` | string | `careful` |  | one of fast \\| careful | How careful. |"
        ),
        "{out}"
    );
    let e = doc::replace_table("# X\n", "nodes/x/README.md", "t").unwrap_err();
    assert!(e.to_string().contains("nodes/x/README.md"), "{e}");
}

#[test]
fn drift_is_reported_with_the_first_differing_line() {
    let root = std::env::temp_dir().join(format!("riskmerge_params_doc_{}", std::process::id()));
    let out = Output {
        path: "config/demo.param.yaml".into(),
        text: "a\nb\nc\n".into(),
    };
    assert!(out.drift(&root).unwrap().contains("missing"));
    assert!(out.write(&root).unwrap());
    assert!(!out.write(&root).unwrap(), "unchanged: not written again");
    assert_eq!(out.drift(&root), None);
    std::fs::write(root.join(&out.path), "a\nB\nc\n").unwrap();
    assert_eq!(
        out.drift(&root).unwrap(),
        "config/demo.param.yaml:2: differs from the generated text"
    );
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn units_come_from_suffixes_or_descriptions() {
    assert_eq!(doc::unit_of("safe_decel_mps2", "").as_deref(), Some("m/s²"));
    assert_eq!(doc::unit_of("v_mps", "").as_deref(), Some("m/s"));
    assert_eq!(doc::unit_of("length_m", "").as_deref(), Some("m"));
    assert_eq!(
        doc::unit_of("v0", "Desired speed v0 (m/s): the limit.").as_deref(),
        Some("m/s")
    );
    assert_eq!(
        doc::unit_of("b", "Deceleration (m/s², positive).").as_deref(),
        Some("m/s²")
    );
    assert_eq!(
        doc::unit_of("tau", "TTC threshold of a conflict, s.").as_deref(),
        Some("s")
    );
    assert_eq!(doc::unit_of("x", "Coefficient per m/s.").as_deref(), None);
    assert_eq!(
        doc::unit_of("mode", "Lockstep or realtime.").as_deref(),
        None
    );
    assert_eq!(
        doc::unit_of("seed", "Traffic seed (s is not a unit here: (seed))").as_deref(),
        None
    );
}
