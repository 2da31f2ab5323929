//! Collects the QPs of a closed-loop run (lane changes 0 → 3.7 m at 20 and 29 m/s, then lane
//! keeping from a 0.3 m offset at 25 m/s with ±2 cm / ±2 mrad measurement noise; RK4 bicycle
//! plant, 0.02 s), times the structure-aware solve (exact path + Clarabel fallback), Clarabel alone, and the whole MPC step on them, and
//! writes the QPs (Clarabel's sparse form) with our solutions and timings as JSON for the OSQP
//! comparison (`nodes/control/benches/osqp_compare.py`, which runs this binary).
//!
//! `cargo run --release -p riskmerge_control --example mpc_qp_bench -- [OUT.json] [REPEATS]`

use std::time::Instant;

use riskmerge_control::mpc::qp::LateralQp;
use riskmerge_control::mpc::solver::{LateralQpSolver, QpPath, QpStatus};
use riskmerge_control::mpc::sparse::SparseQp;
use riskmerge_control::{ControllerConfig, LateralMpc, MpcInput};
use riskmerge_dynamics::bicycle::{BicycleParams, BicycleState};
use serde_json::json;

const DT: f64 = 0.02;

struct Scenario {
    name: &'static str,
    v: f64,
    y0: f64,
    y_ref: f64,
    seconds: f64,
    /// Amplitude of uniform measurement noise on y (m; a tenth of it in rad on ψ), so that
    /// lane keeping keeps solving non-trivial QPs.
    noise: f64,
}

const SCENARIOS: [Scenario; 3] = [
    Scenario {
        name: "lane_change_20",
        v: 20.0,
        y0: 0.0,
        y_ref: 3.7,
        seconds: 6.0,
        noise: 0.0,
    },
    Scenario {
        name: "lane_change_29",
        v: 29.0,
        y0: 0.0,
        y_ref: 3.7,
        seconds: 6.0,
        noise: 0.0,
    },
    Scenario {
        name: "lane_keeping_25",
        v: 25.0,
        y0: 0.3,
        y_ref: 0.0,
        seconds: 4.0,
        noise: 0.02,
    },
];

/// Runs the closed loop; returns the QPs and the wall time of each MPC step (µs).
fn closed_loop(
    cfg: &ControllerConfig,
    sc: &Scenario,
) -> Result<(Vec<LateralQp>, Vec<f64>), String> {
    let mut mpc = LateralMpc::new(cfg.mpc, cfg.vehicle).map_err(|e| e.to_string())?;
    let plant = BicycleParams::default();
    let mut s = BicycleState {
        x: 0.0,
        y: sc.y0,
        psi: 0.0,
        v: sc.v,
    };
    let (mut qps, mut step_us) = (Vec::new(), Vec::new());
    let mut seed = 0x5eed_u64;
    let mut uniform = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for _ in 0..(sc.seconds / DT).round() as usize {
        let input = MpcInput {
            x: s.x,
            y: s.y + sc.noise * uniform(),
            psi: s.psi + 0.1 * sc.noise * uniform(),
            v: s.v,
            accel: 0.0,
            y_ref: sc.y_ref,
        };
        let t = Instant::now();
        let o = mpc.step_observed(&input, &mut |qp, _, _| qps.push(qp.clone()));
        step_us.push(t.elapsed().as_secs_f64() * 1e6);
        s = plant.step(&s, o.steering, 0.0, DT);
    }
    Ok((qps, step_us))
}

fn percentile(xs: &[f64], p: f64) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    let i = ((p / 100.0) * (v.len() - 1) as f64).round() as usize;
    v[i.min(v.len() - 1)]
}

/// Per-QP timings (µs): median and minimum over the passes; solutions, paths and Clarabel
/// iterations of the last pass.
struct Timing {
    median: Vec<f64>,
    min: Vec<f64>,
    sols: Vec<Vec<f64>>,
    paths: Vec<QpPath>,
    iterations: Vec<u32>,
}

/// Times `solve` on every QP in order, `repeats` passes. With `prepared`, one solver per pass
/// is built (Clarabel setup) before the timed loop, as the MPC does at construction; without,
/// a new solver is built for every QP inside the timing.
fn time_sequence(
    qps: &[LateralQp],
    repeats: usize,
    make: impl Fn() -> LateralQpSolver,
    clarabel_only: bool,
    prepared: bool,
) -> Timing {
    let n = qps.len();
    let mut samples = vec![Vec::with_capacity(repeats); n];
    let mut sols = vec![vec![0.0; 50]; n];
    let mut paths = vec![QpPath::Exact; n];
    let mut iterations = vec![0; n];
    for _ in 0..repeats {
        let mut solver = make();
        if let Some(first) = qps.first() {
            // as LateralMpc::new does: set up on the all-zero QP of the same pattern
            solver.prepare(&LateralQp::zeros(
                first.horizon(),
                first.weights,
                first.max_steering,
            ));
        }
        for (i, qp) in qps.iter().enumerate() {
            let mut u = vec![0.0; qp.horizon()];
            let t = Instant::now();
            if !prepared {
                solver = make();
            }
            let r = if clarabel_only {
                solver.solve_clarabel(qp, &mut u)
            } else {
                solver.solve(qp, &mut u)
            };
            samples[i].push(t.elapsed().as_secs_f64() * 1e6);
            if r.status != QpStatus::Solved {
                eprintln!("QP {i}: {:?}", r.status);
            }
            paths[i] = r.path;
            iterations[i] = r.clarabel_iterations;
            sols[i] = u;
        }
    }
    Timing {
        median: samples.iter().map(|s| percentile(s, 50.0)).collect(),
        min: samples.iter().map(|s| percentile(s, 0.0)).collect(),
        sols,
        paths,
        iterations,
    }
}

