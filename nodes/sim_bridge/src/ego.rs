//! The AV: its state as seen from outside, and its insertion after the warm-up.
//!
//! Merge: the AV appears on the ramp (lane 0) at `ego.merge_start_x` with speed
//! `ego.merge_initial_speed`. Lane change: it appears in lane `ego.lane_change_lane` at
//! `ego.lane_change_start_x`, at `ego.slow_vehicle_speed`, `ego.slow_vehicle_gap` behind a
//! slower human vehicle that is placed with it (desired speed = that speed, never changes
//! lanes, never yields); the AV's target is the leftmost lane. To make room, human
//! vehicles in the AV's lane from `clear_behind` behind the AV to `clear_ahead` ahead of
//! the AV (or of the slower vehicle), and any vehicle touching the AV's footprint, are
//! removed at the insertion instant. Behind a queue the AV's initial speed is capped so
//! that it can stop behind the nearest vehicle ahead at its IDM comfortable deceleration:
//! `v ≤ v_lead + √(2·b·(gap − s0))`.

use riskmerge_dynamics::bicycle::BicycleState;
use serde::{Deserialize, Serialize};

use crate::config::{ScenarioConfig, ScenarioKind};
use crate::driver::Driver;
use crate::road::{LEFTMOST_LANE, Road};
use crate::sim::{EgoRuntime, Sim};
use crate::vehicle::{Control, EGO_ID, Origin, Vehicle, VehicleId};

/// The AV's state after the last step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EgoState {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Heading ψ (rad).
    pub heading: f64,
    /// Speed (m/s).
    pub speed: f64,
    /// Acceleration applied over the last step (m/s², after clamping).
    pub accel: f64,
    /// Steering angle applied over the last step (rad, after clamping).
    pub steer: f64,
    /// Lane containing the centre.
    pub lane: Option<u8>,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// The bicycle model's state (x, y, ψ, v).
    pub bicycle: BicycleState,
}

/// Where the AV starts and which lane it should end in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EgoMission {
    /// Lane the AV starts in.
    pub start_lane: u8,
    /// Lane the AV must reach (1 for merging, the leftmost lane for the lane change).
    pub target_lane: u8,
    /// Id of the slower vehicle placed ahead of the AV (lane change).
    pub slow_vehicle: Option<VehicleId>,
}

/// Where and how the AV is inserted — the rules above, shared by both backends.
#[derive(Debug, Clone)]
pub(crate) struct EgoPlacement {
    /// The AV's lane.
    pub lane: u8,
    /// The AV's entry in the vehicle list (at the configured speed; see
    /// [`EgoPlacement::start_speed`]).
    pub vehicle: Vehicle,
    /// Centre x of the slower vehicle (lane change).
    pub slow_x: Option<f64>,
    /// Clearing window along x in the AV's lane.
    lo: f64,
    hi: f64,
}

impl EgoPlacement {
    /// The AV's placement on `road`; `slow_length` is the length of the slower vehicle
    /// (lane change only).
    pub fn new(cfg: &ScenarioConfig, road: &Road, slow_length: Option<f64>) -> EgoPlacement {
        let e = &cfg.ego;
        let len = e.bicycle.length;
        let (lane, x, speed) = match cfg.kind {
            ScenarioKind::Merge => (0, e.merge_start_x, e.merge_initial_speed),
            ScenarioKind::LaneChange => (
                e.lane_change_lane,
                e.lane_change_start_x,
                e.slow_vehicle_speed,
            ),
        };
        let slow = slow_length
            .filter(|_| cfg.kind == ScenarioKind::LaneChange)
            .map(|l| (x + len / 2.0 + e.slow_vehicle_gap + l / 2.0, l));
        let lo = x - len / 2.0 - e.clear_behind;
        let hi = match slow {
            Some((xs, l)) => xs + l / 2.0 + e.clear_ahead,
            None => x + len / 2.0 + e.clear_ahead,
        };
        let y = road.center_y(lane);
        let vehicle = Vehicle {
            id: EGO_ID,
            control: Control::Ego,
            origin: Origin::Placed,
            x,
            y,
            heading: 0.0,
            v: speed,
            a: 0.0,
            length: len,
            width: e.bicycle.width,
            lane,
            lane_change: None,
            last_lane_change_end: f64::NEG_INFINITY,
            zone_entry: None,
        };
        EgoPlacement {
            lane,
            vehicle,
            slow_x: slow.map(|(xs, _)| xs),
            lo,
            hi,
        }
    }

    /// Whether `v` (in the AV's lane: `in_lane`) must make room: inside the clearing
    /// window of the AV's lane, or touching the AV's footprint.
    pub fn must_clear(&self, v: &Vehicle, in_lane: bool) -> bool {
        let (hx, _) = v.half_extents();
        let in_window = in_lane && v.x + hx > self.lo && v.x - hx < self.hi;
        in_window || v.footprint().overlaps(&self.vehicle.footprint())
    }

