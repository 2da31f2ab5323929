//! Real-time factor of the in-process merge experiment at near-congested demand with the
//! risk strategy: the full pipeline of [`run_one`] (simulator, ground-truth perception, risk
//! stage, planner, IDM + lateral MPC), one run per seed.
//!
//! `cargo run --release -p riskmerge_experiment --example rtf_bench -- [SEEDS] [FIRST_SEED]`
//! (defaults 5 and 0). Real-time factor = simulated seconds / wall seconds (above 1 is
//! faster than real time). The traffic-only warm-up happens inside `Sim::new`; it is
//! timed separately by building the same simulator once more before each run, so the
//! figures are given with and without it.

use std::time::Instant;

use riskmerge_experiment::run::scenario_config;
use riskmerge_experiment::{ExperimentConfig, RunSpec, Strategy, run_one};
use riskmerge_sim_bridge::{Condition, ScenarioKind, Sim};

/// Figures of one run.
struct Sample {
    warm_sim_s: f64,
    warm_wall_s: f64,
    run_sim_s: f64,
    run_wall_s: f64,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let parse = |i: usize, d: u64| match args.get(i) {
        None => Ok(d),
        Some(a) => a
            .parse::<u64>()
            .map_err(|e| format!("argument {i} ({a}): {e}")),
    };
    let (seeds, first) = match (parse(1, 5), parse(2, 0)) {
        (Ok(s), Ok(f)) if s > 0 => (s, f),
        (Err(e), _) | (_, Err(e)) => {
            eprintln!("rtf_bench: {e}");
            std::process::exit(2);
        }
        _ => {
            eprintln!("rtf_bench: SEEDS must be at least 1");
            std::process::exit(2);
        }
    };
    let cfg = ExperimentConfig::default();
    let mut samples = Vec::new();
    for seed in first..first.saturating_add(seeds) {
        let spec = RunSpec {
            kind: ScenarioKind::Merge,
            condition: Condition::NearCongested,
            strategy: Strategy::Risk,
            seed,
        };
        let scfg = scenario_config(&spec, &cfg);
        // The warm-up alone: the same simulator `run_one` builds first.
        let t0 = Instant::now();
        let sim = match Sim::new(&scfg, &scfg.kind.map(), seed) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("rtf_bench: seed {seed}: simulator: {e}");
                std::process::exit(1);
            }
        };
        let warm_wall_s = t0.elapsed().as_secs_f64();
        let warm_sim_s = sim.run_start_time();
        drop(sim);
        let t1 = Instant::now();
        let r = match run_one(&spec, &cfg, None) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("rtf_bench: seed {seed}: {e}");
                std::process::exit(1);
            }
        };
        let total_wall_s = t1.elapsed().as_secs_f64();
        let s = Sample {
            warm_sim_s,
            warm_wall_s,
            run_sim_s: r.detail.sim_time_s,
            run_wall_s: (total_wall_s - warm_wall_s).max(0.0),
        };
        println!(
            "seed {seed}: {} | warm-up {:.1} sim s in {:.3} wall s | run {:.1} sim s in {:.3} wall s ({} steps)",
            r.detail.outcome,
            s.warm_sim_s,
            s.warm_wall_s,
            s.run_sim_s,
            s.run_wall_s,
            r.detail.steps
        );
        samples.push(s);
    }
    let sum = |f: fn(&Sample) -> f64| samples.iter().map(f).sum::<f64>();
    let med = |f: fn(&Sample) -> f64| median(samples.iter().map(f).collect());
    let (ws, ww, rs, rw) = (
        sum(|s| s.warm_sim_s),
        sum(|s| s.warm_wall_s),
        sum(|s| s.run_sim_s),
        sum(|s| s.run_wall_s),
    );
    println!(
        "\nmerge / near-congested / risk, {} runs (seeds {first}..{}), ground-truth perception",
        samples.len(),
        first.saturating_add(seeds)
    );
    println!(
        "{:<28} {:>12} {:>10} {:>16}",
        "", "simulated s", "wall s", "real-time factor"
    );
    let row = |name: &str, sim: f64, wall: f64| {
        println!("{name:<28} {sim:>12.1} {wall:>10.3} {:>16.1}", sim / wall);
    };
    row("total, with warm-up", ws + rs, ww + rw);
    row("total, without warm-up", rs, rw);
    row("warm-up only (traffic)", ws, ww);
    row(
        "median run, with warm-up",
        med(|s| s.warm_sim_s + s.run_sim_s),
        med(|s| s.warm_wall_s + s.run_wall_s),
    );
    row(
        "median run, without warm-up",
        med(|s| s.run_sim_s),
        med(|s| s.run_wall_s),
    );
    println!(
        "median real-time factor per run: with warm-up {:.1}, without warm-up {:.1}",
        med(|s| (s.warm_sim_s + s.run_sim_s) / (s.warm_wall_s + s.run_wall_s)),
        med(|s| s.run_sim_s / s.run_wall_s)
    );
}