fn csc(m: &clarabel::algebra::CscMatrix<f64>) -> serde_json::Value {
    json!({"m": m.m, "n": m.n, "colptr": m.colptr, "rowval": m.rowval, "nzval": m.nzval})
}

fn summary(name: &str, xs: &[f64], mins: &[f64]) {
    println!(
        "  {name:<46} median {:8.2} [{:8.2}] µs   p99 {:8.2} [{:8.2}] µs   max {:8.2} µs",
        percentile(xs, 50.0),
        percentile(mins, 50.0),
        percentile(xs, 99.0),
        percentile(mins, 99.0),
        percentile(xs, 100.0)
    );
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "/tmp/riskmerge_mpc_qps.json".to_owned());
    let repeats: usize = args
        .get(2)
        .map_or(Ok(30), |s| s.parse())
        .map_err(|e| format!("REPEATS: {e}"))?;
    let cfg = ControllerConfig::default();
    let (mut qps, mut steps, mut labels) = (Vec::new(), Vec::new(), Vec::new());
    for sc in &SCENARIOS {
        let (q, s) = closed_loop(&cfg, sc)?;
        labels.extend(std::iter::repeat_n(sc.name, q.len()));
        qps.extend(q);
        steps.extend(s);
    }
    let (tol, it) = (cfg.mpc.solver_tolerance, cfg.mpc.solver_max_iterations);
    let make = || LateralQpSolver::new(tol, it);
    let ours = time_sequence(&qps, repeats, make, false, true);
    let clar = time_sequence(&qps, repeats.min(10), make, true, true);
    let clar_cold = time_sequence(&qps, 3, make, true, false);
    let paths = &ours.paths;
    let n_clar = paths.iter().filter(|p| **p == QpPath::Clarabel).count();
    let on = |xs: &[f64], path: QpPath| -> Vec<f64> {
        xs.iter()
            .zip(paths)
            .filter(|(_, p)| **p == path)
            .map(|(t, _)| *t)
            .collect()
    };
    let clar_iters: Vec<f64> = ours
        .iterations
        .iter()
        .zip(paths)
        .filter(|(_, p)| **p == QpPath::Clarabel)
        .map(|(i, _)| f64::from(*i))
        .collect();
    println!(
        "{} closed-loop QPs ({} exact path, {n_clar} Clarabel path, Clarabel iterations median {}), \
         {repeats} timing passes; per-QP median over passes (per-QP minimum in brackets)",
        qps.len(),
        qps.len() - n_clar,
        percentile(&clar_iters, 50.0)
    );
    summary(
        "structure-aware (exact | Clarabel fallback)",
        &ours.median,
        &ours.min,
    );
    summary(
        "  of which exact-path QPs",
        &on(&ours.median, QpPath::Exact),
        &on(&ours.min, QpPath::Exact),
    );
    summary(
        "  of which Clarabel-path QPs",
        &on(&ours.median, QpPath::Clarabel),
        &on(&ours.min, QpPath::Clarabel),
    );
    summary(
        "Clarabel sparse only, kept solver (updated)",
        &clar.median,
        &clar.min,
    );
    summary(
        "Clarabel sparse only, new solver per QP",
        &clar_cold.median,
        &clar_cold.min,
    );
    summary(
        "whole MPC step (linearise + SQP), closed loop",
        &steps,
        &steps,
    );
    let max_dev = ours
        .sols
        .iter()
        .zip(&clar.sols)
        .zip(&qps)
        .map(|((a, b), qp)| (qp.objective(a) - qp.objective(b)) / qp.objective(b).max(1e-12))
        .fold(f64::NEG_INFINITY, f64::max);
    println!("  objective(ours) − objective(Clarabel only), relative, max over QPs: {max_dev:.2e}");
    let items: Vec<serde_json::Value> = qps
        .iter()
        .enumerate()
        .map(|(i, qp)| {
            let sp = SparseQp::from_lateral(qp);
            let n = qp.horizon();
            let (mut y, mut psi) = (vec![0.0; n], vec![0.0; n]);
            qp.rollout(&ours.sols[i], &mut y, &mut psi);
            let z: Vec<f64> = ours.sols[i].iter().chain(&y).chain(&psi).copied().collect();
            json!({
                "scenario": labels[i],
                "P": csc(&sp.p), "q": sp.q, "A": csc(&sp.a), "b": sp.b, "n_eq": sp.n_eq,
                "z_ours": z, "objective_ours": qp.objective(&ours.sols[i]),
                "path": format!("{:?}", paths[i]), "time_us_ours": ours.median[i],
                "time_us_ours_min": ours.min[i], "time_us_clarabel": clar.median[i],
            })
        })
        .collect();
    let doc = json!({"tolerance": tol, "horizon": 50, "repeats": repeats, "qps": items, "step_us": steps});
    std::fs::write(&out, doc.to_string()).map_err(|e| format!("{out}: {e}"))?;
    println!("wrote {out}");
    Ok(())
}
