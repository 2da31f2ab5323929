//! Naming the neighbours (METHOD.md "Names of the surrounding vehicles").
//!
//! A track's lane is the map lane nearest to its absolute lateral position
//! `y_AV + l` (none when more than half a lane beyond the outermost lanes). In the target
//! lane: `lead` is the nearest track whose centre is ahead of the AV's centre (s ≥ 0),
//! `lag` the nearest behind, `lag2` the second nearest behind. In the AV's lane: `front`
//! ahead, `following` behind. Gaps are bumper to bumper:
//! ahead `s − L/2 − L_AV/2`, behind `−s − L/2 − L_AV/2` (so `lag2`'s gap reaches from its
//! front to the AV's rear, as the planner expects); negative means overlap.

use riskmerge_msgs::geometry_msgs::msg::Point;
use riskmerge_msgs::riskmerge_msgs::msg::PerceivedVehicle;
use riskmerge_sensors::frames::rotate;

use crate::config::MapConfig;
use crate::tracker::TrackEstimate;

/// The named neighbours.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Roles {
    /// Target lane, ahead.
    pub lead: PerceivedVehicle,
    /// Target lane, behind.
    pub lag: PerceivedVehicle,
    /// Target lane, behind the lag vehicle.
    pub lag2: PerceivedVehicle,
    /// Current lane, ahead.
    pub front: PerceivedVehicle,
    /// Current lane, behind.
    pub following: PerceivedVehicle,
}

/// The AV as the role assignment needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoView {
    /// Road-frame y of the AV centre (m).
    pub y: f64,
    /// Lane of the AV.
    pub lane: u8,
    /// Speed along the road (m/s).
    pub speed_along: f64,
    /// Acceleration (m/s²).
    pub accel: f64,
    /// Heading relative to the road (rad).
    pub heading: f64,
    /// Length (m).
    pub length: f64,
}

/// The lane containing road-frame `y`, if it is on the map.
pub fn lane_of(map: &MapConfig, y: f64) -> Option<u8> {
    let k = (y / map.lane_width_m).round();
    let (lo, hi) = (f64::from(map.lowest_lane), f64::from(map.highest_lane));
    // Exact cast: k is a small integer inside [lo, hi].
    (k.is_finite() && k >= lo && k <= hi).then_some(k as u8)
}

/// The default target lane: left of `lane` if the map has it, else right.
pub fn default_target(map: &MapConfig, lane: u8) -> Option<u8> {
    if lane < map.highest_lane {
        Some(lane + 1)
    } else if lane > map.lowest_lane {
        Some(lane - 1)
    } else {
        None
    }
}

fn perceived(t: &TrackEstimate, gap: f64, ego: &EgoView) -> PerceivedVehicle {
    let (x, y) = rotate(t.s, t.l, -ego.heading);
    PerceivedVehicle {
        present: true,
        track_id: t.id,
        gap_m: gap,
        speed_mps: ego.speed_along + t.vs,
        accel_mps2: ego.accel + t.a_s,
        relative_position: Point { x, y, z: 0.0 },
        length_m: t.length,
    }
}

/// Name the confirmed tracks.
pub fn assign(
    map: &MapConfig,
    tracks: &[TrackEstimate],
    ego: &EgoView,
    target: Option<u8>,
) -> Roles {
    let ahead = |lane: u8| {
        tracks
            .iter()
            .filter(|t| lane_of(map, ego.y + t.l) == Some(lane) && t.s >= 0.0)
            .min_by(|a, b| a.s.total_cmp(&b.s).then(a.id.cmp(&b.id)))
            .map(|t| perceived(t, t.s - t.length / 2.0 - ego.length / 2.0, ego))
            .unwrap_or_default()
    };
    let mut out = Roles {
        front: ahead(ego.lane),
        ..Roles::default()
    };
    if let Some(k) = target {
        out.lead = ahead(k);
    }
    let behind = |lane: u8| {
        let mut v: Vec<&TrackEstimate> = tracks
            .iter()
            .filter(|t| lane_of(map, ego.y + t.l) == Some(lane) && t.s < 0.0)
            .collect();
        v.sort_by(|a, b| b.s.total_cmp(&a.s).then(a.id.cmp(&b.id)));
        v.into_iter()
            .take(2)
            .map(|t| perceived(t, -t.s - t.length / 2.0 - ego.length / 2.0, ego))
            .collect::<Vec<_>>()
    };
    out.following = behind(ego.lane).into_iter().next().unwrap_or_default();
    if let Some(k) = target {
        let mut b = behind(k).into_iter();
        out.lag = b.next().unwrap_or_default();
        out.lag2 = b.next().unwrap_or_default();
    }
    out
}
