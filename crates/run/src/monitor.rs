//! The measurements of one run, as one reusable piece: [`crate::run::run_one`] and the
//! `sim_bridge` node both drive a [`RunMonitor`], so the in-process summary and the DDS
//! summary come from the same code. It holds the [`Observer`], is fed the planner's
//! events of step k before the simulator's state of step k is sampled, applies the end rule
//! (`post_maneuver_s` after the maneuver ended, or a terminal outcome) and builds the
//! [`RunResult`]. [`summary_json`] is the one-line run summary `sim_bridge` and
//! `riskmerge run` print.
//!
//! What it measures with is a [`MonitorConfig`]: in-process [`ExperimentConfig::monitor`]
//! (τ, Δk and the Gipps parameters of the run's risk configuration), in `sim_bridge` its
//! own `monitor.*` parameters, whose defaults are the same values ([`MonitorConfig::default`]
//! is built from `RiskConfig::default()` and [`Evaluation::default`]).

use riskmerge_msgs::riskmerge_msgs::msg::ManeuverEvent;
use riskmerge_risk_assessment::{Gipps, RiskConfig};
use riskmerge_sim_bridge::{EgoMission, ScenarioKind, StepOutcome, TrafficBackend};
use serde::{Deserialize, Serialize};

use crate::metrics::{HARD_BRAKE_MPS2, change_pct, mean, min, share_below};
use crate::observe::{Observer, ObserverConfig};
use crate::result::{RunDetail, RunResult};
#[cfg(doc)]
use crate::spec::ExperimentConfig;
use crate::spec::{Evaluation, RunSpec, scenario_name};

/// What a [`RunMonitor`] measures with (METHOD §9).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct MonitorConfig {
    /// TTC threshold τ of TET/TIT in the merge (s); the risk node's `merge.tau`.
    pub merge_tau_s: f64,
    /// TTC threshold τ of TET/TIT in the lane change (s); the risk node's `lane_change.tau`.
    pub lane_change_tau_s: f64,
    /// Δk of TET/TIT in the merge (s); the risk node's `metrics.merge_step`.
    pub merge_step_s: f64,
    /// Δk of TET/TIT in the lane change (s); the risk node's `metrics.lane_change_step`.
    pub lane_change_step_s: f64,
    /// Gipps safe gap of the lead-gap margin; the risk node's `metrics.gipps`.
    pub gipps: Gipps,
    /// The run goes on this long after the maneuver ended (s).
    pub post_maneuver_s: f64,
    /// Length of the "before" and "after" windows of the target-lane speed (s).
    pub speed_window_s: f64,
    /// Target-lane vehicles counted for the speed: this far upstream of the AV (m) ...
    pub speed_zone_behind_m: f64,
    /// ... to this far downstream (m).
    pub speed_zone_ahead_m: f64,
}

impl MonitorConfig {
    /// τ, Δk and Gipps of `risk`, the rest from `evaluation`.
    pub fn new(risk: &RiskConfig, evaluation: &Evaluation) -> Self {
        MonitorConfig {
            merge_tau_s: risk.merge.tau,
            lane_change_tau_s: risk.lane_change.tau,
            merge_step_s: risk.metrics.merge_step,
            lane_change_step_s: risk.metrics.lane_change_step,
            gipps: risk.metrics.gipps,
            post_maneuver_s: evaluation.post_maneuver_s,
            speed_window_s: evaluation.speed_window_s,
            speed_zone_behind_m: evaluation.speed_zone_behind_m,
            speed_zone_ahead_m: evaluation.speed_zone_ahead_m,
        }
    }

    /// Records every value outside its range under `key`s relative to the caller's group.
    pub fn validate(&self, c: &mut riskmerge_params::Checker) {
        use riskmerge_params::Range;
        let pos = Range::positive();
        c.range("merge_tau_s", self.merge_tau_s, pos);
        c.range("lane_change_tau_s", self.lane_change_tau_s, pos);
        c.range("merge_step_s", self.merge_step_s, pos);
        c.range("lane_change_step_s", self.lane_change_step_s, pos);
        c.group("gipps", |c| {
            c.range("tau", self.gipps.tau, Range::non_negative());
            c.range("b_av", self.gipps.b_av, pos);
            c.range("b_lead", self.gipps.b_lead, pos);
        });
        c.range(
            "post_maneuver_s",
            self.post_maneuver_s,
            Range::non_negative(),
        );
        c.range("speed_window_s", self.speed_window_s, pos);
        c.range(
            "speed_zone_behind_m",
            self.speed_zone_behind_m,
            Range::non_negative(),
        );
        c.range(
            "speed_zone_ahead_m",
            self.speed_zone_ahead_m,
            Range::non_negative(),
        );
    }
}

impl Default for MonitorConfig {
    /// The shipped risk configuration's values and [`Evaluation::default`].
    fn default() -> Self {
        MonitorConfig::new(&RiskConfig::default(), &Evaluation::default())
    }
}

/// Measurements of one run.
#[derive(Debug, Clone)]
pub struct RunMonitor {
    spec: RunSpec,
    obs: Observer,
    detail: RunDetail,
    post_maneuver_s: f64,
}

