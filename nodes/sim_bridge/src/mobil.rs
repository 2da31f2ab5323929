//! MOBIL lane-change decisions of freeway drivers (Kesting, Treiber & Helbing 2007).
//!
//! A driver in lane k considers k ± 1 (never the merge lane). With `L`, `F` the current
//! leader/follower and `L'`, `F'` those in the candidate lane, all accelerations from IDM:
//!
//! - safety: both bumper gaps to `L'` and `F'` at least [`MIN_LANE_CHANGE_GAP`], the new
//!   follower's acceleration `ã_F' ≥ −b_safe`, and the driver's own `ã ≥ −b_safe`;
//! - incentive: `ã − a + p·[(ã_F' − a_F') + (ã_F − a_F)] > Δa_th ± a_bias`
//!   (`a_bias` favours moving right), plus [`crate::config::YieldConfig::move_left_bias`]
//!   for a yielding driver in lane 1 next to a merging vehicle.

use crate::longitudinal::yield_candidate;
use crate::road::MERGE_TARGET_LANE;
use crate::vehicle::Control;
use crate::world::World;

/// Smallest bumper gap to the new leader and follower at the start of a lane change (m).
pub(crate) const MIN_LANE_CHANGE_GAP: f64 = 2.0;

/// Evaluate MOBIL for the human in `slot`; returns the lane to change to, if any.
pub(crate) fn decide(w: &World, slot: usize) -> Option<u8> {
    let v = &w.vehicles[slot];
    let Control::Human(driver) = &v.control else {
        return None;
    };
    let lane = v.lane;
    let d = &w.cfg.drivers;
    if v.v < d.min_lane_change_speed {
        return None;
    }
    let old_leader = w.leader_in(slot, lane);
    let old_follower = w.follower_in(slot, lane);
    let a_self = w.accel_behind(slot, old_leader);
    // The old follower's gain when we leave.
    let old_follower_gain = old_follower.map_or(0.0, |f| {
        w.accel_behind(f, old_leader) - w.accel_behind(f, Some(slot))
    });
    let yielding_near_merge = driver.yields
        && lane == MERGE_TARGET_LANE
        && w.road.merge.is_some()
        && yield_candidate(w, slot).is_some();

    let mut best: Option<(u8, f64)> = None;
    for target in [lane + 1, lane.wrapping_sub(1)] {
        if !w.road.lane_change_allowed(lane, target, v.x) {
            continue;
        }
        let new_leader = w.leader_in(slot, target);
        let new_follower = w.follower_in(slot, target);
        if new_leader.is_some_and(|l| w.gap(slot, l) < MIN_LANE_CHANGE_GAP)
            || new_follower.is_some_and(|f| w.gap(f, slot) < MIN_LANE_CHANGE_GAP)
        {
            continue;
        }
        let a_self_new = w.accel_behind(slot, new_leader);
        if a_self_new < -d.b_safe {
            continue;
        }
        let new_follower_gain = match new_follower {
            None => 0.0,
            Some(f) => {
                let after = w.accel_behind(f, Some(slot));
                if after < -d.b_safe {
                    continue;
                }
                after - w.accel_behind(f, w.index.ahead(target, w.vehicles[f].x, w.vehicles[f].id))
            }
        };
        let mut incentive =
            a_self_new - a_self + driver.politeness * (new_follower_gain + old_follower_gain);
        incentive += if target < lane {
            d.keep_right_bias
        } else {
            -d.keep_right_bias
        };
        if yielding_near_merge && target > lane {
            incentive += w.cfg.yielding.move_left_bias;
        }
        if incentive > d.lane_change_threshold && best.is_none_or(|(_, b)| incentive > b) {
            best = Some((target, incentive));
        }
    }
    best.map(|(t, _)| t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{human, world_for};

    fn decide_for(vs: &[crate::vehicle::Vehicle], slot: usize) -> Option<u8> {
        world_for(vs, |w| decide(w, slot))
    }

    #[test]
    fn a_faster_free_lane_attracts() {
        // Stuck 20 m behind a 15 m/s vehicle in lane 2; lane 1 blocked right beside us,
        // lane 3 empty: change to lane 3.
        let vs = [
            human(1, 2, 100.0, 25.0, 30.0),
            human(2, 2, 125.0, 15.0, 15.0),
            human(3, 1, 101.0, 25.0, 30.0),
        ];
        assert_eq!(decide_for(&vs, 0), Some(3));
        // With lane 3 also blocked beside us: stay (unsafe everywhere).
        let mut blocked = vs.to_vec();
        blocked.push(human(4, 3, 99.0, 25.0, 30.0));
        assert_eq!(decide_for(&blocked, 0), None);
    }

    #[test]
    fn no_change_without_advantage_or_into_danger() {
        // Free road ahead at the desired speed: no incentive.
        let vs = [
            human(1, 2, 100.0, 30.0, 30.0),
            human(2, 2, 400.0, 30.0, 30.0),
        ];
        assert_eq!(decide_for(&vs, 0), None);
        // Slow leader, lane 3 free ahead but a fast vehicle 6 m behind there: the new
        // follower would have to brake harder than b_safe.
        let vs = [
            human(1, 2, 100.0, 20.0, 30.0),
            human(2, 2, 120.0, 10.0, 10.0),
            human(3, 3, 89.0, 32.0, 33.0),
            human(4, 1, 100.0, 20.0, 30.0),
        ];
        assert_eq!(decide_for(&vs, 0), None);
        // Too slow for a discretionary change (below min_lane_change_speed).
        let vs = [human(1, 2, 100.0, 3.0, 30.0), human(2, 2, 110.0, 1.0, 1.0)];
        assert_eq!(decide_for(&vs, 0), None);
    }
}
