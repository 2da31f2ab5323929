//! The lateral QP in sparse form (states and inputs as variables) solved by Clarabel.
//!
//! Variables z = (u_0..u_{N−1}, y_1..y_N, ψ_1..ψ_N); Clarabel's form is
//! min ½zᵀPz + qᵀz s.t. Az + s = b, s ∈ {0}^{2N} × ℝ₊^{2N}: the first 2N rows are the
//! linearised dynamics (y rows, then ψ rows), the last 2N the bounds u_k ≤ u_max, −u_k ≤ u_max.
//! The sparsity pattern depends on N only, so a solver built once is updated in place
//! (`update_q`, `update_A`, `update_b`: no new allocation or symbolic factorisation) whenever the
//! weights are unchanged.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};

use super::qp::{LateralQp, MpcWeights};

/// The sparse QP data in Clarabel's form (P upper triangular, CSC).
#[derive(Debug, Clone, PartialEq)]
pub struct SparseQp {
    /// Quadratic cost (upper triangle).
    pub p: CscMatrix<f64>,
    /// Linear cost.
    pub q: Vec<f64>,
    /// Constraint matrix.
    pub a: CscMatrix<f64>,
    /// Constraint right-hand side.
    pub b: Vec<f64>,
    /// Number of equality rows (first rows of `a`).
    pub n_eq: usize,
}

/// Index of u_k, y_{k+1}, ψ_{k+1} in z.
fn iu(_n: usize, k: usize) -> usize {
    k
}
fn iy(n: usize, k: usize) -> usize {
    n + k
}
fn ipsi(n: usize, k: usize) -> usize {
    2 * n + k
}

/// Upper-triangular P for horizon `n`: tridiagonal blocks for u and ψ, diagonal for y.
fn build_p(n: usize, w: MpcWeights) -> CscMatrix<f64> {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    let block =
        |weight: f64, k: usize, first: usize, rowval: &mut Vec<usize>, nz: &mut Vec<f64>| {
            if k > 0 {
                rowval.push(first + k - 1);
                nz.push(-2.0 * weight);
            }
            rowval.push(first + k);
            nz.push(if k + 1 < n {
                4.0 * weight
            } else {
                2.0 * weight
            });
        };
    for k in 0..n {
        block(w.steering_rate, k, iu(n, 0), &mut rowval, &mut nzval);
        colptr.push(rowval.len());
    }
    for k in 0..n {
        rowval.push(iy(n, k));
        nzval.push(2.0 * w.cross_track);
        colptr.push(rowval.len());
    }
    for k in 0..n {
        block(w.heading_rate, k, ipsi(n, 0), &mut rowval, &mut nzval);
        colptr.push(rowval.len());
    }
    CscMatrix::new(3 * n, 3 * n, colptr, rowval, nzval)
}

/// Column-wise A values in the fixed pattern (see [`build_a_pattern`]).
fn fill_a_values(qp: &LateralQp, nz: &mut Vec<f64>) {
    let n = qp.horizon();
    nz.clear();
    for k in 0..n {
        nz.extend_from_slice(&[-qp.by[k], -qp.bpsi[k], 1.0, -1.0]);
    }
    for k in 0..n {
        nz.push(1.0);
        if k + 1 < n {
            nz.push(-1.0);
        }
    }
    for k in 0..n {
        if k + 1 < n {
            nz.push(-qp.a[k + 1]);
        }
        nz.push(1.0);
        if k + 1 < n {
            nz.push(-1.0);
        }
    }
}

/// Row pattern of A (values from [`fill_a_values`]).
fn build_a_pattern(n: usize) -> (Vec<usize>, Vec<usize>) {
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    for k in 0..n {
        rowval.extend_from_slice(&[k, n + k, 2 * n + k, 3 * n + k]);
        colptr.push(rowval.len());
    }
    for k in 0..n {
        // y_{k+1}: its own dynamics row k, and row k+1 where it is the previous state.
        rowval.push(k);
        if k + 1 < n {
            rowval.push(k + 1);
        }
        colptr.push(rowval.len());
    }
    for k in 0..n {
        // ψ_{k+1}: y row k+1 (coefficient −a_{k+1}), ψ row k, ψ row k+1.
        if k + 1 < n {
            rowval.push(k + 1);
        }
        rowval.push(n + k);
        if k + 1 < n {
            rowval.push(n + k + 1);
        }
        colptr.push(rowval.len());
    }
    (colptr, rowval)
}

fn fill_q(qp: &LateralQp, q: &mut Vec<f64>) {
    let n = qp.horizon();
    let w = qp.weights;
    q.clear();
    q.resize(3 * n, 0.0);
    q[iu(n, 0)] = -2.0 * w.steering_rate * qp.u_prev;
    for k in 0..n {
        q[iy(n, k)] = -2.0 * w.cross_track * qp.y_ref;
    }
    q[ipsi(n, 0)] = -2.0 * w.heading_rate * qp.psi0;
}

