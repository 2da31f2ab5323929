//! SUMO's frame against ours. Both have x east/downstream and y north/left (the networks
//! are built in our coordinates); SUMO reports a vehicle's **front bumper** position and
//! its angle in degrees, 0 = north (+y), clockwise; we use the footprint **centre** and the
//! heading in radians, 0 = +x, counter-clockwise.

use std::f64::consts::PI;

/// Our heading (rad, in (−π, π]) from SUMO's angle (degrees).
pub fn heading_from_sumo(angle_deg: f64) -> f64 {
    let h = (90.0 - angle_deg).to_radians();
    let w = h.rem_euclid(2.0 * PI);
    if w > PI { w - 2.0 * PI } else { w }
}

/// SUMO's angle (degrees in [0, 360)) from our heading (rad).
pub fn sumo_angle(heading: f64) -> f64 {
    (90.0 - heading.to_degrees()).rem_euclid(360.0)
}

/// Footprint centre from the front-bumper point.
pub fn centre_from_front(fx: f64, fy: f64, heading: f64, length: f64) -> (f64, f64) {
    let (s, c) = heading.sin_cos();
    (fx - 0.5 * length * c, fy - 0.5 * length * s)
}

/// Front-bumper point from the footprint centre.
pub fn front_from_centre(cx: f64, cy: f64, heading: f64, length: f64) -> (f64, f64) {
    let (s, c) = heading.sin_cos();
    (cx + 0.5 * length * c, cy + 0.5 * length * s)
}

/// Our lane from a SUMO lane id `<edge>_<index>`: on the 4-lane edges (`fwy_b`, `merge`)
/// SUMO index i is our lane i, on the 3-lane edges our lane i + 1. Internal (junction)
/// lanes (`:…`) and unknown edges give `None` (then the lane follows from y).
pub fn lane_from_sumo(lane_id: &str) -> Option<u8> {
    if lane_id.starts_with(':') {
        return None;
    }
    let (edge, idx) = lane_id.rsplit_once('_')?;
    let i: u8 = idx.parse().ok()?;
    match edge {
        "fwy_b" | "merge" => (i <= 3).then_some(i),
        "fwy_a" | "down" | "road" => (i <= 2).then_some(i + 1),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_by_hand() {
        // East = 90° in SUMO = heading 0; north = 0° = +π/2; a 5° left turn = 85°.
        assert!(heading_from_sumo(90.0).abs() < 1e-12);
        assert!((heading_from_sumo(0.0) - PI / 2.0).abs() < 1e-12);
        assert!((heading_from_sumo(85.0) - 5f64.to_radians()).abs() < 1e-12);
        assert!((heading_from_sumo(180.0) + PI / 2.0).abs() < 1e-12);
        assert!((sumo_angle(0.1) - (90.0 - 0.1f64.to_degrees())).abs() < 1e-12);
        assert!((sumo_angle(-PI / 2.0) - 180.0).abs() < 1e-9);
        for h in [-0.3, 0.0, 0.2, 1.0] {
            assert!((heading_from_sumo(sumo_angle(h)) - h).abs() < 1e-12);
        }
    }

    #[test]
    fn front_and_centre() {
        // 5 m car heading 0.2 rad: the front is 2.5·(cos 0.2, sin 0.2) ahead of the centre.
        let (fx, fy) = front_from_centre(100.0, 3.7, 0.2, 5.0);
        assert!((fx - (100.0 + 2.5 * 0.2f64.cos())).abs() < 1e-12);
        assert!((fy - (3.7 + 2.5 * 0.2f64.sin())).abs() < 1e-12);
        let (cx, cy) = centre_from_front(fx, fy, 0.2, 5.0);
        assert!((cx - 100.0).abs() < 1e-12 && (cy - 3.7).abs() < 1e-12);
    }

    #[test]
    fn lane_ids() {
        assert_eq!(lane_from_sumo("merge_0"), Some(0));
        assert_eq!(lane_from_sumo("fwy_b_3"), Some(3));
        assert_eq!(lane_from_sumo("fwy_a_0"), Some(1));
        assert_eq!(lane_from_sumo("down_2"), Some(3));
        assert_eq!(lane_from_sumo("road_1"), Some(2));
        assert_eq!(lane_from_sumo(":merge_start_0_1"), None);
        assert_eq!(lane_from_sumo("down_3"), None);
        assert_eq!(lane_from_sumo("other_0"), None);
        assert_eq!(lane_from_sumo("nounderscore"), None);
    }
}
