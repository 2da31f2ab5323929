//! The structure-aware QP solve: the exact (Riccati) path equals an independent dense solve
//! and Clarabel's optimum when the bound is inactive; Clarabel is used, and the bound holds,
//! when it is active.

mod common;

use common::{Lcg, dense_box, dense_unconstrained, qp_from};
use riskmerge_control::mpc::qp::LateralQp;
use riskmerge_control::mpc::riccati::RiccatiSolver;
use riskmerge_control::mpc::solver::{LateralQpSolver, QpPath, QpStatus};

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// Lane-keeping-like instances: small offsets, headings and guesses (bound inactive).
fn inactive_instances() -> Vec<LateralQp> {
    let mut rng = Lcg(7);
    (0..12)
        .map(|i| {
            let v = 5.0 + 25.0 * (i as f64 / 11.0);
            let guess: Vec<f64> = (0..50).map(|_| 0.01 * rng.next()).collect();
            qp_from(
                0.3 * rng.next(),
                0.02 * rng.next(),
                v,
                0.01 * rng.next(),
                0.2 * rng.next(),
                &guess,
            )
        })
        .collect()
}

#[test]
fn riccati_matches_dense_cholesky() {
    let mut rng = Lcg(11);
    for qp in inactive_instances().into_iter().chain((0..6).map(|_| {
        // also large offsets and curved guesses (unconstrained solve only)
        let guess: Vec<f64> = (0..50).map(|_| 0.2 * rng.next()).collect();
        qp_from(3.0 * rng.next(), 0.3 * rng.next(), 29.0, 0.1, 3.7, &guess)
    })) {
        let mut u = vec![0.0; 50];
        assert!(RiccatiSolver::default().solve(&qp, &mut u));
        let reference = dense_unconstrained(&qp);
        assert!(
            max_diff(&u, &reference) < 1e-9,
            "{}",
            max_diff(&u, &reference)
        );
    }
}

#[test]
fn exact_and_clarabel_give_the_same_optimum_when_bound_inactive() {
    for qp in inactive_instances() {
        let mut exact = vec![0.0; 50];
        let mut solver = LateralQpSolver::new(1e-6, 100);
        let r = solver.solve(&qp, &mut exact);
        assert_eq!((r.path, r.status), (QpPath::Exact, QpStatus::Solved));
        assert!(exact.iter().all(|u| u.abs() < 0.25));
        // Clarabel at the configured accuracy: same objective to 1e-6 (relative)...
        let mut clar = vec![0.0; 50];
        let rc = solver.solve_clarabel(&qp, &mut clar);
        assert_eq!((rc.path, rc.status), (QpPath::Clarabel, QpStatus::Solved));
        let (je, jc) = (qp.objective(&exact), qp.objective(&clar));
        assert!(
            je <= jc + 1e-12 && (jc - je) <= 1e-6 * je.max(1.0),
            "{je} {jc}"
        );
        // ...and at a tight accuracy the same minimiser to 1e-6.
        let mut tight = LateralQpSolver::new(1e-10, 100);
        let rt = tight.solve_clarabel(&qp, &mut clar);
        assert_eq!(rt.status, QpStatus::Solved);
        assert!(
            max_diff(&exact, &clar) < 1e-6,
            "{}",
            max_diff(&exact, &clar)
        );
    }
}

#[test]
fn clarabel_path_when_bound_active_matches_projected_gradient() {
    // Lane change start: 3.7 m to go from rest on the centerline, straight guess.
    for &v in &[20.0, 29.0] {
        let qp = qp_from(0.0, 0.0, v, 0.0, 3.7, &[0.0; 50]);
        let mut unconstrained = vec![0.0; 50];
        assert!(RiccatiSolver::default().solve(&qp, &mut unconstrained));
        assert!(
            unconstrained.iter().any(|u| u.abs() > 0.25),
            "instance must violate the bound"
        );
        // At the configured accuracy (1e-6): Clarabel path, bound respected, optimal objective.
        let mut u = vec![0.0; 50];
        let mut solver = LateralQpSolver::new(1e-6, 100);
        let r = solver.solve(&qp, &mut u);
        assert_eq!((r.path, r.status), (QpPath::Clarabel, QpStatus::Solved));
        assert!(r.clarabel_iterations > 0);
        assert!(u.iter().all(|x| x.abs() <= 0.25));
        let reference = dense_box(&qp);
        assert!(
            reference.iter().any(|x| (x.abs() - 0.25).abs() < 1e-9),
            "bound active at the optimum"
        );
        let (j, jr) = (qp.objective(&u), qp.objective(&reference));
        assert!((j - jr).abs() <= 1e-6 * jr, "{j} {jr}");
        // At a tight accuracy the minimiser itself (the cost is flat along some directions, so
        // u converges more slowly than J).
        let mut tight = LateralQpSolver::new(1e-10, 100);
        assert_eq!(tight.solve(&qp, &mut u).status, QpStatus::Solved);
        assert!(
            max_diff(&u, &reference) < 1e-6,
            "{}",
            max_diff(&u, &reference)
        );
    }
}

#[test]
fn kept_clarabel_solver_is_updated_in_place() {
    // Solving a second, different QP with the kept solver gives the same as a fresh solver.
    let a = qp_from(0.0, 0.0, 25.0, 0.0, 3.7, &[0.0; 50]);
    let b = qp_from(1.0, 0.2, 25.0, 0.25, 3.7, &[0.1; 50]);
    let mut kept = LateralQpSolver::new(1e-8, 100);
    let mut u = vec![0.0; 50];
    kept.solve_clarabel(&a, &mut u);
    kept.solve_clarabel(&b, &mut u);
    let mut fresh = vec![0.0; 50];
    LateralQpSolver::new(1e-8, 100).solve_clarabel(&b, &mut fresh);
    assert!(max_diff(&u, &fresh) < 1e-7);
}

#[test]
fn non_finite_qp_is_a_numerical_error_status() {
    let mut qp = qp_from(0.0, 0.0, 20.0, 0.0, 1.0, &[0.0; 50]);
    qp.by[3] = f64::NAN;
    let mut u = vec![0.0; 50];
    let r = LateralQpSolver::new(1e-6, 50).solve(&qp, &mut u);
    assert_eq!(r.status, QpStatus::NumericalError);
}
