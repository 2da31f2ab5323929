//! `config/sim_bridge.param.yaml` must be exactly the defaults of `ScenarioConfig` (the one
//! source of every default), written by `riskmerge_params::to_param_yaml`.

#[test]
fn param_file_matches_defaults() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../config/sim_bridge.param.yaml"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let body: String = text
        .lines()
        .filter(|l| !l.trim_start().starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let want = riskmerge_params::to_param_yaml(
        "sim_bridge",
        &riskmerge_sim_bridge::ScenarioConfig::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        body, want,
        "regenerate with `cargo run -p riskmerge_sim_bridge --example write_params`"
    );
}
