//! The simulation loop.
//!
//! Every vehicle, the AV included, is updated at the fixed step `dt` (0.02 s): humans with
//! IDM and a ballistic update, the AV with the kinematic bicycle (RK4) under the external
//! command. Human lane-change and merge *decisions* are taken every `decision_interval_s`
//! (0.2 s, a multiple of dt) in a fixed order (vehicle creation order); a lane change that
//! starts is visible to the decisions that follow in the same step. Order within a step:
//! decisions → accelerations (all from the same state) → integration (detectors count the
//! crossings) → removal of vehicles past the road end → lane index → insertions at the
//! boundaries → collision test → AV road/finish/time checks.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use riskmerge_dynamics::bicycle::BicycleState;
use riskmerge_dynamics::idm::integrate;
use riskmerge_map::MapConfig;

use crate::collision::Sweep;
use crate::config::{ScenarioConfig, ScenarioKind};
use crate::detector::Detector;
use crate::error::ConfigError;
use crate::index::LaneIndex;
use crate::inflow::Source;
use crate::lateral;
use crate::longitudinal::human_accel;
use crate::merging::{self, AcceptedGap};
use crate::mobil;
use crate::outcome::{EgoCommand, RunEnd, StepOutcome, run_end};
use crate::road::{LEFTMOST_LANE, MERGE_TARGET_LANE, Road};
use crate::vehicle::{Control, LaneChange, Origin, Vehicle, VehicleId};
use crate::world::World;

/// Random stream of the ramp source; freeway lane k uses stream k, placements stream 100.
const RAMP_STREAM: u64 = 0;
pub(crate) const PLACEMENT_STREAM: u64 = 100;

/// State of the AV beyond its [`Vehicle`] entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EgoRuntime {
    pub state: BicycleState,
    pub steer: f64,
}

/// The traffic simulation of one run. Cloning gives an independent copy (same future).
#[derive(Debug, Clone)]
pub struct Sim {
    pub(crate) cfg: ScenarioConfig,
    pub(crate) road: Road,
    pub(crate) time: f64,
    step_count: u64,
    decision_every: u64,
    pub(crate) vehicles: Vec<Vehicle>,
    pub(crate) index: LaneIndex,
    sweep: Sweep,
    pub(crate) sources: Vec<Source>,
    pub(crate) detectors: Vec<Detector>,
    pub(crate) accepted: Vec<AcceptedGap>,
    pub(crate) next_id: VehicleId,
    pub(crate) ego: Option<EgoRuntime>,
    pub(crate) run_start: f64,
    pub(crate) placement_rng: ChaCha8Rng,
    pub(crate) slow_vehicle: Option<VehicleId>,
    terminal: Option<StepOutcome>,
    warmed_up: bool,
    accels: Vec<f64>,
}

fn stream(seed: u64, s: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(s);
    rng
}

