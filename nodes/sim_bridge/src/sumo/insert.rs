//! Insertion of the AV (and the lane change's slower vehicle) into a SUMO run, and the
//! end-of-step checks — the same rules as the built-in simulator (`crate::ego`,
//! `crate::sim`): humans in the AV's lane from `clear_behind` behind to `clear_ahead`
//! ahead (of the slower vehicle) or touching it are removed, the AV's initial speed is
//! capped behind a queue, and the run ends on a footprint collision, the AV off the road,
//! at the finish, or at the time limit.

use crate::config::ScenarioKind;
use crate::ego::{EgoPlacement, nearest_ahead};
use crate::outcome::{RunEnd, StepOutcome, run_end};
use crate::sim::EgoRuntime;
use crate::sumo::codec::Value;
use crate::sumo::error::SumoError;
use crate::sumo::net::av_placement;
use crate::sumo::sim::{AV_SUMO_ID, SLOW_SUMO_ID, SumoSim};
use crate::sumo::traci::{Batch, add_vehicle, id};
use crate::vehicle::Vehicle;

impl SumoSim {
    /// Remove SUMO vehicles, place the AV (and the slower vehicle) — the same rules as
    /// the built-in simulator's insertion.
    pub(crate) fn insert_ego(&mut self) -> Result<(), SumoError> {
        let e = self.cfg.ego.clone();
        let slow_len = self.cfg.drivers.length.mean;
        let placement = EgoPlacement::new(&self.cfg, &self.road, Some(slow_len));
        let lane = placement.lane;
        let x = placement.vehicle.x;
        let len = placement.vehicle.length;
        let mut remove = Vec::new();
        for (slot, v) in self.vehicles.iter().enumerate() {
            if placement.must_clear(v, self.index.is_in(slot, lane)) {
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
        let ahead = nearest_ahead(
            self.vehicles
                .iter()
                .enumerate()
                .filter(|&(slot, _)| self.index.is_in(slot, lane))
                .map(|(_, v)| v),
            x,
        );
        let speed = placement.start_speed(&self.cfg, ahead);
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
        if let Some(slow_x) = placement.slow_x {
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
        let state = placement.state(speed);
        self.vehicles.push(Vehicle {
            v: speed,
            ..placement.vehicle
        });
        self.sumo_ids.push(AV_SUMO_ID.to_string());
        self.ego = Some(EgoRuntime { state, steer: 0.0 });
        self.index_now();
        Ok(())
    }

    pub(crate) fn check_end(&mut self) -> StepOutcome {
        run_end(RunEnd {
            sweep: &mut self.sweep,
            vehicles: &self.vehicles,
            road: &self.road,
            cfg: &self.cfg,
            ego_x: self.ego.map(|e| e.state.x),
            time: self.time,
            run_start: self.warmed_up.then_some(self.run_start),
        })
    }
}
