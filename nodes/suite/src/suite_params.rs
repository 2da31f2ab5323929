//! Parameters: each node's typed config from its parameter files and `-p` overrides, plus
//! the `suite.*` group every node shares (usually set once under `/**` in
//! `config/suite.param.yaml`) and `use_sim_time`.
//!
//! Layering, as rcl: the library's shipped defaults, then every `--params-file` in order
//! (entries matching the node's fully qualified name, `/**` included), then `-p`. The
//! `suite.*` keys and `use_sim_time` are taken out before the rest is deserialised into the
//! node's config (which denies unknown keys), so a misspelt key is still an error naming
//! its file and line.

use riskmerge_experiment::{PerceptionKind, Strategy};
use riskmerge_params::{
    Checker, NodeConfig, Origin, ParamError, ParamFile, ParamSet, ParamSource, ParamValue, Range,
    RosArgs, from_params,
};
use riskmerge_ros::NodeHandle;
use riskmerge_sim_bridge::{Condition, ScenarioKind};
use serde::{Deserialize, Serialize};

/// How simulated time advances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ClockMode {
    /// A step advances when the controller answered it (deterministic, as fast as possible).
    Lockstep,
    /// Steps on the wall clock at `rate_hz`.
    Realtime,
}

/// The `suite.*` parameters shared by every node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SuiteParams {
    /// `lockstep` or `realtime`.
    pub clock_mode: ClockMode,
    /// `merge` or `lane-change`.
    pub scenario: ScenarioKind,
    /// Traffic condition.
    pub condition: Condition,
    /// Decision strategy (`risk`, `gap50`, `gap85`, `ttc`).
    pub strategy: Strategy,
    /// Traffic seed.
    pub seed: u64,
    /// Sensor-noise seed.
    pub sensor_seed: u64,
    /// Where `Surroundings` come from: `ground-truth` (sim_bridge builds them exactly, as
    /// the in-process runner's default) or `sensors` (raw sensors -> perception node).
    pub perception: PerceptionKind,
    /// A recorder runs: sim_bridge starts only once it reads every pipeline topic, so the
    /// bag holds every message of the run.
    pub record: bool,
    /// Lockstep: give up when a step is not answered within this (s, wall clock).
    pub step_timeout_s: f64,
    /// Give up when the other nodes are not discovered within this (s, wall clock).
    pub start_timeout_s: f64,
    /// Lockstep: resend a step's messages when unanswered for this long (s, wall clock).
    pub resend_s: f64,
    /// Real-time step rate (Hz).
    pub rate_hz: f64,
    /// sim_bridge: a node heard on `/diagnostics` and then silent this long (s, wall clock)
    /// is reported dead (check `nodes`, ERROR); nodes publish at least once a second.
    pub node_silence_s: f64,
}

impl Default for SuiteParams {
    fn default() -> Self {
        SuiteParams {
            clock_mode: ClockMode::Lockstep,
            scenario: ScenarioKind::Merge,
            condition: Condition::NearCongested,
            strategy: Strategy::Risk,
            seed: 1,
            sensor_seed: 1,
            perception: PerceptionKind::GroundTruth,
            record: false,
            step_timeout_s: 10.0,
            start_timeout_s: 30.0,
            resend_s: 0.5,
            rate_hz: 50.0,
            node_silence_s: 3.0,
        }
    }
}

impl NodeConfig for SuiteParams {
    const NODE_NAME: &'static str = "suite";

    fn validate(&self, c: &mut Checker) {
        let pos = Range::positive();
        c.range("step_timeout_s", self.step_timeout_s, pos);
        c.range("start_timeout_s", self.start_timeout_s, pos);
        c.range("resend_s", self.resend_s, pos);
        c.range("rate_hz", self.rate_hz, Range::closed(1.0, 1000.0));
        c.range("node_silence_s", self.node_silence_s, pos);
    }
}

impl SuiteParams {
    /// The mission lanes (start, target) of the scenario, as the simulator sets them.
    pub fn mission_lanes(&self, sim: &riskmerge_sim_bridge::ScenarioConfig) -> (u8, u8) {
        match self.scenario {
            ScenarioKind::Merge => (0, 1),
            ScenarioKind::LaneChange => (sim.ego.lane_change_lane, 3),
        }
    }

    /// `ManeuverEvent.scenario` label, as the experiment runner writes it.
    pub fn label(&self) -> String {
        riskmerge_experiment::RunSpec {
            kind: self.scenario,
            condition: self.condition,
            strategy: self.strategy,
            seed: self.seed,
        }
        .label()
    }
}