impl RunMonitor {
    /// A monitor for `spec` measuring with `cfg`, on a simulator of step `dt` (s) whose AV
    /// has `mission`.
    pub fn new(spec: RunSpec, cfg: &MonitorConfig, dt: f64, mission: &EgoMission) -> Self {
        let (tau, dk) = match spec.kind {
            ScenarioKind::Merge => (cfg.merge_tau_s, cfg.merge_step_s),
            ScenarioKind::LaneChange => (cfg.lane_change_tau_s, cfg.lane_change_step_s),
        };
        let obs = Observer::new(ObserverConfig {
            tau,
            dk_steps: ((dk / dt).round() as u64).max(1),
            dt,
            gipps: cfg.gipps,
            target_lane: mission.target_lane,
            speed_zone_behind_m: cfg.speed_zone_behind_m,
            speed_zone_ahead_m: cfg.speed_zone_ahead_m,
            speed_window_s: cfg.speed_window_s,
        });
        RunMonitor {
            spec,
            obs,
            detail: RunDetail::new(spec),
            post_maneuver_s: cfg.post_maneuver_s,
        }
    }

    /// The planner's events of step `step` at time `now`.
    pub fn events(&mut self, step: u64, now: f64, events: &[ManeuverEvent]) {
        self.obs.events(step, now, events);
        self.detail.events += events.len() as u32;
    }

    /// Samples the simulator at step `step` (after [`RunMonitor::events`] of that step).
    pub fn sample(&mut self, sim: &dyn TrafficBackend, step: u64) {
        self.obs.sample(sim, step);
    }

    /// The maneuver ended `post_maneuver_s` ago: the run is over (before stepping).
    pub fn finished(&mut self, now: f64) -> bool {
        let done = self
            .obs
            .maneuver_end
            .is_some_and(|t| now >= t + self.post_maneuver_s - 1e-9);
        if done {
            self.detail.outcome = "finished".to_string();
        }
        done
    }

    /// Records a terminal simulator outcome (or an invalid command).
    pub fn terminal(&mut self, o: &StepOutcome) {
        self.detail.outcome = match o {
            StepOutcome::Collision(c) => {
                self.detail.collision = Some(*c);
                format!(
                    "collision of vehicles {} and {} at t = {:.2} s",
                    c.a, c.b, c.time
                )
            }
            StepOutcome::EgoOffRoad { time, reason } => {
                self.detail.off_road = true;
                format!("AV off road ({reason:?}) at t = {time:.2} s")
            }
            StepOutcome::EgoFinished { time } => {
                format!("AV reached the road end at t = {time:.2} s")
            }
            StepOutcome::TimeLimit { time } => format!("time limit at t = {time:.2} s"),
            StepOutcome::InvalidCommand => "invalid command".to_string(),
            StepOutcome::Running => "running".to_string(),
        };
    }

    /// Sets the outcome text (e.g. a lockstep timeout).
    pub fn set_outcome(&mut self, text: impl Into<String>) {
        self.detail.outcome = text.into();
    }

    /// The result, as `run_one` returns it.
    pub fn finish(self, sim: &dyn TrafficBackend, final_state: u8, steps: u64) -> RunResult {
        let RunMonitor {
            spec,
            obs,
            mut detail,
            ..
        } = self;
        detail.final_state = final_state;
        detail.outcome = format!("{} (planner state {})", detail.outcome, final_state);
        detail.sim_time_s = sim.time() - sim.run_start_time();
        detail.steps = steps;
        let (before, after) = obs.speed_windows();
        let duration = match (obs.prepare, obs.maneuver_end) {
            (Some((_, a)), Some(b)) => Some(b - a),
            _ => None,
        };
        let collisions = u32::from(detail.collision.is_some());
        let result = RunResult {
            scenario: scenario_name(spec.kind).to_string(),
            condition: spec.condition.name().to_string(),
            strategy: spec.strategy.name().to_string(),
            seed: spec.seed,
            completed: obs.maneuver_end.is_some(),
            collisions,
            tet_s: obs.surrogate.tet,
            tit: obs.surrogate.tit,
            duration_s: duration,
            min_lead_gap_margin_m: min(&obs.margins),
            mean_lead_gap_margin_m: mean(&obs.margins),
            lag_hard_brake_share: share_below(&obs.lag_accels, HARD_BRAKE_MPS2),
            mean_lag_accel: mean(&obs.lag_accels),
            target_lane_speed_change_pct: change_pct(&before, &after),
            detail: RunDetail::default(),
        };
        detail.margins = obs.margins;
        detail.lag_accels = obs.lag_accels;
        RunResult { detail, ..result }
    }
}

/// The run summary printed by `sim_bridge`: the `summary.json` run fields plus how the
/// run ended.
pub fn summary_json(r: &RunResult) -> serde_json::Value {
    serde_json::json!({
        "run": r,
        "outcome": r.detail.outcome,
        "steps": r.detail.steps,
        "sim_time_s": r.detail.sim_time_s,
        "final_state": r.detail.final_state,
        "events": r.detail.events,
        "margin_samples": r.detail.margins.len(),
        "lag_samples": r.detail.lag_accels.len(),
    })
}
