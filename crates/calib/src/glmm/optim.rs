//! Damped Newton ascent on the Laplace log-likelihood: exact gradient, Hessian by central
//! differences of the gradient, Levenberg damping when the Hessian is not negative definite,
//! backtracking line search with the Armijo condition.

use nalgebra::{DMatrix, DVector};

/// Outcome of the maximisation.
#[derive(Debug, Clone)]
pub struct Maximum {
    /// Parameters at the end.
    pub theta: DVector<f64>,
    /// Objective there.
    pub value: f64,
    /// Negative Hessian there (observed information).
    pub information: DMatrix<f64>,
    /// Newton iterations run.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: Stop,
}

/// Why the maximisation stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The Newton decrement gᵀ(−H)⁻¹g fell below the tolerance.
    Converged,
    /// The iteration limit was reached.
    MaxIterations,
    /// No step along the Newton direction increased the objective.
    NoProgress,
    /// `leave(θ)` returned true (a parameter left its sensible range).
    Left,
}

/// The objective: value and gradient at θ.
pub trait Objective {
    /// Value and gradient at `theta`.
    fn value_grad(&mut self, theta: &DVector<f64>) -> (f64, DVector<f64>);
}

/// Central-difference Hessian of the gradient, symmetrised; `steps[k]` is the step of θₖ.
pub fn hessian(f: &mut impl Objective, theta: &DVector<f64>, steps: &[f64]) -> DMatrix<f64> {
    let k = theta.len();
    let mut h = DMatrix::zeros(k, k);
    for j in 0..k {
        let mut tp = theta.clone();
        let mut tm = theta.clone();
        tp[j] += steps[j];
        tm[j] -= steps[j];
        let gp = f.value_grad(&tp).1;
        let gm = f.value_grad(&tm).1;
        h.set_column(j, &((gp - gm) / (2.0 * steps[j])));
    }
    (&h + h.transpose()) * 0.5
}

/// Maximises `f` from `theta`. `steps` are the finite-difference steps; `leave` stops early
/// when it returns true for the current θ.
pub fn maximise(
    f: &mut impl Objective,
    mut theta: DVector<f64>,
    steps: &[f64],
    max_iter: usize,
    tol: f64,
    leave: impl Fn(&DVector<f64>) -> bool,
) -> Maximum {
    let (mut value, mut grad) = f.value_grad(&theta);
    let mut stop = Stop::MaxIterations;
    let mut iterations = 0;
    let mut info = -hessian(f, &theta, steps);
    for it in 1..=max_iter {
        iterations = it;
        let dir = damped_solve(&info, &grad);
        let decrement = grad.dot(&dir);
        if decrement.abs() < tol {
            stop = Stop::Converged;
            break;
        }
        let mut alpha = 1.0;
        let mut accepted = None;
        while alpha > 1e-12 {
            let cand = &theta + &dir * alpha;
            let (v, g) = f.value_grad(&cand);
            if v.is_finite() && v >= value + 1e-4 * alpha * decrement {
                accepted = Some((cand, v, g));
                break;
            }
            alpha *= 0.5;
        }
        let Some((t, v, g)) = accepted else {
            stop = if decrement.abs() < tol.sqrt() {
                Stop::Converged
            } else {
                Stop::NoProgress
            };
            break;
        };
        theta = t;
        value = v;
        grad = g;
        info = -hessian(f, &theta, steps);
        if leave(&theta) {
            stop = Stop::Left;
            break;
        }
    }
    Maximum {
        theta,
        value,
        information: info,
        iterations,
        stop,
    }
}

/// Solves (I + λ·I)·d = g for the smallest λ ≥ 0 (0, then 1e-8·scale × 10ᵏ) that makes the
/// matrix positive definite; falls back to steepest ascent.
fn damped_solve(info: &DMatrix<f64>, grad: &DVector<f64>) -> DVector<f64> {
    let scale = info
        .diagonal()
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-12);
    let mut lambda = 0.0;
    for _ in 0..30 {
        let m = info + DMatrix::identity(info.nrows(), info.ncols()) * lambda;
        if let Some(ch) = m.cholesky() {
            return ch.solve(grad);
        }
        lambda = if lambda == 0.0 {
            1e-8 * scale
        } else {
            lambda * 10.0
        };
    }
    grad / scale
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rosenbrock, negated: maximum 0 at (1, 1), a classic hard valley.
    struct NegRosen;
    impl Objective for NegRosen {
        fn value_grad(&mut self, t: &DVector<f64>) -> (f64, DVector<f64>) {
            let (x, y) = (t[0], t[1]);
            let v = -((1.0 - x).powi(2) + 100.0 * (y - x * x).powi(2));
            let g = DVector::from_vec(vec![
                2.0 * (1.0 - x) + 400.0 * x * (y - x * x),
                -200.0 * (y - x * x),
            ]);
            (v, g)
        }
    }

    #[test]
    fn finds_the_rosenbrock_maximum() {
        let m = maximise(
            &mut NegRosen,
            DVector::from_vec(vec![-1.2, 1.0]),
            &[1e-5, 1e-5],
            200,
            1e-20,
            |_| false,
        );
        assert_eq!(m.stop, Stop::Converged);
        assert!(
            (m.theta[0] - 1.0).abs() < 1e-8 && (m.theta[1] - 1.0).abs() < 1e-8,
            "{:?}",
            m.theta
        );
        // Information at (1,1) is [[802, -400], [-400, 200]].
        assert!(
            (m.information[(0, 0)] - 802.0).abs() < 1e-4
                && (m.information[(0, 1)] + 400.0).abs() < 1e-4
        );
    }
}
