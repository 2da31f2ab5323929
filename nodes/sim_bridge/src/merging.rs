//! Gap acceptance of human ramp drivers in the merge lane, and the record of accepted gaps
//! (the gap-50 / gap-85 strategies' critical gaps come from it).
//!
//! A ramp driver whose centre is in the merge zone looks at the lead `L` and lag `F` in
//! lane 1 (nearest vehicles in lane 1 ahead of / behind its centre) and merges when
//!
//! - lead gap (L's rear − own front) ≥ `critical_gap_min + t_lead·v_own`,
//! - lag gap (own rear − F's front) ≥ `critical_gap_min + t_lag·v_F`,
//! - kinematic safety: closing on the vehicle ahead (F on it, it on L) at constant
//!   deceleration within the gap less `critical_gap_min` needs at most the accepted
//!   deceleration, `Δv² / (2·(gap − g_min)) ≤ b` (Δv = closing speed, none if opening),
//! - it can move its centre out of the merge lane before the hard end (see
//!   [`crate::lateral::distance_to_cross`]).
//!
//! `t_lead`, `t_lag` are drawn per driver. Impatience: with `f = max(0, 1 − w/patience)`
//! after waiting `w` since entering the merge zone, the critical times become `f·t` and the
//! accepted deceleration `merge_b_safe + (1 − f)·(b_max − merge_b_safe)` (forced merges).

use serde::{Deserialize, Serialize};

use crate::lateral::distance_to_cross;
use crate::road::MERGE_TARGET_LANE;
use crate::vehicle::{Control, VehicleId};
use crate::world::World;

/// The gaps a human merging vehicle accepted when it started its merge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AcceptedGap {
    /// Simulation time of the decision (s).
    pub time: f64,
    /// The merging vehicle.
    pub vehicle: VehicleId,
    /// Its centre x (m).
    pub x: f64,
    /// Its speed (m/s).
    pub speed: f64,
    /// Bumper-to-bumper lead gap (m); `None` when lane 1 had no vehicle ahead.
    pub lead_gap: Option<f64>,
    /// Bumper-to-bumper lag gap (m); `None` when lane 1 had no vehicle behind.
    pub lag_gap: Option<f64>,
    /// Lead vehicle id and speed (m/s).
    pub lead: Option<(VehicleId, f64)>,
    /// Lag vehicle id and speed (m/s).
    pub lag: Option<(VehicleId, f64)>,
}

/// Constant deceleration that removes a closing speed `dv` within `room` metres (0 when
/// the gap opens, infinite without room).
fn closing_decel(dv: f64, room: f64) -> f64 {
    if dv <= 0.0 {
        0.0
    } else if room <= 0.0 {
        f64::INFINITY
    } else {
        dv * dv / (2.0 * room)
    }
}

/// Whether the ramp human in `slot` starts its merge now; returns the record if so.
pub(crate) fn decide(w: &World, slot: usize, now: f64) -> Option<AcceptedGap> {
    let v = &w.vehicles[slot];
    let Control::Human(driver) = &v.control else {
        return None;
    };
    let m = w.road.merge?;
    if v.lane != 0 || !w.road.lane_change_allowed(0, MERGE_TARGET_LANE, v.x) {
        return None;
    }
    let d = &w.cfg.drivers;
    let waited = v.zone_entry.map_or(0.0, |t0| (now - t0).max(0.0));
    let f = (1.0 - waited / d.merge_patience_s).max(0.0);
    let b_safe = d.merge_b_safe + (1.0 - f) * (d.b_max - d.merge_b_safe).max(0.0);
    let cross = distance_to_cross(
        v.v,
        driver.lane_change_duration,
        w.road.lane_width,
        d.max_lane_change_heading,
        driver.idm.a_max,
        driver.idm.v0,
    );
    if v.front() + cross > m.merge_end_x {
        return None;
    }
    let lead = w.leader_in(slot, MERGE_TARGET_LANE);
    let lag = w.follower_in(slot, MERGE_TARGET_LANE);
    let lead_gap = lead.map(|l| w.gap(slot, l));
    let lag_gap = lag.map(|f| w.gap(f, slot));
    if let (Some(l), Some(g)) = (lead, lead_gap) {
        let critical = d.critical_gap_min + f * driver.critical_lead_time * v.v;
        if g < critical || closing_decel(v.v - w.vehicles[l].v, g - d.critical_gap_min) > b_safe {
            return None;
        }
    }
    if let (Some(lag_slot), Some(g)) = (lag, lag_gap) {
        let critical = d.critical_gap_min + f * driver.critical_lag_time * w.vehicles[lag_slot].v;
        let closing = w.vehicles[lag_slot].v - v.v;
        if g < critical || closing_decel(closing, g - d.critical_gap_min) > b_safe {
            return None;
        }
    }
    Some(AcceptedGap {
        time: now,
        vehicle: v.id,
        x: v.x,
        speed: v.v,
        lead_gap,
        lag_gap,
        lead: lead.map(|l| (w.vehicles[l].id, w.vehicles[l].v)),
        lag: lag.map(|f| (w.vehicles[f].id, w.vehicles[f].v)),
    })
}
