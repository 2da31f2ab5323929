//! Painted lane markings of the road at a given x.
//!
//! Rule: every lane boundary is painted, road edges included. A boundary between two lanes
//! that both exist at x is **dashed**, except the one between the ramp (lane 0) and lane 1
//! upstream of the merge zone (the gore), which is **solid**; a boundary with a lane on one
//! side only is a road edge, **solid**. So where the merge lane does not exist (upstream of
//! the ramp, downstream of its end), lane 1's right marking is the road edge.

use crate::road::{LEFTMOST_LANE, Road};
use riskmerge_msgs::riskmerge_msgs::msg::LaneMarking;

/// One marking line `y = y_m` (road frame) and its `LaneMarking` type constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Marking {
    /// Lateral position (m).
    pub y_m: f64,
    /// `LaneMarking::TYPE_DASHED` or `TYPE_SOLID`.
    pub marking_type: u8,
}

/// The markings at `x`, from right to left.
pub fn markings_at(road: &Road, x: f64) -> Vec<Marking> {
    let half = road.lane_width / 2.0;
    let exists: Vec<u8> = (0..=LEFTMOST_LANE)
        .filter(|&k| road.lane_exists_at(k, x))
        .collect();
    let mut out = Vec::with_capacity(exists.len() + 1);
    for (i, &k) in exists.iter().enumerate() {
        let right_neighbour = i > 0 && exists[i - 1] + 1 == k;
        if !right_neighbour {
            out.push(Marking {
                y_m: road.center_y(k) - half,
                marking_type: LaneMarking::TYPE_SOLID,
            });
        }
        let left_neighbour = exists.get(i + 1).is_some_and(|&j| j == k + 1);
        let marking_type = if !left_neighbour || (k == 0 && !road.in_merge_zone(x)) {
            LaneMarking::TYPE_SOLID
        } else {
            LaneMarking::TYPE_DASHED
        };
        out.push(Marking {
            y_m: road.center_y(k) + half,
            marking_type,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::ScenarioKind;

    #[test]
    fn merge_road_markings() {
        let road = Road::shipped(ScenarioKind::Merge);
        let ys = |x| -> Vec<(f64, u8)> {
            markings_at(&road, x)
                .iter()
                .map(|m| ((m.y_m * 100.0).round() / 100.0, m.marking_type))
                .collect()
        };
        let (d, s) = (LaneMarking::TYPE_DASHED, LaneMarking::TYPE_SOLID);
        // Upstream of the ramp: lanes 1..3, right edge at 1.85.
        assert_eq!(ys(100.0), vec![(1.85, s), (5.55, d), (9.25, d), (12.95, s)]);
        // Ramp beside the gore: solid between 0 and 1.
        assert_eq!(
            ys(500.0),
            vec![(-1.85, s), (1.85, s), (5.55, d), (9.25, d), (12.95, s)]
        );
        // Merge zone: dashed.
        assert_eq!(
            ys(650.0),
            vec![(-1.85, s), (1.85, d), (5.55, d), (9.25, d), (12.95, s)]
        );
        // Past the merge lane's end.
        assert_eq!(ys(800.0), vec![(1.85, s), (5.55, d), (9.25, d), (12.95, s)]);
    }
}
