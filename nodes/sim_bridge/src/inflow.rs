//! Vehicle generation at the upstream boundary of each freeway lane and of the ramp.
//!
//! Arrivals per source follow shifted-exponential headways `h = h_min + Exp(mean − h_min)`
//! with `mean = 3600 / demand`. Each arrival (with its driver, drawn at arrival from the
//! source's own random stream, so the arrival sequence does not depend on what happens on
//! the road) joins the source's queue. The queue's head is inserted — rear bumper at the
//! entry point, centred in its lane — once that is safe: at its desired speed (capped on
//! the ramp by the ramp entry speed) or else at the last vehicle's speed, whichever first
//! gives an IDM acceleration ≥ −`insertion_max_decel` (never slower than the leader, or
//! the entry speeds of a standing queue would decay vehicle by vehicle). Vehicles that
//! could not enter stay queued and are reported as unserved demand.

use std::collections::VecDeque;

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use riskmerge_dynamics::idm::Leader;
use serde::{Deserialize, Serialize};

use crate::config::ScenarioConfig;
use crate::driver::Driver;

/// An arrival waiting to enter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Pending {
    pub arrival_time: f64,
    pub driver: Driver,
}

/// Counters of one source.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InflowStats {
    /// Lane the source feeds (0 = ramp).
    pub lane: u8,
    /// Demand (veh/h).
    pub demand_veh_h: f64,
    /// Vehicles that arrived (were generated) so far.
    pub arrived: u64,
    /// Vehicles inserted onto the road.
    pub inserted: u64,
    /// Vehicles still waiting to enter (unserved demand).
    pub queued: u64,
    /// Longest wait of any vehicle, inserted or still queued (s).
    pub max_wait_s: f64,
}

/// One entry point.
#[derive(Debug, Clone)]
pub(crate) struct Source {
    pub lane: u8,
    /// x of the rear bumper of an inserted vehicle.
    pub entry_x: f64,
    /// Cap on the insertion speed (ramp), if any.
    pub speed_cap: Option<f64>,
    demand: f64,
    rng: ChaCha8Rng,
    next_arrival: f64,
    queue: VecDeque<Pending>,
    arrived: u64,
    inserted: u64,
    max_wait: f64,
}

/// Where and how fast a queued vehicle may enter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Insertion {
    pub driver: Driver,
    pub speed: f64,
}

impl Source {
    /// A source feeding `lane` at `demand` veh/h (0 = never). The first arrival comes after
    /// one headway from `t0`.
    pub fn new(
        lane: u8,
        entry_x: f64,
        speed_cap: Option<f64>,
        demand: f64,
        mut rng: ChaCha8Rng,
        cfg: &ScenarioConfig,
        t0: f64,
    ) -> Source {
        let first = t0 + headway(&mut rng, demand, cfg.inflow.min_headway_s);
        Source {
            lane,
            entry_x,
            speed_cap,
            demand,
            rng,
            next_arrival: first,
            queue: VecDeque::new(),
            arrived: 0,
            inserted: 0,
            max_wait: 0.0,
        }
    }

    /// Generate the arrivals up to time `now` on a road with `speed_limit` (m/s).
    pub fn generate(&mut self, now: f64, cfg: &ScenarioConfig, speed_limit: f64) {
        while self.next_arrival <= now {
            let driver = Driver::sample(cfg, speed_limit, &mut self.rng);
            self.queue.push_back(Pending {
                arrival_time: self.next_arrival,
                driver,
            });
            self.arrived += 1;
            self.next_arrival += headway(&mut self.rng, self.demand, cfg.inflow.min_headway_s);
        }
    }

