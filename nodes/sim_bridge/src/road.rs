//! Road geometry: a straight freeway along +x.
//!
//! Convention: x runs downstream from the freeway's upstream end (x = 0), y is to the left
//! (right-handed, z up), heading 0 is along +x. Lanes are numbered from the right: **lane 0
//! is the on-ramp / merge lane** (merge scenario only) and **lanes 1, 2, 3 are the freeway
//! lanes**, lane 3 the leftmost. Lane k's centerline is at `y = k · lane_width` (3.7 m:
//! lane 0 at y = 0, lane 1 at 3.7, lane 2 at 7.4, lane 3 at 11.1); its band is
//! `[y_k − w/2, y_k + w/2]`.
//!
//! Merge scenario: lane 0 exists for `x ∈ [ramp_start_x, merge_end_x]`. Upstream of
//! `merge_start_x` it is the ramp, separated from lane 1 by the gore (no lane change);
//! `[merge_start_x, merge_end_x]` (125 m) is the merge (acceleration) lane, from which
//! vehicles may move to lane 1 only; `merge_end_x` is a hard end. The ramp is modelled
//! parallel to the freeway (only its last straight part matters to the merge).

use riskmerge_dynamics::footprint::Footprint;
use riskmerge_map::MapConfig;
use riskmerge_params::Checker;
use serde::{Deserialize, Serialize};

use crate::config::ScenarioKind;
use crate::error::ConfigError;

/// Lane slots (lane 0 = merge lane, 1..=3 freeway).
pub const NUM_LANES: usize = 4;
/// The leftmost freeway lane.
pub const LEFTMOST_LANE: u8 = 3;
/// The freeway lane a merging vehicle moves into.
pub const MERGE_TARGET_LANE: u8 = 1;

/// One lane's extent.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LaneGeometry {
    /// Lane number (0 = merge lane).
    pub index: u8,
    /// Centerline y (m).
    pub center_y: f64,
    /// First x where the lane exists (m).
    pub x_start: f64,
    /// Last x where the lane exists (m).
    pub x_end: f64,
}

/// The merge area of the merge scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MergeGeometry {
    /// Where the ramp (lane 0) begins (m).
    pub ramp_start_x: f64,
    /// Where merging into lane 1 becomes allowed (m).
    pub merge_start_x: f64,
    /// The hard end of the merge lane (m).
    pub merge_end_x: f64,
}

/// Why the AV's footprint is off the paved road.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum OffRoad {
    /// It reached into the area beyond the merge lane's hard end.
    PastMergeLaneEnd,
    /// It crossed the left edge of the leftmost lane.
    LeftEdge,
    /// It crossed the right edge of the road.
    RightEdge,
}

/// The whole road.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Road {
    /// Scenario the road belongs to.
    pub kind: ScenarioKind,
    /// Lane width (m).
    pub lane_width: f64,
    /// Freeway length (m); vehicles leave the simulation beyond it.
    pub length: f64,
    /// Speed limit (m/s).
    pub speed_limit: f64,
    /// The lanes, in increasing index.
    pub lanes: Vec<LaneGeometry>,
    /// Merge area (merge scenario only).
    pub merge: Option<MergeGeometry>,
    /// The map the road was built from.
    pub map: MapConfig,
}

