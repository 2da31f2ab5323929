//! Perception accuracy on simulated runs: the simulator drives traffic, the AV holds a
//! constant command, `riskmerge_sensors` produces the noisy raw messages and perception
//! estimates from them alone; the estimates are compared with the simulator's ground truth.
//!
//! Truth is computed here independently of perception's code: a vehicle's lane is the
//! simulator's lane of its centre, roles are the nearest vehicles by centre x, gaps are
//! rear bumper minus front bumper.

use riskmerge_msgs::riskmerge_msgs::msg::{PerceivedVehicle, Surroundings};
use riskmerge_perception::{Perception, PerceptionConfig, PerceptionInputs};
use riskmerge_sensors::SensorsConfig;
use riskmerge_sim_bridge::SensorSuite;
use riskmerge_sim_bridge::{
    Condition, EgoCommand, ScenarioConfig, ScenarioKind, Sim, StepOutcome, VehicleSnapshot,
};

#[derive(Debug, Default)]
struct Stats {
    n: usize,
    sq: f64,
    max: f64,
}

impl Stats {
    fn add(&mut self, e: f64) {
        self.n += 1;
        self.sq += e * e;
        self.max = self.max.max(e.abs());
    }
    fn rms(&self) -> f64 {
        (self.sq / self.n.max(1) as f64).sqrt()
    }
}

#[derive(Debug, Default)]
struct RoleStats {
    /// Steps where truth and perception agree on presence and (if present) on the vehicle.
    agree: usize,
    steps: usize,
    gap: Stats,
    speed: Stats,
    accel: Stats,
}

/// Truth role: the nearest vehicle in `lane` ahead (`ahead`) or behind the AV, `skip`
/// more. "In the lane" is by true footprint: the vehicle's lateral extent (true y ± half its
/// true width) reaches into the lane's band, so a vehicle changing lanes is in both — the
/// rule perception follows with an assumed width (the simulator's own lane index switches
/// to the target lane at the start of a lane change, which no sensor can see).
fn truth_role(
    all: &[VehicleSnapshot],
    ego: &VehicleSnapshot,
    lane: u8,
    lane_width: f64,
    ahead: bool,
    skip: usize,
) -> Option<(VehicleSnapshot, f64)> {
    let reaches = |v: &VehicleSnapshot| {
        (v.y - f64::from(lane) * lane_width).abs() < lane_width / 2.0 + v.width / 2.0
    };
    let mut v: Vec<&VehicleSnapshot> = all
        .iter()
        .filter(|v| !v.is_av && reaches(v) && (v.x >= ego.x) == ahead)
        .collect();
    v.sort_by(|a, b| (a.x - ego.x).abs().total_cmp(&(b.x - ego.x).abs()));
    let t = *v.get(skip)?;
    let gap = if ahead {
        t.rear() - ego.front()
    } else {
        ego.rear() - t.front()
    };
    Some((*t, gap))
}

/// The truth vehicle nearest to the perceived relative position (AV frame).
fn matched<'a>(
    all: &'a [VehicleSnapshot],
    ego: &VehicleSnapshot,
    p: &PerceivedVehicle,
) -> Option<&'a VehicleSnapshot> {
    let (s, c) = ego.heading.sin_cos();
    let (x, y) = (
        ego.x + c * p.relative_position.x - s * p.relative_position.y,
        ego.y + s * p.relative_position.x + c * p.relative_position.y,
    );
    all.iter()
        .filter(|v| !v.is_av)
        .min_by(|a, b| {
            (a.x - x)
                .hypot(a.y - y)
                .total_cmp(&(b.x - x).hypot(b.y - y))
        })
        .filter(|v| (v.x - x).hypot(v.y - y) < 3.0)
}

