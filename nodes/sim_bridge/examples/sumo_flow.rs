//! Realised flow of SUMO's traffic on the generated networks, per condition:
//! `cargo run -p riskmerge_sim_bridge --example sumo_flow [-- <measured seconds> <seed>]`
//! (traffic only, 60 s warm-up; detectors at 400 m and 1000 m; mean over lanes 1–3).

use riskmerge_sim_bridge::sumo::{SumoConfig, SumoSim};
use riskmerge_sim_bridge::{Condition, EgoCommand, ScenarioConfig, ScenarioKind};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let secs: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(300.0);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut cases: Vec<(ScenarioKind, Condition)> = Condition::ALL
        .iter()
        .map(|&c| (ScenarioKind::Merge, c))
        .collect();
    cases.push((ScenarioKind::LaneChange, Condition::NearCongested));
    for (kind, condition) in cases {
        let mut cfg = ScenarioConfig::new(kind, condition);
        cfg.warm_up_s = 60.0;
        cfg.max_run_s = secs;
        cfg.insert_ego = false;
        let mut sim = match SumoSim::new(&cfg, &cfg.kind.map(), seed, &SumoConfig::default()) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        loop {
            match sim.step(&EgoCommand::default()) {
                Ok(o) if o.is_terminal() => break,
                Ok(_) => {}
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(1);
                }
            }
        }
        let demand = cfg.demand_per_lane();
        let flows: Vec<String> = sim
            .detector_counts()
            .iter()
            .map(|r| {
                let f = r.mean_freeway_flow_veh_h();
                format!("x = {} m: {f:.0} ({:.3})", r.x, f / demand)
            })
            .collect();
        println!(
            "{:?} {}: demand {demand} veh/h/lane; {}; human merges {}",
            kind,
            condition.name(),
            flows.join(", "),
            sim.accepted_gaps().len()
        );
    }
}
