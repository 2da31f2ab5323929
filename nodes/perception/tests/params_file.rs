//! `config/perception.param.yaml` loads into the defaults of `PerceptionConfig`. (That it is
//! generated from them is checked by the workspace's `tests/params_generated.rs`; that the
//! defaults agree with the simulated sensors and AV by riskmerge_sim_bridge's
//! `tests/perception_defaults.rs`, which sees both.)

use riskmerge_params::load_node_config;
use riskmerge_perception::PerceptionConfig;

const PATH: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../config/perception.param.yaml"
);

#[test]
fn param_file_loads_into_the_defaults() {
    let (cfg, _) = load_node_config::<PerceptionConfig, _>(None, &[PATH], &[]).expect("loads");
    assert_eq!(cfg, PerceptionConfig::default());
}
