//! `config/sensors.param.yaml` (generated from `SensorsConfig::default()`, `cargo run --
//! params gen`) loads to the defaults, and a bad value is reported with its key and range.

use riskmerge_params::{ParamOverride, load_node_config};
use riskmerge_sensors::{SensorsConfig, first_violation};

const PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../config/sensors.param.yaml"
);

#[test]
fn param_file_loads_to_the_defaults() {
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
