//! [`SumoSim`]: the scenario run on SUMO, stepped over TraCI, with the AV integrated here
//! (kinematic bicycle, exactly as in [`crate::Sim`]) and pushed into SUMO every step with
//! `moveToXY` (keepRoute = 1: mapped onto its route's lanes, so SUMO's drivers follow it and
//! yield to it as to any vehicle). Human vehicles are SUMO's (Krauss + LC2013) and are read
//! back through variable subscriptions; new ones are found through a subscription to the
//! departed / arrived id lists.
//!
//! Step order: AV bicycle step → `moveToXY` + `simulationStep` (one TraCI message, one
//! round trip) → read subscriptions,
//! subscribe departed vehicles, drop arrived ones → detectors → lane index → collision test
//! on footprints → AV road / finish / time checks (as in the built-in simulator).
//!
//! Warm-up runs inside SUMO in one `simulationStep(warm_up_s − dt)` call; then the whole
//! vehicle list is subscribed, the AV's insertion window is cleared (vehicles removed), the
//! AV (and the lane change's slower vehicle: max speed fixed, lane changes off) is added,
//! and one more step reaches `warm_up_s`. Detectors count from the end of the warm-up.

use std::collections::HashMap;
use std::net::TcpStream;
use std::time::Duration;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::collision::Sweep;
use crate::config::{ScenarioConfig, ScenarioKind};
use crate::detector::Detector;
use crate::driver::Driver;
use crate::index::LaneIndex;
use crate::merging::AcceptedGap;
use crate::outcome::{EgoCommand, StepOutcome};
use crate::road::Road;
use crate::sim::EgoRuntime;
use crate::sumo::codec::Value;
use crate::sumo::config::SumoConfig;
use crate::sumo::error::SumoError;
use crate::sumo::frame::{
    centre_from_front, front_from_centre, heading_from_sumo, lane_from_sumo, sumo_angle,
};
use crate::sumo::net::{net_file, route_file};
use crate::sumo::process::{SumoProcess, find_tool};
use crate::sumo::traci::{Batch, SubscriptionResult, Traci, id, move_to_xy};
use crate::vehicle::{Control, Origin, Vehicle, VehicleId};

/// SUMO id of the AV.
pub const AV_SUMO_ID: &str = "av";
/// SUMO id of the lane-change scenario's slower vehicle.
pub const SLOW_SUMO_ID: &str = "slow";

const VEHICLE_VARS: [u8; 7] = [
    id::VAR_POSITION,
    id::VAR_SPEED,
    id::VAR_ACCELERATION,
    id::VAR_ANGLE,
    id::VAR_LANE_ID,
    id::VAR_LENGTH,
    id::VAR_WIDTH,
];

/// The scenario on SUMO. Dropping it closes TraCI and kills `sumo`.
#[derive(Debug)]
pub struct SumoSim {
    pub(crate) cfg: ScenarioConfig,
    pub(crate) road: Road,
    pub(crate) traci: Traci<TcpStream>,
    pub(crate) process: SumoProcess,
    pub(crate) time: f64,
    pub(crate) step_count: u64,
    pub(crate) run_start: f64,
    pub(crate) vehicles: Vec<Vehicle>,
    /// SUMO id of each entry of `vehicles`.
    pub(crate) sumo_ids: Vec<String>,
    pub(crate) id_map: HashMap<String, VehicleId>,
    pub(crate) index: LaneIndex,
    pub(crate) sweep: Sweep,
    pub(crate) detectors: Vec<Detector>,
    pub(crate) accepted: Vec<AcceptedGap>,
    pub(crate) next_id: VehicleId,
    pub(crate) ego: Option<EgoRuntime>,
    pub(crate) slow_vehicle: Option<VehicleId>,
    pub(crate) terminal: Option<StepOutcome>,
    pub(crate) failed: Option<String>,
    pub(crate) warmed_up: bool,
    pub(crate) tag: Driver,
    pub(crate) version: String,
}

/// Readings of one subscribed vehicle.
struct Reading {
    front: (f64, f64),
    speed: f64,
    accel: f64,
    angle: f64,
    lane: Option<u8>,
    length: f64,
    width: f64,
}

