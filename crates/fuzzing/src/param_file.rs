//! The ROS 2 parameter-file parser (`riskmerge_params`) and the typed, validated node
//! configs it feeds.
//!
//! Input: byte 0 picks the node (risk_assessment, perception, planner, controller,
//! sensors) and whether the shipped defaults are loaded first (as the nodes do); the rest
//! is the text of a parameter file (lossily UTF-8). Checked: parsing, node matching,
//! merging, deserializing and validating never panic; an accepted config written back with
//! `to_param_yaml` loads again to the same config (same YAML).

use riskmerge_control::ControllerConfig;
use riskmerge_params::{NodeConfig, ParamFile, ParamSet, from_params, to_param_yaml};
use riskmerge_perception::PerceptionConfig;
use riskmerge_planner::PlannerConfig;
use riskmerge_risk_assessment::RiskConfig;
use riskmerge_sensors::SensorsConfig;

fn check<C: NodeConfig>(defaults: Option<&str>, text: &str) {
    let fqn = format!("/{}", C::NODE_NAME);
    let mut set = ParamSet::new();
    if let Some(d) = defaults {
        match ParamFile::parse(d, "defaults.yaml") {
            Ok(f) => set.merge(f.params_for(&fqn)),
            Err(e) => panic!("shipped defaults of {}: {e}", C::NODE_NAME),
        }
    }
    let Ok(file) = ParamFile::parse(text, "fuzz.yaml") else {
        return;
    };
    set.merge_tagged(file.params_for(&fqn), C::TAG_KEY);
    let Ok(config) = from_params::<C>(&set) else {
        return;
    };
    let Ok(yaml) = to_param_yaml(C::NODE_NAME, &config) else {
        return;
    };
    let reread = match ParamFile::parse(&yaml, "written.yaml") {
        Ok(f) => f.params_for(&fqn),
        Err(e) => panic!("written YAML does not parse: {e}\n{yaml}"),
    };
    let again: C = match from_params(&reread) {
        Ok(c) => c,
        Err(e) => panic!("written YAML does not load: {e}\n{yaml}"),
    };
    match to_param_yaml(C::NODE_NAME, &again) {
        Ok(y) => assert_eq!(y, yaml, "config changed on a write/read round trip"),
        Err(e) => panic!("re-read config does not serialize: {e}"),
    }
}

const RISK: &str = include_str!("../../../config/risk_assessment.param.yaml");
const PERCEPTION: &str = include_str!("../../../config/perception.param.yaml");
const PLANNER: &str = include_str!("../../../config/planner.param.yaml");
const CONTROLLER: &str = include_str!("../../../config/controller.param.yaml");
const SENSORS: &str = include_str!("../../../config/sensors.param.yaml");

/// The target's body: panics when a checked property fails.
pub fn run(data: &[u8]) {
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let text = String::from_utf8_lossy(rest);
    let with_defaults = pick & 0x80 != 0;
    let d = |t: &'static str| with_defaults.then_some(t);
    match pick % 5 {
        0 => check::<RiskConfig>(d(RISK), &text),
        1 => check::<PerceptionConfig>(d(PERCEPTION), &text),
        2 => check::<PlannerConfig>(d(PLANNER), &text),
        3 => check::<ControllerConfig>(d(CONTROLLER), &text),
        _ => check::<SensorsConfig>(d(SENSORS), &text),
    }
}
