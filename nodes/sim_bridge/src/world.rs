//! A read-only view of the traffic at one instant, with the car-following helpers every
//! human behaviour uses (IDM against any vehicle, bumper-to-bumper gaps).

use riskmerge_dynamics::idm::{IdmParams, Leader};

use crate::config::ScenarioConfig;
use crate::index::LaneIndex;
use crate::road::Road;
use crate::vehicle::{Control, Vehicle};

/// Vehicles, their lane index, the road and the config, borrowed together.
#[derive(Clone, Copy)]
pub(crate) struct World<'a> {
    pub vehicles: &'a [Vehicle],
    pub index: &'a LaneIndex,
    pub road: &'a Road,
    pub cfg: &'a ScenarioConfig,
    /// Slot of the AV, if present.
    pub ego_slot: Option<usize>,
}

impl World<'_> {
    /// The IDM a vehicle follows (for the AV: the one humans use to predict it).
    pub fn idm(&self, slot: usize) -> &IdmParams {
        match &self.vehicles[slot].control {
            Control::Human(d) => &d.idm,
            Control::Ego => &self.cfg.ego.idm,
        }
    }

    /// Bumper-to-bumper gap from `follower`'s front to `leader`'s rear (m).
    pub fn gap(&self, follower: usize, leader: usize) -> f64 {
        self.vehicles[leader].rear() - self.vehicles[follower].front()
    }

    /// Nearest vehicle ahead of `slot` in `lane`.
    pub fn leader_in(&self, slot: usize, lane: u8) -> Option<usize> {
        let v = &self.vehicles[slot];
        self.index.ahead(lane, v.x, v.id)
    }

    /// Nearest vehicle behind `slot` in `lane`.
    pub fn follower_in(&self, slot: usize, lane: u8) -> Option<usize> {
        let v = &self.vehicles[slot];
        self.index.behind(lane, v.x, v.id)
    }

    /// IDM acceleration of `slot` behind `leader` (or on a free road).
    pub fn accel_behind(&self, slot: usize, leader: Option<usize>) -> f64 {
        let v = self.vehicles[slot].v;
        let l = leader.map(|l| Leader {
            gap: self.gap(slot, l),
            speed: self.vehicles[l].v,
        });
        self.idm(slot).accel(v, l)
    }

    /// IDM acceleration of `slot` behind the nearest vehicle in `lane`.
    pub fn accel_in_lane(&self, slot: usize, lane: u8) -> f64 {
        self.accel_behind(slot, self.leader_in(slot, lane))
    }
}
