//! sim_bridge's parameters: only its own entries (`sim_bridge` and `/**`) and `-p`, as rcl
//! gives them, in four parts:
//!
//! - `suite.*` and `use_sim_time` (under `/**`, shared by every node): the clock mode and
//!   the real-time rate;
//! - `map.*` (`config/map/<scenario>.param.yaml`): the road every node is given; checked
//!   against the simulator's road, so perception and the controller cannot drive on another;
//! - the run's own keys ([`BridgeParams`]: `strategy`, `seed`, `sensor_seed`, `perception`,
//!   `record`, the timeouts and `monitor.*`, the measurements of the summary);
//! - everything else: the scenario configuration (`riskmerge_sim_bridge::ScenarioConfig`,
//!   `kind`, `condition`, `warm_up_s`, `backend`, …, defaults `ScenarioConfig::default()`,
//!   written to `config/sim_bridge.param.yaml` by `riskmerge params gen`).
//!
//! The sensors' configuration (`/sensors` entries) is the simulated sensors' own.

use riskmerge_map::MapConfig;
use riskmerge_node::NodeError;
use riskmerge_node::params::{
    MAP_GROUP, SUITE_GROUP, SuiteParams, merged, serve_group, serve_own, served, shipped_defaults,
    take_group, use_sim_time_doc,
};
use riskmerge_params::{
    NodeConfig, ParamError, ParamFile, ParamSet, ParamValue, RosArgs, from_params,
};
use riskmerge_run::RunSpec;
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::ScenarioConfig;
use riskmerge_suite::bridge_params::BridgeParams;
use riskmerge_suite::embedded::load_embedded;

/// Everything the node is configured with.
pub struct Setup {
    /// The simulator's scenario.
    pub sim: ScenarioConfig,
    /// The shared `suite.*` parameters (clock mode, rate).
    pub suite: SuiteParams,
    /// The run keys.
    pub run: BridgeParams,
    /// The simulated sensors.
    pub sensors: SensorsConfig,
    /// The map the other nodes were given, if any.
    pub map: Option<MapConfig>,
    /// rclcpp's `qos_overrides.*` for sim_bridge's publishers and subscriptions.
    pub qos_overrides: riskmerge_ros::QosOverrides,
    /// `use_sim_time` as given (`/**` passes it to every node); sim_bridge does not read
    /// it, it is only reported on its parameter services.
    pub use_sim_time: bool,
}

/// What sim_bridge's `use_sim_time` says on its parameter services.
const USE_SIM_TIME: &str = "Not read by sim_bridge: it is the clock (it publishes /clock) and runs on its \
                            simulation's time; reported as given (config/suite.param.yaml gives every node true).";

impl Setup {
    /// The parameters sim_bridge serves on its parameter services: the scenario, the run
    /// keys, `suite.*`, the map `map` it drives on (given or the scenario's) and
    /// `use_sim_time`, with the values it runs with.
    pub fn parameter_table(
        &self,
        fqn: &str,
        map: &MapConfig,
    ) -> Result<riskmerge_ros::ParameterTable, ParamError> {
        let mut table = served(fqn, &self.sim)?;
        serve_own(&mut table, &self.run)?;
        serve_group(&mut table, &self.suite, SUITE_GROUP)?;
        serve_group(&mut table, map, MAP_GROUP)?;
        table.extend_docs([&use_sim_time_doc(self.use_sim_time, USE_SIM_TIME)]);
        Ok(table)
    }

    /// The run: the scenario's kind and condition, the strategy and the traffic seed.
    pub fn spec(&self) -> RunSpec {
        RunSpec {
            kind: self.sim.kind,
            condition: self.sim.condition,
            strategy: self.run.strategy,
            seed: self.run.seed,
        }
    }
}

/// The first segments of the keys of `C`'s parameters.
fn top_keys<C: NodeConfig + Default>() -> Result<Vec<String>, ParamError> {
    let (text, text_name) = shipped_defaults::<C>()?;
    let set = ParamFile::parse(&text, &text_name)?.params_for(&format!("/{}", C::NODE_NAME));
    let mut tops: Vec<String> = set
        .iter()
        .map(|(k, _)| k.split('.').next().unwrap_or(k).to_owned())
        .collect();
    tops.dedup();
    Ok(tops)
}

