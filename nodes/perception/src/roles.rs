//! Naming the neighbours (METHOD.md "Names of the surrounding vehicles").
//!
//! A track is in every map lane that its footprint reaches: its absolute lateral position
//! `y_AV + l` ± half the assumed vehicle width (`neighbour_width_m`), so a vehicle changing
//! lanes counts in both lanes while it straddles them **[choice]**: the simulator (and any
//! driver) treats a vehicle as in its target lane from the start of its lane change, and a
//! cut-in seen only once its centre crossed comes too late. In the target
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

/// Whether a vehicle centred at road-frame `y`, `half_width` to each side, reaches `lane`.
pub fn occupies(map: &MapConfig, y: f64, half_width: f64, lane: u8) -> bool {
    let w = map.lane_width_m;
    y.is_finite()
        && lane >= map.lowest_lane
        && lane <= map.highest_lane
        && (y - f64::from(lane) * w).abs() < w / 2.0 + half_width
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
    neighbour_width_m: f64,
) -> Roles {
    let hw = neighbour_width_m / 2.0;
    let ahead = |lane: u8| {
        tracks
            .iter()
            .filter(|t| occupies(map, ego.y + t.l, hw, lane) && t.s >= 0.0)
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
            .filter(|t| occupies(map, ego.y + t.l, hw, lane) && t.s < 0.0)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> MapConfig {
        MapConfig {
            lane_width_m: 3.7,
            lowest_lane: 0,
            highest_lane: 3,
            merge_end_x_m: None,
        }
    }

    fn track(id: u32, s: f64, l: f64) -> TrackEstimate {
        TrackEstimate {
            id,
            s,
            l,
            vs: 0.0,
            a_s: 0.0,
            length: 4.8,
        }
    }

    #[test]
    fn a_straddling_vehicle_is_in_both_lanes() {
        let m = map();
        // Lane 1 is centred at 3.7 m; with 0.9 m half width a centre up to 2.75 m away
        // (1.85 + 0.9) reaches it.
        assert!(occupies(&m, 3.7, 0.9, 1) && !occupies(&m, 3.7, 0.9, 2));
        assert!(occupies(&m, 6.44, 0.9, 1) && occupies(&m, 6.44, 0.9, 2));
        assert!(!occupies(&m, 6.46, 0.9, 1));
        assert!(!occupies(&m, -2.8, 0.9, 0) && occupies(&m, -2.7, 0.9, 0));
        assert!(!occupies(&m, f64::NAN, 0.9, 0));
    }

    #[test]
    fn a_cut_in_is_the_front_vehicle_before_its_centre_crosses() {
        let m = map();
        let ego = EgoView {
            y: 3.7,
            lane: 1,
            speed_along: 25.0,
            accel: 0.0,
            heading: 0.0,
            length: 5.0,
        };
        // A car 30 m ahead, 2.6 m to the left: its centre is still in lane 2 (y = 6.3),
        // but its right side is over the marking into the AV's lane.
        let cut_in = track(7, 30.0, 2.6);
        let far_left = track(8, 20.0, 3.7);
        let r = assign(&m, &[cut_in, far_left], &ego, Some(2), 1.8);
        assert!(r.front.present && r.front.track_id == 7, "{r:?}");
        assert!((r.front.gap_m - (30.0 - 2.4 - 2.5)).abs() < 1e-12);
        // It is also a target-lane vehicle; the nearer one ahead there is the lead.
        assert_eq!(r.lead.track_id, 8);
        // With a zero width only the centre counts (the old rule).
        let r0 = assign(&m, &[cut_in, far_left], &ego, Some(2), 0.0);
        assert!(!r0.front.present);
    }
}