fn score(
    st: &mut RoleStats,
    all: &[VehicleSnapshot],
    ego: &VehicleSnapshot,
    truth: Option<(VehicleSnapshot, f64)>,
    p: &PerceivedVehicle,
) {
    st.steps += 1;
    let m = if p.present {
        matched(all, ego, p)
    } else {
        None
    };
    let same = match (&truth, p.present) {
        (None, false) => true,
        (Some((t, _)), true) => m.is_some_and(|m| m.id == t.id),
        _ => false,
    };
    if same {
        st.agree += 1;
    }
    if let (Some((t, gap)), true, true) = (truth, p.present, same) {
        st.gap.add(p.gap_m - gap);
        st.speed.add(p.speed_mps - t.speed * t.heading.cos());
        st.accel.add(p.accel_mps2 - t.accel);
    }
}

struct Run {
    roles: [RoleStats; 5],
    lane_ok: usize,
    steps: usize,
    cte: Stats,
    heading: Stats,
    ego_speed: Stats,
    ego_accel: Stats,
    remaining: Stats,
    lanes_seen: Vec<u8>,
}

/// How a run is set up.
struct Setup {
    kind: ScenarioKind,
    warm_up_s: f64,
    seconds: f64,
    seed: u64,
    /// Freeway demand override (veh/h/lane).
    demand: Option<f64>,
    occlusion: bool,
    /// Probability that a radar message is dropped.
    radar_dropout: f64,
}

fn run(setup: &Setup, cmd: impl Fn(f64) -> EgoCommand) -> Run {
    let (kind, seconds, seed) = (setup.kind, setup.seconds, setup.seed);
    let mut cfg = ScenarioConfig::new(kind, Condition::NearCongested);
    cfg.warm_up_s = setup.warm_up_s;
    cfg.max_run_s = seconds + 5.0;
    cfg.demand_veh_h_per_lane = setup.demand;
    let mut sim = Sim::new(&cfg, &cfg.kind.map(), seed).expect("valid scenario");
    // With occlusion off, role agreement is judged against every vehicle in reach (an
    // occluded vehicle cannot be seen; the occlusion model has its own test).
    let mut scfg = SensorsConfig::default();
    for r in [
        &mut scfg.radars.front,
        &mut scfg.radars.rear,
        &mut scfg.radars.left,
        &mut scfg.radars.right,
    ] {
        r.occlusion = setup.occlusion;
        r.dropout_probability = setup.radar_dropout;
    }
    let mut sensors = SensorSuite::new(&scfg, seed + 1000).expect("valid");
    let mut perception = Perception::new(PerceptionConfig::default(), kind.map()).expect("valid");
    let target = sim.mission().target_lane;
    let start = sim.time();
    let mut r = Run {
        roles: Default::default(),
        lane_ok: 0,
        steps: 0,
        cte: Stats::default(),
        heading: Stats::default(),
        ego_speed: Stats::default(),
        ego_accel: Stats::default(),
        remaining: Stats::default(),
        lanes_seen: Vec::new(),
    };
    let merge_end = sim.road().merge_end_x();
    while sim.time() - start < seconds {
        let outcome = sim.step(&cmd(sim.time() - start));
        assert_eq!(outcome, StepOutcome::Running, "run ended early");
        let t = sim.time();
        let all = sim.vehicles();
        let frame = sensors.step(&all, sim.road(), t);
        let inputs = PerceptionInputs::from_sensors(frame, Some(target));
        let out: Surroundings = perception.step(&inputs, t);
        if t - start < 2.0 {
            continue; // filters converging
        }
        let ego = *all.iter().find(|v| v.is_av).expect("AV present");
        r.steps += 1;
        let lane = ego.lane.expect("AV on a lane");
        if !r.lanes_seen.contains(&lane) {
            r.lanes_seen.push(lane);
        }
        if out.lane_index == i32::from(lane) {
            r.lane_ok += 1;
        }
        // Lateral position implied by lane index + cross-track error (a lane index off by
        // one at the very instant the centre crosses a marking is counted in `lane_ok`).
        let w = sim.road().lane_width;
        r.cte
            .add(f64::from(out.lane_index) * w + out.cross_track_error_m - ego.y);
        r.heading.add(out.heading_error_rad - ego.heading);
        r.ego_speed.add(out.ego_speed_mps - ego.speed);
        r.ego_accel.add(out.ego_accel_mps2 - ego.accel);
        if let (Some(end), 0) = (merge_end, lane)
            && ego.front() < end - 0.5
        {
            assert!(out.remaining_distance_valid);
            r.remaining
                .add(out.remaining_distance_m - (end - ego.front()));
        }
        let cur = lane;
        let roles: [(Option<(VehicleSnapshot, f64)>, &PerceivedVehicle); 5] = [
            (truth_role(&all, &ego, target, w, true, 0), &out.lead),
            (truth_role(&all, &ego, target, w, false, 0), &out.lag),
            (truth_role(&all, &ego, target, w, false, 1), &out.lag2),
            (truth_role(&all, &ego, cur, w, true, 0), &out.front),
            (truth_role(&all, &ego, cur, w, false, 0), &out.following),
        ];
        for (st, (truth, p)) in r.roles.iter_mut().zip(roles) {
            // Only vehicles within the sensors' reach count as "should be seen".
            let truth = truth.filter(|(v, _)| (v.x - ego.x).abs() < 90.0);
            let p_in_reach = p.present && p.relative_position.x.abs() < 90.0;
            if truth.is_none() && p.present && !p_in_reach {
                continue;
            }
            score(st, &all, &ego, truth, p);
        }
    }
    r
}

