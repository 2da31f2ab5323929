//! Insertion of the AV (and the lane change's slower vehicle) into a SUMO run, and the
//! end-of-step checks — the same rules as the built-in simulator (`crate::ego`,
//! `crate::sim`): humans in the AV's lane from `clear_behind` behind to `clear_ahead`
//! ahead (of the slower vehicle) or touching it are removed, the AV's initial speed is
//! capped behind a queue, and the run ends on a footprint collision, the AV off the road,
//! at the finish, or at the time limit.

use riskmerge_dynamics::bicycle::BicycleState;

use crate::config::ScenarioKind;
use crate::outcome::StepOutcome;
use crate::sim::EgoRuntime;
use crate::sumo::codec::Value;
use crate::sumo::error::SumoError;
use crate::sumo::net::av_placement;
use crate::sumo::sim::{AV_SUMO_ID, SLOW_SUMO_ID, SumoSim};
use crate::sumo::traci::{Batch, add_vehicle, id};
use crate::vehicle::{Control, EGO_ID, Origin, Vehicle};

impl SumoSim {
    /// Remove SUMO vehicles, place the AV (and the slower vehicle) — the same rules as
    /// the built-in simulator's insertion.
    pub(crate) fn insert_ego(&mut self) -> Result<(), SumoError> {
        let e = self.cfg.ego.clone();
        let len = e.bicycle.length;
        let (lane, x, speed) = match self.cfg.kind {
            ScenarioKind::Merge => (0, e.merge_start_x, e.merge_initial_speed),
            ScenarioKind::LaneChange => (
                e.lane_change_lane,
                e.lane_change_start_x,
                e.slow_vehicle_speed,
            ),
        };
        let slow_len = self.cfg.drivers.length.mean;
        let slow_x = x + len / 2.0 + e.slow_vehicle_gap + slow_len / 2.0;
        let lo = x - len / 2.0 - e.clear_behind;
        let hi = match self.cfg.kind {
            ScenarioKind::LaneChange => slow_x + slow_len / 2.0 + e.clear_ahead,
            ScenarioKind::Merge => x + len / 2.0 + e.clear_ahead,
        };
        let y = self.road.center_y(lane);
        let ego = Vehicle {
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
        let fp = ego.footprint();
        let mut remove = Vec::new();
        for (slot, v) in self.vehicles.iter().enumerate() {
            let (hx, _) = v.half_extents();
            let in_window = self.index.is_in(slot, lane) && v.x + hx > lo && v.x - hx < hi;
            if in_window || v.footprint().overlaps(&fp) {
                remove.push(self.sumo_ids[slot].clone());
            }
        }
        let mut b = Batch::default();
        for sid in &remove {
            b.set_vehicle(id::REMOVE, sid, &Value::Byte(id::REMOVE_VAPORIZED));
        }
        self.traci.send(&b)?;
        self.drop_vehicles(&remove);
        self.index_now();
        // Behind a queue the AV starts no faster than it can stop at comfortable braking.
        let ahead = self
            .vehicles
            .iter()
            .enumerate()
            .filter(|&(slot, v)| self.index.is_in(slot, lane) && v.x > x)
            .min_by(|a, b| a.1.x.total_cmp(&b.1.x))
            .map(|(_, v)| (v.rear() - (x + len / 2.0), v.v));
        let speed = match ahead {
            Some((gap, v_lead)) => {
                let room = (gap - e.idm.s0).max(0.0);
                speed.min(v_lead + (2.0 * e.idm.b_comf * room).sqrt())
            }
            None => speed,
        };
        let place = av_placement(&self.road);
        let sumo_lane = match self.cfg.kind {
            ScenarioKind::Merge => lane,
            ScenarioKind::LaneChange => lane - 1,
        };
        let mut b = Batch::default();
        b.set_vehicle(
            id::ADD_FULL,
            AV_SUMO_ID,
            &add_vehicle(
                place.route,
                "av",
                sumo_lane,
                x + len / 2.0 - place.edge_start_x,
                speed,
            ),
        );
        b.set_vehicle(id::VAR_SPEEDSETMODE, AV_SUMO_ID, &Value::Int(0));
        b.set_vehicle(id::VAR_LANECHANGE_MODE, AV_SUMO_ID, &Value::Int(0));
        if self.cfg.kind == ScenarioKind::LaneChange {
            b.set_vehicle(
                id::ADD_FULL,
                SLOW_SUMO_ID,
                &add_vehicle(
                    place.route,
                    "human",
                    sumo_lane,
                    slow_x + slow_len / 2.0 - place.edge_start_x,
                    e.slow_vehicle_speed,
                ),
            );
            b.set_vehicle(
                id::VAR_MAXSPEED,
                SLOW_SUMO_ID,
                &Value::Double(e.slow_vehicle_speed),
            );
            b.set_vehicle(id::VAR_LANECHANGE_MODE, SLOW_SUMO_ID, &Value::Int(0));
            self.slow_vehicle = Some(self.next_id);
            self.next_id += 1;
        }
        self.traci.send(&b)?;
        let state = BicycleState {
            x,
            y,
            psi: 0.0,
            v: speed,
        };
        self.vehicles.push(Vehicle { v: speed, ..ego });
        self.sumo_ids.push(AV_SUMO_ID.to_string());
        self.ego = Some(EgoRuntime { state, steer: 0.0 });
        self.index_now();
        Ok(())
    }

    pub(crate) fn check_end(&mut self) -> StepOutcome {
        if let Some(c) = self.sweep.first_collision(&self.vehicles, self.time) {
            return StepOutcome::Collision(c);
        }
        if let Some(ego) = self.ego {
            let v = self.vehicles.iter().find(|v| v.is_ego());
            if let Some(reason) = v.and_then(|v| self.road.off_road(&v.footprint())) {
                return StepOutcome::EgoOffRoad {
                    time: self.time,
                    reason,
                };
            }
            if ego.state.x >= self.road.length - self.cfg.ego.finish_before_end {
                return StepOutcome::EgoFinished { time: self.time };
            }
        }
        if self.warmed_up && self.time - self.run_start >= self.cfg.max_run_s - 1e-9 {
            return StepOutcome::TimeLimit { time: self.time };
        }
        StepOutcome::Running
    }
}
