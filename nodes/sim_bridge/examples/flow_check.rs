//! Realised flow per condition: traffic only (no AV), warm-up, then count at the detectors
//! over a measurement window and compare with the demand.
//!
//! `cargo run -p riskmerge_sim_bridge --example flow_check [-- <measure_s> <seeds>]`

use std::time::Instant;

use riskmerge_sim_bridge::{Condition, EgoCommand, ScenarioConfig, ScenarioKind, Sim, StepOutcome};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let measure_s: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(900.0);
    let seeds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let cases = [
        (ScenarioKind::Merge, Condition::Uncongested),
        (ScenarioKind::Merge, Condition::NearCongested),
        (ScenarioKind::Merge, Condition::Congested),
        (ScenarioKind::LaneChange, Condition::NearCongested),
    ];
    println!(
        "scenario     condition       seed demand  det_x  lane1  lane2  lane3  mean  ratio  ramp  queued  merges  wall_s"
    );
    for (kind, condition) in cases {
        for seed in 0..seeds {
            let mut cfg = ScenarioConfig::new(kind, condition);
            cfg.insert_ego = false;
            cfg.max_run_s = measure_s;
            let t0 = Instant::now();
            let mut sim = match Sim::new(&cfg, &cfg.kind.map(), seed) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(2);
                }
            };
            sim.reset_detectors();
            let gaps_before = sim.accepted_gaps().len();
            let outcome = loop {
                let o = sim.step(&EgoCommand::default());
                if o.is_terminal() {
                    break o;
                }
            };
            let wall = t0.elapsed().as_secs_f64();
            if !matches!(outcome, StepOutcome::TimeLimit { .. }) {
                println!("  run ended early: {outcome:?}");
                if let StepOutcome::Collision(c) = outcome {
                    println!("    {:?}", sim.vehicle(c.a));
                    println!("    {:?}", sim.vehicle(c.b));
                }
            }
            let stats = sim.inflow_stats();
            let queued: u64 = stats.iter().filter(|s| s.lane > 0).map(|s| s.queued).sum();
            let merges = sim.accepted_gaps().len() - gaps_before;
            let pct = |lead: bool| {
                let mut g: Vec<f64> = sim.accepted_gaps()[gaps_before..]
                    .iter()
                    .filter_map(|a| if lead { a.lead_gap } else { a.lag_gap })
                    .collect();
                g.sort_by(f64::total_cmp);
                let at = |q: f64| {
                    if g.is_empty() {
                        f64::NAN
                    } else {
                        g[((q * (g.len() - 1) as f64).round() as usize).min(g.len() - 1)]
                    }
                };
                (at(0.5), at(0.85))
            };
            if merges > 0 {
                let (l50, l85) = pct(true);
                let (g50, g85) = pct(false);
                let slow = sim.accepted_gaps()[gaps_before..]
                    .iter()
                    .filter(|a| a.speed < 5.0)
                    .count();
                println!(
                    "  accepted gaps (m, nearest-rank): lead p50 {l50:.1} p85 {l85:.1}, lag p50 {g50:.1} p85 {g85:.1}; {slow} of {merges} merges below 5 m/s"
                );
            }
            for r in sim.detector_counts() {
                let demand = cfg.demand_per_lane();
                let mean = r.mean_freeway_flow_veh_h();
                println!(
                    "{:<12} {:<15} {:>4} {:>6.0} {:>6.0} {:>6.0} {:>6.0} {:>6.0} {:>5.0} {:>6.3} {:>5.0} {:>7} {:>7} {:>7.2}",
                    format!("{kind:?}"),
                    condition.name(),
                    seed,
                    demand,
                    r.x,
                    r.flow_veh_h(1),
                    r.flow_veh_h(2),
                    r.flow_veh_h(3),
                    mean,
                    mean / demand,
                    r.flow_veh_h(0),
                    queued,
                    merges,
                    wall
                );
            }
        }
    }
}