const NAMES: [&str; 5] = ["lead", "lag", "lag2", "front", "following"];

fn report(name: &str, r: &Run) {
    eprintln!(
        "{name}: lane {}/{}  cte rms {:.3} m  heading rms {:.4} rad  ego speed rms {:.3} m/s  \
         ego accel rms {:.3} m/s²  remaining rms {:.3} m (n {})",
        r.lane_ok,
        r.steps,
        r.cte.rms(),
        r.heading.rms(),
        r.ego_speed.rms(),
        r.ego_accel.rms(),
        r.remaining.rms(),
        r.remaining.n
    );
    for (n, s) in NAMES.iter().zip(&r.roles) {
        eprintln!(
            "  {n:9} agree {}/{}  gap rms {:.3} max {:.3}  speed rms {:.3} max {:.3}  accel rms {:.3} max {:.3}  (n {})",
            s.agree,
            s.steps,
            s.gap.rms(),
            s.gap.max,
            s.speed.rms(),
            s.speed.max,
            s.accel.rms(),
            s.accel.max,
            s.gap.n
        );
    }
}

/// Tolerances, from the default noise: radar range σ 0.15 m, relative velocity σ 0.1 m/s
/// per axis at 20 Hz, odometry σ 0.05 m/s at 50 Hz, camera offset σ 0.05 m at 20 Hz.
/// A filtered gap should be well inside one radar reading's σ; speeds inside a few tenths;
/// accelerations (differentiated velocity) inside ~0.6 m/s² RMS. `accel_tol` is looser for
/// ramp vehicles: they brake in steps (IDM against the lane end, down to −9 m/s²) and a
/// history-based estimate lags such a step by a few tenths of a second.
fn check(r: &Run, accel_tol: [f64; 5], min_agree: f64) {
    check_ego(r, 0.01);
    for ((n, s), tol) in NAMES.iter().zip(&r.roles).zip(accel_tol) {
        assert!(
            s.agree as f64 >= min_agree * s.steps as f64,
            "{n}: roles agree {}/{}",
            s.agree,
            s.steps
        );
        if s.gap.n > 0 {
            assert!(s.gap.rms() < 0.2, "{n}: gap rms {}", s.gap.rms());
            assert!(s.speed.rms() < 0.3, "{n}: speed rms {}", s.speed.rms());
            assert!(s.accel.rms() < tol, "{n}: accel rms {}", s.accel.rms());
        }
    }
}

