//! Logical-time helpers: a periodic decision cycle and the "settled" detector. Time is
//! always passed in (`now`, s); nothing reads a clock.

use serde::{Deserialize, Serialize};

use crate::config::SettleConfig;
use crate::inputs::EgoState;

/// Slack for comparing times that are sums of periods (s).
const TIME_EPS: f64 = 1e-9;

/// A decision cycle of fixed period, started on demand.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Cycle {
    period_s: f64,
    next_s: Option<f64>,
}

impl Cycle {
    /// A stopped cycle of the given period.
    pub fn new(period_s: f64) -> Self {
        Cycle {
            period_s,
            next_s: None,
        }
    }

    /// (Re)starts the cycle so that the first tick is at `now`.
    pub fn start(&mut self, now: f64) {
        self.next_s = Some(now);
    }

    /// Stops the cycle.
    pub fn stop(&mut self) {
        self.next_s = None;
    }

    /// True when a decision is due at `now`; then schedules the next one on the period grid
    /// (ticks missed by a coarse caller are skipped, not replayed).
    pub fn due(&mut self, now: f64) -> bool {
        let Some(next) = self.next_s else {
            return false;
        };
        if now + TIME_EPS < next {
            return false;
        }
        let skipped = ((now - next) / self.period_s + TIME_EPS).floor().max(0.0);
        self.next_s = Some(next + (skipped + 1.0) * self.period_s);
        true
    }
}

/// Tracks how long the AV has been centred and aligned in a lane.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SettleTracker {
    since_s: Option<f64>,
}

impl SettleTracker {
    /// Forgets any history.
    pub fn reset(&mut self) {
        self.since_s = None;
    }

    /// Updates with the AV's state at `now`; true once the AV has been in `lane` within the
    /// offset and heading bounds for at least `hold_s`.
    pub fn update(&mut self, ego: &EgoState, lane: u32, cfg: &SettleConfig, now: f64) -> bool {
        let inside = ego.lane == lane
            && ego.lateral_offset_m.abs() < cfg.lateral_offset_m
            && ego.heading_rad.abs() < cfg.heading_rad;
        if !inside {
            self.since_s = None;
            return false;
        }
        let since = *self.since_s.get_or_insert(now);
        now - since + TIME_EPS >= cfg.hold_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycle_ticks_on_its_grid_and_skips_missed_ticks() {
        let mut c = Cycle::new(0.2);
        assert!(!c.due(0.0));
        c.start(1.0);
        let ticks: Vec<bool> = [0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.9, 2.0]
            .iter()
            .map(|&t| c.due(t))
            .collect();
        // 1.9 skips 1.6 and 1.8; next tick at 2.0.
        assert_eq!(ticks, [false, true, false, true, false, true, true, true]);
    }

    #[test]
    fn settle_needs_the_whole_hold_time() {
        let cfg = SettleConfig {
            lateral_offset_m: 0.3,
            heading_rad: 0.03,
            hold_s: 1.0,
        };
        let mut ego = EgoState {
            lane: 2,
            lateral_offset_m: 0.1,
            heading_rad: 0.0,
            speed_mps: 20.0,
            accel_mps2: 0.0,
            length_m: 5.0,
            merge_end_distance_m: None,
        };
        let mut s = SettleTracker::default();
        assert!(!s.update(&ego, 2, &cfg, 0.0));
        assert!(!s.update(&ego, 2, &cfg, 0.9));
        ego.heading_rad = 0.05; // breaks the streak
        assert!(!s.update(&ego, 2, &cfg, 1.0));
        ego.heading_rad = 0.0;
        assert!(!s.update(&ego, 2, &cfg, 1.1));
        assert!(s.update(&ego, 2, &cfg, 2.1));
        assert!(!s.update(&ego, 1, &cfg, 2.2), "wrong lane");
    }
}
