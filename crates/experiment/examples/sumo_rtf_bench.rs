//! Real-time factor of the SUMO-backed merge experiment against SUMO alone on the same
//! network, demand and seed (issue 8's bench). Per seed, over the same simulated span
//! (warm-up + the run's length):
//!
//! - **SUMO alone**: `sumo -n … -r … --end T` with the backend's options, no TraCI
//!   client, `--no-step-log`, timed as a whole process (start-up included);
//! - **SUMO over TraCI, traffic only**: [`SumoSim`] with no AV, stepped to `T` (the
//!   warm-up is one TraCI step, then one round trip per 0.02 s step with the subscription
//!   results of every vehicle);
//! - **experiment**: [`run_one`] on `--backend sumo` (the same TraCI stepping plus the AV:
//!   ground-truth perception, risk, planner, IDM + MPC controller each step).
//!
//! `cargo run --release -p riskmerge_experiment --example sumo_rtf_bench -- [SEEDS] [FIRST_SEED]`
//! (defaults 3 and 0). Real-time factor = simulated s / wall s.

use std::process::{Command, Stdio};
use std::time::Instant;

use riskmerge_experiment::run::scenario_config;
use riskmerge_experiment::{ExperimentConfig, RunSpec, Strategy, run_one};
use riskmerge_sim_bridge::sumo::SumoSim;
use riskmerge_sim_bridge::sumo::net::{net_file, route_file};
use riskmerge_sim_bridge::sumo::process::find_tool;
use riskmerge_sim_bridge::{BackendKind, Condition, EgoCommand, ScenarioKind};