impl Road {
    /// Build the road of a `kind` scenario on `map`. The simulator's layout is fixed —
    /// freeway lanes 1..=[`LEFTMOST_LANE`], plus merge lane 0 exactly in the merge
    /// scenario — so the map must have that layout; the error names the `map.*` key.
    pub fn new(kind: ScenarioKind, map: &MapConfig) -> Result<Road, ConfigError> {
        let mut check = Checker::new();
        check.group(riskmerge_map::GROUP, |c| map.validate(c));
        if let Some(v) = check.into_violations().into_iter().next() {
            return Err(ConfigError::Invalid {
                field: v.key,
                reason: format!("{} is not allowed (allowed: {})", v.value, v.allowed),
            });
        }
        let invalid = |key: &str, reason: String| ConfigError::Invalid {
            field: format!("{}.{key}", riskmerge_map::GROUP),
            reason,
        };
        if map.highest_lane != LEFTMOST_LANE {
            return Err(invalid(
                "highest_lane",
                format!(
                    "{} is not the simulator's leftmost lane {LEFTMOST_LANE}",
                    map.highest_lane
                ),
            ));
        }
        let area = map.merge_area();
        match (kind, area) {
            (ScenarioKind::Merge, None) => {
                return Err(invalid(
                    "merge_end_x_m",
                    "not set: the merge scenario needs a map with a merge lane".into(),
                ));
            }
            (ScenarioKind::LaneChange, Some(_)) => {
                return Err(invalid(
                    "merge_end_x_m",
                    "set: the lane-change scenario needs a map without a merge lane".into(),
                ));
            }
            _ => {}
        }
        let merge = area.map(|m| MergeGeometry {
            ramp_start_x: m.ramp_start_x_m,
            merge_start_x: m.merge_start_x_m,
            merge_end_x: m.merge_end_x_m,
        });
        if let Some(m) = merge
            && m.merge_end_x >= map.length_m
        {
            return Err(invalid(
                "merge_end_x_m",
                format!(
                    "{} must lie before the road end length_m = {}",
                    m.merge_end_x, map.length_m
                ),
            ));
        }
        let w = map.lane_width_m;
        let length = map.length_m;
        let mut lanes = Vec::with_capacity(NUM_LANES);
        if let Some(m) = merge {
            lanes.push(LaneGeometry {
                index: 0,
                center_y: 0.0,
                x_start: m.ramp_start_x,
                x_end: m.merge_end_x,
            });
        }
        for k in 1..=LEFTMOST_LANE {
            lanes.push(LaneGeometry {
                index: k,
                center_y: f64::from(k) * w,
                x_start: 0.0,
                x_end: length,
            });
        }
        Ok(Road {
            kind,
            lane_width: w,
            length,
            speed_limit: map.speed_limit_mps,
            lanes,
            merge,
            map: map.clone(),
        })
    }

    /// The road of a `kind` scenario on its shipped map ([`ScenarioKind::map`]).
    pub fn shipped(kind: ScenarioKind) -> Road {
        match Road::new(kind, &kind.map()) {
            Ok(road) => road,
            // The shipped maps are the simulator's layout (tested).
            Err(e) => unreachable!("shipped map of {kind:?}: {e}"),
        }
    }

    /// Centerline y of lane `k` (m), whether or not the lane exists in this scenario.
    pub fn center_y(&self, k: u8) -> f64 {
        f64::from(k) * self.lane_width
    }

    /// The lane's geometry, if the scenario has it.
    pub fn lane(&self, k: u8) -> Option<&LaneGeometry> {
        self.lanes.iter().find(|l| l.index == k)
    }

    /// Whether lane `k` exists at `x`.
    pub fn lane_exists_at(&self, k: u8, x: f64) -> bool {
        self.lane(k).is_some_and(|l| x >= l.x_start && x <= l.x_end)
    }

    /// The lowest lane index of the scenario (0 for merge, 1 for lane change).
    pub fn rightmost_lane(&self) -> u8 {
        if self.merge.is_some() { 0 } else { 1 }
    }

    /// The lane whose band contains `y` (ignoring x), if any.
    pub fn lane_by_y(&self, y: f64) -> Option<u8> {
        let k = (y / self.lane_width).round();
        if !k.is_finite() || k < f64::from(self.rightmost_lane()) || k > f64::from(LEFTMOST_LANE) {
            return None;
        }
        // Exact cast: k is a small non-negative integer here.
        Some(k as u8)
    }

