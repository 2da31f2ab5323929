//! `config/perception.param.yaml` equals the defaults of `PerceptionConfig` and loads; the
//! defaults agree with the simulator's road and AV and with the sensors' defaults.

use riskmerge_params::load_node_config;
use riskmerge_perception::PerceptionConfig;
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::ScenarioConfig;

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

#[test]
fn defaults_agree_with_the_simulator_and_the_sensors() {
    let p = PerceptionConfig::default();
    let sim = ScenarioConfig::default();
    let s = SensorsConfig::default();
    assert_eq!(p.map.lane_width_m, sim.road.lane_width);
    assert_eq!(
        p.map.merge_end_x_m,
        Some(sim.road.merge.merge_start_x + sim.road.merge.merge_length)
    );
    assert_eq!(p.ego_length_m, sim.ego.bicycle.length);
    assert_eq!(p.origin, s.gps.origin);
    for (pr, sr) in p.radars.all().iter().zip(s.radars.all()) {
        assert_eq!(pr.frame_id, sr.frame_id);
        assert_eq!(pr.mount, sr.mount);
        assert_eq!(pr.max_range_m, sr.max_range_m);
    }
    // The sensors' default mounts sit on the AV's footprint edges.
    assert_eq!(s.radars.front.mount.x_m, sim.ego.bicycle.length / 2.0);
    assert_eq!(s.radars.left.mount.y_m, sim.ego.bicycle.width / 2.0);
}
