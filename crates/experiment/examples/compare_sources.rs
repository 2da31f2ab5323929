//! Prints lane index, cross-track error, heading and lead gap from both perception sources
//! along one lane-keeping run (diagnostic): `cargo run -p riskmerge_experiment --example
//! compare_sources -- merge 0`.

use riskmerge_experiment::source::{GroundTruth, PerceptionSource, Sensors};
use riskmerge_risk_assessment::stage::sec_to_stamp;
use riskmerge_sim_bridge::{Condition, EgoCommand, ScenarioConfig, ScenarioKind, Sim};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = if args.get(1).is_some_and(|a| a == "lane-change") {
        ScenarioKind::LaneChange
    } else {
        ScenarioKind::Merge
    };
    let seed = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0);
    let cfg = ScenarioConfig::new(kind, Condition::NearCongested);
    let Ok(mut sim) = Sim::new(&cfg, &cfg.kind.map(), seed) else {
        return;
    };
    let Ok(mut sensors) = Sensors::new(&sim, seed) else {
        return;
    };
    let mut truth = GroundTruth;
    for step in 0..200u32 {
        let stamp = sec_to_stamp(sim.time());
        let (Ok(a), Ok(b)) = (
            truth.surroundings(&sim, &stamp),
            sensors.surroundings(&sim, &stamp),
        ) else {
            return;
        };
        if step % 20 == 0 {
            println!(
                "t={:.2} truth lane {} cte {:.3} psi {:.4} rem {:.1}/{} | sensors lane {} cte {:.3} psi {:.4} rem {:.1}/{}",
                sim.time(),
                a.lane_index,
                a.cross_track_error_m,
                a.heading_error_rad,
                a.remaining_distance_m,
                a.remaining_distance_valid,
                b.lane_index,
                b.cross_track_error_m,
                b.heading_error_rad,
                b.remaining_distance_m,
                b.remaining_distance_valid
            );
        }
        // Steer toward the left lane slowly to see a lane crossing.
        let steer = if step < 100 { 0.0 } else { 0.01 };
        if sim.step(&EgoCommand { accel: 0.0, steer }).is_terminal() {
            break;
        }
    }
}
