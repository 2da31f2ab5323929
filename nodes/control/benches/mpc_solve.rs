//! One MPC solve: the QP alone (exact path, Clarabel path kept/new solver) and the whole MPC
//! step (linearise + SQP), warm and cold. The OSQP comparison is `osqp_compare.py` beside this.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use riskmerge_control::mpc::model::AxleGeometry;
use riskmerge_control::mpc::qp::{LateralQp, MpcWeights};
use riskmerge_control::mpc::solver::{LateralQpSolver, QpPath};
use riskmerge_control::{ControllerConfig, LateralMpc, MpcInput};

fn qp(y0: f64, psi0: f64, v: f64, y_ref: f64) -> LateralQp {
    let w = MpcWeights {
        cross_track: 1.0,
        heading_rate: 10.0,
        steering_rate: 10.0,
    };
    let g = AxleGeometry { lf: 1.4, lr: 1.4 };
    let mut q = LateralQp::zeros(50, w, 0.25);
    (q.y0, q.psi0, q.y_ref) = (y0, psi0, y_ref);
    let (mut x, mut y, mut psi) = (0.0, y0, psi0);
    for k in 0..50 {
        let s = g.step(x, y, psi, v, 0.0, 0.02);
        (q.a[k], q.by[k], q.bpsi[k]) = (s.dy_dpsi, s.dy_ddelta, s.dpsi_ddelta);
        q.cy[k] = s.y_next - y - s.dy_dpsi * psi;
        q.cpsi[k] = s.psi_next - psi;
        (x, y, psi) = (s.x_next, s.y_next, s.psi_next);
    }
    q
}

fn bench(c: &mut Criterion) {
    let keep = qp(0.2, 0.01, 25.0, 0.0);
    let change = qp(0.0, 0.0, 25.0, 3.7);
    let mut u = vec![0.0; 50];
    let mut solver = LateralQpSolver::new(1e-6, 50);
    assert_eq!(solver.solve(&keep, &mut u).path, QpPath::Exact);
    assert_eq!(solver.solve(&change, &mut u).path, QpPath::Clarabel);
    c.bench_function("qp/exact_path (bound inactive)", |b| {
        b.iter(|| solver.solve(black_box(&keep), &mut u))
    });
    c.bench_function("qp/clarabel_path warm (kept solver, data updated)", |b| {
        b.iter(|| solver.solve(black_box(&change), &mut u))
    });
    c.bench_function("qp/clarabel_path cold (new solver)", |b| {
        b.iter(|| LateralQpSolver::new(1e-6, 50).solve(black_box(&change), &mut u))
    });
    let cfg = ControllerConfig::default();
    let keeping = MpcInput {
        x: 0.0,
        y: 0.05,
        psi: 0.0,
        v: 25.0,
        accel: 0.0,
        y_ref: 0.0,
    };
    let warmed = || {
        let mut m = LateralMpc::new(cfg.mpc, cfg.vehicle).expect("valid");
        for _ in 0..5 {
            m.step(&keeping);
        }
        m
    };
    c.bench_function("mpc_step/lane_keeping warm", |b| {
        b.iter_batched_ref(
            warmed,
            |m| m.step(black_box(&keeping)),
            BatchSize::SmallInput,
        )
    });
    c.bench_function("mpc_step/lane_keeping cold", |b| {
        b.iter_batched_ref(
            || LateralMpc::new(cfg.mpc, cfg.vehicle).expect("valid"),
            |m| m.step(black_box(&keeping)),
            BatchSize::SmallInput,
        )
    });
    let start = MpcInput {
        y_ref: 3.7,
        y: 0.0,
        ..keeping
    };
    c.bench_function("mpc_step/lane_change_start cold (bound active)", |b| {
        b.iter_batched_ref(
            || LateralMpc::new(cfg.mpc, cfg.vehicle).expect("valid"),
            |m| m.step(black_box(&start)),
            BatchSize::SmallInput,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(50).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