    /// Lanes `[lo, hi]` whose band overlaps `[y_lo, y_hi]` by more than `min_overlap`
    /// (ignoring x), or `None` when it overlaps none.
    pub fn lanes_overlapped(&self, y_lo: f64, y_hi: f64, min_overlap: f64) -> Option<(u8, u8)> {
        let half = self.lane_width / 2.0;
        let mut found: Option<(u8, u8)> = None;
        for k in self.rightmost_lane()..=LEFTMOST_LANE {
            let c = self.center_y(k);
            let overlap = (y_hi.min(c + half) - y_lo.max(c - half)).max(0.0);
            // A vehicle narrower than the threshold still counts where it is fully inside.
            if overlap > min_overlap.min(0.5 * (y_hi - y_lo)) {
                found = Some(match found {
                    None => (k, k),
                    Some((lo, _)) => (lo, k),
                });
            }
        }
        found
    }

    /// Whether a lane change from `from` to `to` may start at `x`: adjacent lanes, both
    /// existing, never into the merge lane, and out of it only inside the merge zone.
    pub fn lane_change_allowed(&self, from: u8, to: u8, x: f64) -> bool {
        if from.abs_diff(to) != 1 || to == 0 || to > LEFTMOST_LANE {
            return false;
        }
        if !self.lane_exists_at(from, x) || !self.lane_exists_at(to, x) {
            return false;
        }
        match (from, self.merge) {
            (0, Some(m)) => x >= m.merge_start_x && x <= m.merge_end_x,
            (0, None) => false,
            _ => true,
        }
    }

    /// Whether `x` lies in the merge zone `[merge_start_x, merge_end_x]`.
    pub fn in_merge_zone(&self, x: f64) -> bool {
        self.merge
            .is_some_and(|m| x >= m.merge_start_x && x <= m.merge_end_x)
    }

    /// The merge lane's hard end (merge scenario).
    pub fn merge_end_x(&self) -> Option<f64> {
        self.merge.map(|m| m.merge_end_x)
    }

