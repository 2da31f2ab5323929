//! Ground-truth queries of [`SumoSim`], the same as the built-in simulator's (shared code
//! in `crate::queries::Truth`), plus the record of human merges.

use crate::config::ScenarioConfig;
use crate::detector::DetectorReading;
use crate::ego::{EgoMission, EgoState, ego_state, mission_of};
use crate::merging::AcceptedGap;
use crate::queries::{LeaderLink, Neighbour, Truth};
use crate::road::{MERGE_TARGET_LANE, Road};
use crate::sumo::sim::SumoSim;
use crate::vehicle::{Origin, VehicleId, VehicleSnapshot};

impl SumoSim {
    fn truth(&self) -> Truth<'_> {
        Truth {
            vehicles: &self.vehicles,
            index: &self.index,
        }
    }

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

    /// Road geometry (the same as the built-in simulator's).
    pub fn road(&self) -> &Road {
        &self.road
    }

    /// The AV's state.
    pub fn ego(&self) -> Option<EgoState> {
        ego_state(self.ego, &self.vehicles, &self.road)
    }

    /// The AV's start and target lanes.
    pub fn mission(&self) -> EgoMission {
        mission_of(&self.cfg, self.slow_vehicle)
    }

    /// Ground truth of every vehicle (the AV included).
    pub fn vehicles(&self) -> Vec<VehicleSnapshot> {
        self.truth().vehicles()
    }

    /// Ground truth of one vehicle.
    pub fn vehicle(&self, id: VehicleId) -> Option<VehicleSnapshot> {
        self.truth().vehicle(id)
    }

    /// Nearest vehicle in `lane` ahead of vehicle `id` (by centre x).
    pub fn leader(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
        self.truth().leader(id, lane)
    }

    /// Nearest vehicle in `lane` behind vehicle `id` (by centre x).
    pub fn follower(&self, id: VehicleId, lane: u8) -> Option<Neighbour> {
        self.truth().follower(id, lane)
    }

    /// Every vehicle with its own leader.
    pub fn leaders(&self) -> Vec<LeaderLink> {
        self.truth().leaders()
    }

    /// Gaps accepted by SUMO's ramp vehicles, recorded when the centre crosses from the
    /// merge lane into lane 1 (SUMO does not expose the decision instant), after the
    /// warm-up.
    pub fn accepted_gaps(&self) -> &[AcceptedGap] {
        &self.accepted
    }

    /// Detector counts since the last reset (the end of the warm-up at the latest).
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

    /// Record ramp vehicles whose centre moved from lane 0 (`prev`, by id) into lane 1.
    pub(crate) fn record_merges(
        &mut self,
        prev: &std::collections::HashMap<VehicleId, Option<u8>>,
    ) {
        let mut new = Vec::new();
        for v in &self.vehicles {
            if v.is_ego() || v.origin != Origin::Ramp {
                continue;
            }
            let was = prev.get(&v.id).copied().flatten();
            if was != Some(0) || self.road.lane_by_y(v.y) != Some(MERGE_TARGET_LANE) {
                continue;
            }
            let lead = self.leader(v.id, MERGE_TARGET_LANE);
            let lag = self.follower(v.id, MERGE_TARGET_LANE);
            new.push(AcceptedGap {
                time: self.time,
                vehicle: v.id,
                x: v.x,
                speed: v.v,
                lead_gap: lead.map(|n| n.gap),
                lag_gap: lag.map(|n| n.gap),
                lead: lead.map(|n| (n.id, n.speed)),
                lag: lag.map(|n| (n.id, n.speed)),
            });
        }
        self.accepted.extend(new);
    }
}
