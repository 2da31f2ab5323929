//! Vehicle state (internal) and the public ground-truth snapshot.

use riskmerge_dynamics::footprint::Footprint;
use serde::{Deserialize, Serialize};

use crate::driver::Driver;

/// Vehicle id. The AV is [`EGO_ID`]; humans count up from 1 in order of creation.
pub type VehicleId = u32;

/// The AV's id.
pub const EGO_ID: VehicleId = 0;

/// Who controls a vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Control {
    /// The AV: driven by the external command through the kinematic bicycle.
    Ego,
    /// A human driver (IDM + MOBIL + gap acceptance).
    Human(Driver),
}

/// Where a vehicle entered the network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Origin {
    /// A freeway lane at the upstream boundary.
    Freeway,
    /// The on-ramp.
    Ramp,
    /// Placed at the AV's insertion (the AV itself, the slower vehicle).
    Placed,
}

/// Lateral motion of an ongoing lane change: `y = y_from + (y_to − y_from)·s(p)` with the
/// minimum-jerk profile `s(p) = 10p³ − 15p⁴ + 6p⁵`, progress `p` advancing at
/// `1/duration` per second (slower in proportion to speed below the reference speed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LaneChange {
    pub from: u8,
    pub to: u8,
    pub y_from: f64,
    pub y_to: f64,
    pub duration: f64,
    pub progress: f64,
}

impl LaneChange {
    /// Lateral position at progress `p`.
    pub fn y_at(&self, p: f64) -> f64 {
        let p = p.clamp(0.0, 1.0);
        let s = p * p * p * (10.0 - 15.0 * p + 6.0 * p * p);
        self.y_from + (self.y_to - self.y_from) * s
    }

    /// dy/dp at progress `p`.
    pub fn dy_dp(&self, p: f64) -> f64 {
        let p = p.clamp(0.0, 1.0);
        let ds = 30.0 * p * p * (1.0 - p) * (1.0 - p);
        (self.y_to - self.y_from) * ds
    }
}

/// A vehicle in the simulation (centre-referenced: `x`, `y` are the footprint centre).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Vehicle {
    pub id: VehicleId,
    pub control: Control,
    pub origin: Origin,
    pub x: f64,
    pub y: f64,
    pub heading: f64,
    pub v: f64,
    pub a: f64,
    pub length: f64,
    pub width: f64,
    /// The lane the vehicle drives in (the target lane once a lane change has started).
    pub lane: u8,
    pub lane_change: Option<LaneChange>,
    /// Time the last lane change ended (s), for the cooldown.
    pub last_lane_change_end: f64,
    /// Time a ramp vehicle's centre entered the merge zone (s), for the merge impatience.
    pub zone_entry: Option<f64>,
}

impl Vehicle {
    pub fn is_ego(&self) -> bool {
        matches!(self.control, Control::Ego)
    }

    pub fn footprint(&self) -> Footprint {
        Footprint {
            cx: self.x,
            cy: self.y,
            heading: self.heading,
            length: self.length,
            width: self.width,
        }
    }

    /// Half extents of the footprint along x and y (axis-aligned bounding box).
    pub fn half_extents(&self) -> (f64, f64) {
        let (s, c) = self.heading.sin_cos();
        let (hl, hw) = (self.length / 2.0, self.width / 2.0);
        (hl * c.abs() + hw * s.abs(), hl * s.abs() + hw * c.abs())
    }

    pub fn front(&self) -> f64 {
        self.x + self.length / 2.0
    }

    pub fn rear(&self) -> f64 {
        self.x - self.length / 2.0
    }

    pub fn snapshot(&self, lane_by_centre: Option<u8>) -> VehicleSnapshot {
        VehicleSnapshot {
            id: self.id,
            x: self.x,
            y: self.y,
            heading: self.heading,
            speed: self.v,
            accel: self.a,
            lane: lane_by_centre,
            target_lane: self.lane_change.map(|lc| lc.to),
            length: self.length,
            width: self.width,
            is_av: self.is_ego(),
            origin: self.origin,
        }
    }
}

/// Ground truth of one vehicle (for evaluation and simulated sensors only).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleSnapshot {
    /// Vehicle id ([`EGO_ID`] for the AV).
    pub id: VehicleId,
    /// Footprint centre x (m).
    pub x: f64,
    /// Footprint centre y (m).
    pub y: f64,
    /// Heading (rad), 0 along +x.
    pub heading: f64,
    /// Speed (m/s).
    pub speed: f64,
    /// Acceleration applied over the last step (m/s²).
    pub accel: f64,
    /// Lane whose band contains the centre (None off the lanes).
    pub lane: Option<u8>,
    /// Target lane of an ongoing human lane change.
    pub target_lane: Option<u8>,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Whether this is the AV.
    pub is_av: bool,
    /// Where it entered.
    pub origin: Origin,
}

impl VehicleSnapshot {
    /// Front bumper x (m).
    pub fn front(&self) -> f64 {
        self.x + self.length / 2.0
    }

    /// Rear bumper x (m).
    pub fn rear(&self) -> f64 {
        self.x - self.length / 2.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_jerk_profile() {
        let lc = LaneChange {
            from: 1,
            to: 2,
            y_from: 3.7,
            y_to: 7.4,
            duration: 4.0,
            progress: 0.0,
        };
        assert!((lc.y_at(0.0) - 3.7).abs() < 1e-12);
        assert!((lc.y_at(0.5) - 5.55).abs() < 1e-12);
        assert!((lc.y_at(1.0) - 7.4).abs() < 1e-12);
        // Peak slope 30/16 · Δy at p = 0.5; zero at both ends.
        assert!((lc.dy_dp(0.5) - 3.7 * 30.0 / 16.0).abs() < 1e-12);
        assert!(lc.dy_dp(0.0).abs() < 1e-12 && lc.dy_dp(1.0).abs() < 1e-12);
        // Numerical derivative agrees.
        let h = 1e-6;
        let num = (lc.y_at(0.3 + h) - lc.y_at(0.3 - h)) / (2.0 * h);
        assert!((num - lc.dy_dp(0.3)).abs() < 1e-6);
    }
}