impl Sim {
    /// Build the scenario on `map`, run the traffic-only warm-up and insert the AV (if
    /// configured). Same config, map and seed ⇒ the same run.
    pub fn new(cfg: &ScenarioConfig, map: &MapConfig, seed: u64) -> Result<Sim, ConfigError> {
        cfg.validate()?;
        let road = Road::new(cfg.kind, map)?;
        cfg.validate_on(&road)?;
        let ratio = (cfg.decision_interval_s / cfg.dt).round();
        // Validated: ratio is a positive integer-valued float.
        let decision_every = ratio as u64;
        let mut sources = Vec::new();
        for k in 1..=LEFTMOST_LANE {
            sources.push(Source::new(
                k,
                0.0,
                None,
                cfg.demand_per_lane(),
                stream(seed, u64::from(k)),
                cfg,
                0.0,
            ));
        }
        if let Some(m) = road.merge {
            sources.push(Source::new(
                0,
                m.ramp_start_x,
                Some(cfg.inflow.ramp_entry_speed),
                cfg.ramp_demand_veh_h,
                stream(seed, RAMP_STREAM),
                cfg,
                0.0,
            ));
        }
        let detectors_x = match cfg.kind {
            ScenarioKind::Merge => &cfg.road.merge.detectors_x,
            ScenarioKind::LaneChange => &cfg.road.lane_change.detectors_x,
        };
        let detectors = detectors_x.iter().map(|&x| Detector::new(x, 0.0)).collect();
        let mut sim = Sim {
            cfg: cfg.clone(),
            road,
            time: 0.0,
            step_count: 0,
            decision_every,
            vehicles: Vec::new(),
            index: LaneIndex::default(),
            sweep: Sweep::default(),
            sources,
            detectors,
            accepted: Vec::new(),
            next_id: 1,
            ego: None,
            run_start: 0.0,
            placement_rng: stream(seed, PLACEMENT_STREAM),
            slow_vehicle: None,
            terminal: None,
            warmed_up: false,
            accels: Vec::new(),
        };
        let warm_steps = (cfg.warm_up_s / cfg.dt).round() as u64;
        for _ in 0..warm_steps {
            if sim.advance(None).is_terminal() {
                break;
            }
        }
        sim.run_start = sim.time;
        sim.warmed_up = true;
        if cfg.insert_ego && sim.terminal.is_none() {
            sim.insert_ego();
        }
        Ok(sim)
    }

    /// Advance one step with the AV's command (ignored when there is no AV).
    pub fn step(&mut self, cmd: &EgoCommand) -> StepOutcome {
        if !(cmd.accel.is_finite() && cmd.steer.is_finite()) {
            return self.terminal.unwrap_or(StepOutcome::InvalidCommand);
        }
        self.advance(Some(*cmd))
    }

    /// The terminal outcome, once the run has ended.
    pub fn terminal_outcome(&self) -> Option<StepOutcome> {
        self.terminal
    }

    fn advance(&mut self, cmd: Option<EgoCommand>) -> StepOutcome {
        if let Some(t) = self.terminal {
            return t;
        }
        if self.step_count.is_multiple_of(self.decision_every) {
            self.decide();
        }
        self.compute_accels();
        self.integrate(cmd.unwrap_or_default());
        let dt = self.cfg.dt;
        self.step_count += 1;
        self.time = self.step_count as f64 * dt;
        let end = self.road.length;
        self.vehicles.retain(|v| v.is_ego() || v.rear() <= end);
        self.rebuild_index();
        if self.insert_arrivals() {
            self.rebuild_index();
        }
        let outcome = self.check_end();
        if outcome.is_terminal() {
            self.terminal = Some(outcome);
        }
        outcome
    }

    pub(crate) fn rebuild_index(&mut self) {
        self.index.rebuild(
            &self.vehicles,
            &self.road,
            self.cfg.drivers.lane_overlap_min,
        );
    }

