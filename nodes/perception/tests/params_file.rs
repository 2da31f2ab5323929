//! `config/perception.param.yaml` equals the defaults of `PerceptionConfig` and loads (that
//! the defaults agree with the simulated sensors and AV is checked in riskmerge_sim_bridge's
//! `tests/perception_defaults.rs`, which sees both).

use riskmerge_params::load_node_config;
use riskmerge_perception::PerceptionConfig;

const PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../config/perception.param.yaml"
);

#[test]
fn param_file_matches_defaults() {
    let text = std::fs::read_to_string(PATH).unwrap_or_else(|e| panic!("{PATH}: {e}"));
    let body: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let want = riskmerge_params::to_param_yaml("perception", &PerceptionConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        body, want,
        "regenerate with `cargo run -p riskmerge_perception --example write_perception_params`"
    );
    let (cfg, _) = load_node_config::<PerceptionConfig, _>(None, &[PATH], &[]).expect("loads");
    assert_eq!(cfg, PerceptionConfig::default());
}