    /// Whether `fp` leaves the paved road: beyond the left edge, right of the rightmost
    /// lane, or into the area past the merge lane's hard end (right of lane 1, downstream of
    /// the end). The gore line between ramp and lane 1 is not a barrier here.
    pub fn off_road(&self, fp: &Footprint) -> Option<OffRoad> {
        let half = self.lane_width / 2.0;
        let left_edge = self.center_y(LEFTMOST_LANE) + half;
        let right_edge = self.center_y(self.rightmost_lane()) - half;
        let corners = fp.corners();
        if corners.iter().any(|&(_, y)| y > left_edge) {
            return Some(OffRoad::LeftEdge);
        }
        if corners.iter().any(|&(_, y)| y < right_edge) {
            return Some(OffRoad::RightEdge);
        }
        if let Some(m) = self.merge {
            // The unpaved quadrant x > merge_end, y < lane 1's right edge, as a big box.
            let big = 1.0e4;
            let beyond = Footprint {
                cx: m.merge_end_x + big / 2.0,
                cy: self.center_y(MERGE_TARGET_LANE) - half - big / 2.0,
                heading: 0.0,
                length: big,
                width: big,
            };
            if fp.overlaps(&beyond) {
                return Some(OffRoad::PastMergeLaneEnd);
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn merge_road() -> Road {
        Road::shipped(ScenarioKind::Merge)
    }

    fn car(cx: f64, cy: f64) -> Footprint {
        Footprint {
            cx,
            cy,
            heading: 0.0,
            length: 5.0,
            width: 2.0,
        }
    }

    #[test]
    fn lane_centerlines_and_bands() {
        let r = merge_road();
        assert_eq!(r.lanes.len(), 4);
        assert!((r.center_y(1) - 3.7).abs() < 1e-12);
        assert!((r.center_y(3) - 11.1).abs() < 1e-12);
        assert_eq!(r.lane_by_y(0.3), Some(0));
        assert_eq!(r.lane_by_y(5.5), Some(1));
        assert_eq!(r.lane_by_y(5.6), Some(2));
        assert_eq!(r.lane_by_y(-2.0), None);
        // A 2 m wide car centred 1 m left of lane 1's centre reaches 0.15 m into lane 2.
        assert_eq!(r.lanes_overlapped(3.7, 5.7, 0.1), Some((1, 2)));
        assert_eq!(r.lanes_overlapped(3.7, 5.7, 0.2), Some((1, 1)));
        let lc = Road::shipped(ScenarioKind::LaneChange);
        assert_eq!(lc.rightmost_lane(), 1);
        assert_eq!(lc.lanes.len(), 3);
        assert!((lc.length - 2000.0).abs() < 1e-12);
    }

    #[test]
    fn lane_change_rules() {
        let r = merge_road();
        assert!(
            !r.lane_change_allowed(0, 1, 550.0),
            "gore: no merge on the ramp"
        );
        assert!(r.lane_change_allowed(0, 1, 650.0));
        assert!(!r.lane_change_allowed(0, 1, 730.0), "past the end");
        assert!(
            !r.lane_change_allowed(1, 0, 650.0),
            "never into the merge lane"
        );
        assert!(r.lane_change_allowed(1, 2, 650.0));
        assert!(!r.lane_change_allowed(1, 3, 650.0));
    }

    #[test]
    fn off_road_detection() {
        let r = merge_road();
        assert_eq!(r.off_road(&car(700.0, 0.0)), None);
        // Front bumper 0.5 m past the merge lane end at x = 725.
        assert_eq!(
            r.off_road(&car(723.0, 0.0)),
            Some(OffRoad::PastMergeLaneEnd)
        );
        assert_eq!(r.off_road(&car(900.0, 3.7)), None);
        assert_eq!(
            r.off_road(&car(900.0, 2.5)),
            Some(OffRoad::PastMergeLaneEnd)
        );
        assert_eq!(r.off_road(&car(900.0, 12.0)), Some(OffRoad::LeftEdge));
        assert_eq!(r.off_road(&car(650.0, -1.0)), Some(OffRoad::RightEdge));
    }

    #[test]
    fn the_road_is_built_from_the_map() {
        let map = MapConfig {
            lane_width_m: 3.5,
            length_m: 1600.0,
            merge_start_x_m: Some(620.0),
            merge_end_x_m: Some(800.0),
            speed_limit_mps: 25.0,
            ..MapConfig::merge()
        };
        let r = Road::new(ScenarioKind::Merge, &map).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(r.center_y(2), 7.0);
        assert_eq!((r.length, r.speed_limit), (1600.0, 25.0));
        assert_eq!(r.merge_end_x(), Some(800.0));
        assert!(!r.lane_change_allowed(0, 1, 610.0));
        assert!(r.lane_change_allowed(0, 1, 790.0));
        assert_eq!(r.lane(3).map(|l| l.x_end), Some(1600.0));
    }

    #[test]
    fn a_map_that_does_not_fit_the_scenario_is_an_error_naming_the_key() {
        let field = |kind, map: &MapConfig| match Road::new(kind, map) {
            Err(ConfigError::Invalid { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(
            field(ScenarioKind::LaneChange, &MapConfig::merge()),
            "map.merge_end_x_m"
        );
        assert_eq!(
            field(ScenarioKind::Merge, &MapConfig::lane_change()),
            "map.merge_end_x_m"
        );
        let four = MapConfig {
            highest_lane: 4,
            ..MapConfig::merge()
        };
        assert_eq!(field(ScenarioKind::Merge, &four), "map.highest_lane");
        let at_end = MapConfig {
            merge_end_x_m: Some(1400.0),
            ..MapConfig::merge()
        };
        assert_eq!(field(ScenarioKind::Merge, &at_end), "map.merge_end_x_m");
        let narrow = MapConfig {
            lane_width_m: 0.5,
            ..MapConfig::merge()
        };
        assert_eq!(field(ScenarioKind::Merge, &narrow), "map.lane_width_m");
    }
}
