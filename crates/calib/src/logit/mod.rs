//! Binary logistic regression by IRLS, with the figures R's `summary(glm(family = binomial))`
//! prints, and separation or non-convergence reported as a status.

mod irls;
mod separation;
mod summary;

pub use irls::{IrlsOptions, IrlsResult, deviance, irls, null_deviance};
pub use separation::{Separation, detect as detect_separation};
pub use summary::status_text;

use serde::Serialize;

use crate::design::Design;
use crate::special::{FiveNumbers, logistic, two_sided_p};

/// One row of the coefficient table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Coefficient {
    /// Term name; the intercept is `(Intercept)`.
    pub term: String,
    /// Maximum-likelihood estimate.
    pub estimate: f64,
    /// Standard error from the inverse Fisher information.
    pub std_error: f64,
    /// Wald statistic `estimate / std_error`.
    pub z: f64,
    /// Two-sided p-value of `z` under the standard normal.
    pub p: f64,
}

/// How the fit ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LogitStatus {
    /// IRLS converged and the classes overlap: the estimates are the MLE.
    Converged,
    /// The data are completely separated: no finite MLE, no estimates reported.
    CompleteSeparation,
    /// The data are quasi-completely separated: no finite MLE, no estimates reported.
    QuasiCompleteSeparation,
    /// IRLS did not meet its convergence criterion within the iteration limit.
    NotConverged,
}

/// A logistic-regression fit. Figures that do not exist for the status (estimates under
/// separation or non-convergence) are `None`, serialised as `null`.
#[derive(Debug, Clone, Serialize)]
pub struct LogitFit {
    /// How the fit ended.
    pub status: LogitStatus,
    /// Response column.
    pub response: String,
    /// Term names, `(Intercept)` first.
    pub terms: Vec<String>,
    /// Five-number summary of the deviance residuals
    /// sign(y − μ)·√(−2·ln P(y | μ)) (R's "Deviance Residuals").
    pub deviance_residuals: Option<FiveNumbers>,
    /// Coefficient table, intercept first.
    pub coefficients: Option<Vec<Coefficient>>,
    /// Deviance of the intercept-only model.
    pub null_deviance: f64,
    /// Deviance of the fitted model.
    pub residual_deviance: Option<f64>,
    /// Degrees of freedom of the null deviance, n − 1.
    pub df_null: usize,
    /// Degrees of freedom of the residual deviance, n − p.
    pub df_residual: usize,
    /// Akaike information criterion, residual deviance + 2p.
    pub aic: Option<f64>,
    /// Fisher-scoring (IRLS) iterations run.
    pub iterations: usize,
    /// Number of observations.
    pub n: usize,
    /// Result of the separation check.
    pub separation: Separation,
}

/// Fits `y ~ x` by IRLS after checking for separation.
pub fn fit_logit(design: &Design, response: &str, opts: IrlsOptions) -> LogitFit {
    let (n, p) = (design.n(), design.p());
    let sep = separation::detect(&design.x, &design.y);
    let r = irls::irls(&design.x, &design.y, opts);
    let status = match (&sep, r.converged) {
        (Separation::Complete { .. }, _) => LogitStatus::CompleteSeparation,
        (Separation::QuasiComplete { .. }, _) => LogitStatus::QuasiCompleteSeparation,
        (_, true) => LogitStatus::Converged,
        (_, false) => LogitStatus::NotConverged,
    };
    let ok = status == LogitStatus::Converged;
    let coefficients = ok.then(|| {
        (0..p)
            .map(|j| {
                let se = r.cov[(j, j)].sqrt();
                let z = r.beta[j] / se;
                Coefficient {
                    term: design.terms[j].clone(),
                    estimate: r.beta[j],
                    std_error: se,
                    z,
                    p: two_sided_p(z),
                }
            })
            .collect()
    });
    LogitFit {
        status,
        response: response.to_string(),
        terms: design.terms.clone(),
        deviance_residuals: if ok {
            deviance_residuals(&design.y, &r.mu)
        } else {
            None
        },
        coefficients,
        null_deviance: irls::null_deviance(&design.y),
        residual_deviance: ok.then_some(r.deviance),
        df_null: n - 1,
        df_residual: n - p,
        aic: ok.then_some(r.deviance + 2.0 * p as f64),
        iterations: r.iterations,
        n,
        separation: sep,
    }
}

fn deviance_residuals(
    y: &nalgebra::DVector<f64>,
    mu: &nalgebra::DVector<f64>,
) -> Option<FiveNumbers> {
    let r = y
        .iter()
        .zip(mu.iter())
        .map(|(&y, &m)| {
            let lp = if y == 1.0 { m.ln() } else { (1.0 - m).ln() };
            (y - m).signum() * (-2.0 * lp).sqrt()
        })
        .collect();
    FiveNumbers::of(r)
}

impl LogitFit {
    /// Predicted probability for a row of the model matrix (intercept first); `None` when the
    /// fit has no estimates or the row has the wrong length.
    pub fn predict(&self, row: &[f64]) -> Option<f64> {
        let c = self.coefficients.as_ref()?;
        (row.len() == c.len())
            .then(|| logistic(c.iter().zip(row).map(|(c, x)| c.estimate * x).sum()))
    }

    /// The coefficient of `term`, if estimated.
    pub fn coefficient(&self, term: &str) -> Option<&Coefficient> {
        self.coefficients.as_ref()?.iter().find(|c| c.term == term)
    }
}

#[cfg(test)]
mod tests;