fn fail(msg: String) -> ! {
    eprintln!("sumo_rtf_bench: {msg}");
    std::process::exit(1);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, d: u64| {
        args.get(i).map_or(Ok(d), |a| {
            a.parse::<u64>()
                .map_err(|e| format!("argument {i} ({a}): {e}"))
        })
    };
    let (seeds, first) = match (arg(1, 3), arg(2, 0)) {
        (Ok(s), Ok(f)) if s > 0 => (s, f),
        (Err(e), _) | (_, Err(e)) => fail(e),
        _ => fail("SEEDS must be at least 1".to_string()),
    };
    let cfg = ExperimentConfig {
        backend: BackendKind::Sumo,
        ..ExperimentConfig::default()
    };
    let sumo =
        find_tool("sumo", cfg.sumo.sumo_path().as_deref()).unwrap_or_else(|e| fail(e.to_string()));
    let dir = cfg.sumo.resolved_net_dir();
    // (simulated s, wall s) per mode, summed over seeds.
    let mut alone = (0.0, 0.0);
    let mut traci = (0.0, 0.0);
    let mut full = (0.0, 0.0);
    let mut stepping: Vec<(f64, f64, f64, f64)> = Vec::new();
    for seed in first..first.saturating_add(seeds) {
        let spec = RunSpec {
            kind: ScenarioKind::Merge,
            condition: Condition::NearCongested,
            strategy: Strategy::Risk,
            seed,
        };
        let scfg = scenario_config(&spec, &cfg);
        let t = Instant::now();
        let r = run_one(&spec, &cfg, None).unwrap_or_else(|e| fail(format!("seed {seed}: {e}")));
        let full_wall = t.elapsed().as_secs_f64();
        let span = scfg.warm_up_s + r.detail.sim_time_s;
        // Traffic only over TraCI, the same span.
        let mut tcfg = scfg.clone();
        tcfg.insert_ego = false;
        tcfg.max_run_s = r.detail.sim_time_s.max(scfg.dt);
        let t = Instant::now();
        let mut sim = SumoSim::new(&tcfg, &tcfg.kind.map(), seed, &cfg.sumo)
            .unwrap_or_else(|e| fail(format!("seed {seed}: {e}")));
        let traci_warm_wall = t.elapsed().as_secs_f64();
        loop {
            match sim.step(&EgoCommand::default()) {
                Ok(o) if o.is_terminal() => break,
                Ok(_) => {}
                Err(e) => fail(format!("seed {seed}: {e}")),
            }
        }
        let traci_span = sim.time();
        drop(sim);
        let traci_wall = t.elapsed().as_secs_f64();
        // SUMO alone, the same span (and the warm-up alone), the backend's options.
        let run_sumo = |end: f64| {
            let t = Instant::now();
            let status = Command::new(&sumo)
                .args(["-n", &net_file(&dir, scfg.kind).display().to_string()])
                .args(["-r", &route_file(&dir, &scfg).display().to_string()])
                .args(["--step-length", &scfg.dt.to_string()])
                .args(["--seed", &(seed % (i32::MAX as u64)).to_string()])
                .args(["--no-step-log", "true", "--duration-log.disable", "true"])
                .args(["--collision.action", "none", "--time-to-teleport", "-1"])
                .args([
                    "--lanechange.duration",
                    &cfg.sumo.lane_change_duration_s.to_string(),
                ])
                .args(["--begin", "0", "--end", &format!("{end}")])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .status()
                .unwrap_or_else(|e| fail(format!("{}: {e}", sumo.display())));
            if !status.success() {
                fail(format!("{} exited with {status}", sumo.display()));
            }
            t.elapsed().as_secs_f64()
        };
        let alone_wall = run_sumo(span);
        let alone_warm_wall = run_sumo(scfg.warm_up_s);
        let run_s = r.detail.sim_time_s;
        let step_rtf = |wall: f64, warm: f64| run_s / (wall - warm).max(1e-9);
        println!(
            "seed {seed}: after the warm-up ({run_s:.1} sim s, one TraCI round trip per step): SUMO alone {:.0}x, traffic over TraCI {:.0}x, experiment {:.0}x",
            step_rtf(alone_wall, alone_warm_wall),
            step_rtf(traci_wall, traci_warm_wall),
            step_rtf(full_wall, traci_warm_wall)
        );
        stepping.push((
            run_s,
            (alone_wall - alone_warm_wall).max(0.0),
            (traci_wall - traci_warm_wall).max(0.0),
            (full_wall - traci_warm_wall).max(0.0),
        ));
        println!(
            "seed {seed}: {:.1} sim s | SUMO alone {alone_wall:.2} wall s ({:.0}x) | SUMO over TraCI, traffic only {traci_wall:.2} wall s ({:.0}x) | experiment {full_wall:.2} wall s ({:.0}x; {})",
            span,
            span / alone_wall,
            traci_span / traci_wall,
            span / full_wall,
            r.detail.outcome
        );
        alone = (alone.0 + span, alone.1 + alone_wall);
        traci = (traci.0 + traci_span, traci.1 + traci_wall);
        full = (full.0 + span, full.1 + full_wall);
    }
    let rtf = |(s, w): (f64, f64)| s / w;
    println!(
        "\nmerge / near-congested / risk, {seeds} seeds from {first}; real-time factors over warm-up + run:"
    );
    println!(
        "  SUMO alone (no TraCI client):         {:>6.1}x",
        rtf(alone)
    );
    println!(
        "  SUMO over TraCI, traffic only:        {:>6.1}x",
        rtf(traci)
    );
    println!(
        "  SUMO-backed experiment (whole stack): {:>6.1}x",
        rtf(full)
    );
    println!(
        "  ratio experiment / SUMO alone: {:.2}; TraCI traffic-only / SUMO alone: {:.2}",
        rtf(full) / rtf(alone),
        rtf(traci) / rtf(alone)
    );
    let run_s: f64 = stepping.iter().map(|s| s.0).sum();
    let (a, t, f) = (
        stepping.iter().map(|s| s.1).sum::<f64>(),
        stepping.iter().map(|s| s.2).sum::<f64>(),
        stepping.iter().map(|s| s.3).sum::<f64>(),
    );
    println!(
        "after the warm-up only ({run_s:.1} sim s): SUMO alone {:.1}x, traffic over TraCI {:.1}x, experiment {:.1}x",
        run_s / a.max(1e-9),
        run_s / t.max(1e-9),
        run_s / f.max(1e-9)
    );
    println!(
        "  wall time per 0.02 s step: SUMO alone {:.3} ms, + TraCI round trip and decoding {:.3} ms, + the AV stack {:.3} ms",
        1e3 * a / (run_s / 0.02),
        1e3 * (t - a) / (run_s / 0.02),
        1e3 * (f - t) / (run_s / 0.02)
    );
}
