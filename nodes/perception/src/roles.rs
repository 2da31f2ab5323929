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
//!
//! Beyond METHOD.md **[choice]**: `far_lead` / `far_lag` are the same roles in the lane
//! beyond the target lane (on its far side from the AV) among the tracks moving sideways
//! towards the target lane faster than `far_lane_lateral_mps` (starting a lane change into
//! it while the AV does) or closing on the AV faster than `far_lane_closing_mps` (they could
//! still move over before it shows); `merging` is, with the AV in lane 1 beside the merge lane, the
//! nearest track ahead whose footprint reaches the merge lane before the lane's end (it has
//! to leave that lane, and may cut in).

use riskmerge_msgs::geometry_msgs::msg::Point;
use riskmerge_msgs::riskmerge_msgs::msg::PerceivedVehicle;
use riskmerge_sensors::frames::rotate;

use crate::tracker::TrackEstimate;
use riskmerge_map::MapConfig;

/// Which tracks in the lane beyond the target lane are `far_lead` / `far_lag`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FarLane {
    /// Moving sideways towards the target lane faster than this (m/s)...
    pub lateral_mps: f64,
    /// ... or closing on the AV faster than this (m/s).
    pub closing_mps: f64,
}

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
    /// Lane beyond the target lane, ahead.
    pub far_lead: PerceivedVehicle,
    /// Lane beyond the target lane, behind.
    pub far_lag: PerceivedVehicle,
    /// The merge lane beside the AV's lane 1, ahead, before the lane's end.
    pub merging: PerceivedVehicle,
}

/// The AV as the role assignment needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoView {
    /// Road-frame x of the AV centre (m); `None` before the first GPS fix.
    pub x: Option<f64>,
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

/// What the role assignment needs of one neighbour, whatever produced it (perception's
/// radar tracks here; a stack's object list in `riskmerge_autoware_adapter`): its place
/// relative to the AV in the road frame, which lanes it is in, and how it is reported.
pub trait Neighbour {
    /// Identifier (ties between equal `s` go to the smaller).
    fn id(&self) -> u32;
    /// Road-frame longitudinal offset of its centre from the AV's centre (m).
    fn s(&self) -> f64;
    /// Longitudinal speed relative to the AV's speed along the road (m/s).
    fn vs(&self) -> f64;
    /// Lateral speed relative to the AV's (m/s, positive to the left).
    fn vl(&self) -> f64;
    /// Whether it is in `lane` of `map` (the AV at road-frame lateral position `ego.y`).
    fn in_lane(&self, map: &MapConfig, ego: &EgoView, lane: u8) -> bool;
    /// The message for it, `ahead` of the AV (`s ≥ 0`) or behind.
    fn perceived(&self, ego: &EgoView, ahead: bool) -> PerceivedVehicle;
    /// Whether its centre is before road-frame `end_x` (the AV's centre at `ego_x`).
    fn before(&self, ego_x: f64, end_x: f64) -> bool {
        ego_x + self.s() <= end_x
    }
}

/// A radar track with the vehicle width perception assumes for all of them.
struct Track<'a> {
    t: &'a TrackEstimate,
    half_width: f64,
}

impl Neighbour for Track<'_> {
    fn id(&self) -> u32 {
        self.t.id
    }
    fn s(&self) -> f64 {
        self.t.s
    }
    fn vs(&self) -> f64 {
        self.t.vs
    }
    fn vl(&self) -> f64 {
        self.t.vl
    }
    fn in_lane(&self, map: &MapConfig, ego: &EgoView, lane: u8) -> bool {
        occupies(map, ego.y + self.t.l, self.half_width, lane)
    }
    fn perceived(&self, ego: &EgoView, ahead: bool) -> PerceivedVehicle {
        let t = self.t;
        let gap = if ahead {
            t.s - t.length / 2.0 - ego.length / 2.0
        } else {
            -t.s - t.length / 2.0 - ego.length / 2.0
        };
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
}

