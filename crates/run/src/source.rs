//! Perception sources: where the `Surroundings` message of each step comes from.
//!
//! [`GroundTruth`] builds it exactly from the simulator, with the conventions the
//! perception node follows:
//! - `lane_index`: the lane whose band contains the AV's centre, in the road's numbering
//!   (lane k centred at y = k·w; the merge lane is 0; the lane-change road has lanes 1–3),
//!   −1 off the lanes;
//! - `cross_track_error_m` = y − centre of that lane; `heading_error_rad` = ψ (the road is
//!   straight);
//! - `remaining_distance_m`: from the AV's **front bumper** to the merge lane's hard end,
//!   valid while the AV's centre is in the merge lane (0) and the end is ahead;
//! - `lead`/`lag`: nearest vehicles ahead/behind (by centre x) in the mission's **target
//!   lane** (merge: 1, lane change: the leftmost lane), whether or not the AV is in it yet;
//!   `front`/`following`: likewise in the AV's current lane; `lag2`: the vehicle behind
//!   `lag` in the target lane;
//! - gaps bumper to bumper: ahead `other.rear − av.front`, behind `av.rear − other.front`
//!   (so `lag2.gap_m = D_2,1 + L_1 + D_AV,1`);
//! - `far_lead`/`far_lag`: nearest ahead/behind in the lane beyond the target lane (on its
//!   far side from the AV), while the AV is not in the target lane and that lane exists,
//!   when that vehicle is changing lanes into the target lane (it signals);
//! - `merging`: with the AV in lane 1 beside a merge lane that has not ended, the nearest
//!   vehicle ahead in the merge lane (0) whose centre is before the lane's end;
//! - `lag_view_limited` is false: ground truth sees the whole lane;
//! - `track_id` = simulator vehicle id; `relative_position` = centre offset rotated into
//!   the AV frame; accelerations are those applied over the last step.

use riskmerge_msgs::builtin_interfaces::msg::Time;
use riskmerge_msgs::geometry_msgs::msg::Point;
use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, Surroundings};
use riskmerge_msgs::std_msgs::msg::Header;
use riskmerge_sim_bridge::{EGO_ID, EgoState, Neighbour, TrafficBackend, VehicleSnapshot};

use crate::error::RunError;

/// Something that turns the simulator's state into the AV's `Surroundings`.
pub trait PerceptionSource {
    /// The message describing the simulator's current state, stamped `stamp`.
    fn surroundings(
        &mut self,
        sim: &dyn TrafficBackend,
        stamp: &Time,
    ) -> Result<Surroundings, RunError>;
}

/// Surroundings taken exactly from the simulator's ground truth.
#[derive(Debug, Clone, Copy, Default)]
pub struct GroundTruth;

fn perceived(ego: &EgoState, n: Option<Neighbour>, sim: &dyn TrafficBackend) -> PerceivedVehicle {
    let Some(n) = n else {
        return PerceivedVehicle::default();
    };
    let length_m = sim.vehicle(n.id).map_or(0.0, |v| v.length);
    let rel = sim.vehicle(n.id).map_or(Point::default(), |v| {
        let (dx, dy) = (v.x - ego.x, v.y - ego.y);
        let (s, c) = ego.heading.sin_cos();
        Point {
            x: c * dx + s * dy,
            y: -s * dx + c * dy,
            z: 0.0,
        }
    });
    PerceivedVehicle {
        present: true,
        track_id: n.id,
        gap_m: n.gap,
        speed_mps: n.speed,
        accel_mps2: n.accel,
        relative_position: rel,
        length_m,
    }
}

/// The vehicle behind `lag` in `lane`, with its gap measured to the AV's rear bumper.
fn lag2(
    sim: &dyn TrafficBackend,
    ego: &EgoState,
    lag: Option<Neighbour>,
    lane: u8,
) -> Option<Neighbour> {
    let behind = sim.follower(lag?.id, lane)?;
    let v: VehicleSnapshot = sim.vehicle(behind.id)?;
    Some(Neighbour {
        gap: (ego.x - ego.length / 2.0) - v.front(),
        ..behind
    })
}

/// `n` if it is changing lanes into `target`. Ground truth knows the turn signal, so the
/// far-lane roles are exactly the vehicles moving over; perception, which cannot see a
/// signal, also counts those closing fast on the AV (`far_lane_closing_mps`).
fn signalling(sim: &dyn TrafficBackend, n: Option<Neighbour>, target: u8) -> Option<Neighbour> {
    n.filter(|n| {
        sim.vehicle(n.id)
            .is_some_and(|v| v.target_lane == Some(target))
    })
}

