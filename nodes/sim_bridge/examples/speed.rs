//! Simulation speed of traffic alone (no AV): `cargo run --release -p riskmerge_sim_bridge --example
//! speed -- <condition> <seconds>`; prints wall time per simulated second. Run it under
//! `/usr/bin/time` for CPU time on a loaded machine.

use std::time::Instant;

use riskmerge_sim_bridge::{Condition, EgoCommand, ScenarioConfig, ScenarioKind, Sim};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let condition = match args.get(1).map(String::as_str) {
        Some("uncongested") => Condition::Uncongested,
        Some("congested") => Condition::Congested,
        _ => Condition::NearCongested,
    };
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(600.0);
    let mut cfg = ScenarioConfig::new(ScenarioKind::Merge, condition);
    cfg.insert_ego = false;
    cfg.max_run_s = seconds;
    let Ok(mut sim) = Sim::new(&cfg, &cfg.kind.map(), 1) else {
        eprintln!("invalid default config");
        std::process::exit(2);
    };
    let t0 = Instant::now();
    let mut steps = 0u64;
    while !sim.step(&EgoCommand::default()).is_terminal() {
        steps += 1;
    }
    let wall = t0.elapsed().as_secs_f64();
    let sim_s = steps as f64 * cfg.dt;
    println!(
        "{}: {} vehicles at the end, {:.1} sim-s in {:.3} s wall = {:.3} ms per sim-second",
        condition.name(),
        sim.vehicles().len(),
        sim_s,
        wall,
        1e3 * wall / sim_s
    );
}
