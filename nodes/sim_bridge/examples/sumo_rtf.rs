//! Real-time factor of the SUMO backend against SUMO alone on the same network and demand:
//! `cargo run --release -p riskmerge_sim_bridge --example sumo_rtf [-- <condition> <seconds> <seed>]`.
//!
//! (a) `sumo` runs the merge scenario's network and routes by itself for `seconds`
//! (step 0.02 s, the backend's options); (b) `SumoSim` steps the same simulation over
//! TraCI every 0.02 s, reading every vehicle through subscriptions (traffic only, from an
//! empty road, as in (a)). Prints wall time, CPU time (ours + sumo's) and the ratios.

use std::time::Instant;

use riskmerge_sim_bridge::sumo::net::{net_file, route_file};
use riskmerge_sim_bridge::sumo::process::find_tool;
use riskmerge_sim_bridge::sumo::{SumoConfig, SumoSim};
use riskmerge_sim_bridge::{Condition, EgoCommand, ScenarioConfig, ScenarioKind};

fn cpu_s(who: i32) -> f64 {
    // SAFETY: getrusage writes into the zeroed struct we pass.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(who, &mut u) };
    let t = |tv: libc::timeval| tv.tv_sec as f64 + tv.tv_usec as f64 * 1e-6;
    t(u.ru_utime) + t(u.ru_stime)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let condition = match args.get(1).map(String::as_str) {
        Some("uncongested") => Condition::Uncongested,
        Some("congested") => Condition::Congested,
        _ => Condition::NearCongested,
    };
    let secs: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(120.0);
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let mut cfg = ScenarioConfig::new(ScenarioKind::Merge, condition);
    cfg.warm_up_s = 0.0;
    cfg.max_run_s = secs;
    cfg.insert_ego = false;
    let sumo_cfg = SumoConfig::default();
    let dir = sumo_cfg.resolved_net_dir();
    let bin = match find_tool("sumo", None) {
        Ok(b) => b,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    // (a) SUMO alone.
    let c0 = cpu_s(libc::RUSAGE_CHILDREN);
    let t0 = Instant::now();
    let mut alone = std::process::Command::new(&bin);
    if std::env::var_os("SUMO_HOME").is_none()
        && let Some(home) = bin.parent().and_then(|b| b.parent())
    {
        alone.env("SUMO_HOME", home);
    }
    let status = alone
        .arg("-n")
        .arg(net_file(&dir, cfg.kind))
        .arg("-r")
        .arg(route_file(&dir, &cfg))
        .args(["--step-length", "0.02", "--end", &format!("{secs}")])
        .args(["--seed", &seed.to_string(), "--no-step-log", "true"])
        .args(["--duration-log.disable", "true", "--no-warnings", "true"])
        .args(["--collision.action", "none", "--time-to-teleport", "-1"])
        .args(["--lanechange.duration", "3"])
        .status();
    let alone_wall = t0.elapsed().as_secs_f64();
    let alone_cpu = cpu_s(libc::RUSAGE_CHILDREN) - c0;
    if !status.is_ok_and(|s| s.success()) {
        eprintln!("sumo alone failed");
        std::process::exit(1);
    }
    // (b) Coupled.
    let (s0, c1) = (cpu_s(libc::RUSAGE_SELF), cpu_s(libc::RUSAGE_CHILDREN));
    let t1 = Instant::now();
    let mut steps = 0u64;
    let mut vehicles = 0usize;
    {
        let mut sim = match SumoSim::new(&cfg, &cfg.kind.map(), seed, &sumo_cfg) {
            Ok(s) => s,
            Err(e) => {
                eprintln!("{e}");
                std::process::exit(1);
            }
        };
        loop {
            match sim.step(&EgoCommand::default()) {
                Ok(o) if o.is_terminal() => break,
                Ok(_) => steps += 1,
                Err(e) => {
                    eprintln!("{e}");
                    std::process::exit(1);
                }
            }
        }
        vehicles = vehicles.max(sim.vehicles().len());
    }
    let coupled_wall = t1.elapsed().as_secs_f64();
    let ours = cpu_s(libc::RUSAGE_SELF) - s0;
    let theirs = cpu_s(libc::RUSAGE_CHILDREN) - c1;
    println!(
        "merge {} seed {seed}: {secs} s simulated, {steps} steps, {vehicles} vehicles at the end",
        condition.name()
    );
    println!(
        "SUMO alone:   wall {alone_wall:.2} s (RTF {:.1}x), cpu {alone_cpu:.2} s (RTF {:.1}x)",
        secs / alone_wall,
        secs / alone_cpu
    );
    println!(
        "SUMO backend: wall {coupled_wall:.2} s (RTF {:.1}x), cpu {:.2} s = ours {ours:.2} + sumo {theirs:.2} (RTF {:.1}x)",
        secs / coupled_wall,
        ours + theirs,
        secs / (ours + theirs)
    );
    println!(
        "ratio backend/alone: wall {:.2}, cpu {:.2}",
        coupled_wall / alone_wall,
        (ours + theirs) / alone_cpu
    );
}
