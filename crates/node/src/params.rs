//! Parameters: each node's typed config from its parameter files and `-p` overrides, as
//! rcl layers them, plus the two groups shared under `/**` that the loader splits off
//! before deserialising the node's own config:
//!
//! - `suite.*` ([`SuiteParams`]: `clock_mode`, `rate_hz`, usually from
//!   `config/suite.param.yaml`) and `use_sim_time`;
//! - `map.*` (the road as every node knows it, from `config/map/<scenario>.param.yaml`),
//!   kept as a raw [`ParamSet`] in [`Loaded::map`]; the nodes that need the road
//!   (sim_bridge, perception, controller) deserialise it, the others ignore it.
//!
//! Layering, as rcl: the library's shipped defaults, then every `--params-file` in order
//! (entries matching the node's fully qualified name, `/**` included), then `-p`. The
//! node's config denies unknown keys, so a misspelt key is still an error naming its file
//! and line. No node reads another node's entries.

use riskmerge_params::doc::{self, ParamDoc};
use riskmerge_params::{
    Checker, NodeConfig, Origin, ParamError, ParamFile, ParamSet, ParamValue, Range, RosArgs,
    from_params,
};
use riskmerge_ros::{NodeHandle, ParameterTable, QosOverrides};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// How simulated time advances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum ClockMode {
    /// A step advances when the controller answered it (deterministic, as fast as possible).
    Lockstep,
    /// Steps on the wall clock at `rate_hz`.
    Realtime,
}

/// The `suite.*` parameters shared by every node (under `/**`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SuiteParams {
    /// `lockstep` or `realtime`.
    pub clock_mode: ClockMode,
    /// Real-time step rate (Hz): sim_bridge's step rate, the controller's hold period.
    pub rate_hz: f64,
    /// How far ahead of the node's clock an input's stamp may be (s): a stamp beyond `now +
    /// max_future_s` is rejected at the boundary (counted, never processed, never advancing
    /// the node's progress), whatever the message type. Several steps of `rate_hz`, so a
    /// node whose `/clock` lags a step behind its inputs still accepts them.
    pub max_future_s: f64,
}

impl Default for SuiteParams {
    fn default() -> Self {
        SuiteParams {
            clock_mode: ClockMode::Lockstep,
            rate_hz: 50.0,
            max_future_s: 0.5,
        }
    }
}

impl SuiteParams {
    /// The documentation of the `/**` section every suite node reads
    /// (`config/suite.param.yaml`): `use_sim_time` (read by the node runtime, not a field)
    /// and `suite.*`.
    pub fn doc() -> Result<riskmerge_params::doc::NodeDoc, ParamError> {
        Ok(
            riskmerge_params::doc::describe_shared(&SuiteParams::default(), "suite")?
                .with_leading(use_sim_time_doc(true, USE_SIM_TIME_DESCRIPTION)),
        )
    }
}

/// What `use_sim_time` means for a node of the suite (the parameter file's comment and
/// what `ros2 param describe` says).
pub const USE_SIM_TIME_DESCRIPTION: &str = "Node time = /clock (published by sim_bridge); the launch scripts pass this file to every node.";

/// `use_sim_time` = `value`, documented as `description`.
pub fn use_sim_time_doc(value: bool, description: &str) -> ParamDoc {
    ParamDoc {
        key: "use_sim_time".into(),
        value: ParamValue::Bool(value),
        unit: None,
        allowed: Vec::new(),
        choices: Vec::new(),
        description: description.into(),
    }
}

impl NodeConfig for SuiteParams {
    const NODE_NAME: &'static str = "suite";

    fn validate(&self, c: &mut Checker) {
        c.range("rate_hz", self.rate_hz, Range::closed(1.0, 1000.0));
        c.range("max_future_s", self.max_future_s, Range::closed(0.01, 60.0));
    }
}

