//! Print the default scenario config as a ROS 2 parameter file — the source of
//! `config/sim_bridge.param.yaml`:
//! `cargo run -p riskmerge_sim_bridge --example write_params > config/sim_bridge.param.yaml`.

const HEADER: &str = "\
# sim_bridge scenario parameters (riskmerge_sim_bridge::ScenarioConfig). Units: SI (m, s, m/s,
# m/s², rad); demands in veh/h. Generated from the Rust defaults, the one source:
#   cargo run -p riskmerge_sim_bridge --example write_params > config/sim_bridge.param.yaml
# (tests/params_file.rs checks this file equals them). Optional, absent here:
# demand_veh_h_per_lane overrides the condition's demand (veh/h/lane).
";

fn main() {
    match riskmerge_params::to_param_yaml(
        "sim_bridge",
        &riskmerge_sim_bridge::ScenarioConfig::default(),
    ) {
        Ok(text) => print!("{HEADER}{text}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