    /// Try to insert the queue's head behind `leader` (gap from the entry point to the
    /// leader's rear bumper, and its speed); `None` = the lane is clear ahead.
    pub fn try_insert(
        &mut self,
        leader: Option<(f64, f64)>,
        now: f64,
        cfg: &ScenarioConfig,
    ) -> Option<Insertion> {
        let head = *self.queue.front()?;
        let d = head.driver;
        let lookahead = cfg.inflow.insertion_lookahead;
        let leader = leader.filter(|&(gap, _)| gap < lookahead);
        let mut cap = d.idm.v0;
        if let Some(c) = self.speed_cap {
            cap = cap.min(c);
        }
        // Its desired speed, else the leader's speed: never slower than the leader, or the
        // entry speeds of a standing queue would decay from one vehicle to the next.
        let candidates = [
            cap,
            leader.map_or(cap, |(_, v_lead)| v_lead.clamp(0.0, cap)),
        ];
        let speed = candidates.into_iter().find(|&v| match leader {
            None => true,
            Some((gap_rear, v_lead)) => {
                let gap = gap_rear - d.length;
                gap >= d.idm.s0
                    && d.idm.accel(v, Some(Leader { gap, speed: v_lead }))
                        >= -cfg.inflow.insertion_max_decel
            }
        })?;
        self.queue.pop_front();
        self.inserted += 1;
        self.max_wait = self.max_wait.max(now - head.arrival_time);
        Some(Insertion { driver: d, speed })
    }

    /// Counters so far, at time `now`.
    pub fn stats(&self, now: f64) -> InflowStats {
        let oldest = self
            .queue
            .front()
            .map_or(0.0, |p| (now - p.arrival_time).max(0.0));
        InflowStats {
            lane: self.lane,
            demand_veh_h: self.demand,
            arrived: self.arrived,
            inserted: self.inserted,
            queued: self.queue.len() as u64,
            max_wait_s: self.max_wait.max(oldest),
        }
    }
}

/// One shifted-exponential headway (s); infinite for zero demand.
fn headway(rng: &mut ChaCha8Rng, demand: f64, min: f64) -> f64 {
    if demand <= 0.0 {
        return f64::INFINITY;
    }
    let mean = 3600.0 / demand;
    let u: f64 = rng.random::<f64>();
    // u in [0, 1): 1 − u in (0, 1], so the log is finite.
    min + (mean - min) * -(1.0 - u).ln()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn arrival_rate_matches_demand() {
        let cfg = ScenarioConfig::default();
        let rng = ChaCha8Rng::seed_from_u64(3);
        let mut s = Source::new(1, 0.0, None, 2300.0, rng, &cfg, 0.0);
        s.generate(36_000.0, &cfg, 29.0);
        // 10 h at 2300 veh/h: 23000 arrivals, Poisson-like sd ≈ 150·(1 − h_min/mean).
        let n = s.stats(36_000.0).arrived as f64;
        assert!((n - 23_000.0).abs() < 400.0, "{n}");
        let mut gaps_ok = true;
        let times: Vec<f64> = s.queue.iter().map(|p| p.arrival_time).collect();
        for w in times.windows(2) {
            gaps_ok &= w[1] - w[0] >= cfg.inflow.min_headway_s - 1e-12;
        }
        assert!(gaps_ok);
    }

    #[test]
    fn insertion_waits_for_a_safe_gap() {
        let cfg = ScenarioConfig::default();
        let rng = ChaCha8Rng::seed_from_u64(4);
        let mut s = Source::new(1, 0.0, None, 2300.0, rng, &cfg, 0.0);
        s.generate(10.0, &cfg, 29.0);
        let queued = s.stats(10.0).queued;
        assert!(queued > 0);
        // A stopped leader 3 m from the entry point: nobody fits.
        assert!(s.try_insert(Some((3.0, 0.0)), 10.0, &cfg).is_none());
        // Clear road: the head enters at its desired speed.
        let ins = s.try_insert(None, 10.0, &cfg).expect("clear road");
        assert!((ins.speed - ins.driver.idm.v0).abs() < 1e-12);
        assert_eq!(s.stats(10.0).queued, queued - 1);
    }
}