fn reading(r: &SubscriptionResult) -> Option<Reading> {
    let f = |var| match r.get(var) {
        Some(Value::Double(d)) if d.is_finite() => Some(*d),
        _ => None,
    };
    let front = match r.get(id::VAR_POSITION) {
        Some(Value::Pos2D(x, y)) if x.is_finite() && y.is_finite() => (*x, *y),
        _ => return None,
    };
    let lane = match r.get(id::VAR_LANE_ID) {
        Some(Value::Str(s)) => lane_from_sumo(s),
        _ => None,
    };
    Some(Reading {
        front,
        speed: f(id::VAR_SPEED)?,
        accel: f(id::VAR_ACCELERATION).unwrap_or(0.0),
        angle: f(id::VAR_ANGLE)?,
        lane,
        length: f(id::VAR_LENGTH)?,
        width: f(id::VAR_WIDTH)?,
    })
}

fn origin_of(sumo_id: &str) -> Origin {
    if sumo_id.starts_with("ramp.") {
        Origin::Ramp
    } else if sumo_id == SLOW_SUMO_ID || sumo_id == AV_SUMO_ID {
        Origin::Placed
    } else {
        Origin::Freeway
    }
}

impl SumoSim {
    /// Start `sumo` on the generated network of `cfg` (from `sumo.net_dir`), warm up and
    /// insert the AV. Same config and seed ⇒ the same SUMO run.
    pub fn new(cfg: &ScenarioConfig, seed: u64, sumo: &SumoConfig) -> Result<SumoSim, SumoError> {
        cfg.validate()?;
        sumo.validate()?;
        let binary = find_tool("sumo", sumo.sumo_path().as_deref())?;
        let dir = sumo.resolved_net_dir();
        let (net, routes) = (net_file(&dir, cfg.kind), route_file(&dir, cfg));
        for p in [&net, &routes] {
            if !p.is_file() {
                return Err(SumoError::NetworkFile {
                    path: p.clone(),
                    reason:
                        "missing: generate it with `cargo run -p riskmerge_sim_bridge --example \
                             gen_sumo`"
                            .to_string(),
                });
            }
        }
        let args: Vec<String> = vec![
            "-n".into(),
            net.display().to_string(),
            "-r".into(),
            routes.display().to_string(),
            "--step-length".into(),
            format!("{}", cfg.dt),
            "--seed".into(),
            (seed % (i32::MAX as u64)).to_string(),
            "--no-step-log".into(),
            "true".into(),
            "--duration-log.disable".into(),
            "true".into(),
            "--collision.action".into(),
            "none".into(),
            "--time-to-teleport".into(),
            "-1".into(),
            "--lanechange.duration".into(),
            format!("{}", sumo.lane_change_duration_s),
        ];
        let mut process = SumoProcess::spawn(&binary, &args)?;
        let stream = process.connect(Duration::from_secs_f64(sumo.connect_timeout_s.max(0.1)))?;
        let mut traci = Traci::new(stream);
        let (_, version) = traci.get_version()?;
        traci.subscribe(
            id::CMD_SUBSCRIBE_SIM_VARIABLE,
            "",
            &[id::VAR_DEPARTED_VEHICLES_IDS, id::VAR_ARRIVED_VEHICLES_IDS],
        )?;
        let detectors_x = match cfg.kind {
            ScenarioKind::Merge => &cfg.road.merge.detectors_x,
            ScenarioKind::LaneChange => &cfg.road.lane_change.detectors_x,
        };
        let tag = Driver::sample(cfg, &mut ChaCha8Rng::seed_from_u64(seed));
        let mut sim = SumoSim {
            cfg: cfg.clone(),
            road: Road::new(cfg),
            traci,
            process,
            time: 0.0,
            step_count: 0,
            run_start: 0.0,
            vehicles: Vec::new(),
            sumo_ids: Vec::new(),
            id_map: HashMap::new(),
            index: LaneIndex::default(),
            sweep: Sweep::default(),
            detectors: detectors_x.iter().map(|&x| Detector::new(x, 0.0)).collect(),
            accepted: Vec::new(),
            next_id: 1,
            ego: None,
            slow_vehicle: None,
            terminal: None,
            failed: None,
            warmed_up: false,
            tag,
            version,
        };
        sim.warm_up()?;
        Ok(sim)
    }

    /// SUMO's version string (from getVersion).
    pub fn sumo_version(&self) -> &str {
        &self.version
    }

    /// The `sumo` child's process id.
    pub fn sumo_pid(&self) -> u32 {
        self.process.pid()
    }