/// Moves the keys of `set` whose first segment is in `tops` into a new set.
fn take_keys(set: &mut ParamSet, tops: &[String]) -> ParamSet {
    let first = |k: &str| k.split('.').next().unwrap_or(k).to_owned();
    let mine: Vec<String> = set
        .iter()
        .filter(|(k, _)| tops.contains(&first(k)))
        .map(|(k, _)| k.to_owned())
        .collect();
    let mut out = ParamSet::new();
    for k in mine {
        if let Some(p) = set.remove(&k) {
            out.insert(k, p.value, p.origin);
        }
    }
    out
}

/// The parameters of node `fqn` (plain name `name`).
pub fn configure_for(fqn: &str, name: &str, ros_args: &RosArgs) -> Result<Setup, NodeError> {
    let (text, text_name) = shipped_defaults::<ScenarioConfig>()?;
    let mut set = merged(
        ros_args,
        fqn,
        name,
        ScenarioConfig::NODE_NAME,
        (&text, &text_name),
        ScenarioConfig::TAG_KEY,
    )?;
    let qos_overrides = riskmerge_ros::QosOverrides::take_from(&mut set, fqn)?;
    let suite = from_params::<SuiteParams>(&take_group(&mut set, "suite"))?;
    // use_sim_time: sim_bridge is the clock; it reads no time but its simulation's (the
    // value is only reported on the parameter services).
    let use_sim_time = match set.remove("use_sim_time").map(|p| p.value) {
        None => false,
        Some(ParamValue::Bool(b)) => b,
        Some(other) => {
            return Err(NodeError::Config(format!(
                "{fqn}: parameter `use_sim_time`: expected true or false, got {}",
                other.type_name()
            )));
        }
    };
    let map = MapConfig::take_from(&mut set, fqn)?;
    let run_set = take_keys(&mut set, &top_keys::<BridgeParams>()?);
    let run = from_params::<BridgeParams>(&run_set)?;
    let sim = from_params::<ScenarioConfig>(&set)?;
    let (sensors_text, sensors_name) = shipped_defaults::<SensorsConfig>()?;
    // The sensors' entries only (`/sensors` of the files, `-p sensors:…`).
    let sensors = load_embedded::<SensorsConfig>(ros_args, (&sensors_text, &sensors_name))?;
    if !run.strategy.fits(sim.kind) {
        return Err(NodeError::Config(format!(
            "{fqn}: parameter `strategy` = {} does not apply to `kind` = {}",
            run.strategy.name(),
            riskmerge_run::spec::scenario_name(sim.kind)
        )));
    }
    let setup = Setup {
        sim,
        suite,
        run,
        sensors,
        map,
        qos_overrides,
        use_sim_time,
    };
    Ok(setup)
}

