//! Read-only queries on the current state (after the last step): ground truth for metrics
//! and simulated sensors. Gaps are bumper to bumper along x (`leader.rear − follower.front`);
//! "in a lane" means lateral overlap with the lane band (see [`crate::road`]).

use serde::{Deserialize, Serialize};

use crate::config::ScenarioConfig;
use crate::detector::DetectorReading;
use crate::index::LaneIndex;
use crate::inflow::InflowStats;
use crate::merging::AcceptedGap;
use crate::road::Road;
use crate::sim::Sim;
use crate::vehicle::{Vehicle, VehicleId, VehicleSnapshot};

/// A neighbouring vehicle and the gap to it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Neighbour {
    /// The neighbour's id.
    pub id: VehicleId,
    /// Bumper-to-bumper gap (m); negative when they overlap along x.
    pub gap: f64,
    /// The neighbour's speed (m/s).
    pub speed: f64,
    /// The neighbour's acceleration over the last step (m/s²).
    pub accel: f64,
}

/// A vehicle and its own leader (in the lane containing its centre), for TTC metrics.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LeaderLink {
    /// The follower.
    pub id: VehicleId,
    /// Its speed (m/s).
    pub speed: f64,
    /// Its lane (by centre).
    pub lane: Option<u8>,
    /// Its leader, if any.
    pub leader: Option<Neighbour>,
}

/// The ground-truth queries over a vehicle list and its lane index (shared by the
/// built-in simulator and the SUMO backend).
pub(crate) struct Truth<'a> {
    pub vehicles: &'a [Vehicle],
    pub index: &'a LaneIndex,
}

impl Truth<'_> {
    /// Ground truth of every vehicle (the AV included), in creation order.
    pub fn vehicles(&self) -> Vec<VehicleSnapshot> {
        self.vehicles
            .iter()
            .enumerate()
            .map(|(slot, v)| v.snapshot(self.index.lane_by_centre(slot)))
            .collect()
    }

    /// Ground truth of one vehicle.
    pub fn vehicle(&self, id: VehicleId) -> Option<VehicleSnapshot> {
        let slot = self.slot_of(id)?;
        Some(self.vehicles[slot].snapshot(self.index.lane_by_centre(slot)))
    }

    fn slot_of(&self, id: VehicleId) -> Option<usize> {
        self.vehicles.iter().position(|v| v.id == id)
    }

    fn neighbour(&self, slot: usize, other: usize, other_ahead: bool) -> Neighbour {
        let (me, o) = (&self.vehicles[slot], &self.vehicles[other]);
        let gap = if other_ahead {
            o.rear() - me.front()
        } else {
            me.rear() - o.front()
        };
        Neighbour {
            id: o.id,
            gap,
            speed: o.v,
            accel: o.a,
        }
    }

    /// Nearest vehicle in `lane` ahead of vehicle `id` (by centre x), whichever lane `id`
    /// is in.
    pub fn leader(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
        let slot = self.slot_of(id)?;
        let v = &self.vehicles[slot];
        let l = self.index.ahead(lane, v.x, v.id)?;
        Some(self.neighbour(slot, l, true))
    }

    /// Nearest vehicle in `lane` behind vehicle `id` (by centre x).
    pub fn follower(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
        let slot = self.slot_of(id)?;
        let v = &self.vehicles[slot];
        let f = self.index.behind(lane, v.x, v.id)?;
        Some(self.neighbour(slot, f, false))
    }

    /// Every vehicle with its own leader (lane of its centre), for TET/TIT over all vehicles.
    pub fn leaders(&self) -> Vec<LeaderLink> {
        self.vehicles
            .iter()
            .enumerate()
            .map(|(slot, v)| {
                let lane = self.index.lane_by_centre(slot);
                let leader = lane
                    .and_then(|k| self.index.ahead(k, v.x, v.id))
                    .map(|l| self.neighbour(slot, l, true));
                LeaderLink {
                    id: v.id,
                    speed: v.v,
                    lane,
                    leader,
                }
            })
            .collect()
    }
}

impl Sim {
    /// Current simulation time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Time the warm-up ended and the AV was inserted (s).
    pub fn run_start_time(&self) -> f64 {
        self.run_start
    }

    /// The configuration this run uses.
    pub fn config(&self) -> &ScenarioConfig {
        &self.cfg
    }

    /// Road geometry.
    pub fn road(&self) -> &Road {
        &self.road
    }

    /// Ground truth of every vehicle (the AV included), in creation order.
    pub fn vehicles(&self) -> Vec<VehicleSnapshot> {
        self.truth().vehicles()
    }

    /// Ground truth of one vehicle.
    pub fn vehicle(&self, id: VehicleId) -> Option<VehicleSnapshot> {
        self.truth().vehicle(id)
    }

    /// Nearest vehicle in `lane` ahead of vehicle `id` (by centre x), whichever lane `id`
    /// is in.
    pub fn leader(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
        self.truth().leader(id, lane)
    }

    /// Nearest vehicle in `lane` behind vehicle `id` (by centre x).
    pub fn follower(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
        self.truth().follower(id, lane)
    }

    /// Every vehicle with its own leader (lane of its centre), for TET/TIT over all vehicles.
    pub fn leaders(&self) -> Vec<LeaderLink> {
        self.truth().leaders()
    }

    fn truth(&self) -> Truth<'_> {
        Truth {
            vehicles: &self.vehicles,
            index: &self.index,
        }
    }

    /// Lead and lag gaps accepted by human merging vehicles so far (warm-up included).
    pub fn accepted_gaps(&self) -> &[AcceptedGap] {
        &self.accepted
    }

    /// Detector counts since the last reset (or the start).
    pub fn detector_counts(&self) -> Vec<DetectorReading> {
        self.detectors
            .iter()
            .map(|d| d.reading(self.time))
            .collect()
    }

    /// Restart every detector's count at the current time.
    pub fn reset_detectors(&mut self) {
        for d in &mut self.detectors {
            d.counts = [0; crate::road::NUM_LANES];
            d.since = self.time;
        }
    }

    /// Arrivals, insertions and unserved demand of every source (freeway lanes, ramp).
    pub fn inflow_stats(&self) -> Vec<InflowStats> {
        self.sources.iter().map(|s| s.stats(self.time)).collect()
    }
}
