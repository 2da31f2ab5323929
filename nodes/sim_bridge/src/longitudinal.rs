//! Human longitudinal behaviour: IDM against the leader in every lane the vehicle is in
//! (and its target lane during a lane change), the merge-lane end, and cooperative
//! deceleration of yielding drivers (for merge-lane vehicles, and for the AV when it moves
//! towards their lane).

use riskmerge_dynamics::idm::Leader;

use crate::road::MERGE_TARGET_LANE;
use crate::vehicle::{Control, Vehicle};
use crate::world::World;

/// Ramp vehicles stop with their front bumper this far before the merge lane's hard end, so
/// that a merge from standstill can still move the centre out of the lane before the end.
pub(crate) const LANE_END_STOP_MARGIN: f64 = 8.0;

/// Within this distance of the stop point the lane end also acts as an IDM standstill leader.
const LANE_END_CREEP_ZONE: f64 = 10.0;

/// Acceleration (m/s²) of the human in `slot`, clamped to `[−b_max, a_max]`.
pub(crate) fn human_accel(w: &World, slot: usize) -> f64 {
    let v = &w.vehicles[slot];
    let Control::Human(driver) = &v.control else {
        return 0.0;
    };
    let mut acc = w.accel_in_lane(slot, v.lane);
    if let Some((lo, hi)) = w.index.occupied(slot) {
        for k in lo..=hi {
            if k != v.lane {
                acc = acc.min(w.accel_in_lane(slot, k));
            }
        }
    }
    if v.lane == 0 && v.lane_change.is_none() {
        acc = acc.min(lane_end_accel(w, v));
    }
    if driver.yields && v.lane_change.is_none() {
        if v.lane == MERGE_TARGET_LANE
            && let Some(c) = yield_candidate(w, slot)
        {
            acc = acc.min(cooperative_accel(w, slot, c));
        }
        if let Some(e) = signalling_ego(w, slot) {
            acc = acc.min(cooperative_accel(w, slot, e));
        }
    }
    acc.clamp(-w.cfg.drivers.b_max, driver.idm.a_max)
}

/// Acceleration demanded by the merge lane's end for a ramp vehicle that has not started to
/// merge: no constraint while stopping would need less than `lane_end_brake_decel`, then the
/// constant deceleration that stops at the stop point; close to it, IDM against a standstill
/// obstacle (so a stopped vehicle creeps up and waits).
fn lane_end_accel(w: &World, v: &Vehicle) -> f64 {
    let Some(end) = w.road.merge_end_x() else {
        return f64::INFINITY;
    };
    let stop_x = end - LANE_END_STOP_MARGIN;
    let d = stop_x - v.front();
    let b_max = w.cfg.drivers.b_max;
    if d <= 0.0 {
        return -b_max;
    }
    let mut acc = f64::INFINITY;
    let b_req = v.v * v.v / (2.0 * d);
    if b_req >= w.cfg.drivers.lane_end_brake_decel {
        acc = -b_req.min(b_max);
    }
    if d < LANE_END_CREEP_ZONE
        && let Control::Human(driver) = &v.control
    {
        let idm = driver.idm;
        let gap = d + idm.s0.min(LANE_END_STOP_MARGIN);
        acc = acc.min(idm.accel(v.v, Some(Leader { gap, speed: 0.0 })));
    }
    acc
}

/// The merge-lane vehicle a yielding driver in lane 1 gives way to: the nearest one whose
/// centre is ahead (within the window), near or in the merge zone, and whose rear bumper is
/// still at least the yielder's s0 ahead of its front bumper (closer than that, yielding
/// cannot open a usable gap any more and the yielder drives on — this also breaks the
/// deadlock of a yielder and a merger both waiting side by side).
pub(crate) fn yield_candidate(w: &World, slot: usize) -> Option<usize> {
    let m = w.road.merge?;
    let v = &w.vehicles[slot];
    let y = &w.cfg.yielding;
    if v.x > m.merge_end_x || v.x < m.merge_start_x - y.lookback_before_zone - y.window_ahead {
        return None;
    }
    let c = w.index.ahead(0, v.x, v.id)?;
    let cand = &w.vehicles[c];
    let near_zone = cand.x >= m.merge_start_x - y.lookback_before_zone;
    let in_merge_lane = cand.lane == 0 || w.index.lane_by_centre(c) == Some(0);
    let s0 = match &v.control {
        Control::Human(d) => d.idm.s0,
        Control::Ego => 0.0,
    };
    let still_ahead = cand.rear() - v.front() >= s0;
    (near_zone && in_merge_lane && still_ahead && cand.x - v.x <= y.window_ahead).then_some(c)
}

