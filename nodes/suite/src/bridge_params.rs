//! sim_bridge's run keys ([`BridgeParams`]), beside the scenario configuration in its own
//! `sim_bridge: ros__parameters` section. A library type (not the binary's) so that
//! `riskmerge params gen` documents them with the scenario's keys.

use riskmerge_params::{Checker, NodeConfig, Range};
use riskmerge_run::{MonitorConfig, PerceptionKind, Strategy};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The run keys of sim_bridge's own section (beside the scenario configuration).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct BridgeParams {
    /// The AV's decision strategy (`risk`, `gap50`, `gap85`, `ttc`), for the summary and the
    /// events (the planner is given the same).
    pub strategy: Strategy,
    /// Traffic seed.
    pub seed: u64,
    /// Sensor-noise seed.
    pub sensor_seed: u64,
    /// What sim_bridge publishes for the AV: `ground-truth` (the exact `Surroundings`, as
    /// the in-process runner's default) or `sensors` (raw sensors for the perception node).
    pub perception: PerceptionKind,
    /// A recorder runs: sim_bridge starts only once it reads every pipeline topic, so the
    /// bag holds every message of the run.
    pub record: bool,
    /// A live_view node runs (launchers' `--live`): sim_bridge starts only once it reads
    /// every topic waited for, too (its readers would otherwise stand in for a node's or
    /// the recorder's in the counts).
    pub live: bool,
    /// Lockstep: give up when a step is not answered within this (s, wall clock).
    pub step_timeout_s: f64,
    /// Give up when the other nodes are not discovered within this (s, wall clock).
    pub start_timeout_s: f64,
    /// Lockstep: resend a step's messages when unanswered for this long (s, wall clock).
    pub resend_s: f64,
    /// A node heard on `/diagnostics` and then silent this long (s, wall clock) is reported
    /// dead (check `nodes`, ERROR); nodes publish at least once a second.
    pub node_silence_s: f64,
    /// Real time: the newest `/control/command` is applied while stamped at most this long
    /// before sim_bridge's clock (s, sim time); older, the AV holds (straight wheels,
    /// braking at `hold_decel_mps2`): the drive-by-wire watchdog.
    pub command_timeout_s: f64,
    /// Real time: the hold command's deceleration (m/s², positive; firm, so that an AV left
    /// without commands stops within its lane).
    pub hold_decel_mps2: f64,
    /// Print a progress line on stdout every this many seconds of sim time (`progress:
    /// t=… s, state …, the posteriors of the planner's last risk message`; the launchers show
    /// it in place); 0: none. The run summary stays stdout's last line.
    pub progress_s: f64,
    /// The measurements of the run summary (METHOD §9): τ, Δk, Gipps (defaults: the shipped
    /// risk configuration's), the end rule and the speed windows.
    pub monitor: MonitorConfig,
    /// The scene markers (`/scene/road` once, `/scene/markers` at `scene.rate_hz`).
    pub scene: SceneParams,
}

/// sim_bridge's scene markers for RViz and Foxglove's 3D panel
/// (`riskmerge_sim_bridge::scene`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct SceneParams {
    /// Rate of `/scene/markers` (Hz, sim time): every `round(1 / (rate_hz · dt))`-th step
    /// (at least every step), from the first. Output only: the run is the same at any rate.
    pub rate_hz: f64,
}

impl Default for SceneParams {
    fn default() -> Self {
        SceneParams { rate_hz: 10.0 }
    }
}

impl Default for BridgeParams {
    fn default() -> Self {
        BridgeParams {
            strategy: Strategy::Risk,
            seed: 1,
            sensor_seed: 1,
            perception: PerceptionKind::GroundTruth,
            record: false,
            live: false,
            step_timeout_s: 10.0,
            start_timeout_s: 30.0,
            resend_s: 0.5,
            node_silence_s: 3.0,
            command_timeout_s: 1.0,
            hold_decel_mps2: 4.0,
            progress_s: 1.0,
            monitor: MonitorConfig::default(),
            scene: SceneParams::default(),
        }
    }
}

impl NodeConfig for BridgeParams {
    const NODE_NAME: &'static str = "sim_bridge";

    fn validate(&self, c: &mut Checker) {
        let pos = Range::positive();
        c.range("step_timeout_s", self.step_timeout_s, pos);
        c.range("start_timeout_s", self.start_timeout_s, pos);
        c.range("resend_s", self.resend_s, pos);
        c.range("node_silence_s", self.node_silence_s, pos);
        c.range("command_timeout_s", self.command_timeout_s, pos);
        c.range(
            "hold_decel_mps2",
            self.hold_decel_mps2,
            Range::closed(0.1, 10.0),
        );
        c.range("progress_s", self.progress_s, Range::non_negative());
        c.group("monitor", |c| self.monitor.validate(c));
        c.group("scene", |c| c.range("rate_hz", self.scene.rate_hz, pos));
    }
}
