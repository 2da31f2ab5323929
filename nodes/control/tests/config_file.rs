//! The shipped parameter file (generated from the defaults, `cargo run -- params gen`) loads
//! to them; bad files name the key.

use riskmerge_control::ControllerConfig;
use riskmerge_params::load_node_config;

const FILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../config/controller.param.yaml"
);

#[test]
fn shipped_file_loads_to_the_defaults() {
    let (cfg, _) = load_node_config::<ControllerConfig, _>(None, &[FILE], &[]).expect("file loads");
    assert_eq!(cfg, ControllerConfig::default());
    assert!(cfg.validate().is_ok());
}

#[test]
fn unknown_and_out_of_range_keys_are_named() {
    let dir = std::env::temp_dir().join(format!("riskmerge_control_cfg_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let bad = dir.join("bad.param.yaml");
    std::fs::write(
        &bad,
        "controller:\n  ros__parameters:\n    mpc:\n      horizon_stepz: 50\n",
    )
    .expect("write");
    let err = load_node_config::<ControllerConfig, _>(None, &[&bad], &[]).expect_err("unknown key");
    assert!(err.to_string().contains("horizon_stepz"), "{err}");
    std::fs::write(
        &bad,
        "controller:\n  ros__parameters:\n    mpc:\n      max_steering: -0.1\n",
    )
    .expect("write");
    let err =
        load_node_config::<ControllerConfig, _>(None, &[&bad], &[]).expect_err("out of range");
    assert!(err.to_string().contains("mpc.max_steering"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
