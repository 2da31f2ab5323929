//! Lateral model predictive controller (METHOD §6): SQP over the linearised bicycle model,
//! each QP solved by the structure-aware [`LateralQpSolver`].
//!
//! One control step: (1) an initial steering sequence — the previous solution shifted by one
//! step (warm start) or the previous steering held (cold); (2) roll the nonlinear model out and
//! linearise about that trajectory; (3) solve the QP; (4) repeat (2)–(3) about the new
//! solution until the steering sequence moves by less than `sqp_tolerance` or
//! `max_sqp_iterations` is reached. The first steering of the final sequence is applied.

pub mod model;
pub mod qp;
pub mod riccati;
pub mod solver;
pub mod sparse;

use serde::Serialize;

use crate::config::{ConfigError, MpcConfig, VehicleConfig, validate_vehicle};
use model::AxleGeometry;
use qp::{LateralQp, MpcWeights};
use solver::{LateralQpSolver, QpPath, QpSolveReport, QpStatus};

/// Inputs of one MPC step (road frame: x along the road, y to the left, ψ from the x axis).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MpcInput {
    /// Longitudinal position of the centre of gravity (m).
    pub x: f64,
    /// Lateral position of the centre of gravity (m).
    pub y: f64,
    /// Heading (rad).
    pub psi: f64,
    /// Speed (m/s, ≥ 0).
    pub v: f64,
    /// Longitudinal acceleration assumed over the horizon (m/s², from the IDM).
    pub accel: f64,
    /// Target lateral position: the centerline of the own lane (lane keeping) or of the target
    /// lane (merge, lane change) (m).
    pub y_ref: f64,
}

/// Outcome of one MPC step (a status, not an error).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum MpcStatus {
    /// Converged; the final QP was solved by Clarabel (steering bound active).
    Solved,
    /// Converged; the final QP was solved by the exact path (bound inactive).
    SolvedExact,
    /// The SQP did not converge within `max_sqp_iterations`: the last QP solution (which
    /// respects the bound) is applied; or Clarabel hit its iteration limit (fallback applied).
    MaxIterations,
    /// A QP was reported infeasible: fallback applied.
    Infeasible,
    /// Non-finite numbers in a QP or its solution: fallback applied.
    NumericalError,
    /// Non-finite input: fallback applied.
    InvalidInput,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct MpcStats {
    /// QPs solved (SQP iterations).
    pub sqp_iterations: u32,
    /// Of those, solved by the exact path.
    pub exact_solves: u32,
    /// Of those, solved by Clarabel.
    pub clarabel_solves: u32,
    /// Clarabel interior-point iterations over the step.
    pub clarabel_iterations: u32,
    /// Path of the last QP.
    pub final_path: QpPath,
    /// Linearised about the shifted previous solution.
    pub warm_started: bool,
    /// The safe steering (hold previous, zero rate) was applied instead of a solution.
    pub fallback: bool,
}

/// Result of one MPC step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MpcOutput {
    /// Steering command δ (rad), always finite and within the bound.
    pub steering: f64,
    /// Outcome.
    pub status: MpcStatus,
    /// Statistics.
    pub stats: MpcStats,
}

/// The lateral MPC with its warm-start state and reusable buffers.
#[derive(Debug)]
pub struct LateralMpc {
    cfg: MpcConfig,
    geom: AxleGeometry,
    solver: LateralQpSolver,
    qp: LateralQp,
    guess: Vec<f64>,
    candidate: Vec<f64>,
    pred_y: Vec<f64>,
    pred_psi: Vec<f64>,
    last_steering: f64,
    has_solution: bool,
}

impl LateralMpc {
    /// A controller for `vehicle` with `cfg` (validated).
    pub fn new(cfg: MpcConfig, vehicle: VehicleConfig) -> Result<Self, ConfigError> {
        cfg.validate()?;
        validate_vehicle(&vehicle)?;
        let n = cfg.horizon_steps;
        let weights = MpcWeights {
            cross_track: cfg.w_cross_track,
            heading_rate: cfg.w_heading_rate,
            steering_rate: cfg.w_steering_rate,
        };
        let qp = LateralQp::zeros(n, weights, cfg.max_steering);
        let mut solver = LateralQpSolver::new(cfg.solver_tolerance, cfg.solver_max_iterations);
        // Clarabel's setup happens here, not in the first control step that needs it (if it
        // fails, the first such step retries and reports the outcome).
        solver.prepare(&qp);
        Ok(Self {
            cfg,
            geom: AxleGeometry {
                lf: vehicle.lf,
                lr: vehicle.lr,
            },
            solver,
            qp,
            guess: vec![0.0; n],
            candidate: vec![0.0; n],
            pred_y: vec![0.0; n],
            pred_psi: vec![0.0; n],
            last_steering: 0.0,
            has_solution: false,
        })
    }

    /// The configuration in use.
    pub fn config(&self) -> &MpcConfig {
        &self.cfg
    }

    /// Forgets the warm start and the previous steering (e.g. after a reset of the vehicle).
    pub fn reset(&mut self, steering: f64) {
        self.has_solution = false;
        self.last_steering = if steering.is_finite() {
            steering.clamp(-self.cfg.max_steering, self.cfg.max_steering)
        } else {
            0.0
        };
        self.solver.reset();
        self.solver.prepare(&self.qp);
    }

    /// The steering sequence of the last successful step (u_0..u_{N−1}).
    pub fn planned_steering(&self) -> &[f64] {
        &self.guess
    }

    /// Predicted (y_1..y_N, ψ_1..ψ_N) of the last QP under its solution.
    pub fn predicted(&self) -> (&[f64], &[f64]) {
        (&self.pred_y, &self.pred_psi)
    }

