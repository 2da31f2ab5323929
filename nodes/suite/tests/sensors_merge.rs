//! Sensors mode closed loop: the AV drives on perception's estimates from the noisy raw
//! sensors (two lane cameras, four radars, GPS, odometry; never ground truth) through the
//! same risk, planner and controller stages the nodes run (`riskmerge_run::run_one`
//! with `PerceptionKind::Sensors`), and must merge without leaving the road or hitting a
//! vehicle, on several traffic and sensor-noise seeds.
//!
//! Before perception propagated the heading with the odometry yaw rate between camera
//! frames (and started its lateral filter from the first GPS fix *and* the cameras of the
//! same instant), every one of these seeds left the road: the lateral MPC acted on a heading
//! held for up to 50 ms and lagged by smoothing, and on a first lateral estimate up to a
//! metre off.

use riskmerge_run::{ExperimentConfig, PerceptionKind, RunSpec, Strategy, run_one};
use riskmerge_sim_bridge::{Condition, ScenarioKind};

#[test]
fn sensors_mode_merges_stay_on_the_road() {
    let cfg = ExperimentConfig {
        perception: PerceptionKind::Sensors,
        warm_up_s: Some(20.0),
        max_run_s: Some(40.0),
        ..ExperimentConfig::default()
    };
    let mut outcomes = Vec::new();
    for seed in 1..=4 {
        let spec = RunSpec {
            kind: ScenarioKind::Merge,
            condition: Condition::NearCongested,
            strategy: Strategy::Risk,
            seed,
        };
        let r = run_one(&spec, &cfg, None).expect("run");
        let d = &r.detail;
        assert!(!d.off_road, "seed {seed}: {}", d.outcome);
        assert!(!d.av_collision(), "seed {seed}: {}", d.outcome);
        // The AV merged and drove on until the run's post-maneuver window ended.
        assert!(r.completed, "seed {seed}: {}", d.outcome);
        outcomes.push(d.outcome.clone());
    }
    assert_eq!(outcomes.len(), 4);
}
