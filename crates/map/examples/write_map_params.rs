//! Writes `config/map/merge.param.yaml` and `config/map/lane_change.param.yaml` from
//! `MapConfig::merge()` / `MapConfig::lane_change()`.

use std::path::Path;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../config/map");
    std::fs::create_dir_all(&dir)?;
    for (name, text) in riskmerge_map::shipped_files()? {
        std::fs::write(dir.join(name), text)?;
    }
    Ok(())
}