impl PerceptionSource for GroundTruth {
    fn surroundings(
        &mut self,
        sim: &dyn TrafficBackend,
        stamp: &Time,
    ) -> Result<Surroundings, RunError> {
        let ego = sim.ego().ok_or(RunError::NoEgo)?;
        let road = sim.road();
        let target = sim.mission().target_lane;
        let lane = ego.lane;
        let cte = lane.map_or(0.0, |k| ego.y - road.center_y(k));
        let front_x = ego.x + ego.length / 2.0;
        let end = road
            .merge_end_x()
            .filter(|&e| lane == Some(0) && front_x <= e);
        let lead = sim.leader(EGO_ID, target);
        let lag = sim.follower(EGO_ID, target);
        let (front, following) = match lane {
            Some(k) => (sim.leader(EGO_ID, k), sim.follower(EGO_ID, k)),
            None => (None, None),
        };
        let far = lane.and_then(|k| road.map.beyond(k, target));
        let merging = road
            .merge_end_x()
            .filter(|&e| lane == Some(1) && front_x <= e)
            .and_then(|e| {
                sim.leader(EGO_ID, 0)
                    .filter(|n| sim.vehicle(n.id).is_some_and(|v| v.x <= e))
            });
        Ok(Surroundings {
            header: Header {
                stamp: stamp.clone(),
                frame_id: "base_link".to_string(),
            },
            ego_speed_mps: ego.speed,
            ego_accel_mps2: ego.accel,
            lane_index: lane.map_or(-1, i32::from),
            cross_track_error_m: cte,
            heading_error_rad: ego.heading,
            remaining_distance_valid: end.is_some(),
            remaining_distance_m: end.map_or(0.0, |e| e - front_x),
            lead: perceived(&ego, lead, sim),
            lag: perceived(&ego, lag, sim),
            front: perceived(&ego, front, sim),
            following: perceived(&ego, following, sim),
            lag2: perceived(&ego, lag2(sim, &ego, lag, target), sim),
            stale_sensors: Vec::new(),
            far_lead: perceived(
                &ego,
                far.and_then(|k| signalling(sim, sim.leader(EGO_ID, k), target)),
                sim,
            ),
            far_lag: perceived(
                &ego,
                far.and_then(|k| signalling(sim, sim.follower(EGO_ID, k), target)),
                sim,
            ),
            merging: perceived(&ego, merging, sim),
            lag_view_limited: false,
            lag_view_m: 0.0,
        })
    }
}

/// Surroundings from simulated sensors (`riskmerge_sim_bridge::sensors`) through the perception
/// stage (`riskmerge_perception`), exactly as the perception node computes them: the
/// sensors see the simulator's ground truth, perception sees only the sensor messages.
#[derive(Debug, Clone)]
pub struct Sensors {
    suite: riskmerge_sim_bridge::SensorSuite,
    perception: riskmerge_perception::Perception,
    target_lane: u8,
}

impl Sensors {
    /// Sensors with their shipped configuration and noise seed `noise_seed`, perception
    /// with its shipped configuration and the map of `sim`'s road.
    pub fn new(sim: &dyn TrafficBackend, noise_seed: u64) -> Result<Self, RunError> {
        Sensors::with_config(
            sim,
            &riskmerge_sensors::SensorsConfig::default(),
            noise_seed,
        )
    }

    /// Sensors configured by `sensors` (e.g. with scaled noise), otherwise as [`Sensors::new`].
    pub fn with_config(
        sim: &dyn TrafficBackend,
        sensors: &riskmerge_sensors::SensorsConfig,
        noise_seed: u64,
    ) -> Result<Self, RunError> {
        let suite = riskmerge_sim_bridge::SensorSuite::new(sensors, noise_seed)
            .map_err(|e| RunError::Perception(e.to_string()))?;
        let perception = riskmerge_perception::Perception::new(
            riskmerge_perception::PerceptionConfig::default(),
            sim.road().map.clone(),
        )
        .map_err(|e| RunError::Perception(e.to_string()))?;
        Ok(Sensors {
            suite,
            perception,
            target_lane: sim.mission().target_lane,
        })
    }
}

impl PerceptionSource for Sensors {
    fn surroundings(
        &mut self,
        sim: &dyn TrafficBackend,
        stamp: &Time,
    ) -> Result<Surroundings, RunError> {
        let t = riskmerge_msgs::time::to_sec(stamp);
        let frame = self.suite.step(&sim.vehicles(), sim.road(), t);
        let inputs =
            riskmerge_perception::PerceptionInputs::from_sensors(frame, Some(self.target_lane));
        Ok(self.perception.step(&inputs, t))
    }
}