/// Checks that the map the other nodes were given is the simulator's road (the values
/// perception and the controller use: lane width, lowest lane, merge-lane end).
pub fn check_map(
    fqn: &str,
    map: &MapConfig,
    road: &riskmerge_sim_bridge::road::Road,
) -> Result<(), NodeError> {
    let mut differ = Vec::new();
    if map.lane_width_m != road.lane_width {
        differ.push(format!(
            "map.lane_width_m = {} but the road's is {}",
            map.lane_width_m, road.lane_width
        ));
    }
    if map.lowest_lane != road.rightmost_lane() {
        differ.push(format!(
            "map.lowest_lane = {} but the road's is {}",
            map.lowest_lane,
            road.rightmost_lane()
        ));
    }
    if map.merge_end_x_m != road.merge_end_x() {
        differ.push(format!(
            "map.merge_end_x_m = {:?} but the road's is {:?}",
            map.merge_end_x_m,
            road.merge_end_x()
        ));
    }
    if differ.is_empty() {
        Ok(())
    } else {
        Err(NodeError::Config(format!(
            "{fqn}: the map given is not the simulated road ({}); pass the scenario's map file",
            differ.join("; ")
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use riskmerge_run::{PerceptionKind, Strategy};
    use riskmerge_sim_bridge::{Condition, ScenarioKind};

    fn args(extra: &[&str]) -> RosArgs {
        let mut a = vec!["--ros-args"];
        a.extend_from_slice(extra);
        RosArgs::parse(a).expect("arguments").0
    }

    #[test]
    fn own_keys_split_from_the_scenario() {
        let a = args(&[
            "-p",
            "kind:=lane-change",
            "-p",
            "seed:=7",
            "-p",
            "strategy:=ttc",
            "-p",
            "perception:=sensors",
            "-p",
            "warm_up_s:=20",
            "-p",
            "monitor.post_maneuver_s:=2.5",
            "-p",
            "suite.clock_mode:=realtime",
            "-p",
            "planner:seed:=9",
            "-p",
            "use_sim_time:=true",
        ]);
        let s = configure_for("/sim_bridge", "sim_bridge", &a).expect("configures");
        assert_eq!(s.sim.kind, ScenarioKind::LaneChange);
        assert_eq!(s.sim.warm_up_s, 20.0);
        assert_eq!(s.run.seed, 7); // the `planner:`-prefixed override is not for this node
        assert_eq!(s.run.strategy, Strategy::Ttc);
        assert_eq!(s.run.perception, PerceptionKind::Sensors);
        assert_eq!(s.run.monitor.post_maneuver_s, 2.5);
        assert_eq!(s.run.sensor_seed, BridgeParams::default().sensor_seed);
        assert_eq!(
            s.suite.clock_mode,
            riskmerge_node::params::ClockMode::Realtime
        );
        assert!(s.map.is_none());
        let spec = s.spec();
        assert_eq!(
            (spec.kind, spec.condition, spec.seed),
            (ScenarioKind::LaneChange, Condition::NearCongested, 7)
        );
    }

    #[test]
    fn monitor_defaults_are_the_risk_configuration() {
        let risk = riskmerge_risk_assessment::RiskConfig::default();
        let m = BridgeParams::default().monitor;
        assert_eq!(m.merge_tau_s, risk.merge.tau);
        assert_eq!(m.lane_change_tau_s, risk.lane_change.tau);
        assert_eq!(m.merge_step_s, risk.metrics.merge_step);
        assert_eq!(m.lane_change_step_s, risk.metrics.lane_change_step);
        assert_eq!(m.gipps, risk.metrics.gipps);
        assert_eq!(m, riskmerge_run::ExperimentConfig::default().monitor());
    }

    /// The error of configuring with `a` (which must fail: `what`).
    fn fails(a: &RosArgs, what: &str) -> NodeError {
        match configure_for("/sim_bridge", "sim_bridge", a) {
            Ok(_) => panic!("configured despite {what}"),
            Err(e) => e,
        }
    }

    #[test]
    fn bad_keys_and_values_are_named() {
        let e = fails(&args(&["-p", "sed:=3"]), "unknown key");
        assert!(e.to_string().contains("sed"), "{}", e.to_string());
        assert_eq!(e.exit_code(), 2);
        let e = fails(&args(&["-p", "monitor.speed_window_s:=0.0"]), "range");
        assert!(
            e.to_string().contains("monitor.speed_window_s"),
            "{}",
            e.to_string()
        );
        let e = fails(&args(&["-p", "strategy:=ttc"]), "mismatch");
        assert!(
            e.to_string().contains("strategy") && e.to_string().contains("merge"),
            "{}",
            e.to_string()
        );
        let e = fails(&args(&["-p", "map.lane_width_m:=-1.0"]), "map");
        assert!(
            e.to_string().contains("map.lane_width_m"),
            "{}",
            e.to_string()
        );
    }

    #[test]
    fn the_shipped_maps_are_the_simulated_roads() {
        for (kind, map) in [
            (ScenarioKind::Merge, MapConfig::merge()),
            (ScenarioKind::LaneChange, MapConfig::lane_change()),
        ] {
            let cfg = ScenarioConfig::new(kind, Condition::NearCongested);
            let sim = riskmerge_sim_bridge::Sim::new(&cfg, &map, 1).expect("simulator");
            check_map("/sim_bridge", &map, sim.road()).expect("same road");
        }
        let sim = riskmerge_sim_bridge::Sim::new(
            &ScenarioConfig::new(ScenarioKind::Merge, Condition::NearCongested),
            &MapConfig::merge(),
            1,
        )
        .expect("simulator");
        let e =
            check_map("/sim_bridge", &MapConfig::lane_change(), sim.road()).expect_err("differs");
        assert!(
            e.to_string().contains("map.lowest_lane")
                && e.to_string().contains("map.merge_end_x_m"),
            "{}",
            e.to_string()
        );
    }
}