    fn warm_up(&mut self) -> Result<(), SumoError> {
        let dt = self.cfg.dt;
        let warm_steps = (self.cfg.warm_up_s / dt).round() as u64;
        if warm_steps > 1 {
            self.step_count = warm_steps - 1;
            self.time = self.step_count as f64 * dt;
            self.traci.simulation_step(self.time)?;
            let ids = match self.traci.get_vehicle(id::ID_LIST, "")? {
                Value::StrList(l) => l,
                other => {
                    return Err(SumoError::Protocol(format!("vehicle id list: {other:?}")));
                }
            };
            for sid in ids {
                self.subscribe_new(&sid)?;
            }
            self.index_now();
        }
        if self.cfg.insert_ego {
            self.insert_ego()?;
        }
        if warm_steps > 0 {
            self.advance(None)?;
        }
        for d in &mut self.detectors {
            d.counts = [0; crate::road::NUM_LANES];
            d.since = self.time;
        }
        self.run_start = self.time;
        self.warmed_up = true;
        self.terminal = None;
        Ok(())
    }

    fn subscribe_new(&mut self, sid: &str) -> Result<(), SumoError> {
        if sid == AV_SUMO_ID || self.id_map.contains_key(sid) {
            return Ok(());
        }
        let first = self
            .traci
            .subscribe(id::CMD_SUBSCRIBE_VEHICLE_VARIABLE, sid, &VEHICLE_VARS)?;
        let Some(r) = reading(&first) else {
            return Err(SumoError::Protocol(format!(
                "vehicle {sid}: incomplete subscription values {:?}",
                first.values
            )));
        };
        let id = if sid == SLOW_SUMO_ID && self.slow_vehicle.is_some() {
            self.slow_vehicle.unwrap_or(0)
        } else {
            let id = self.next_id;
            self.next_id += 1;
            id
        };
        let heading = heading_from_sumo(r.angle);
        let (x, y) = centre_from_front(r.front.0, r.front.1, heading, r.length);
        let mut v = Vehicle {
            id,
            control: Control::Human(self.tag),
            origin: origin_of(sid),
            x,
            y,
            heading,
            v: r.speed,
            a: r.accel,
            length: r.length,
            width: r.width,
            lane: 1,
            lane_change: None,
            last_lane_change_end: f64::NEG_INFINITY,
            zone_entry: None,
        };
        v.lane = r.lane.or_else(|| self.road.lane_by_y(y)).unwrap_or(1);
        self.id_map.insert(sid.to_string(), id);
        self.sumo_ids.push(sid.to_string());
        self.vehicles.push(v);
        Ok(())
    }

    pub(crate) fn index_now(&mut self) {
        self.index.rebuild(
            &self.vehicles,
            &self.road,
            self.cfg.drivers.lane_overlap_min,
        );
    }

    /// Advance one step with the AV's command. A TraCI failure is an error (and every
    /// later call returns it again); run outcomes are as in [`crate::Sim::step`].
    pub fn step(&mut self, cmd: &EgoCommand) -> Result<StepOutcome, SumoError> {
        if let Some(f) = &self.failed {
            return Err(SumoError::Stopped(f.clone()));
        }
        if let Some(t) = self.terminal {
            return Ok(t);
        }
        if !(cmd.accel.is_finite() && cmd.steer.is_finite()) {
            return Ok(StepOutcome::InvalidCommand);
        }
        match self.advance(Some(*cmd)) {
            Ok(o) => Ok(o),
            Err(e) => {
                self.failed = Some(e.to_string());
                Err(e)
            }
        }
    }

    /// The terminal outcome, once the run has ended.
    pub fn terminal_outcome(&self) -> Option<StepOutcome> {
        self.terminal
    }

