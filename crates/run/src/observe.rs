//! What one run measures, step by step, from the simulator's ground truth (METHOD §9).
//!
//! Evaluation instants k lie on a grid of Δk (merge 0.2 s, lane change 0.02 s) anchored at
//! the step the planner reports `prepare_start`, up to and including the step it reports
//! `maneuver_end` (or the end of the run). At each k:
//! - TET/TIT: the TTC of **every** vehicle in the simulation against its own leader (lane
//!   of its centre), the AV included, with τ of the scenario;
//! - from `maneuver_start` on: the Gipps margin to the AV's lead in the target lane and the
//!   acceleration of its lag in the target lane, when there is one.
//!
//! Independently, every 0.2 s of the run, the mean speed of the human vehicles whose
//! centre is in the target lane between `speed_zone_behind_m` upstream and
//! `speed_zone_ahead_m` downstream of the AV; the speed change compares the samples of
//! the `speed_window_s` before `maneuver_start` with those of the `speed_window_s` after
//! `maneuver_end` **\[choice\]**.

use riskmerge_msgs::riskmerge_msgs::msg::ManeuverEvent;
use riskmerge_risk_assessment::{Gipps, SurrogateSafety};
use riskmerge_sim_bridge::{EGO_ID, TrafficBackend};

use crate::metrics::follower_ttc;

/// Steps between two target-lane speed samples.
const SPEED_EVERY: u64 = 10;

/// Settings of an [`Observer`].
#[derive(Debug, Clone, Copy)]
pub struct ObserverConfig {
    /// TTC threshold τ (s).
    pub tau: f64,
    /// Δk in simulation steps.
    pub dk_steps: u64,
    /// Simulation step (s).
    pub dt: f64,
    /// Gipps parameters.
    pub gipps: Gipps,
    /// The mission's target lane.
    pub target_lane: u8,
    /// Speed zone upstream of the AV (m).
    pub speed_zone_behind_m: f64,
    /// Speed zone downstream of the AV (m).
    pub speed_zone_ahead_m: f64,
    /// Speed windows (s).
    pub speed_window_s: f64,
}

/// The measurements of one run.
#[derive(Debug, Clone)]
pub struct Observer {
    cfg: ObserverConfig,
    /// Step and time of `prepare_start`.
    pub prepare: Option<(u64, f64)>,
    /// Time of `maneuver_start`.
    pub maneuver_start: Option<f64>,
    /// Time of `maneuver_end`.
    pub maneuver_end: Option<f64>,
    /// TET/TIT accumulator.
    pub surrogate: SurrogateSafety,
    /// Gipps margins (m) at the evaluation instants of the maneuver.
    pub margins: Vec<f64>,
    /// Lag-vehicle accelerations (m/s²) at the same instants.
    pub lag_accels: Vec<f64>,
    /// (time, mean target-lane speed) samples.
    pub speeds: Vec<(f64, f64)>,
}

impl Observer {
    /// An observer that has seen nothing.
    pub fn new(cfg: ObserverConfig) -> Self {
        Observer {
            surrogate: SurrogateSafety::new(cfg.tau, cfg.dk_steps as f64 * cfg.dt),
            cfg,
            prepare: None,
            maneuver_start: None,
            maneuver_end: None,
            margins: Vec::new(),
            lag_accels: Vec::new(),
            speeds: Vec::new(),
        }
    }

    /// Records the planner's events of the step at `now`.
    pub fn events(&mut self, step: u64, now: f64, events: &[ManeuverEvent]) {
        for e in events {
            match e.event {
                ManeuverEvent::EVENT_PREPARE_START if self.prepare.is_none() => {
                    self.prepare = Some((step, now));
                }
                ManeuverEvent::EVENT_MANEUVER_START if self.maneuver_start.is_none() => {
                    self.maneuver_start = Some(now);
                }
                ManeuverEvent::EVENT_MANEUVER_END if self.maneuver_end.is_none() => {
                    self.maneuver_end = Some(now);
                }
                _ => {}
            }
        }
    }

    /// Samples the simulator's state of step `step` (after [`Observer::events`] of it).
    pub fn sample(&mut self, sim: &dyn TrafficBackend, step: u64) {
        if step.is_multiple_of(SPEED_EVERY) {
            self.sample_speed(sim);
        }
        let Some((p, _)) = self.prepare else {
            return;
        };
        let closed_before = self
            .maneuver_end
            .is_some_and(|t| t + 0.5 * self.cfg.dt < sim.time());
        if closed_before || !(step - p).is_multiple_of(self.cfg.dk_steps.max(1)) {
            return;
        }
        let vehicles = sim.vehicles();
        let links = sim.leaders();
        let ttcs = vehicles.iter().zip(&links).filter_map(|(v, l)| {
            let n = l.leader?;
            Some(follower_ttc(n.gap, v.speed, v.accel, n.speed, n.accel))
        });
        self.surrogate.add_step(ttcs);
        if self.maneuver_start.is_none() {
            return;
        }
        let Some(ego) = sim.ego() else {
            return;
        };
        let lane = self.cfg.target_lane;
        if let Some(lead) = sim.leader(EGO_ID, lane) {
            self.margins
                .push(self.cfg.gipps.margin(lead.gap, ego.speed, lead.speed));
        }
        if let Some(lag) = sim.follower(EGO_ID, lane) {
            self.lag_accels.push(lag.accel);
        }
    }

    fn sample_speed(&mut self, sim: &dyn TrafficBackend) {
        let Some(ego) = sim.ego() else {
            return;
        };
        let (lo, hi) = (
            ego.x - self.cfg.speed_zone_behind_m,
            ego.x + self.cfg.speed_zone_ahead_m,
        );
        let lane = Some(self.cfg.target_lane);
        let (mut sum, mut n) = (0.0, 0usize);
        for v in sim.vehicles() {
            if !v.is_av && v.lane == lane && v.x >= lo && v.x <= hi {
                sum += v.speed;
                n += 1;
            }
        }
        if n > 0 {
            self.speeds.push((sim.time(), sum / n as f64));
        }
    }

    /// Speed samples (before, after) the maneuver; empty when it did not start / end.
    pub fn speed_windows(&self) -> (Vec<f64>, Vec<f64>) {
        let w = self.cfg.speed_window_s;
        let eps = 1e-9;
        let pick = |lo: f64, hi: f64| -> Vec<f64> {
            self.speeds
                .iter()
                .filter(|(t, _)| *t >= lo - eps && *t <= hi + eps)
                .map(|&(_, v)| v)
                .collect()
        };
        let before = self.maneuver_start.map_or(Vec::new(), |t| pick(t - w, t));
        let after = self.maneuver_end.map_or(Vec::new(), |t| pick(t, t + w));
        (before, after)
    }
}
