//! Both FSMs on long random input sequences with stale, missing, future-stamped and
//! non-finite values and backward time jumps: no panic, every override finite and within
//! the acceleration bounds, and a maneuver never starts in a step whose required inputs
//! were not all present, finite and fresh (checked here independently of the planner).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use riskmerge_planner::config::{LaneChangeStrategy, MergeStrategy, PlannerConfig, Scenario};
use riskmerge_planner::{
    EgoState, EventKind, MergeRiskView, Neighbour, Planner, PlannerInputs, SideRiskView, Stamped,
    SurroundingsView,
};

const STEPS: usize = 4000;

fn value(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    match rng.random_range(0..100) {
        0 => f64::NAN,
        1 => f64::INFINITY,
        _ => rng.random_range(lo..hi),
    }
}

fn neighbour(rng: &mut ChaCha8Rng) -> Option<Neighbour> {
    rng.random_bool(0.8).then(|| Neighbour {
        gap_m: value(rng, -10.0, 80.0),
        speed_mps: value(rng, 0.0, 35.0),
        accel_mps2: value(rng, -4.0, 3.0),
        length_m: 5.0,
    })
}

/// A stamp for `now`: usually fresh, sometimes stale or from the future.
fn stamp(rng: &mut ChaCha8Rng, now: f64) -> f64 {
    match rng.random_range(0..10) {
        0 => now - rng.random_range(0.6..3.0),
        1 => now + rng.random_range(0.0..2.0),
        _ => now - rng.random_range(0.0..0.3),
    }
}

fn inputs(rng: &mut ChaCha8Rng, now: f64, lanes: (u32, u32)) -> PlannerInputs {
    let ego = EgoState {
        lane: if rng.random_bool(0.5) {
            lanes.0
        } else {
            lanes.1
        },
        lateral_offset_m: value(rng, -0.5, 0.5),
        heading_rad: value(rng, -0.05, 0.05),
        speed_mps: value(rng, 0.0, 35.0),
        accel_mps2: value(rng, -4.0, 3.0),
        length_m: 5.0,
        merge_end_distance_m: rng.random_bool(0.8).then(|| value(rng, -5.0, 200.0)),
    };
    let around = SurroundingsView {
        lead: neighbour(rng),
        lag: neighbour(rng),
        lag2: neighbour(rng),
        front: neighbour(rng),
        stale_sensors: u32::from(rng.random_bool(0.1)),
        hazards: Default::default(),
    };
    let side = |rng: &mut ChaCha8Rng| SideRiskView {
        seen: rng.random_bool(0.8),
        posterior: value(rng, 0.0, 1.0),
    };
    let risk = MergeRiskView {
        lead: side(rng),
        lag: side(rng),
        // Mostly the planner's own threshold (a risk at another one is refused outright).
        threshold: if rng.random_bool(0.8) {
            PlannerConfig::default().merge.risk_threshold
        } else {
            value(rng, 0.0, 1.0)
        },
    };
    PlannerInputs {
        ego: rng
            .random_bool(0.95)
            .then(|| Stamped::new(stamp(rng, now), ego)),
        around: rng
            .random_bool(0.95)
            .then(|| Stamped::new(stamp(rng, now), around)),
        risk: rng
            .random_bool(0.95)
            .then(|| Stamped::new(stamp(rng, now), risk)),
    }
}

fn finite_ego(e: &EgoState) -> bool {
    [e.lateral_offset_m, e.heading_rad, e.speed_mps, e.accel_mps2]
        .iter()
        .chain(e.merge_end_distance_m.iter())
        .all(|v| v.is_finite())
}

fn finite_around(a: &SurroundingsView) -> bool {
    [a.lead, a.lag, a.lag2, a.front].iter().flatten().all(|n| {
        [n.gap_m, n.speed_mps, n.accel_mps2]
            .iter()
            .all(|v| v.is_finite())
    })
}

fn ok<T>(s: &Option<Stamped<T>>, now: f64, valid: impl Fn(&T) -> bool) -> bool {
    s.as_ref()
        .is_some_and(|s| (now - s.stamp_s).abs() <= 0.6 + 1e-12 && valid(&s.value))
}

fn run(cfg: PlannerConfig, seed: u64) -> usize {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let lanes = match cfg.scenario {
        Scenario::Merge => (cfg.merge.merge_lane, cfg.merge.target_lane),
        Scenario::LaneChange => (cfg.lane_change.origin_lane, cfg.lane_change.target_lane),
    };
    let mut p = Planner::new(cfg).expect("valid config");
    let (mut now, mut starts) = (0.0, 0);
    for _ in 0..STEPS {
        now += if rng.random_bool(0.02) { -0.5 } else { 0.1 };
        let inp = inputs(&mut rng, now, lanes);
        let out = p.step(&inp, now);
        if let Some(a) = out.accel_override_mps2 {
            assert!(a.is_finite() && (-4.6..=4.0).contains(&a), "override {a}");
        }
        assert!(out.time_in_state_s.is_finite() && out.time_in_state_s >= 0.0);
        if out
            .events
            .iter()
            .any(|e| e.kind == EventKind::ManeuverStart)
        {
            starts += 1;
            let ego_ok = ok(&inp.ego, now, finite_ego);
            let needed_ok = match cfg.scenario {
                Scenario::Merge if cfg.merge.strategy == MergeStrategy::Risk => {
                    ok(&inp.risk, now, |r| {
                        r.lead.posterior.is_finite()
                            && r.lag.posterior.is_finite()
                            && r.threshold == cfg.merge.risk_threshold
                    })
                }
                _ => ok(&inp.around, now, finite_around),
            };
            assert!(
                ego_ok && needed_ok,
                "maneuver started on bad input: {inp:?} -> {out:?}"
            );
        }
        // Restart after a start or a completed maneuver so that starts keep being exercised.
        if out
            .events
            .iter()
            .any(|e| matches!(e.kind, EventKind::ManeuverStart | EventKind::ManeuverEnd))
        {
            p = Planner::new(cfg).expect("valid config");
        }
    }
    starts
}

#[test]
fn merge_fsm_survives_garbage_and_only_starts_on_good_input() {
    for (i, s) in [
        MergeStrategy::Risk,
        MergeStrategy::Gap50,
        MergeStrategy::Gap85,
    ]
    .into_iter()
    .enumerate()
    {
        let mut cfg = PlannerConfig::default();
        cfg.merge.strategy = s;
        let starts = run(cfg, 100 + i as u64);
        eprintln!("{s:?}: {starts} maneuver starts in {STEPS} steps");
        assert!(
            starts > 0,
            "{s:?}: no maneuver ever started: the test exercised nothing"
        );
    }
}

#[test]
fn lane_change_fsm_survives_garbage_and_only_starts_on_good_input() {
    for (i, s) in [LaneChangeStrategy::Risk, LaneChangeStrategy::Ttc]
        .into_iter()
        .enumerate()
    {
        let mut cfg = PlannerConfig {
            scenario: Scenario::LaneChange,
            ..PlannerConfig::default()
        };
        cfg.lane_change.strategy = s;
        let starts = run(cfg, 200 + i as u64);
        eprintln!("{s:?}: {starts} maneuver starts in {STEPS} steps");
        assert!(
            starts > 0,
            "{s:?}: no maneuver ever started: the test exercised nothing"
        );
    }
}
