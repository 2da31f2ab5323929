//! Structure-aware solve of one lateral QP: the exact equality-constrained solve (Riccati)
//! first, accepted when it satisfies the steering bound (then it is the optimum of the bounded
//! convex QP), Clarabel on the sparse form otherwise.

use clarabel::solver::SolverStatus;
use serde::Serialize;

use super::qp::LateralQp;
use super::riccati::RiccatiSolver;
use super::sparse::ClarabelQpSolver;

/// Which path produced a QP solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum QpPath {
    /// Riccati solve of the equality-constrained QP; the bound was inactive.
    Exact,
    /// Clarabel interior-point solve of the sparse QP (the bound was active, or the exact
    /// solve failed).
    Clarabel,
}

/// Outcome of one QP solve (a status, not an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum QpStatus {
    /// Optimal to the configured accuracy.
    Solved,
    /// Clarabel reached its iteration limit.
    MaxIterations,
    /// Clarabel reported the QP infeasible (cannot happen for consistent data).
    Infeasible,
    /// Non-finite data or a numerical failure.
    NumericalError,
}

/// Result of [`LateralQpSolver::solve`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct QpSolveReport {
    /// Path taken.
    pub path: QpPath,
    /// Outcome.
    pub status: QpStatus,
    /// Clarabel iterations (0 on the exact path).
    pub clarabel_iterations: u32,
}

/// Exact path plus Clarabel fallback, with reusable buffers.
#[derive(Debug)]
pub struct LateralQpSolver {
    riccati: RiccatiSolver,
    clarabel: ClarabelQpSolver,
    /// Slack allowed on the bound when accepting the exact solution (rad).
    bound_slack: f64,
}

impl LateralQpSolver {
    /// A solver whose Clarabel fallback uses tolerance `tol` and at most `max_iter` iterations.
    pub fn new(tol: f64, max_iter: u32) -> Self {
        Self {
            riccati: RiccatiSolver::default(),
            clarabel: ClarabelQpSolver::new(tol, max_iter),
            bound_slack: 1e-12,
        }
    }

    /// Builds the Clarabel solver for `qp`'s pattern ahead of the first solve (see
    /// [`ClarabelQpSolver::prepare`]).
    pub fn prepare(&mut self, qp: &LateralQp) -> bool {
        self.clarabel.prepare(qp)
    }

    /// Forgets the kept Clarabel solver (next Clarabel solve is built from scratch).
    pub fn reset(&mut self) {
        self.clarabel.reset();
    }

    /// Solves `qp` into `u` (length N). On a status other than Solved, `u` is unspecified.
    pub fn solve(&mut self, qp: &LateralQp, u: &mut [f64]) -> QpSolveReport {
        if !qp.is_finite() || u.len() < qp.horizon() {
            return QpSolveReport {
                path: QpPath::Exact,
                status: QpStatus::NumericalError,
                clarabel_iterations: 0,
            };
        }
        let u = &mut u[..qp.horizon()];
        let limit = qp.max_steering + self.bound_slack;
        if self.riccati.solve(qp, u) && u.iter().all(|v| v.abs() <= limit) {
            return QpSolveReport {
                path: QpPath::Exact,
                status: QpStatus::Solved,
                clarabel_iterations: 0,
            };
        }
        self.solve_clarabel(qp, u)
    }

    /// Solves `qp` with Clarabel only (used by tests and benchmarks to compare the paths).
    pub fn solve_clarabel(&mut self, qp: &LateralQp, u: &mut [f64]) -> QpSolveReport {
        let report = |status, iterations| QpSolveReport {
            path: QpPath::Clarabel,
            status,
            clarabel_iterations: iterations,
        };
        let Some(out) = self.clarabel.solve(qp, u) else {
            return report(QpStatus::NumericalError, 0);
        };
        let status = match out.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => QpStatus::Solved,
            SolverStatus::PrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::AlmostDualInfeasible => QpStatus::Infeasible,
            SolverStatus::MaxIterations | SolverStatus::MaxTime => QpStatus::MaxIterations,
            _ => QpStatus::NumericalError,
        };
        if status == QpStatus::Solved {
            // Interior-point iterates satisfy the bound to the tolerance; project the residual.
            for v in u.iter_mut() {
                *v = v.clamp(-qp.max_steering, qp.max_steering);
            }
            if u.iter().any(|v| !v.is_finite()) {
                return report(QpStatus::NumericalError, out.iterations);
            }
        }
        report(status, out.iterations)
    }
}