/// Name the confirmed tracks.
pub fn assign(
    map: &MapConfig,
    tracks: &[TrackEstimate],
    ego: &EgoView,
    target: Option<u8>,
    neighbour_width_m: f64,
    far: FarLane,
) -> Roles {
    let half_width = neighbour_width_m / 2.0;
    let tracks: Vec<Track<'_>> = tracks.iter().map(|t| Track { t, half_width }).collect();
    assign_neighbours(map, &tracks, ego, target, far)
}

/// Name the neighbours (the rules of the module docs; lane membership is each
/// neighbour's [`Neighbour::in_lane`]).
pub fn assign_neighbours<N: Neighbour>(
    map: &MapConfig,
    tracks: &[N],
    ego: &EgoView,
    target: Option<u8>,
    far: FarLane,
) -> Roles {
    let ahead_where = |lane: u8, keep: &dyn Fn(&N) -> bool| {
        tracks
            .iter()
            .filter(|t| t.in_lane(map, ego, lane) && t.s() >= 0.0 && keep(t))
            .min_by(|a, b| a.s().total_cmp(&b.s()).then(a.id().cmp(&b.id())))
            .map(|t| t.perceived(ego, true))
            .unwrap_or_default()
    };
    let ahead = |lane: u8| ahead_where(lane, &|_| true);
    let mut out = Roles {
        front: ahead(ego.lane),
        ..Roles::default()
    };
    if let Some(k) = target {
        out.lead = ahead(k);
    }
    let behind_where = |lane: u8, keep: &dyn Fn(&N) -> bool| {
        let mut v: Vec<&N> = tracks
            .iter()
            .filter(|t| t.in_lane(map, ego, lane) && t.s() < 0.0 && keep(t))
            .collect();
        v.sort_by(|a, b| b.s().total_cmp(&a.s()).then(a.id().cmp(&b.id())));
        v.into_iter()
            .take(2)
            .map(|t| t.perceived(ego, false))
            .collect::<Vec<_>>()
    };
    let behind = |lane: u8| behind_where(lane, &|_| true);
    out.following = behind(ego.lane).into_iter().next().unwrap_or_default();
    if let Some(k) = target {
        let mut b = behind(k).into_iter();
        out.lag = b.next().unwrap_or_default();
        out.lag2 = b.next().unwrap_or_default();
        if let Some(f) = map.beyond(ego.lane, k) {
            // Sideways speed over the road towards the target lane (the AV's own lateral
            // speed added back to the relative one).
            let towards = if k < f { -1.0 } else { 1.0 };
            let ego_lateral = ego.speed_along * ego.heading.tan();
            let moving_in = |t: &N| towards * (t.vl() + ego_lateral) > far.lateral_mps;
            out.far_lead = ahead_where(f, &|t| moving_in(t) || -t.vs() > far.closing_mps);
            out.far_lag = behind_where(f, &|t| moving_in(t) || t.vs() > far.closing_mps)
                .into_iter()
                .next()
                .unwrap_or_default();
        }
    }
    if let (Some(end), Some(x), 1, 0) = (map.merge_end_x_m, ego.x, ego.lane, map.lowest_lane)
        && x + ego.length / 2.0 <= end
    {
        out.merging = ahead_where(0, &|t| t.before(x, end));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lanes 0..=3 of 3.7 m and no merge-lane end.
    fn map() -> MapConfig {
        MapConfig {
            ramp_start_x_m: None,
            merge_start_x_m: None,
            merge_end_x_m: None,
            ..MapConfig::merge()
        }
    }

    fn far(lateral_mps: f64) -> FarLane {
        FarLane {
            lateral_mps,
            closing_mps: 3.0,
        }
    }

    fn track(id: u32, s: f64, l: f64) -> TrackEstimate {
        TrackEstimate {
            id,
            s,
            l,
            vs: 0.0,
            vl: 0.0,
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
            x: Some(500.0),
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
        let r = assign(&m, &[cut_in, far_left], &ego, Some(2), 1.8, far(0.2));
        assert!(r.front.present && r.front.track_id == 7, "{r:?}");
        assert!((r.front.gap_m - (30.0 - 2.4 - 2.5)).abs() < 1e-12);
        // It is also a target-lane vehicle; the nearer one ahead there is the lead.
        assert_eq!(r.lead.track_id, 8);
        // With a zero width only the centre counts (the old rule).
        let r0 = assign(&m, &[cut_in, far_left], &ego, Some(2), 0.0, far(0.2));
        assert!(!r0.front.present);
    }

    #[test]
    fn far_lane_and_merging_roles() {
        let m = MapConfig {
            merge_end_x_m: Some(725.0),
            ..map()
        };
        // AV in the merge lane (y = 0) at x = 600, merging into lane 1.
        let mut ego = EgoView {
            x: Some(600.0),
            y: 0.0,
            lane: 0,
            speed_along: 20.0,
            accel: 0.0,
            heading: 0.0,
            length: 5.0,
        };
        // Lane 2 tracks moving right (towards lane 1) at 0.5 m/s, one going straight.
        let moving = |id, s, l| TrackEstimate {
            vl: -0.5,
            ..track(id, s, l)
        };
        let lane2_behind = moving(1, -8.0, 7.4);
        let lane2_ahead = moving(2, 12.0, 7.4);
        let straight = track(7, 6.0, 7.4);
        let lane3 = moving(3, 5.0, 11.1);
        let all = [lane2_behind, lane2_ahead, lane3, straight];
        let r = assign(&m, &all, &ego, Some(1), 1.8, far(0.2));
        assert_eq!((r.far_lead.track_id, r.far_lag.track_id), (2, 1), "{r:?}");
        assert!(r.far_lead.present && r.far_lag.present && !r.lead.present);
        assert!((r.far_lag.gap_m - (8.0 - 2.4 - 2.5)).abs() < 1e-12);
        // Not moving in fast enough: not a far-lane hazard.
        let r = assign(&m, &all, &ego, Some(1), 1.8, far(0.6));
        assert!(!r.far_lead.present && !r.far_lag.present, "{r:?}");
        // The AV's own sideways speed counts: with the AV drifting left at 0.5 m/s (heading
        // 0.025 rad at 20 m/s), the tracks' relative −0.5 m/s is none over the road.
        let drifting = EgoView {
            heading: (0.5f64 / 20.0).atan(),
            ..ego
        };
        let r = assign(&m, &all, &drifting, Some(1), 1.8, far(0.2));
        assert!(!r.far_lead.present && !r.far_lag.present, "{r:?}");
        // Going straight but 4 m/s faster than the AV, behind it: it could still move over.
        let fast = TrackEstimate {
            vs: 4.0,
            ..track(8, -6.0, 7.4)
        };
        let r = assign(&m, &[fast, straight], &ego, Some(1), 1.8, far(0.2));
        assert!(r.far_lag.present && r.far_lag.track_id == 8 && !r.far_lead.present);
        let slow_ahead = TrackEstimate {
            vs: -4.0,
            ..track(9, 9.0, 7.4)
        };
        let r = assign(&m, &[slow_ahead], &ego, Some(1), 1.8, far(0.2));
        assert!(r.far_lead.present && r.far_lead.track_id == 9);
        assert!(!r.merging.present, "the AV is in the merge lane itself");
        // In the target lane there is no lane beyond to look at.
        assert!(
            !assign(&m, &[lane2_ahead], &ego, Some(0), 1.8, far(0.2))
                .far_lead
                .present
        );
        // AV in lane 1 at x = 600: merge-lane tracks ahead before the end (x ≤ 725) count.
        ego.y = 3.7;
        ego.lane = 1;
        let stopped_at_end = track(4, 120.0, -3.7);
        let past_end = track(5, 130.0, -3.7);
        let behind = track(6, -10.0, -3.7);
        let r = assign(
            &m,
            &[past_end, behind, stopped_at_end],
            &ego,
            Some(2),
            1.8,
            far(0.2),
        );
        assert!(r.merging.present && r.merging.track_id == 4, "{r:?}");
        let r = assign(&m, &[past_end, behind], &ego, Some(2), 1.8, far(0.2));
        assert!(!r.merging.present, "{r:?}");
        // Unknown x: nothing is reported as merging.
        ego.x = None;
        assert!(
            !assign(&m, &[stopped_at_end], &ego, Some(2), 1.8, far(0.2))
                .merging
                .present
        );
    }
}