/// A node's loaded parameters.
#[derive(Debug, Clone)]
pub struct Loaded<C> {
    /// The node's typed config.
    pub config: C,
    /// The shared `suite.*` parameters.
    pub suite: SuiteParams,
    /// `use_sim_time`.
    pub use_sim_time: bool,
}

/// Removes the keys under `group.` from `set` and returns them without the prefix.
fn take_group(set: &mut ParamSet, group: &str) -> ParamSet {
    let prefix = format!("{group}.");
    let keys: Vec<String> = set
        .iter()
        .filter(|(k, _)| k.starts_with(&prefix))
        .map(|(k, _)| k.to_owned())
        .collect();
    let mut out = ParamSet::new();
    for k in keys {
        if let Some(p) = set.remove(&k) {
            out.insert(&k[prefix.len()..], p.value, p.origin);
        }
    }
    out
}

/// The parameters the command line gives `fqn`: defaults (`defaults` = parameter-file text
/// and its name, entries for `/<default_node>`), then files and `-p`.
fn merged(
    ros_args: &RosArgs,
    fqn: &str,
    node: &str,
    default_node: &str,
    defaults: (&str, &str),
    tag: &str,
) -> Result<ParamSet, ParamError> {
    let mut set = ParamFile::parse(defaults.0, defaults.1)?.params_for(&format!("/{default_node}"));
    set.merge_tagged(ros_args.params_for(fqn, node, tag)?, tag);
    Ok(set)
}

/// Loads config `C` of `node` with the library defaults `defaults` (parameter-file text,
/// name), splitting off `suite.*` and `use_sim_time`.
pub fn load<C: NodeConfig>(
    node: &NodeHandle,
    ros_args: &RosArgs,
    defaults: (&str, &str),
) -> Result<Loaded<C>, ParamError> {
    load_for(
        &node.fully_qualified_name(),
        node.name(),
        ros_args,
        defaults,
    )
}

/// [`load`] for the node `fqn` (plain name `name`), without a DDS node.
pub fn load_for<C: NodeConfig>(
    fqn: &str,
    name: &str,
    ros_args: &RosArgs,
    defaults: (&str, &str),
) -> Result<Loaded<C>, ParamError> {
    let fqn = fqn.to_owned();
    let mut set = merged(ros_args, &fqn, name, C::NODE_NAME, defaults, C::TAG_KEY)?;
    let suite_set = take_group(&mut set, "suite");
    let use_sim_time = match set.remove("use_sim_time") {
        None => false,
        Some(p) => match p.value {
            ParamValue::Bool(b) => b,
            other => {
                return Err(ParamError::Invalid {
                    key: "use_sim_time".to_owned(),
                    origin: p.origin.to_string(),
                    node: fqn,
                    msg: format!("expected true or false, got {}", other.type_name()),
                });
            }
        },
    };
    let config = from_params::<C>(&set)?;
    let suite = from_params::<SuiteParams>(&suite_set)?;
    Ok(Loaded {
        config,
        suite,
        use_sim_time,
    })
}

/// Shipped defaults of a config without a parameter file of its own, as parameter-file
/// text (generated from `C::default()`).
pub fn generated_defaults<C: NodeConfig + Default>() -> Result<String, ParamError> {
    riskmerge_params::to_param_yaml(C::NODE_NAME, &C::default())
}

/// Loads a second config `C` inside another node's process (e.g. the sensors in
/// sim_bridge): entries for `/<C::NODE_NAME>` of every `--params-file`, and only the `-p`
/// overrides prefixed with `<C::NODE_NAME>:`.
pub fn load_embedded<C: NodeConfig>(
    ros_args: &RosArgs,
    defaults: (&str, &str),
) -> Result<C, ParamError> {
    let mut only = ros_args.clone();
    only.params.retain(|s| match s {
        ParamSource::File(_) => true,
        ParamSource::Override(o) => o.node.as_deref() == Some(C::NODE_NAME),
    });
    let fqn = format!("/{}", C::NODE_NAME);
    let mut set = merged(
        &only,
        &fqn,
        C::NODE_NAME,
        C::NODE_NAME,
        defaults,
        C::TAG_KEY,
    )?;
    // The shared keys may reach this node through `/**`.
    let _ = take_group(&mut set, "suite");
    set.remove("use_sim_time");
    from_params::<C>(&set)
}