/// A node's loaded parameters.
#[derive(Debug, Clone)]
pub struct Loaded<C, S = SuiteParams> {
    /// The node's typed config.
    pub config: C,
    /// The shared `suite.*` parameters.
    pub suite: S,
    /// The `map.*` entries as given (keys keep their `map.` prefix, so errors name them in
    /// full); empty when no map file was passed.
    pub map: ParamSet,
    /// `use_sim_time`.
    pub use_sim_time: bool,
    /// rclcpp's `qos_overrides.<topic>.publisher|subscription.<policy>` parameters: give
    /// them to the node ([`riskmerge_ros::NodeHandle::set_qos_overrides`]) before it creates
    /// its publishers and subscriptions.
    pub qos_overrides: QosOverrides,
}

impl<C: NodeConfig + JsonSchema, S: NodeConfig + JsonSchema> Loaded<C, S> {
    /// The parameters node `fqn` serves on its parameter services
    /// ([`NodeHandle::serve_parameters`]): its own config, `suite.*` and `use_sim_time`,
    /// with the values it runs with (after the files and `-p`, validated) and the
    /// descriptions and ranges of their types. A node that uses the map adds it
    /// ([`serve_group`] with [`MAP_GROUP`]).
    pub fn parameter_table(&self, fqn: &str) -> Result<ParameterTable, ParamError> {
        let mut table = served(fqn, &self.config)?;
        serve_group(&mut table, &self.suite, SUITE_GROUP)?;
        table.extend_docs([&use_sim_time_doc(
            self.use_sim_time,
            USE_SIM_TIME_DESCRIPTION,
        )]);
        Ok(table)
    }
}

impl<C, S> Loaded<C, S> {
    /// The map (`map.*`) of node `node`; an error naming `map.lane_width_m` and the map
    /// files when no map was given (a node that needs the road cannot guess it).
    pub fn map(&self, node: &str) -> Result<riskmerge_map::MapConfig, ParamError> {
        if self.map.is_empty() {
            return Err(ParamError::Missing {
                key: format!("{MAP_GROUP}.lane_width_m"),
                node: node.to_owned(),
                near: " (no map.* parameters: pass the scenario's map, --params-file config/map/<scenario>.param.yaml)".to_owned(),
            });
        }
        riskmerge_map::MapConfig::from_group(&self.map, node)
    }
}

/// The shared group of the map (`map.*`).
pub const MAP_GROUP: &str = "map";
/// The shared group of the suite (`suite.*`).
pub const SUITE_GROUP: &str = "suite";

/// Removes the keys under `group.` from `set` and returns them without the prefix.
pub fn take_group(set: &mut ParamSet, group: &str) -> ParamSet {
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

/// Removes the keys under `group.` from `set` and returns them as they are (prefix kept).
fn take_group_prefixed(set: &mut ParamSet, group: &str) -> ParamSet {
    let mut out = ParamSet::new();
    for (k, p) in take_group(set, group).iter() {
        out.insert(format!("{group}.{k}"), p.value.clone(), p.origin.clone());
    }
    out
}

/// The parameters the command line gives node `fqn` (plain name `node`): the library
/// defaults (`defaults` = parameter-file text and its name, entries for
/// `/<default_node>`, without any `map.*` entry), then the files and `-p` overrides that
/// apply to it.
pub fn merged(
    ros_args: &RosArgs,
    fqn: &str,
    node: &str,
    default_node: &str,
    defaults: (&str, &str),
    tag: &str,
) -> Result<ParamSet, ParamError> {
    let mut set = ParamFile::parse(defaults.0, defaults.1)?.params_for(&format!("/{default_node}"));
    // The map is never a node default: only the map files (and `-p map.…`) give it.
    let _ = take_group(&mut set, MAP_GROUP);
    set.merge_tagged(ros_args.params_for(fqn, node, tag)?, tag);
    Ok(set)
}

/// Loads config `C` of `node` with the library defaults `defaults` (parameter-file text,
/// name), splitting off `suite.*`, `map.*` and `use_sim_time`.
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
    load_with::<C, SuiteParams>(fqn, name, ros_args, defaults)
}