fn fill_b(qp: &LateralQp, b: &mut Vec<f64>) {
    let n = qp.horizon();
    b.clear();
    b.extend_from_slice(&qp.cy);
    b.extend_from_slice(&qp.cpsi);
    b[0] += qp.y0 + qp.a[0] * qp.psi0;
    b[n] += qp.psi0;
    b.extend(std::iter::repeat_n(qp.max_steering, 2 * n));
}

impl SparseQp {
    /// Builds the sparse form of `qp`.
    pub fn from_lateral(qp: &LateralQp) -> Self {
        let n = qp.horizon();
        let (colptr, rowval) = build_a_pattern(n);
        let mut nz = Vec::with_capacity(rowval.len());
        fill_a_values(qp, &mut nz);
        let mut q = Vec::new();
        fill_q(qp, &mut q);
        let mut b = Vec::new();
        fill_b(qp, &mut b);
        Self {
            p: build_p(n, qp.weights),
            q,
            a: CscMatrix::new(4 * n, 3 * n, colptr, rowval, nz),
            b,
            n_eq: 2 * n,
        }
    }

    /// The cones matching the row layout.
    pub fn cones(&self) -> [SupportedConeT<f64>; 2] {
        [
            SupportedConeT::ZeroConeT(self.n_eq),
            SupportedConeT::NonnegativeConeT(self.a.m - self.n_eq),
        ]
    }
}

/// Outcome of one Clarabel solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClarabelOutcome {
    /// Clarabel's status.
    pub status: SolverStatus,
    /// Interior-point iterations.
    pub iterations: u32,
}

/// A Clarabel solver kept across steps and updated in place.
pub struct ClarabelQpSolver {
    settings: DefaultSettings<f64>,
    solver: Option<(DefaultSolver<f64>, usize, MpcWeights)>,
    a_values: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
}

impl std::fmt::Debug for ClarabelQpSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClarabelQpSolver")
            .field("built", &self.solver.is_some())
            .finish()
    }
}

impl ClarabelQpSolver {
    /// A solver with gap and feasibility tolerances `tol` (absolute and relative) and an
    /// iteration cap. Presolve and zero dropping are off so the data can be updated in place.
    /// Iterative refinement of the KKT solves is off: on these QPs it nearly doubles the solve
    /// time (measured 350 → 200 µs on the lane-change QP) without changing the optimum, and
    /// Clarabel's termination test is on the true residuals, so a solve reported Solved meets
    /// `tol` either way.
    pub fn new(tol: f64, max_iter: u32) -> Self {
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(tol)
            .tol_gap_rel(tol)
            .tol_feas(tol)
            .max_iter(max_iter)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .iterative_refinement_enable(false)
            .max_threads(1)
            .build()
            .unwrap_or_default();
        Self {
            settings,
            solver: None,
            a_values: Vec::new(),
            q: Vec::new(),
            b: Vec::new(),
        }
    }

    /// Builds the kept solver for the sparsity pattern of `qp` (horizon and weights) without
    /// solving, so that no control step pays Clarabel's setup. Returns false if Clarabel
    /// rejects the data.
    pub fn prepare(&mut self, qp: &LateralQp) -> bool {
        let sp = SparseQp::from_lateral(qp);
        let cones = sp.cones();
        match DefaultSolver::new(&sp.p, &sp.q, &sp.a, &sp.b, &cones, self.settings.clone()) {
            Ok(solver) => {
                self.solver = Some((solver, qp.horizon(), qp.weights));
                true
            }
            Err(_) => false,
        }
    }

    /// Drops the kept solver (the next solve builds a new one: the "cold" path).
    pub fn reset(&mut self) {
        self.solver = None;
    }

    /// Solves `qp`, writing the steering sequence into `u` when Clarabel reports solved or
    /// almost solved. Returns None if Clarabel rejects the data (dimension error).
    pub fn solve(&mut self, qp: &LateralQp, u: &mut [f64]) -> Option<ClarabelOutcome> {
        let n = qp.horizon();
        let reuse = matches!(&self.solver, Some((_, m, w)) if *m == n && *w == qp.weights);
        if reuse {
            fill_a_values(qp, &mut self.a_values);
            fill_q(qp, &mut self.q);
            fill_b(qp, &mut self.b);
            let (solver, _, _) = self.solver.as_mut()?;
            let updated = solver.update_A(&self.a_values).is_ok()
                && solver.update_q(&self.q).is_ok()
                && solver.update_b(&self.b).is_ok();
            if !updated {
                self.solver = None;
            }
        }
        if self.solver.is_none() && !self.prepare(qp) {
            return None;
        }
        let (solver, _, _) = self.solver.as_mut()?;
        solver.solve();
        let sol = &solver.solution;
        if matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            u[..n].copy_from_slice(&sol.x[..n]);
        }
        Some(ClarabelOutcome {
            status: sol.status,
            iterations: sol.iterations,
        })
    }
}
