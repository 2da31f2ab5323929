//! Loading [`ScenarioConfig`] the ROS 2 way (parameter files + `-p` overrides) through
//! `riskmerge_params`. The defaults are [`ScenarioConfig::default`], loaded first (as
//! parameter text), so the user's files change only what they set;
//! `config/sim_bridge.param.yaml` is generated from them (`cargo run -- params gen`).

use std::path::Path;

use riskmerge_params::{
    Checker, NodeConfig, ParamError, ParamOverride, default_param_text, load_node_config,
};

use crate::config::ScenarioConfig;
use crate::error::ConfigError;

/// Name of the defaults layer in messages.
pub const DEFAULTS_NAME: &str = "<defaults of sim_bridge>";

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
    /// The shipped defaults, then each file in order, then the `-p name:=value` overrides;
    /// later values replace earlier ones key by key.
    pub fn from_param_files<P: AsRef<Path>>(
        files: &[P],
        overrides: &[ParamOverride],
    ) -> Result<ScenarioConfig, ParamError> {
        let text = default_param_text::<ScenarioConfig>()?;
        let defaults = Some((text.as_str(), DEFAULTS_NAME));
        load_node_config::<ScenarioConfig, P>(defaults, files, overrides).map(|(c, _)| c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_params::from_param_text;

    #[test]
    fn the_defaults_text_reads_back_to_the_defaults() {
        let text = default_param_text::<ScenarioConfig>().unwrap();
        let c: ScenarioConfig =
            from_param_text(&text, DEFAULTS_NAME).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c, ScenarioConfig::default());
    }

    #[test]
    fn edits_unknown_keys_and_ranges() {
        let defaults = default_param_text::<ScenarioConfig>().unwrap();
        let edited = defaults.replace("yielding_share: 0.5", "yielding_share: 0.2");
        let c = from_param_text::<ScenarioConfig>(&edited, "edited.yaml").expect("valid");
        assert!((c.yielding_share - 0.2).abs() < 1e-12);
        let unknown = defaults.replace("yielding_share: 0.5", "yielding_shares: 0.5");
        let e = from_param_text::<ScenarioConfig>(&unknown, "u.yaml").expect_err("unknown key");
        assert!(e.to_string().contains("yielding_shares"), "{e}");
        let bad = defaults.replace("yielding_share: 0.5", "yielding_share: 2.0");
        let e = from_param_text::<ScenarioConfig>(&bad, "b.yaml").expect_err("range");
        assert!(e.to_string().contains("yielding_share"), "{e}");
    }
}
