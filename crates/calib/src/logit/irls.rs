//! Iteratively reweighted least squares for the binomial GLM with logit link, step for step
//! as R's `glm.fit`: start at μ = (y + ½)/2, solve each weighted least-squares problem by QR,
//! stop when |dev − dev_old| / (|dev| + 0.1) < ε. The iteration count is R's.
//!
//! One deliberate difference: R's standard errors come from the QR factor of the *last* solve,
//! whose weights are those of the previous iterate; here `(XᵀWX)⁻¹` is evaluated at the final
//! estimate (the inverse Fisher information at the MLE, as statsmodels reports it). The two
//! differ by the last step's change, typically in the 4th–6th significant digit.

use nalgebra::{DMatrix, DVector};

/// Options of the IRLS loop; the defaults are R's `glm.control()`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IrlsOptions {
    /// Convergence tolerance ε on the relative change of the deviance (R: 1e-8).
    pub epsilon: f64,
    /// Maximum number of Fisher-scoring iterations (R: 25).
    pub max_iter: usize,
}

impl Default for IrlsOptions {
    fn default() -> Self {
        IrlsOptions {
            epsilon: 1e-8,
            max_iter: 25,
        }
    }
}

/// What the IRLS loop ended with.
#[derive(Debug, Clone)]
pub struct IrlsResult {
    /// Coefficients.
    pub beta: DVector<f64>,
    /// Unscaled covariance `(XᵀWX)⁻¹` at the final estimate.
    pub cov: DMatrix<f64>,
    /// Residual deviance.
    pub deviance: f64,
    /// Iterations run.
    pub iterations: usize,
    /// Whether the deviance criterion was met within `max_iter`.
    pub converged: bool,
    /// Fitted probabilities.
    pub mu: DVector<f64>,
}

/// R's clamped inverse logit (`logit_linkinv` in R's C code): η is limited to ±30 so that μ
/// never reaches 0 or 1.
fn linkinv(eta: f64) -> f64 {
    let e = if eta < -30.0 {
        f64::EPSILON
    } else if eta > 30.0 {
        1.0 / f64::EPSILON
    } else {
        eta.exp()
    };
    e / (1.0 + e)
}

/// dμ/dη (R's `logit_mu_eta`), bounded below by machine epsilon.
fn mu_eta(eta: f64) -> f64 {
    let opexp = 1.0 + eta.exp();
    if !(-30.0..=30.0).contains(&eta) {
        f64::EPSILON
    } else {
        eta.exp() / (opexp * opexp)
    }
}

/// Binomial deviance of binary `y` at fitted `mu`.
pub fn deviance(y: &DVector<f64>, mu: &DVector<f64>) -> f64 {
    2.0 * y
        .iter()
        .zip(mu.iter())
        .map(|(&yi, &m)| if yi == 1.0 { -m.ln() } else { -(1.0 - m).ln() })
        .sum::<f64>()
}

/// Deviance of the intercept-only model.
pub fn null_deviance(y: &DVector<f64>) -> f64 {
    let m = y.mean();
    deviance(y, &DVector::from_element(y.len(), m))
}

/// Runs IRLS on model matrix `x` (full column rank) and binary response `y`.
pub fn irls(x: &DMatrix<f64>, y: &DVector<f64>, opts: IrlsOptions) -> IrlsResult {
    let (n, p) = x.shape();
    let mut mu = y.map(|v| (v + 0.5) / 2.0);
    let mut eta = mu.map(|m| (m / (1.0 - m)).ln());
    let mut dev_old = deviance(y, &mu);
    let mut beta = DVector::zeros(p);
    let mut deviance_now = dev_old;
    let mut converged = false;
    let mut iterations = 0;
    for iter in 1..=opts.max_iter.max(1) {
        iterations = iter;
        let (a, w) = weighted(x, &eta, &mu);
        let mut b = DVector::from_fn(n, |i, _| w[i] * (eta[i] + (y[i] - mu[i]) / mu_eta(eta[i])));
        let qr = a.qr();
        qr.q_tr_mul(&mut b);
        let r = qr.r();
        let qtb = b.rows(0, p).into_owned();
        let Some(new_beta) = r.solve_upper_triangular(&qtb) else {
            break;
        };
        beta = new_beta;
        eta = x * &beta;
        mu = eta.map(linkinv);
        deviance_now = deviance(y, &mu);
        if (deviance_now - dev_old).abs() / (deviance_now.abs() + 0.1) < opts.epsilon {
            converged = true;
            break;
        }
        dev_old = deviance_now;
    }
    let r = weighted(x, &eta, &mu).0.qr().r();
    let cov = r
        .solve_upper_triangular(&DMatrix::identity(p, p))
        .map_or_else(
            || DMatrix::from_element(p, p, f64::NAN),
            |rinv| &rinv * rinv.transpose(),
        );
    IrlsResult {
        beta,
        cov,
        deviance: deviance_now,
        iterations,
        converged,
        mu,
    }
}

/// The weighted model matrix `diag(w)·X` and the weights `w = √(μ_η² / V(μ))`.
fn weighted(
    x: &DMatrix<f64>,
    eta: &DVector<f64>,
    mu: &DVector<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let w = DVector::from_fn(x.nrows(), |i, _| {
        let me = mu_eta(eta[i]);
        (me * me / (mu[i] * (1.0 - mu[i]))).sqrt()
    });
    let mut a = x.clone();
    for (i, mut row) in a.row_iter_mut().enumerate() {
        row *= w[i];
    }
    (a, w)
}