    fn advance(&mut self, cmd: Option<EgoCommand>) -> Result<StepOutcome, SumoError> {
        let dt = self.cfg.dt;
        let mut x_old: HashMap<VehicleId, f64> =
            self.vehicles.iter().map(|v| (v.id, v.x)).collect();
        let prev_lanes: HashMap<VehicleId, Option<u8>> = self
            .vehicles
            .iter()
            .map(|v| (v.id, self.road.lane_by_y(v.y)))
            .collect();
        let batch = match cmd {
            Some(c) => self.move_ego(c),
            None => Batch::default(),
        };
        // The AV's move and the step travel in one message: one round trip per step.
        let subs = self.traci.step_after(&batch, 0.0)?;
        self.step_count += 1;
        self.time = self.step_count as f64 * dt;
        let slots: HashMap<&str, usize> = self
            .sumo_ids
            .iter()
            .enumerate()
            .map(|(i, s)| (s.as_str(), i))
            .collect();
        let mut departed = Vec::new();
        let mut arrived = Vec::new();
        for s in &subs {
            if s.response == id::RESPONSE_SUBSCRIBE_SIM_VARIABLE {
                if let Some(Value::StrList(l)) = s.get(id::VAR_DEPARTED_VEHICLES_IDS) {
                    departed.extend(l.iter().cloned());
                }
                if let Some(Value::StrList(l)) = s.get(id::VAR_ARRIVED_VEHICLES_IDS) {
                    arrived.extend(l.iter().cloned());
                }
                continue;
            }
            let Some(&slot) = slots.get(s.object.as_str()) else {
                continue;
            };
            if let Some(r) = reading(s) {
                let v = &mut self.vehicles[slot];
                v.heading = heading_from_sumo(r.angle);
                (v.x, v.y) = centre_from_front(r.front.0, r.front.1, v.heading, r.length);
                v.v = r.speed;
                v.a = r.accel;
                v.length = r.length;
                v.width = r.width;
                v.lane = r
                    .lane
                    .or_else(|| self.road.lane_by_y(v.y))
                    .unwrap_or(v.lane);
            }
        }
        drop(slots);
        if !arrived.is_empty() {
            self.drop_vehicles(&arrived);
        }
        for sid in departed {
            self.subscribe_new(&sid)?;
            if let Some(&vid) = self.id_map.get(&sid) {
                // A vehicle entering counts at no detector this step.
                x_old.remove(&vid);
            }
        }
        for v in &self.vehicles {
            let lane = self.road.lane_by_y(v.y);
            if let Some(&xo) = x_old.get(&v.id) {
                for d in &mut self.detectors {
                    d.observe(xo, v.x, lane);
                }
            }
        }
        self.index_now();
        self.record_merges(&prev_lanes);
        let outcome = self.check_end();
        if outcome.is_terminal() {
            self.terminal = Some(outcome);
        }
        Ok(outcome)
    }

    pub(crate) fn drop_vehicles(&mut self, gone: &[String]) {
        let gone: std::collections::HashSet<&str> = gone.iter().map(String::as_str).collect();
        let mut keep = Vec::with_capacity(self.vehicles.len());
        for (i, sid) in self.sumo_ids.iter().enumerate() {
            keep.push(!gone.contains(sid.as_str()) || self.vehicles[i].is_ego());
        }
        let mut it = keep.iter();
        self.vehicles.retain(|_| it.next().copied().unwrap_or(true));
        let mut it = keep.iter();
        self.sumo_ids.retain(|_| it.next().copied().unwrap_or(true));
        for g in gone {
            if g != AV_SUMO_ID {
                self.id_map.remove(g);
            }
        }
    }

    /// Integrate the AV; its `moveToXY` and speed, to be sent with the step.
    fn move_ego(&mut self, cmd: EgoCommand) -> Batch {
        let mut b = Batch::default();
        let Some(rt) = self.ego.as_mut() else {
            return b;
        };
        let e = &self.cfg.ego;
        let steer = cmd.steer.clamp(-e.max_steer, e.max_steer);
        let accel = cmd.accel.clamp(-e.max_brake, e.max_accel);
        rt.state = e.bicycle.step(&rt.state, steer, accel, self.cfg.dt);
        rt.steer = steer;
        let s = rt.state;
        if let Some(v) = self.vehicles.iter_mut().find(|v| v.is_ego()) {
            v.x = s.x;
            v.y = s.y;
            v.heading = s.psi;
            v.v = s.v;
            v.a = accel;
            if let Some(k) = self.road.lane_by_y(s.y) {
                v.lane = k;
            }
        }
        let (fx, fy) = front_from_centre(s.x, s.y, s.psi, e.bicycle.length);
        b.set_vehicle(
            id::MOVE_TO_XY,
            AV_SUMO_ID,
            &move_to_xy(fx, fy, sumo_angle(s.psi), 1, 100.0),
        );
        b.set_vehicle(id::VAR_SPEED, AV_SUMO_ID, &Value::Double(s.v.max(0.0)));
        b
    }
}

impl Drop for SumoSim {
    fn drop(&mut self) {
        // A clean close lets sumo exit by itself; the process guard kills it otherwise.
        if self.failed.is_none() && self.traci.close().is_ok() {
            self.process.wait_exit(Duration::from_millis(500));
        }
    }
}
