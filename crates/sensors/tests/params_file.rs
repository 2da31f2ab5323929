//! `config/sensors.param.yaml` must be exactly the defaults of `SensorsConfig`, load through
//! `riskmerge_params`, and a bad value must be reported with its key and range.

use riskmerge_params::{ParamOverride, load_node_config};
use riskmerge_sensors::{SensorsConfig, first_violation};

const PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../config/sensors.param.yaml"
);

#[test]
fn param_file_matches_defaults() {
    let text = std::fs::read_to_string(PATH).unwrap_or_else(|e| panic!("{PATH}: {e}"));
    let body: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let want = riskmerge_params::to_param_yaml("sensors", &SensorsConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        body, want,
        "regenerate with `cargo run -p riskmerge_sensors --example write_sensors_params`"
    );
    let (cfg, _) = load_node_config::<SensorsConfig, _>(None, &[PATH], &[]).expect("loads");
    assert_eq!(cfg, SensorsConfig::default());
}

#[test]
fn out_of_range_values_name_the_key() {
    let bad = ParamOverride::parse("radars.left.detection_probability:=1.5").expect("override");
    let err = load_node_config::<SensorsConfig, _>(None, &[PATH], &[bad])
        .expect_err("1.5 is not a probability")
        .to_string();
    assert!(err.contains("radars.left.detection_probability"), "{err}");
    let mut cfg = SensorsConfig::default();
    cfg.gps.frame_id.clear();
    let err = first_violation(&cfg)
        .expect_err("empty frame id")
        .to_string();
    assert!(err.contains("gps.frame_id"), "{err}");
}
