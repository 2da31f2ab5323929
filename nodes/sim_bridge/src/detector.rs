//! Loop detectors: count vehicles whose centre crosses a given x, per lane (lane of the
//! centre at the crossing), to give the realised flow in veh/h/lane.

use serde::{Deserialize, Serialize};

use crate::road::NUM_LANES;

/// Counts of one detector since `since`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DetectorReading {
    /// Detector position (m).
    pub x: f64,
    /// Counting started at this simulation time (s).
    pub since: f64,
    /// Counting stopped at this simulation time (s) (the current time).
    pub until: f64,
    /// Vehicles counted per lane (index = lane number; lane 0 = merge lane).
    pub counts: [u64; NUM_LANES],
}

impl DetectorReading {
    /// Realised flow in `lane` (veh/h); 0 before any time has passed.
    pub fn flow_veh_h(&self, lane: u8) -> f64 {
        let span = self.until - self.since;
        if span <= 0.0 {
            return 0.0;
        }
        let n = self.counts.get(usize::from(lane)).copied().unwrap_or(0);
        n as f64 * 3600.0 / span
    }

    /// Mean realised flow over the freeway lanes 1..=3 (veh/h/lane).
    pub fn mean_freeway_flow_veh_h(&self) -> f64 {
        (1..=3).map(|k| self.flow_veh_h(k)).sum::<f64>() / 3.0
    }
}

/// One detector.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Detector {
    pub x: f64,
    pub since: f64,
    pub counts: [u64; NUM_LANES],
}

impl Detector {
    pub fn new(x: f64, since: f64) -> Detector {
        Detector {
            x,
            since,
            counts: [0; NUM_LANES],
        }
    }

    /// Count a vehicle that moved from `x_old` to `x_new` in `lane`.
    pub fn observe(&mut self, x_old: f64, x_new: f64, lane: Option<u8>) {
        if x_old < self.x
            && x_new >= self.x
            && let Some(c) = lane.and_then(|k| self.counts.get_mut(usize::from(k)))
        {
            *c += 1;
        }
    }

    pub fn reading(&self, now: f64) -> DetectorReading {
        DetectorReading {
            x: self.x,
            since: self.since,
            until: now,
            counts: self.counts,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_crossings_once() {
        let mut d = Detector::new(100.0, 0.0);
        d.observe(99.0, 100.0, Some(2));
        d.observe(100.0, 101.0, Some(2));
        d.observe(98.0, 99.9, Some(2));
        d.observe(99.5, 100.5, Some(1));
        d.observe(99.5, 100.5, None);
        let r = d.reading(36.0);
        assert_eq!(r.counts, [0, 1, 1, 0]);
        assert!((r.flow_veh_h(2) - 100.0).abs() < 1e-9);
        assert!((r.mean_freeway_flow_veh_h() - 200.0 / 3.0).abs() < 1e-9);
    }
}