    /// The current view; `ego_slot` is where the AV sits in `vehicles`.
    fn world(&self, ego_slot: Option<usize>) -> World<'_> {
        World {
            vehicles: &self.vehicles,
            index: &self.index,
            road: &self.road,
            cfg: &self.cfg,
            ego_slot,
        }
    }

    fn ego_slot(&self) -> Option<usize> {
        self.vehicles.iter().position(Vehicle::is_ego)
    }

    /// Human merge and lane-change decisions.
    fn decide(&mut self) {
        let cooldown = self.cfg.drivers.lane_change_cooldown_s;
        // Decisions change vehicles' fields, never their order.
        let ego_slot = self.ego_slot();
        for slot in 0..self.vehicles.len() {
            let v = &self.vehicles[slot];
            let Control::Human(driver) = v.control else {
                continue;
            };
            if v.lane_change.is_some() || driver.keeps_lane {
                continue;
            }
            let target = if v.lane == 0 {
                if v.zone_entry.is_none() && self.road.in_merge_zone(v.x) {
                    self.vehicles[slot].zone_entry = Some(self.time);
                }
                let Some(record) = merging::decide(&self.world(ego_slot), slot, self.time) else {
                    continue;
                };
                self.accepted.push(record);
                MERGE_TARGET_LANE
            } else {
                if self.time - v.last_lane_change_end < cooldown {
                    continue;
                }
                match mobil::decide(&self.world(ego_slot), slot) {
                    Some(t) => t,
                    None => continue,
                }
            };
            let y_to = self.road.center_y(target);
            let v = &mut self.vehicles[slot];
            v.lane_change = Some(LaneChange {
                from: v.lane,
                to: target,
                y_from: v.y,
                y_to,
                duration: driver.lane_change_duration,
                progress: 0.0,
            });
            v.lane = target;
            let (x, id) = (v.x, v.id);
            self.index.add(target, x, id, slot);
        }
    }

    fn compute_accels(&mut self) {
        let mut accels = std::mem::take(&mut self.accels);
        accels.clear();
        {
            let w = self.world(self.ego_slot());
            accels.extend((0..self.vehicles.len()).map(|slot| human_accel(&w, slot)));
        }
        self.accels = accels;
    }

    fn integrate(&mut self, cmd: EgoCommand) {
        let dt = self.cfg.dt;
        let t_end = (self.step_count + 1) as f64 * dt;
        let max_heading = self.cfg.drivers.max_lane_change_heading;
        let e = &self.cfg.ego;
        let steer = cmd.steer.clamp(-e.max_steer, e.max_steer);
        let accel = cmd.accel.clamp(-e.max_brake, e.max_accel);
        for (slot, v) in self.vehicles.iter_mut().enumerate() {
            let x_old = v.x;
            if v.is_ego() {
                if let Some(ego) = self.ego.as_mut() {
                    ego.state = e.bicycle.step(&ego.state, steer, accel, dt);
                    ego.steer = steer;
                    v.x = ego.state.x;
                    v.y = ego.state.y;
                    v.heading = ego.state.psi;
                    v.v = ego.state.v;
                    v.a = accel;
                }
            } else {
                let a = self.accels.get(slot).copied().unwrap_or(0.0);
                let (dx, v_new) = integrate(v.v, a, dt);
                v.x += dx;
                v.v = v_new;
                v.a = a;
                if lateral::advance(v, dt, max_heading) {
                    v.last_lane_change_end = t_end;
                }
            }
            let lane = self.road.lane_by_y(v.y);
            if v.is_ego()
                && let Some(k) = lane
            {
                v.lane = k;
            }
            for d in &mut self.detectors {
                d.observe(x_old, v.x, lane);
            }
        }
    }

    /// Insert queued arrivals where safe; returns whether any vehicle entered.
    fn insert_arrivals(&mut self) -> bool {
        let mut any = false;
        for s in 0..self.sources.len() {
            let (lane, entry_x) = (self.sources[s].lane, self.sources[s].entry_x);
            self.sources[s].generate(self.time, &self.cfg, self.road.speed_limit);
            let leader = self.index.last(lane).map(|l| {
                let v = &self.vehicles[l];
                (v.rear() - entry_x, v.v)
            });
            // A vehicle reaching back over the entry point blocks it.
            if leader.is_some_and(|(gap, _)| gap <= 0.0) {
                continue;
            }
            let Some(ins) = self.sources[s].try_insert(leader, self.time, &self.cfg) else {
                continue;
            };
            let origin = if lane == 0 {
                Origin::Ramp
            } else {
                Origin::Freeway
            };
            let d = ins.driver;
            let id = self.next_id;
            self.next_id += 1;
            self.vehicles.push(Vehicle {
                id,
                control: Control::Human(d),
                origin,
                x: entry_x + d.length / 2.0,
                y: self.road.center_y(lane),
                heading: 0.0,
                v: ins.speed,
                a: 0.0,
                length: d.length,
                width: d.width,
                lane,
                lane_change: None,
                last_lane_change_end: f64::NEG_INFINITY,
                zone_entry: None,
            });
            any = true;
        }
        any
    }

    fn check_end(&mut self) -> StepOutcome {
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
