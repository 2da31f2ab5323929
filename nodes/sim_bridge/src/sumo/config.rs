//! Settings of the SUMO backend (parameters `sumo.*` of the sim_bridge node).

use std::path::PathBuf;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// How to run SUMO. Every default is here.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SumoConfig {
    /// The `sumo` executable; empty = search (`$SUMO_HOME/bin`, the venv's eclipse-sumo
    /// wheel, `PATH`).
    pub sumo_binary: String,
    /// The `netconvert` executable (only for regenerating networks); empty = search.
    pub netconvert_binary: String,
    /// Directory of the generated network and route files (relative paths: to the working
    /// directory, then to the repository root).
    pub net_dir: String,
    /// Seconds a human lane change takes in SUMO (`--lanechange.duration`; 0 = SUMO's
    /// instantaneous lane jump, which would look like a teleport to the AV's sensors).
    pub lane_change_duration_s: f64,
    /// How long to wait for SUMO's TraCI port (s).
    pub connect_timeout_s: f64,
}

impl Default for SumoConfig {
    fn default() -> Self {
        SumoConfig {
            sumo_binary: String::new(),
            netconvert_binary: String::new(),
            net_dir: "config/sumo".to_string(),
            lane_change_duration_s: 3.0,
            connect_timeout_s: 30.0,
        }
    }
}

impl SumoConfig {
    /// The network directory: as given if it exists, else under the repository root.
    pub fn resolved_net_dir(&self) -> PathBuf {
        let p = PathBuf::from(&self.net_dir);
        if p.is_absolute() || p.is_dir() {
            return p;
        }
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(p)
    }

    /// Range checks (every error names the field).
    pub fn validate(&self) -> Result<(), crate::error::ConfigError> {
        let range = |field: &str, value: f64, ok: bool, expected: &str| {
            if ok {
                Ok(())
            } else {
                Err(crate::error::ConfigError::OutOfRange {
                    field: field.to_string(),
                    value,
                    expected: expected.to_string(),
                })
            }
        };
        let d = self.lane_change_duration_s;
        range(
            "sumo.lane_change_duration_s",
            d,
            d.is_finite() && (0.0..=30.0).contains(&d),
            "0..=30 s",
        )?;
        let t = self.connect_timeout_s;
        range(
            "sumo.connect_timeout_s",
            t,
            t.is_finite() && t > 0.0 && t <= 600.0,
            "(0, 600] s",
        )
    }

    /// The configured `sumo` path, if any.
    pub fn sumo_path(&self) -> Option<PathBuf> {
        (!self.sumo_binary.is_empty()).then(|| PathBuf::from(&self.sumo_binary))
    }

    /// The configured `netconvert` path, if any.
    pub fn netconvert_path(&self) -> Option<PathBuf> {
        (!self.netconvert_binary.is_empty()).then(|| PathBuf::from(&self.netconvert_binary))
    }
}
