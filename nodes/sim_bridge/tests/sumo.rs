//! The SUMO backend against a real `sumo` (the eclipse-sumo wheel in <repo>/.venv, set up
//! by tests/python/setup-venv.sh, or $SUMO_HOME): network regeneration, a merge over SUMO
//! traffic, realised flow, and that no `sumo` process survives us.

use std::path::{Path, PathBuf};

use riskmerge_dynamics::idm::{IdmParams, Leader};
use riskmerge_sim_bridge::sumo::net::generate_all;
use riskmerge_sim_bridge::sumo::process::find_tool;
use riskmerge_sim_bridge::sumo::{SumoConfig, SumoError, SumoSim};
use riskmerge_sim_bridge::{
    BackendKind, Condition, EGO_ID, EgoCommand, ScenarioConfig, ScenarioKind, StepOutcome,
    TrafficBackend, open_backend,
};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn alive(pid: u32) -> bool {
    // A reaped child has no /proc entry; a zombie would show state Z.
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .is_ok_and(|s| s.split_whitespace().nth(2).is_none_or(|st| st != "Z"))
}

fn wait_gone(pid: u32) -> bool {
    for _ in 0..200 {
        if !alive(pid) {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    false
}

#[test]
fn regenerating_the_networks_gives_the_committed_files() {
    let nc = find_tool("netconvert", None).unwrap_or_else(|e| panic!("{e}"));
    let dir = std::env::temp_dir().join(format!("riskmerge-gen-sumo-{}", std::process::id()));
    let files = generate_all(&dir, &nc).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(files.len(), 6);
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok()).map(|e| e.file_name()).collect())
        .unwrap_or_default();
    names.sort();
    assert_eq!(names.len(), 12, "{names:?}");
    for name in names {
        let fresh = std::fs::read(dir.join(&name)).unwrap_or_default();
        let committed = std::fs::read(repo().join("config/sumo").join(&name))
            .unwrap_or_else(|e| panic!("config/sumo/{name:?}: {e}"));
        assert!(
            fresh == committed,
            "config/sumo/{name:?} differs from a regeneration"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_binary_says_how_to_install() {
    let cfg = ScenarioConfig::new(ScenarioKind::Merge, Condition::Uncongested);
    let sumo = SumoConfig {
        sumo_binary: "/nonexistent/sumo".to_string(),
        ..SumoConfig::default()
    };
    let e = SumoSim::new(&cfg, &cfg.kind.map(), 1, &sumo).expect_err("no binary");
    assert!(matches!(e, SumoError::BinaryNotFound { .. }), "{e}");
    let text = e.to_string();
    assert!(text.contains("pip install eclipse-sumo"), "{text}");
    assert!(text.contains("setup-venv.sh"), "{text}");
}

/// A simple AV driver (not the project's controller): IDM on its leaders plus the virtual
/// standstill vehicle 8 m before the merge lane's end, a fixed-gap merge rule, and a
/// proportional heading law.
fn drive(sim: &mut dyn TrafficBackend, idm: &IdmParams) -> (StepOutcome, bool) {
    let end = sim.road().merge_end_x().unwrap_or(f64::INFINITY);
    let mut target = 0u8;
    let mut merged = false;
    loop {
        let Some(e) = sim.ego() else {
            return (StepOutcome::Running, merged);
        };
        merged |= e.lane == Some(1) && (e.y - sim.road().center_y(1)).abs() < 0.3;
        let room = end - (e.x + e.length / 2.0) >= 3.0 * e.speed + 6.0;
        if target == 0 && room && sim.road().in_merge_zone(e.x) {
            let lead_ok = sim
                .leader(EGO_ID, 1)
                .is_none_or(|l| l.gap >= 5.0 + 0.5 * e.speed);
            let lag_ok = sim
                .follower(EGO_ID, 1)
                .is_none_or(|f| f.gap >= 5.0 + 2.0 * (f.speed - e.speed).max(0.0) + 0.5 * f.speed);
            if lead_ok && lag_ok {
                target = 1;
            }
        }
        let mut leaders = vec![sim.leader(EGO_ID, target)];
        if target == 1 {
            leaders.push(sim.leader(EGO_ID, 0));
        }
        let mut accel = leaders
            .into_iter()
            .flatten()
            .map(|l| {
                let leader = Leader {
                    gap: l.gap,
                    speed: l.speed,
                };
                idm.accel(e.speed, Some(leader))
            })
            .fold(idm.accel(e.speed, None), f64::min);
        if e.lane == Some(0) && target == 0 {
            let gap = end - 8.0 - (e.x + e.length / 2.0);
            accel = accel.min(idm.accel(e.speed, Some(Leader { gap, speed: 0.0 })));
        }
        let y_ref = sim.road().center_y(target);
        let max_heading = if e.speed > 10.0 { 0.08 } else { 0.35 };
        let heading_ref = (0.3 * (y_ref - e.y)).clamp(-max_heading, max_heading);
        let steer = (1.5 * (heading_ref - e.heading)).clamp(-0.25, 0.25);
        let o = sim
            .step(&EgoCommand { accel, steer })
            .unwrap_or_else(|err| panic!("{err}"));
        if o.is_terminal() || (merged && e.x > end + 150.0) {
            return (o, merged);
        }
    }
}

#[test]
fn av_merges_over_sumo_traffic_without_collision() {
    let mut cfg = ScenarioConfig::new(ScenarioKind::Merge, Condition::NearCongested);
    cfg.warm_up_s = 60.0;
    cfg.max_run_s = 40.0;
    let mut sim = open_backend(
        BackendKind::Sumo,
        &cfg,
        &cfg.kind.map(),
        7,
        &SumoConfig::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sim.kind(), BackendKind::Sumo);
    assert!((sim.time() - 60.0).abs() < 1e-9);
    let humans = sim.vehicles().iter().filter(|v| !v.is_av).count();
    assert!(humans > 60, "warm-up traffic: {humans} vehicles");
    let e0 = sim.ego().expect("AV inserted");
    assert_eq!((e0.lane, e0.x), (Some(0), 520.0));
    let (outcome, merged) = drive(sim.as_mut(), &cfg.ego.idm);
    assert!(
        !matches!(
            outcome,
            StepOutcome::Collision(_) | StepOutcome::EgoOffRoad { .. }
        ),
        "{outcome:?}"
    );
    assert!(
        merged,
        "the AV never reached lane 1: {outcome:?}, {:?}",
        sim.ego()
    );
    // SUMO's drivers saw the AV: someone is behind it in lane 1 within 150 m.
    let e = sim.ego().expect("AV");
    assert_eq!(e.lane, Some(1));
    let fol = sim.follower(EGO_ID, 1);
    assert!(fol.is_some_and(|f| f.gap > 0.0 && f.gap < 150.0), "{fol:?}");
}

#[test]
fn realised_flow_matches_demand() {
    // Traffic only: 150 s measured after a 60 s warm-up, near-congested (2300 veh/h/lane).
    // SUMO's Krauss drivers (τ = 1 s) with departSpeed = max realise ≈ 0.91 of it at the
    // upstream detector (insertion-limited; see the README), hence the 0.85 lower bound.
    let mut cfg = ScenarioConfig::new(ScenarioKind::Merge, Condition::NearCongested);
    cfg.warm_up_s = 60.0;
    cfg.max_run_s = 150.0;
    cfg.insert_ego = false;
    let mut sim = SumoSim::new(&cfg, &cfg.kind.map(), 3, &SumoConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    loop {
        let o = sim
            .step(&EgoCommand::default())
            .unwrap_or_else(|e| panic!("{e}"));
        if o.is_terminal() {
            assert!(matches!(o, StepOutcome::TimeLimit { .. }), "{o:?}");
            break;
        }
    }
    let r = &sim.detector_counts()[0];
    assert!((r.until - r.since - 150.0).abs() < 1e-6);
    let flow = r.mean_freeway_flow_veh_h();
    let ratio = flow / 2300.0;
    eprintln!("SUMO near-congested flow at x = 400 m: {flow:.0} veh/h/lane ({ratio:.3} of demand)");
    assert!((0.85..=1.1).contains(&ratio), "{flow} veh/h/lane");
}

#[test]
fn no_sumo_left_after_drop_or_panic() {
    let mut cfg = ScenarioConfig::new(ScenarioKind::LaneChange, Condition::NearCongested);
    cfg.warm_up_s = 2.0;
    let sim = SumoSim::new(&cfg, &cfg.kind.map(), 1, &SumoConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let pid = sim.sumo_pid();
    assert!(alive(pid));
    assert!(
        sim.sumo_version().contains("SUMO"),
        "{}",
        sim.sumo_version()
    );
    drop(sim);
    assert!(wait_gone(pid), "sumo {pid} still running after drop");
    let pid = std::sync::Arc::new(std::sync::atomic::AtomicU32::new(0));
    let p2 = pid.clone();
    let r = std::panic::catch_unwind(move || {
        let sim = SumoSim::new(&cfg, &cfg.kind.map(), 1, &SumoConfig::default())
            .unwrap_or_else(|e| panic!("{e}"));
        p2.store(sim.sumo_pid(), std::sync::atomic::Ordering::SeqCst);
        panic!("deliberate");
    });
    assert!(r.is_err());
    let pid = pid.load(std::sync::atomic::Ordering::SeqCst);
    assert!(pid != 0 && wait_gone(pid), "sumo {pid} survived a panic");
}

const CHILD_ENV: &str = "RISKMERGE_SUMO_ABORT_CHILD";

/// Run by `sumo_dies_with_an_aborted_parent` in a child process: start SUMO, print its pid,
/// abort (no destructor runs).
#[test]
fn abort_child() {
    if std::env::var_os(CHILD_ENV).is_none() {
        return;
    }
    let mut cfg = ScenarioConfig::new(ScenarioKind::LaneChange, Condition::NearCongested);
    cfg.warm_up_s = 1.0;
    let sim = SumoSim::new(&cfg, &cfg.kind.map(), 1, &SumoConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    println!("SUMO_PID={}", sim.sumo_pid());
    std::process::abort();
}

#[test]
fn sumo_dies_with_an_aborted_parent() {
    let exe = std::env::current_exe().expect("test binary");
    let out = std::process::Command::new(exe)
        .args([
            "--exact",
            "abort_child",
            "--nocapture",
            "--test-threads",
            "1",
        ])
        .env(CHILD_ENV, "1")
        .output()
        .expect("run child");
    assert!(!out.status.success(), "the child should have aborted");
    let text = String::from_utf8_lossy(&out.stdout);
    let pid: u32 = text
        .lines()
        .find_map(|l| l.split("SUMO_PID=").nth(1))
        .and_then(|p| p.trim().parse().ok())
        .unwrap_or_else(|| panic!("no pid in child output: {text}"));
    assert!(wait_gone(pid), "sumo {pid} outlived its aborted parent");
}