    /// The AV's initial speed behind the nearest remaining vehicle ahead in its lane
    /// (`ahead`, if any): no faster than it can stop behind it at its IDM comfortable
    /// deceleration.
    pub fn start_speed(&self, cfg: &ScenarioConfig, ahead: Option<&Vehicle>) -> f64 {
        let (x, len, speed) = (self.vehicle.x, self.vehicle.length, self.vehicle.v);
        match ahead.map(|v| (v.rear() - (x + len / 2.0), v.v)) {
            Some((gap, v_lead)) => {
                let room = (gap - cfg.ego.idm.s0).max(0.0);
                speed.min(v_lead + (2.0 * cfg.ego.idm.b_comf * room).sqrt())
            }
            None => speed,
        }
    }

    /// The AV's bicycle state at `speed`.
    pub fn state(&self, speed: f64) -> BicycleState {
        BicycleState {
            x: self.vehicle.x,
            y: self.vehicle.y,
            psi: 0.0,
            v: speed,
        }
    }
}

/// The nearest vehicle ahead of `x` among `candidates` (by centre x).
pub(crate) fn nearest_ahead<'a>(
    candidates: impl Iterator<Item = &'a Vehicle>,
    x: f64,
) -> Option<&'a Vehicle> {
    candidates
        .filter(|v| v.x > x)
        .min_by(|a, b| a.x.total_cmp(&b.x))
}

impl Sim {
    /// Place the AV (and, for the lane change, the slower vehicle).
    pub(crate) fn insert_ego(&mut self) {
        let e = self.cfg.ego.clone();
        let slow = (self.cfg.kind == ScenarioKind::LaneChange).then(|| {
            let mut d = Driver::sample(&self.cfg, self.road.speed_limit, &mut self.placement_rng);
            d.idm.v0 = e.slow_vehicle_speed;
            d.keeps_lane = true;
            d.yields = false;
            d
        });
        let place = EgoPlacement::new(&self.cfg, &self.road, slow.as_ref().map(|d| d.length));
        let lane = place.lane;
        let keep: Vec<bool> = self
            .vehicles
            .iter()
            .enumerate()
            .map(|(slot, v)| !place.must_clear(v, self.index.is_in(slot, lane)))
            .collect();
        // Arriving behind a queue (e.g. a congested ramp), the AV starts no faster than it
        // can stop behind the nearest remaining vehicle ahead at its comfortable braking.
        let ahead = nearest_ahead(
            self.vehicles
                .iter()
                .enumerate()
                .filter(|&(slot, _)| keep[slot] && self.index.is_in(slot, lane))
                .map(|(_, v)| v),
            place.vehicle.x,
        );
        let speed = place.start_speed(&self.cfg, ahead);
        let state = place.state(speed);
        let ego = Vehicle {
            v: speed,
            ..place.vehicle.clone()
        };
        let y = ego.y;
        let mut it = keep.iter();
        self.vehicles.retain(|_| it.next().copied().unwrap_or(true));
        self.vehicles.push(ego);
        if let (Some(d), Some(xs)) = (slow, place.slow_x) {
            let id = self.next_id;
            self.next_id += 1;
            self.vehicles.push(Vehicle {
                id,
                origin: Origin::Placed,
                x: xs,
                y,
                heading: 0.0,
                v: e.slow_vehicle_speed,
                a: 0.0,
                length: d.length,
                width: d.width,
                lane,
                lane_change: None,
                last_lane_change_end: f64::NEG_INFINITY,
                zone_entry: None,
                control: Control::Human(d),
            });
            self.slow_vehicle = Some(id);
        }
        self.ego = Some(EgoRuntime { state, steer: 0.0 });
        self.rebuild_index();
    }

    /// The AV's state, if it has been inserted.
    pub fn ego(&self) -> Option<EgoState> {
        ego_state(self.ego, &self.vehicles, &self.road)
    }

    /// The AV's start and target lanes.
    pub fn mission(&self) -> EgoMission {
        mission_of(&self.cfg, self.slow_vehicle)
    }
}

/// The AV's public state from its runtime and its vehicle entry (shared with the SUMO
/// backend).
pub(crate) fn ego_state(
    rt: Option<EgoRuntime>,
    vehicles: &[Vehicle],
    road: &Road,
) -> Option<EgoState> {
    let rt = rt?;
    let v = vehicles.iter().find(|v| v.is_ego())?;
    Some(EgoState {
        x: v.x,
        y: v.y,
        heading: v.heading,
        speed: v.v,
        accel: v.a,
        steer: rt.steer,
        lane: road.lane_by_y(v.y),
        length: v.length,
        width: v.width,
        bicycle: rt.state,
    })
}

/// The mission of the scenario (shared with the SUMO backend).
pub(crate) fn mission_of(cfg: &ScenarioConfig, slow_vehicle: Option<VehicleId>) -> EgoMission {
    match cfg.kind {
        ScenarioKind::Merge => EgoMission {
            start_lane: 0,
            target_lane: crate::road::MERGE_TARGET_LANE,
            slow_vehicle: None,
        },
        ScenarioKind::LaneChange => EgoMission {
            start_lane: cfg.ego.lane_change_lane,
            target_lane: LEFTMOST_LANE,
            slow_vehicle,
        },
    }
}
