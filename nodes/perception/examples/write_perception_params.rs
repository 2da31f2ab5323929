//! Print the default perception config as a ROS 2 parameter file (the source of
//! `config/perception.param.yaml`): `cargo run -p riskmerge_perception --example write_perception_params`.

fn main() {
    match riskmerge_params::to_param_yaml(
        "perception",
        &riskmerge_perception::PerceptionConfig::default(),
    ) {
        Ok(text) => print!("{text}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
