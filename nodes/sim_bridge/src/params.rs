//! Loading [`ScenarioConfig`] the ROS 2 way (parameter files + `-p` overrides) through
//! `riskmerge_params`. The shipped file `config/sim_bridge.param.yaml` is the
//! [`Default`] written out (`cargo run -p riskmerge_sim_bridge --example write_params`), so loading
//! it first and then the user's files changes only what those files set.

use std::path::Path;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamFile, ParamOverride, from_params, load_node_config,
};

use crate::config::ScenarioConfig;
use crate::error::ConfigError;

/// The shipped parameter file.
pub const DEFAULT_PARAM_FILE: &str = include_str!("../../../config/sim_bridge.param.yaml");
/// Its name in error messages.
pub const DEFAULT_PARAM_FILE_NAME: &str = "config/sim_bridge.param.yaml";

impl NodeConfig for ScenarioConfig {
    const NODE_NAME: &'static str = "sim_bridge";

    fn validate(&self, check: &mut Checker) {
        match ScenarioConfig::validate(self) {
            Ok(()) => {}
            Err(ConfigError::OutOfRange {
                field,
                value,
                expected,
            }) => check.rule(&field, value, false, &expected),
            Err(ConfigError::Invalid { field, reason }) => {
                check.rule(&field, "invalid", false, &reason)
            }
        }
    }
}

impl ScenarioConfig {
    /// Parse one complete parameter file's text (the entries for `/sim_bridge`).
    pub fn from_param_text(text: &str, name: &str) -> Result<ScenarioConfig, ParamError> {
        let set = ParamFile::parse(text, name)?.params_for("/sim_bridge");
        from_params(&set)
    }

    /// The shipped defaults, then each file in order, then the `-p name:=value` overrides;
    /// later values replace earlier ones key by key.
    pub fn from_param_files<P: AsRef<Path>>(
        files: &[P],
        overrides: &[ParamOverride],
    ) -> Result<ScenarioConfig, ParamError> {
        let defaults = Some((DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME));
        load_node_config::<ScenarioConfig, P>(defaults, files, overrides).map(|(c, _)| c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_file_parses_to_the_defaults() {
        let c = ScenarioConfig::from_param_text(DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME)
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c, ScenarioConfig::default());
    }

    #[test]
    fn edits_unknown_keys_and_ranges() {
        let edited = DEFAULT_PARAM_FILE.replace("yielding_share: 0.5", "yielding_share: 0.2");
        let c = ScenarioConfig::from_param_text(&edited, "edited.yaml").expect("valid");
        assert!((c.yielding_share - 0.2).abs() < 1e-12);
        let unknown = DEFAULT_PARAM_FILE.replace("yielding_share: 0.5", "yielding_shares: 0.5");
        let e = ScenarioConfig::from_param_text(&unknown, "u.yaml").expect_err("unknown key");
        assert!(e.to_string().contains("yielding_shares"), "{e}");
        let bad = DEFAULT_PARAM_FILE.replace("yielding_share: 0.5", "yielding_share: 2.0");
        let e = ScenarioConfig::from_param_text(&bad, "b.yaml").expect_err("range");
        assert!(e.to_string().contains("yielding_share"), "{e}");
    }
}
