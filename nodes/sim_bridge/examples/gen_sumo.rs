//! Generate the SUMO networks and routes of both scenarios from the default
//! `ScenarioConfig` into `config/sumo/` (or the directory given):
//! `cargo run -p riskmerge_sim_bridge --example gen_sumo [-- <dir>]`. Needs `netconvert`
//! (`pip install eclipse-sumo`, or tests/python/setup-venv.sh).

use std::path::PathBuf;

use riskmerge_sim_bridge::sumo::net::generate_all;
use riskmerge_sim_bridge::sumo::process::find_tool;

fn main() {
    let dir = std::env::args().nth(1).map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../config/sumo"),
        PathBuf::from,
    );
    let result = find_tool("netconvert", None).and_then(|nc| generate_all(&dir, &nc));
    match result {
        Ok(files) => {
            for f in files {
                println!("wrote {}", f.display());
            }
        }
        Err(e) => {
            eprintln!("gen_sumo: {e}");
            std::process::exit(1);
        }
    }
}