/// Marks a value as set on the command line (for overrides built in code).
pub fn command_line(arg: &str) -> Origin {
    Origin::CommandLine(arg.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_risk_assessment::RiskConfig;
    use riskmerge_risk_assessment::config::{DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME};

    const DEFAULTS: (&str, &str) = (DEFAULT_PARAM_FILE, DEFAULT_PARAM_FILE_NAME);

    fn args(file: &std::path::Path, extra: &[&str]) -> RosArgs {
        let mut a = vec!["--ros-args", "--params-file", file.to_str().unwrap()];
        a.extend_from_slice(extra);
        RosArgs::parse(a).unwrap().0
    }

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("riskmerge_nodes_{}_{name}", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    /// `config/suite.param.yaml` and `SuiteParams::default()` are two copies of the
    /// defaults: they must hold the same keys and values.
    #[test]
    fn shipped_suite_file_equals_the_defaults() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../config/suite.param.yaml");
        let text = std::fs::read_to_string(path).unwrap();
        let mut shipped = ParamFile::parse(&text, path)
            .unwrap()
            .params_for("/any_node");
        assert!(matches!(
            shipped.remove("use_sim_time").map(|p| p.value),
            Some(ParamValue::Bool(true))
        ));
        let shipped = take_group(&mut shipped, "suite");
        assert_eq!(
            from_params::<SuiteParams>(&shipped).unwrap(),
            SuiteParams::default()
        );
        let generated = generated_defaults::<SuiteParams>().unwrap();
        let generated = ParamFile::parse(&generated, "generated")
            .unwrap()
            .params_for("/suite");
        let keys = |s: &ParamSet| {
            let mut k: Vec<String> = s.iter().map(|(k, _)| k.to_owned()).collect();
            k.sort();
            k
        };
        assert_eq!(keys(&shipped), keys(&generated));
    }

    #[test]
    fn suite_keys_and_use_sim_time_are_split_off() {
        let f = write(
            "suite.yaml",
            "/**:\n  ros__parameters:\n    use_sim_time: true\n    suite:\n      seed: 7\n      clock_mode: realtime\nrisk_assessment:\n  ros__parameters:\n    merge:\n      threshold: 0.25\n",
        );
        let a = args(
            &f,
            &["-p", "suite.strategy:=gap50", "-p", "planner:suite.seed:=9"],
        );
        let l =
            load_for::<RiskConfig>("/risk_assessment", "risk_assessment", &a, DEFAULTS).unwrap();
        assert!(l.use_sim_time);
        assert_eq!(l.suite.seed, 7); // the `planner:`-prefixed override is not for this node
        assert_eq!(l.suite.clock_mode, ClockMode::Realtime);
        assert_eq!(l.suite.strategy, Strategy::Gap50);
        assert_eq!(l.suite.rate_hz, 50.0); // default
        assert_eq!(l.config.merge.threshold, 0.25);
        std::fs::remove_file(f).unwrap();
    }

    #[test]
    fn unknown_and_out_of_range_keys_are_named() {
        let f = write(
            "bad.yaml",
            "/**:\n  ros__parameters:\n    suite:\n      sed: 7\n",
        );
        let e = load_for::<RiskConfig>(
            "/risk_assessment",
            "risk_assessment",
            &args(&f, &[]),
            DEFAULTS,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("sed"), "{e}");
        std::fs::remove_file(f).unwrap();
        let f = write(
            "range.yaml",
            "/**:\n  ros__parameters:\n    suite:\n      rate_hz: 0.0\n",
        );
        let e = load_for::<RiskConfig>(
            "/risk_assessment",
            "risk_assessment",
            &args(&f, &[]),
            DEFAULTS,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("rate_hz") && e.contains("range.yaml"), "{e}");
        std::fs::remove_file(f).unwrap();
        let a = RosArgs::parse(["--ros-args", "-p", "use_sim_time:=3"])
            .unwrap()
            .0;
        let e = load_for::<RiskConfig>("/risk_assessment", "risk_assessment", &a, DEFAULTS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("use_sim_time"), "{e}");
    }

    #[test]
    fn embedded_configs_take_only_their_prefixed_overrides() {
        let f = write(
            "emb.yaml",
            "risk_assessment:\n  ros__parameters:\n    merge:\n      tau: 3.0\n",
        );
        let a = args(
            &f,
            &[
                "-p",
                "risk_assessment:merge.threshold:=0.3",
                "-p",
                "suite.seed:=4",
            ],
        );
        let c = load_embedded::<RiskConfig>(&a, DEFAULTS).unwrap();
        assert_eq!(c.merge.tau, 3.0);
        assert_eq!(c.merge.threshold, 0.3);
        std::fs::remove_file(f).unwrap();
    }
}