/// The AV, when it is in a lane adjacent to the yielding driver's, ahead of it by at least
/// the driver's s0 (within the window), and visibly moving towards the driver's lane: its
/// centre `signal_offset` or more off its lane centre on that side. (Human lane changes need
/// no such rule: they count in their target lane from the start.)
fn signalling_ego(w: &World, slot: usize) -> Option<usize> {
    let e = w.ego_slot?;
    let v = &w.vehicles[slot];
    let ego = &w.vehicles[e];
    let ego_lane = w.road.lane_by_y(ego.y)?;
    if ego_lane.abs_diff(v.lane) != 1 {
        return None;
    }
    let side = if v.lane > ego_lane { 1.0 } else { -1.0 };
    let offset = side * (ego.y - w.road.center_y(ego_lane));
    let s0 = match &v.control {
        Control::Human(d) => d.idm.s0,
        Control::Ego => 0.0,
    };
    let ahead = ego.rear() - v.front() >= s0 && ego.x - v.x <= w.cfg.yielding.window_ahead;
    (offset >= w.cfg.yielding.signal_offset && ahead).then_some(e)
}

/// Cooperative deceleration towards `other`, bounded by `yielding.max_decel`.
fn cooperative_accel(w: &World, slot: usize, other: usize) -> f64 {
    w.accel_behind(slot, Some(other))
        .max(-w.cfg.yielding.max_decel)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{ego, human, world_for};

    fn yielder(lane: u8, x: f64, v: f64) -> Vehicle {
        let mut h = human(5, lane, x, v, 30.0);
        if let Control::Human(d) = &mut h.control {
            d.yields = true;
        }
        h
    }

    #[test]
    fn yielding_driver_opens_a_gap_for_a_signalling_av() {
        // AV in lane 2 at x = 130, 0.5 m towards lane 3; drivers in lane 3 at x = 100.
        let av = ego(130.0, 7.4 + 0.5, 22.0);
        let free = world_for(&[human(5, 3, 100.0, 28.0, 30.0), av.clone()], |w| {
            human_accel(w, 0)
        });
        let yielding = world_for(&[yielder(3, 100.0, 28.0), av.clone()], |w| {
            human_accel(w, 0)
        });
        // Non-yielder: free road (IDM free term at 28 of 30 m/s).
        let free_term = 1.5 * (1.0 - (28.0f64 / 30.0).powi(4));
        assert!((free - free_term).abs() < 1e-12, "{free}");
        // Yielder: IDM behind the AV (gap 25 m, closing at 6 m/s) is below −2.5, so the
        // cooperative bound −max_decel applies.
        assert!((yielding + 2.5).abs() < 1e-12, "{yielding}");
        // AV offset away from lane 3 (towards lane 1): no yielding.
        let away = ego(130.0, 7.4 - 0.5, 22.0);
        let a = world_for(&[yielder(3, 100.0, 28.0), away], |w| human_accel(w, 0));
        assert!((a - free_term).abs() < 1e-12);
        // AV two lanes away: no yielding.
        let far = ego(130.0, 3.7 + 0.5, 22.0);
        let a = world_for(&[yielder(3, 100.0, 28.0), far], |w| human_accel(w, 0));
        assert!((a - free_term).abs() < 1e-12);
    }

    #[test]
    fn leader_in_every_occupied_lane_counts() {
        // A human straddling lanes 1 and 2 (y = 5.55) brakes for a slow car in lane 2 even
        // though its own lane (1) is free.
        let mut h = human(1, 1, 100.0, 25.0, 30.0);
        h.y = 5.55;
        let slow = human(2, 2, 115.0, 5.0, 5.0);
        let a = world_for(&[h, slow], |w| human_accel(w, 0));
        assert!(a < -5.0, "{a}");
    }
}
