//! The run parameters sim_bridge still reads from the `suite.*` group on this branch
//! (transitional: per CONTRACT they move into sim_bridge's own section, helper `run`), and
//! the loading of another node's entries that only sim_bridge still does
//! ([`load_embedded`]). The other node binaries read [`riskmerge_node::params::SuiteParams`]
//! (`clock_mode`, `rate_hz`) only.

use riskmerge_experiment::{PerceptionKind, Strategy};
use riskmerge_node::params::{Loaded, SUITE_GROUP, load_with, merged, take_group};
use riskmerge_params::{Checker, NodeConfig, ParamError, ParamSource, Range, RosArgs, from_params};
use riskmerge_ros::NodeHandle;
use riskmerge_sim_bridge::{Condition, ScenarioKind};
use serde::{Deserialize, Serialize};

pub use riskmerge_node::params::ClockMode;

/// sim_bridge's `suite.*` parameters (the shared two plus the run's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunParams {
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
    /// A node heard on `/diagnostics` and then silent this long (s, wall clock) is
    /// reported dead (check `nodes`, ERROR); nodes publish at least once a second.
    pub node_silence_s: f64,
}

impl Default for RunParams {
    fn default() -> Self {
        let shared = riskmerge_node::params::SuiteParams::default();
        RunParams {
            clock_mode: shared.clock_mode,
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
            rate_hz: shared.rate_hz,
            node_silence_s: 3.0,
        }
    }
}

impl NodeConfig for RunParams {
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

impl RunParams {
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

/// Loads sim_bridge's config `C` with its `suite.*` group read as [`RunParams`].
pub fn load<C: NodeConfig>(
    node: &NodeHandle,
    ros_args: &RosArgs,
    defaults: (&str, &str),
) -> Result<Loaded<C, RunParams>, ParamError> {
    load_with::<C, RunParams>(
        &node.fully_qualified_name(),
        node.name(),
        ros_args,
        defaults,
    )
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
    let _ = take_group(&mut set, SUITE_GROUP);
    let _ = take_group(&mut set, riskmerge_node::params::MAP_GROUP);
    set.remove("use_sim_time");
    from_params::<C>(&set)
}
