//! Vehicle footprints as oriented rectangles, and their overlap test (separating axes).

use serde::{Deserialize, Serialize};

/// A vehicle's footprint: a `length` × `width` rectangle centred at `(cx, cy)`, its long
/// side along `heading` (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Footprint {
    /// Centre, x (m).
    pub cx: f64,
    /// Centre, y (m).
    pub cy: f64,
    /// Heading of the long axis (rad).
    pub heading: f64,
    /// Length along the heading (m).
    pub length: f64,
    /// Width across the heading (m).
    pub width: f64,
}

impl Footprint {
    /// The four corners, counter-clockwise from front-left, in world coordinates.
    pub fn corners(&self) -> [(f64, f64); 4] {
        let (s, c) = self.heading.sin_cos();
        let (hl, hw) = (self.length / 2.0, self.width / 2.0);
        [(hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw)]
            .map(|(u, v)| (self.cx + u * c - v * s, self.cy + u * s + v * c))
    }

    /// Radius of the circle around the centre that contains the footprint.
    pub fn bounding_radius(&self) -> f64 {
        0.5 * self.length.hypot(self.width)
    }

    /// Whether the two rectangles share interior area (touching edges do not count).
    pub fn overlaps(&self, other: &Footprint) -> bool {
        let reach = self.bounding_radius() + other.bounding_radius();
        if (self.cx - other.cx).hypot(self.cy - other.cy) >= reach {
            return false;
        }
        let a = self.corners();
        let b = other.corners();
        // Separating axis theorem: the candidate axes are the two edge normals of each box.
        [
            self.heading,
            self.heading + std::f64::consts::FRAC_PI_2,
            other.heading,
            other.heading + std::f64::consts::FRAC_PI_2,
        ]
        .iter()
        .all(|&angle| {
            let (s, c) = angle.sin_cos();
            let project = |pts: &[(f64, f64); 4]| {
                pts.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(x, y)| {
                        let p = x * c + y * s;
                        (lo.min(p), hi.max(p))
                    })
            };
            let (alo, ahi) = project(&a);
            let (blo, bhi) = project(&b);
            ahi > blo && bhi > alo
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn car(cx: f64, cy: f64, heading: f64) -> Footprint {
        Footprint {
            cx,
            cy,
            heading,
            length: 5.0,
            width: 2.0,
        }
    }

    #[test]
    fn same_lane_bumper_gaps() {
        let a = car(0.0, 0.0, 0.0);
        assert!(a.overlaps(&car(4.9, 0.0, 0.0)));
        assert!(
            !a.overlaps(&car(5.0, 0.0, 0.0)),
            "touching bumpers is not a collision"
        );
        assert!(!a.overlaps(&car(5.1, 0.0, 0.0)));
    }

    #[test]
    fn adjacent_lanes() {
        let a = car(0.0, 0.0, 0.0);
        assert!(!a.overlaps(&car(0.0, 3.7, 0.0)));
        assert!(a.overlaps(&car(0.0, 1.9, 0.0)));
        assert!(!a.overlaps(&car(0.0, 2.1, 0.0)));
    }

    #[test]
    fn rotated_corner_case() {
        // A car rotated 45°: its foremost corner is (2.5, −1) rotated, i.e.
        // x = (2.5 + 1)/√2, y = (2.5 − 1)/√2. An axis-aligned car centred at that y overlaps
        // it only when its rear bumper is behind that corner.
        let r = car(0.0, 0.0, std::f64::consts::FRAC_PI_4);
        let reach_x = 3.5 * std::f64::consts::FRAC_1_SQRT_2;
        let corner_y = 1.5 * std::f64::consts::FRAC_1_SQRT_2;
        // An axis-aligned car whose rear bumper sits just beyond / inside that reach.
        assert!(!r.overlaps(&car(reach_x + 2.5 + 0.01, corner_y, 0.0)));
        assert!(r.overlaps(&car(reach_x + 2.5 - 0.01, corner_y, 0.0)));
        // Corners are where the projection says.
        let max_x = r
            .corners()
            .iter()
            .map(|c| c.0)
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((max_x - reach_x).abs() < 1e-12);
    }
}