/// [`load_for`] with the `suite.*` group read as `S` (for a node that still reads more
/// shared keys than [`SuiteParams`]).
pub fn load_with<C: NodeConfig, S: NodeConfig>(
    fqn: &str,
    name: &str,
    ros_args: &RosArgs,
    defaults: (&str, &str),
) -> Result<Loaded<C, S>, ParamError> {
    let set = merged(ros_args, fqn, name, C::NODE_NAME, defaults, C::TAG_KEY)?;
    split(fqn, set)
}

/// [`load_for`] for a node whose own section holds, beside the stage's config `C`, the
/// binary's own parameters `X` (defaults `X::default()`): the keys whose first segment is
/// one of `X`'s go to `X`, the rest to `C`. Both deny unknown keys.
pub fn load_extra<C: NodeConfig, X: NodeConfig + Default>(
    fqn: &str,
    name: &str,
    ros_args: &RosArgs,
    defaults: (&str, &str),
) -> Result<(Loaded<C>, X), ParamError> {
    let mut set = merged(ros_args, fqn, name, C::NODE_NAME, defaults, C::TAG_KEY)?;
    let (text, text_name) = shipped_defaults::<X>()?;
    let mut extra = ParamFile::parse(&text, &text_name)?.params_for(&format!("/{}", X::NODE_NAME));
    let first = |k: &str| k.split('.').next().unwrap_or(k).to_owned();
    let tops: Vec<String> = extra.iter().map(|(k, _)| first(k)).collect();
    let mine: Vec<String> = set
        .iter()
        .filter(|(k, _)| tops.contains(&first(k)))
        .map(|(k, _)| k.to_owned())
        .collect();
    let mut given = ParamSet::new();
    for k in mine {
        if let Some(p) = set.remove(&k) {
            given.insert(k, p.value, p.origin);
        }
    }
    extra.merge(given);
    let x = from_params::<X>(&extra)?;
    Ok((split(fqn, set)?, x))
}

/// Splits the shared groups off a node's merged set and deserialises the rest.
fn split<C: NodeConfig, S: NodeConfig>(
    fqn: &str,
    mut set: ParamSet,
) -> Result<Loaded<C, S>, ParamError> {
    let qos_overrides = QosOverrides::take_from(&mut set, fqn)?;
    let suite_set = take_group(&mut set, SUITE_GROUP);
    let map = take_group_prefixed(&mut set, MAP_GROUP);
    let use_sim_time = match set.remove("use_sim_time") {
        None => false,
        Some(p) => match p.value {
            ParamValue::Bool(b) => b,
            other => {
                return Err(ParamError::Invalid {
                    key: "use_sim_time".to_owned(),
                    origin: p.origin.to_string(),
                    node: fqn.to_owned(),
                    msg: format!("expected true or false, got {}", other.type_name()),
                });
            }
        },
    };
    let config = from_params::<C>(&set)?;
    let suite = from_params::<S>(&suite_set)?;
    Ok(Loaded {
        config,
        suite,
        map,
        use_sim_time,
        qos_overrides,
    })
}

/// Shipped defaults of config `C` as parameter-file text, generated from `C::default()`
/// (the one rule: every node's defaults are its Rust `Default`).
pub fn generated_defaults<C: NodeConfig + Default>() -> Result<String, ParamError> {
    riskmerge_params::default_param_text::<C>()
}

/// Shipped defaults of config `C` as the `defaults` argument of [`load`], [`load_for`]
/// and [`load_extra`]: the parameter-file text of `C::default()` and its name
/// ([`riskmerge_params::defaults_name`]). Every binary loads its defaults this way.
pub fn shipped_defaults<C: NodeConfig + Default>() -> Result<(String, String), ParamError> {
    Ok((
        riskmerge_params::default_param_text::<C>()?,
        riskmerge_params::defaults_name::<C>(),
    ))
}

/// The table of node `fqn` serving `config` (a node's own parameters, keys as in its
/// section), documented by its type ([`doc::describe`]: doc comments, `validate` ranges).
pub fn served<C: NodeConfig + JsonSchema>(
    fqn: &str,
    config: &C,
) -> Result<ParameterTable, ParamError> {
    let mut table = ParameterTable::new(fqn);
    serve_own(&mut table, config)?;
    Ok(table)
}

