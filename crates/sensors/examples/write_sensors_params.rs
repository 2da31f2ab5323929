//! Print the default sensor config as a ROS 2 parameter file (the source of
//! `config/sensors.param.yaml`): `cargo run -p riskmerge_sensors --example write_sensors_params`.

fn main() {
    match riskmerge_params::to_param_yaml("sensors", &riskmerge_sensors::SensorsConfig::default()) {
        Ok(text) => print!("{text}"),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}
