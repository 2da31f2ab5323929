//! Collision detection on footprints (oriented rectangles): sort by the bounding boxes'
//! lower x, sweep, and run the exact overlap test only on pairs whose bounding boxes
//! overlap — O(n log n) instead of all pairs.

use serde::{Deserialize, Serialize};

use crate::vehicle::{EGO_ID, Vehicle, VehicleId};

/// Two vehicles whose footprints overlap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Collision {
    /// Simulation time (s).
    pub time: f64,
    /// The lower id of the two.
    pub a: VehicleId,
    /// The higher id.
    pub b: VehicleId,
}

impl Collision {
    /// Whether the AV is one of the two.
    pub fn involves_av(&self) -> bool {
        self.a == EGO_ID || self.b == EGO_ID
    }
}

/// Reusable buffers of the sweep.
#[derive(Debug, Clone, Default)]
pub(crate) struct Sweep {
    boxes: Vec<(f64, f64, f64, f64, usize)>,
}

impl Sweep {
    /// The first overlapping pair (in order of lower x, then id), if any.
    pub fn first_collision(&mut self, vehicles: &[Vehicle], time: f64) -> Option<Collision> {
        self.boxes.clear();
        for (slot, v) in vehicles.iter().enumerate() {
            let (hx, hy) = v.half_extents();
            self.boxes
                .push((v.x - hx, v.x + hx, v.y - hy, v.y + hy, slot));
        }
        self.boxes.sort_unstable_by(|p, q| {
            p.0.total_cmp(&q.0)
                .then(vehicles[p.4].id.cmp(&vehicles[q.4].id))
        });
        for (i, p) in self.boxes.iter().enumerate() {
            for q in &self.boxes[i + 1..] {
                if q.0 >= p.1 {
                    break;
                }
                if q.2 >= p.3 || p.2 >= q.3 {
                    continue;
                }
                let (va, vb) = (&vehicles[p.4], &vehicles[q.4]);
                if va.footprint().overlaps(&vb.footprint()) {
                    return Some(Collision {
                        time,
                        a: va.id.min(vb.id),
                        b: va.id.max(vb.id),
                    });
                }
            }
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Control, Origin};

    fn car(id: VehicleId, x: f64, y: f64, heading: f64) -> Vehicle {
        Vehicle {
            id,
            control: Control::Ego,
            origin: Origin::Placed,
            x,
            y,
            heading,
            v: 20.0,
            a: 0.0,
            length: 5.0,
            width: 2.0,
            lane: 1,
            lane_change: None,
            last_lane_change_end: 0.0,
            zone_entry: None,
        }
    }

    fn brute(vs: &[Vehicle]) -> Option<(VehicleId, VehicleId)> {
        let mut out = None;
        for i in 0..vs.len() {
            for j in i + 1..vs.len() {
                if vs[i].footprint().overlaps(&vs[j].footprint()) {
                    let p = (vs[i].id.min(vs[j].id), vs[i].id.max(vs[j].id));
                    out = Some(out.map_or(p, |o: (u32, u32)| o.min(p)));
                }
            }
        }
        out
    }

    #[test]
    fn constructed_overlaps_and_near_misses() {
        let mut sweep = Sweep::default();
        // Same lane, 0.1 m bumper gap: near miss.
        let near = [car(1, 0.0, 3.7, 0.0), car(2, 5.1, 3.7, 0.0)];
        assert_eq!(sweep.first_collision(&near, 1.0), None);
        // 0.1 m overlap.
        let hit = [car(1, 0.0, 3.7, 0.0), car(2, 4.9, 3.7, 0.0)];
        let c = sweep.first_collision(&hit, 2.0).expect("overlap");
        assert_eq!((c.a, c.b, c.time), (1, 2, 2.0));
        // Side by side, 0.05 m apart laterally: near miss; 0.05 m overlap: hit.
        let side = [car(3, 10.0, 3.7, 0.0), car(4, 10.0, 5.75, 0.0)];
        assert_eq!(sweep.first_collision(&side, 0.0), None);
        let side_hit = [car(3, 10.0, 3.7, 0.0), car(4, 10.0, 5.65, 0.0)];
        assert!(sweep.first_collision(&side_hit, 0.0).is_some());
        // A merging car at 0.2 rad whose front corner reaches a car in the next lane:
        // front-left corner of car 5 at x = 2.5·cos0.2 − 1·sin0.2 ≈ 2.252,
        // y = 1.85 + 2.5·sin0.2 + 1·cos0.2 ≈ 3.327; car 6 spans y ≥ 3.2 for x ≤ 2.25+….
        let angled = [car(5, 0.0, 1.85, 0.2), car(6, 4.6, 4.2, 0.0)];
        assert!(sweep.first_collision(&angled, 0.0).is_some());
        let angled_miss = [car(5, 0.0, 1.85, 0.2), car(6, 4.8, 4.4, 0.0)];
        assert_eq!(sweep.first_collision(&angled_miss, 0.0), None);
    }

    #[test]
    fn sweep_agrees_with_all_pairs() {
        // Deterministic pseudo-random layouts.
        let mut state: u64 = 0x9e3779b97f4a7c15;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut sweep = Sweep::default();
        let mut hits = 0;
        for _ in 0..300 {
            let vs: Vec<Vehicle> = (0..8)
                .map(|i| car(i, next() * 300.0, next() * 12.0, (next() - 0.5) * 0.6))
                .collect();
            let got = sweep.first_collision(&vs, 0.0).map(|c| (c.a, c.b));
            let want = brute(&vs);
            assert_eq!(got.is_some(), want.is_some());
            if let Some((a, b)) = got {
                hits += 1;
                let (fa, fb) = (vs[a as usize].footprint(), vs[b as usize].footprint());
                assert!(fa.overlaps(&fb));
            }
        }
        assert!(hits > 20 && hits < 280, "{hits}");
    }
}