    /// `input` moved ahead by one step of the MPC's model (METHOD §6, `dt`) per command
    /// `(steering, acceleration)` of `sent`, oldest first: where the AV will be when the
    /// next command acts (input-delay compensation). Non-finite commands count as straight
    /// wheels and no acceleration; the speed stays ≥ 0.
    pub fn predict_ahead(
        &self,
        input: &MpcInput,
        sent: impl IntoIterator<Item = (f64, f64)>,
    ) -> MpcInput {
        let dt = self.cfg.dt;
        let mut out = *input;
        for (steer, accel) in sent {
            let steer = if steer.is_finite() {
                steer.clamp(-self.cfg.max_steering, self.cfg.max_steering)
            } else {
                0.0
            };
            let accel = if accel.is_finite() { accel } else { 0.0 };
            let next = self.geom.step(out.x, out.y, out.psi, out.v, steer, dt);
            out.x = next.x_next;
            out.y = next.y_next;
            out.psi = next.psi_next;
            out.v = (out.v + accel * dt).max(0.0);
        }
        out
    }

    /// One control step.
    pub fn step(&mut self, input: &MpcInput) -> MpcOutput {
        self.step_observed(input, &mut |_, _, _| {})
    }

    /// One control step; `observer` sees every QP, its report and its solution (benchmarks
    /// collect the closed-loop QPs this way).
    pub fn step_observed(
        &mut self,
        input: &MpcInput,
        observer: &mut dyn FnMut(&LateralQp, &QpSolveReport, &[f64]),
    ) -> MpcOutput {
        let mut stats = MpcStats {
            sqp_iterations: 0,
            exact_solves: 0,
            clarabel_solves: 0,
            clarabel_iterations: 0,
            final_path: QpPath::Exact,
            warm_started: false,
            fallback: false,
        };
        let finite = [
            input.x,
            input.y,
            input.psi,
            input.v,
            input.accel,
            input.y_ref,
        ]
        .iter()
        .all(|v| v.is_finite());
        if !finite {
            return self.fallback(MpcStatus::InvalidInput, stats);
        }
        let n = self.cfg.horizon_steps;
        if self.cfg.warm_start && self.has_solution {
            self.guess.copy_within(1.., 0);
            stats.warm_started = true;
        } else {
            self.guess.fill(self.last_steering);
        }
        let mut converged = false;
        for _ in 0..self.cfg.max_sqp_iterations {
            self.linearise(input);
            let report = self.solver.solve(&self.qp, &mut self.candidate);
            stats.sqp_iterations += 1;
            stats.final_path = report.path;
            stats.clarabel_iterations += report.clarabel_iterations;
            match report.path {
                QpPath::Exact => stats.exact_solves += 1,
                QpPath::Clarabel => stats.clarabel_solves += 1,
            }
            observer(&self.qp, &report, &self.candidate);
            let status = match report.status {
                QpStatus::Solved => None,
                QpStatus::MaxIterations => Some(MpcStatus::MaxIterations),
                QpStatus::Infeasible => Some(MpcStatus::Infeasible),
                QpStatus::NumericalError => Some(MpcStatus::NumericalError),
            };
            if let Some(status) = status {
                return self.fallback(status, stats);
            }
            let change = self
                .guess
                .iter()
                .zip(&self.candidate)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            self.guess.copy_from_slice(&self.candidate);
            if change < self.cfg.sqp_tolerance {
                converged = true;
                break;
            }
        }
        self.qp
            .rollout(&self.guess, &mut self.pred_y, &mut self.pred_psi);
        let steering = self.guess[0].clamp(-self.cfg.max_steering, self.cfg.max_steering);
        debug_assert_eq!(self.guess.len(), n);
        self.last_steering = steering;
        self.has_solution = true;
        let status = match (converged, stats.final_path) {
            (false, _) => MpcStatus::MaxIterations,
            (true, QpPath::Exact) => MpcStatus::SolvedExact,
            (true, QpPath::Clarabel) => MpcStatus::Solved,
        };
        MpcOutput {
            steering,
            status,
            stats,
        }
    }

    /// Hold the previous steering (zero steering rate) and drop the warm start.
    fn fallback(&mut self, status: MpcStatus, mut stats: MpcStats) -> MpcOutput {
        stats.fallback = true;
        self.has_solution = false;
        self.guess.fill(self.last_steering);
        MpcOutput {
            steering: self.last_steering,
            status,
            stats,
        }
    }

    /// Rolls the nonlinear model out under `self.guess` and fills `self.qp` with the
    /// linearisation about that trajectory.
    fn linearise(&mut self, input: &MpcInput) {
        let dt = self.cfg.dt;
        let qp = &mut self.qp;
        qp.y0 = input.y;
        qp.psi0 = input.psi;
        qp.u_prev = self.last_steering;
        qp.y_ref = input.y_ref;
        let (mut x, mut y, mut psi) = (input.x, input.y, input.psi);
        let v0 = input.v.max(0.0);
        for k in 0..self.cfg.horizon_steps {
            let v = (v0 + input.accel * (k as f64 + 0.5) * dt).max(0.0);
            let u = self.guess[k];
            let s = self.geom.step(x, y, psi, v, u, dt);
            qp.a[k] = s.dy_dpsi;
            qp.by[k] = s.dy_ddelta;
            qp.bpsi[k] = s.dpsi_ddelta;
            qp.cy[k] = s.y_next - y - s.dy_dpsi * psi - s.dy_ddelta * u;
            qp.cpsi[k] = s.psi_next - psi - s.dpsi_ddelta * u;
            x = s.x_next;
            y = s.y_next;
            psi = s.psi_next;
        }
    }
}