fn check_ego(r: &Run, heading_tol: f64) {
    assert!(
        r.lane_ok as f64 >= 0.99 * r.steps as f64,
        "lane {}/{}",
        r.lane_ok,
        r.steps
    );
    assert!(r.cte.rms() < 0.1, "cross-track rms {}", r.cte.rms());
    assert!(
        r.heading.rms() < heading_tol,
        "heading rms {}",
        r.heading.rms()
    );
    assert!(
        r.ego_speed.rms() < 0.1,
        "ego speed rms {}",
        r.ego_speed.rms()
    );
    assert!(
        r.ego_accel.rms() < 0.3,
        "ego accel rms {}",
        r.ego_accel.rms()
    );
}

fn setup(kind: ScenarioKind, seconds: f64, seed: u64) -> Setup {
    Setup {
        kind,
        warm_up_s: 60.0,
        seconds,
        seed,
        demand: None,
        occlusion: false,
        radar_dropout: 0.0,
    }
}

#[test]
fn lane_change_scenario_constant_command_20s() {
    let r = run(&setup(ScenarioKind::LaneChange, 20.0, 7), |_| {
        EgoCommand::default()
    });
    report("lane change", &r);
    check(&r, [0.6; 5], 0.95);
    // The slow vehicle ahead and the traffic in the target lane were actually seen.
    assert!(r.roles[3].gap.n as f64 > 0.9 * r.steps as f64, "front seen");
    assert!(
        r.roles[0].gap.n + r.roles[1].gap.n > r.steps,
        "target lane seen"
    );
}

#[test]
fn default_sensors_with_occlusion() {
    // The default sensors (occlusion on): an occluded vehicle would be missed, whatever is
    // reported must be as accurate.
    let s = Setup {
        occlusion: true,
        ..setup(ScenarioKind::LaneChange, 20.0, 7)
    };
    let r = run(&s, |_| EgoCommand::default());
    report("lane change, occlusion", &r);
    check(&r, [0.6; 5], 0.9);
}

#[test]
fn merge_scenario_accelerating_on_the_ramp() {
    // From x = 520 at 20 m/s with 0.5 m/s² the AV's front reaches ~ 720 in 8.5 s.
    let r = run(&setup(ScenarioKind::Merge, 8.0, 3), |_| EgoCommand {
        accel: 0.5,
        steer: 0.0,
    });
    report("merge", &r);
    // front / following are ramp vehicles here.
    check(&r, [0.6, 0.6, 0.6, 2.5, 1.0], 0.95);
    assert!(
        r.remaining.n > 0 && r.remaining.rms() < 0.5,
        "remaining distance"
    );
}

#[test]
fn own_lane_change_across_a_marking() {
    // A steering doublet (+δ for 1.5 s, −δ for 1.5 s) moves the AV ≈ v²δT²/L ≈ 3.7 m left
    // (v = 21 m/s, L = 2.8 m, δ = 0.0104 rad), from lane 2 into lane 3, with a heading of up
    // to ≈ 0.12 rad. Light traffic, so nobody is in the way.
    let s = Setup {
        demand: Some(300.0),
        occlusion: true,
        ..setup(ScenarioKind::LaneChange, 10.0, 5)
    };
    let r = run(&s, |t| {
        let steer = if (3.0..4.5).contains(&t) {
            0.0104
        } else if (4.5..6.0).contains(&t) {
            -0.0104
        } else {
            0.0
        };
        EgoCommand { accel: 0.0, steer }
    });
    report("own lane change", &r);
    check_ego(&r, 0.01);
    assert!(
        r.lanes_seen.contains(&2) && r.lanes_seen.contains(&3),
        "{:?}",
        r.lanes_seen
    );
}

#[test]
fn thirty_percent_radar_dropout() {
    // Issue 7's fault: 30 % of the radar messages lost. Tracks coast on their prediction
    // between messages (max_unseen_s 0.5 s ≫ the 50 ms period), so nothing is lost.
    let s = Setup {
        radar_dropout: 0.3,
        ..setup(ScenarioKind::LaneChange, 20.0, 7)
    };
    let r = run(&s, |_| EgoCommand::default());
    report("lane change, 30 % radar dropout", &r);
    check(&r, [0.7; 5], 0.95);
}