/// Adds `config`'s parameters (keys as in the node's section) to `table`.
pub fn serve_own<C: NodeConfig + JsonSchema>(
    table: &mut ParameterTable,
    config: &C,
) -> Result<(), ParamError> {
    table.extend_docs(&doc::describe(config)?.params);
    Ok(())
}

/// Adds the shared group `group.*` (`suite`, `map`) with the values of `value` to `table`.
pub fn serve_group<G: NodeConfig + JsonSchema>(
    table: &mut ParameterTable,
    value: &G,
    group: &str,
) -> Result<(), ParamError> {
    table.extend_docs(&doc::describe_shared(value, group)?.params);
    Ok(())
}

/// Marks a value as set on the command line (for overrides built in code).
pub fn command_line(arg: &str) -> Origin {
    Origin::CommandLine(arg.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A node config of the tests (a stand-in for a stage's config).
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
    #[serde(deny_unknown_fields, default)]
    struct Probe {
        /// The probe's threshold.
        threshold: f64,
        /// How deep it looks.
        depth: u32,
    }

    impl Default for Probe {
        fn default() -> Self {
            Probe {
                threshold: 0.5,
                depth: 4,
            }
        }
    }

    impl NodeConfig for Probe {
        const NODE_NAME: &'static str = "probe";
        fn validate(&self, c: &mut Checker) {
            c.range("threshold", self.threshold, Range::closed(0.0, 1.0));
        }
    }

    const DEFAULTS_TEXT: &str = "probe:\n  ros__parameters:\n    threshold: 0.5\n    depth: 4\n";
    const DEFAULTS: (&str, &str) = (DEFAULTS_TEXT, "<probe defaults>");

    fn args(file: &std::path::Path, extra: &[&str]) -> RosArgs {
        let mut a = vec!["--ros-args", "--params-file", file.to_str().unwrap()];
        a.extend_from_slice(extra);
        RosArgs::parse(a).unwrap().0
    }

    fn write(name: &str, text: &str) -> std::path::PathBuf {
        let p = std::env::temp_dir().join(format!("riskmerge_node_{}_{name}", std::process::id()));
        std::fs::write(&p, text).unwrap();
        p
    }

    fn keys(s: &ParamSet) -> Vec<String> {
        let mut k: Vec<String> = s.iter().map(|(k, _)| k.to_owned()).collect();
        k.sort();
        k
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
        let suite = take_group(&mut shipped, SUITE_GROUP);
        assert!(
            shipped.is_empty(),
            "only suite.* and use_sim_time: {:?}",
            keys(&shipped)
        );
        assert_eq!(
            from_params::<SuiteParams>(&suite).unwrap(),
            SuiteParams::default()
        );
        let generated = generated_defaults::<SuiteParams>().unwrap();
        let generated = ParamFile::parse(&generated, "generated")
            .unwrap()
            .params_for("/suite");
        assert_eq!(keys(&suite), keys(&generated));
    }

    #[test]
    fn suite_map_and_use_sim_time_are_split_off() {
        let f = write(
            "suite.yaml",
            "/**:\n  ros__parameters:\n    use_sim_time: true\n    suite:\n      clock_mode: realtime\n    map:\n      lane_width_m: 3.5\nprobe:\n  ros__parameters:\n    threshold: 0.25\n",
        );
        let a = args(
            &f,
            &[
                "-p",
                "suite.rate_hz:=20.0",
                "-p",
                "planner:suite.rate_hz:=9.0",
            ],
        );
        let l = load_for::<Probe>("/probe", "probe", &a, DEFAULTS).unwrap();
        assert!(l.use_sim_time);
        assert_eq!(l.suite.clock_mode, ClockMode::Realtime);
        // The `planner:`-prefixed override is not for this node.
        assert_eq!(l.suite.rate_hz, 20.0);
        assert_eq!(
            l.config,
            Probe {
                threshold: 0.25,
                depth: 4
            }
        );
        assert_eq!(keys(&l.map), ["map.lane_width_m"]);
        assert_eq!(
            l.map.get("map.lane_width_m").map(|p| &p.value),
            Some(&ParamValue::Double(3.5))
        );
        std::fs::remove_file(f).unwrap();
        // Without any file: defaults, no map, wall clock.
        let none = RosArgs::parse(["--ros-args"]).unwrap().0;
        let l = load_for::<Probe>("/probe", "probe", &none, DEFAULTS).unwrap();
        assert_eq!(
            (&l.config, &l.suite, l.use_sim_time),
            (&Probe::default(), &SuiteParams::default(), false)
        );
        assert!(l.map.is_empty());
        let e = l.map("/probe").unwrap_err().to_string();
        assert!(
            e.contains("map.lane_width_m") && e.contains("config/map"),
            "{e}"
        );
    }

    #[test]
    fn the_served_table_is_the_loaded_set() {
        use riskmerge_ros::param_services::NumericRange;
        let a = RosArgs::parse([
            "--ros-args",
            "-p",
            "threshold:=0.25",
            "-p",
            "use_sim_time:=true",
            "-p",
            "suite.rate_hz:=20.0",
            "-p",
            "map.lane_width_m:=3.5",
        ])
        .unwrap()
        .0;
        let l = load_for::<Probe>("/ns/probe", "probe", &a, DEFAULTS).unwrap();
        let t = l.parameter_table("/ns/probe").unwrap();
        assert_eq!(t.node(), "/ns/probe");
        // Its own keys, suite.* and use_sim_time; not the map, which it does not read.
        assert_eq!(
            t.names().collect::<Vec<_>>(),
            [
                "depth",
                "suite.clock_mode",
                "suite.max_future_s",
                "suite.rate_hz",
                "threshold",
                "use_sim_time"
            ]
        );
        let value = |k: &str| t.get(k).map(|s| s.value.clone());
        assert_eq!(value("threshold"), Some(ParamValue::Double(0.25)));
        assert_eq!(value("depth"), Some(ParamValue::Integer(4)));
        assert_eq!(value("suite.rate_hz"), Some(ParamValue::Double(20.0)));
        assert_eq!(
            value("suite.clock_mode"),
            Some(ParamValue::String("lockstep".into()))
        );
        assert_eq!(value("use_sim_time"), Some(ParamValue::Bool(true)));
        let th = t.get("threshold").unwrap();
        assert_eq!(th.description, "The probe's threshold.");
        assert_eq!(th.range, Some(NumericRange::Float(0.0, 1.0)));
        assert_eq!(
            t.get("use_sim_time").unwrap().description,
            USE_SIM_TIME_DESCRIPTION
        );
        // A node that drives on the map adds it.
        let mut t = t;
        let map = riskmerge_map::MapConfig::merge();
        serve_group(&mut t, &map, MAP_GROUP).unwrap();
        assert_eq!(
            t.get("map.lane_width_m").map(|s| s.value.clone()),
            Some(ParamValue::Double(map.lane_width_m))
        );
    }

    #[test]
    fn the_map_comes_from_the_map_file_only() {
        let shipped = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../config/map/lane_change.param.yaml"
        );
        // A node default under `map.` is not a map.
        let defaults =
            "probe:\n  ros__parameters:\n    threshold: 0.5\n    map:\n      lane_width_m: 9.0\n";
        let a = RosArgs::parse([
            "--ros-args",
            "--params-file",
            shipped,
            "-p",
            "map.lane_width_m:=3.5",
        ])
        .unwrap()
        .0;
        let l = load_for::<Probe>("/probe", "probe", &a, (defaults, "<d>")).unwrap();
        let mut expected = riskmerge_map::MapConfig::lane_change();
        expected.lane_width_m = 3.5;
        assert_eq!(l.map("/probe").unwrap(), expected);
        let bad = RosArgs::parse([
            "--ros-args",
            "--params-file",
            shipped,
            "-p",
            "map.lane_width_m:=-1.0",
        ])
        .unwrap()
        .0;
        let l = load_for::<Probe>("/probe", "probe", &bad, (defaults, "<d>")).unwrap();
        let e = l.map("/probe").unwrap_err().to_string();
        assert!(e.contains("map.lane_width_m"), "{e}");
    }

    /// The binary's own keys beside a stage config.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct Extra {
        length_m: f64,
        run: ExtraRun,
    }

    #[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    struct ExtraRun {
        label: String,
        seed: u64,
    }

    impl Default for Extra {
        fn default() -> Self {
            Extra {
                length_m: 5.0,
                run: ExtraRun::default(),
            }
        }
    }

    impl NodeConfig for Extra {
        const NODE_NAME: &'static str = "probe";
        fn validate(&self, c: &mut Checker) {
            c.range("length_m", self.length_m, Range::positive());
        }
    }

    #[test]
    fn a_binarys_own_keys_are_split_from_the_stage_config() {
        let a = RosArgs::parse([
            "--ros-args",
            "-p",
            "run.label:=merge/x",
            "-p",
            "depth:=9",
            "-p",
            "suite.rate_hz:=10.0",
        ])
        .unwrap()
        .0;
        let (l, x) = load_extra::<Probe, Extra>("/probe", "probe", &a, DEFAULTS).unwrap();
        assert_eq!(
            l.config,
            Probe {
                threshold: 0.5,
                depth: 9
            }
        );
        assert_eq!(l.suite.rate_hz, 10.0);
        assert_eq!(
            x,
            Extra {
                length_m: 5.0,
                run: ExtraRun {
                    label: "merge/x".into(),
                    seed: 0
                }
            }
        );
        let a = RosArgs::parse(["--ros-args", "-p", "run.sed:=3"])
            .unwrap()
            .0;
        let e = load_extra::<Probe, Extra>("/probe", "probe", &a, DEFAULTS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("run.sed"), "{e}");
        let a = RosArgs::parse(["--ros-args", "-p", "length_m:=0.0"])
            .unwrap()
            .0;
        let e = load_extra::<Probe, Extra>("/probe", "probe", &a, DEFAULTS)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("length_m") && e.contains("-p length_m:=0.0"),
            "{e}"
        );
    }

    #[test]
    fn another_nodes_entries_are_not_read() {
        let f = write(
            "other.yaml",
            "planner:\n  ros__parameters:\n    scenario: lane_change\nprobe:\n  ros__parameters:\n    depth: 7\n",
        );
        let l = load_for::<Probe>(
            "/probe",
            "probe",
            &args(&f, &["-p", "planner:depth:=1"]),
            DEFAULTS,
        )
        .unwrap();
        assert_eq!(l.config.depth, 7);
        std::fs::remove_file(f).unwrap();
    }

    #[test]
    fn unknown_and_out_of_range_keys_are_named() {
        // A key that moved out of `suite.*` (now sim_bridge's `seed`) is unknown there.
        let f = write(
            "bad.yaml",
            "/**:\n  ros__parameters:\n    suite:\n      seed: 7\n",
        );
        let e = load_for::<Probe>("/probe", "probe", &args(&f, &[]), DEFAULTS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("seed") && e.contains("bad.yaml"), "{e}");
        std::fs::remove_file(f).unwrap();
        let f = write(
            "range.yaml",
            "/**:\n  ros__parameters:\n    suite:\n      rate_hz: 0.0\n",
        );
        let e = load_for::<Probe>("/probe", "probe", &args(&f, &[]), DEFAULTS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("rate_hz") && e.contains("range.yaml"), "{e}");
        std::fs::remove_file(f).unwrap();
        let a = RosArgs::parse(["--ros-args", "-p", "use_sim_time:=3"])
            .unwrap()
            .0;
        let e = load_for::<Probe>("/probe", "probe", &a, DEFAULTS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("use_sim_time"), "{e}");
        let a = RosArgs::parse(["--ros-args", "-p", "treshold:=0.3"])
            .unwrap()
            .0;
        let e = load_for::<Probe>("/probe", "probe", &a, DEFAULTS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("treshold"), "{e}");
    }
}
