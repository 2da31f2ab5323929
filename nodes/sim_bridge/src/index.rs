//! Per-lane ordering of the vehicles, rebuilt every step: who is "in" a lane is decided by
//! lateral overlap of the footprint's bounding box with the lane band (so a vehicle partly
//! in a lane during a lane change is in both), and vehicles are ordered by centre x (ties
//! by id). Leader / follower queries are binary searches.

use std::cmp::Ordering;

use crate::road::{NUM_LANES, Road};
use crate::vehicle::{Vehicle, VehicleId};

#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    x: f64,
    id: VehicleId,
    slot: usize,
}

fn key_cmp(ax: f64, aid: VehicleId, bx: f64, bid: VehicleId) -> Ordering {
    ax.total_cmp(&bx).then(aid.cmp(&bid))
}

/// Lane membership and ordering.
#[derive(Debug, Clone, Default)]
pub(crate) struct LaneIndex {
    lanes: [Vec<Entry>; NUM_LANES],
    /// Per vehicle slot: lanes overlapped, as an inclusive range.
    occupied: Vec<Option<(u8, u8)>>,
    /// Per vehicle slot: lane containing the centre.
    by_centre: Vec<Option<u8>>,
}

impl LaneIndex {
    /// Rebuild from the vehicles' current state.
    pub fn rebuild(&mut self, vehicles: &[Vehicle], road: &Road, min_overlap: f64) {
        for l in &mut self.lanes {
            l.clear();
        }
        self.occupied.clear();
        self.by_centre.clear();
        for (slot, v) in vehicles.iter().enumerate() {
            let (_, hy) = v.half_extents();
            // Freeway lanes run the whole road; the merge lane only where it exists.
            let occ = road
                .lanes_overlapped(v.y - hy, v.y + hy, min_overlap)
                .and_then(|(lo, hi)| {
                    if lo == 0 && !road.lane_exists_at(0, v.x) {
                        (hi > 0).then_some((1, hi))
                    } else {
                        Some((lo, hi))
                    }
                });
            // A human changing lanes counts in its target lane from the start (it signals).
            let occ = match occ {
                Some((lo, hi)) => Some((lo.min(v.lane), hi.max(v.lane))),
                None => Some((v.lane, v.lane)),
            };
            if let Some((lo, hi)) = occ {
                for k in lo..=hi {
                    self.lanes[usize::from(k)].push(Entry {
                        x: v.x,
                        id: v.id,
                        slot,
                    });
                }
            }
            self.occupied.push(occ);
            self.by_centre.push(road.lane_by_y(v.y));
        }
        for l in &mut self.lanes {
            l.sort_unstable_by(|a, b| key_cmp(a.x, a.id, b.x, b.id));
        }
    }

    /// Lanes overlapped by the vehicle in `slot`.
    pub fn occupied(&self, slot: usize) -> Option<(u8, u8)> {
        self.occupied.get(slot).copied().flatten()
    }

    /// Lane containing the centre of the vehicle in `slot`.
    pub fn lane_by_centre(&self, slot: usize) -> Option<u8> {
        self.by_centre.get(slot).copied().flatten()
    }

    /// Whether the vehicle in `slot` is in `lane`.
    pub fn is_in(&self, slot: usize, lane: u8) -> bool {
        self.occupied(slot)
            .is_some_and(|(lo, hi)| lane >= lo && lane <= hi)
    }

    /// Slot of the nearest vehicle in `lane` ahead of the key `(x, id)`.
    pub fn ahead(&self, lane: u8, x: f64, id: VehicleId) -> Option<usize> {
        let l = self.lanes.get(usize::from(lane))?;
        let i = l.partition_point(|e| key_cmp(e.x, e.id, x, id) != Ordering::Greater);
        l.get(i).map(|e| e.slot)
    }

    /// Slot of the nearest vehicle in `lane` behind the key `(x, id)`.
    pub fn behind(&self, lane: u8, x: f64, id: VehicleId) -> Option<usize> {
        let l = self.lanes.get(usize::from(lane))?;
        let i = l.partition_point(|e| key_cmp(e.x, e.id, x, id) == Ordering::Less);
        i.checked_sub(1).and_then(|j| l.get(j)).map(|e| e.slot)
    }

    /// The most upstream vehicle in `lane`.
    pub fn last(&self, lane: u8) -> Option<usize> {
        self.lanes.get(usize::from(lane))?.first().map(|e| e.slot)
    }

    /// Record that the vehicle (`slot`, at `x`, `id`) now also counts as in `lane` (a lane
    /// change just started), so later decisions in the same step see it there.
    pub fn add(&mut self, lane: u8, x: f64, id: VehicleId, slot: usize) {
        let Some(l) = self.lanes.get_mut(usize::from(lane)) else {
            return;
        };
        let i = l.partition_point(|e| key_cmp(e.x, e.id, x, id) == Ordering::Less);
        if l.get(i).is_some_and(|e| e.id == id) {
            return;
        }
        l.insert(i, Entry { x, id, slot });
    }
}
