//! Logistic regression with a random intercept per group, fitted by maximum likelihood on the
//! Laplace approximation (lme4's `glmer` with its default `nAGQ = 1`).
//!
//! The outer problem is a damped Newton ascent in (β, ln σ) on the Laplace log-likelihood
//! ([`laplace`]), started at the ordinary logistic fit with σ = 1; each evaluation finds every
//! group's conditional mode by a safeguarded Newton iteration. Standard errors of β come from
//! the β-block of the inverse observed information of the full (β, ln σ) problem, as lme4's
//! default (`use.hessian = TRUE`); that block does not depend on how σ is parametrised.
//! When the ascent drives σ below 1e-4, or ends at a lower log-likelihood than σ = 0 has,
//! the fit is on the boundary (status `singular`, σ = 0, β and its errors those of the GLM,
//! whose log-likelihood is the Laplace one at σ = 0).

pub mod laplace;
pub mod optim;
mod summary;

use nalgebra::DVector;
use serde::Serialize;

use crate::design::{Design, Grouping};
use crate::error::ModelError;
use crate::logit::{Coefficient, IrlsOptions, Separation, detect_separation, irls};
use crate::special::{FiveNumbers, logistic, two_sided_p};
use laplace::{Problem, evaluate};
use optim::{Objective, Stop, maximise};

/// Options of the GLMM fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlmmOptions {
    /// Maximum Newton iterations of the outer problem.
    pub max_iter: usize,
    /// Convergence tolerance on the Newton decrement gᵀ(−H)⁻¹g.
    pub tol: f64,
    /// Options of the starting GLM fit.
    pub irls: IrlsOptions,
}

impl Default for GlmmOptions {
    fn default() -> Self {
        GlmmOptions {
            max_iter: 100,
            tol: 1e-10,
            irls: IrlsOptions::default(),
        }
    }
}

/// How the GLMM fit ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum GlmmStatus {
    /// Interior maximum found.
    Converged,
    /// Maximum on the boundary σ = 0 (lme4: "boundary (singular) fit").
    Singular,
    /// The fixed-effect design separates the classes: no finite MLE.
    Separated,
    /// No maximum found (see `message`).
    NotConverged,
}

/// A GLMM fit; figures that do not exist for the status are `None`.
#[derive(Debug, Clone, Serialize)]
pub struct GlmmFit {
    /// How the fit ended.
    pub status: GlmmStatus,
    /// Why, when not converged.
    pub message: Option<String>,
    /// Response column.
    pub response: String,
    /// Grouping column.
    pub group: String,
    /// Fixed-effect terms, `(Intercept)` first.
    pub terms: Vec<String>,
    /// Fixed effects with standard errors, z and p.
    pub fixed_effects: Option<Vec<Coefficient>>,
    /// Variance σ² of the random intercept.
    pub random_intercept_variance: Option<f64>,
    /// Its standard deviation σ.
    pub random_intercept_sd: Option<f64>,
    /// Standard error of σ by the delta method (not in lme4's summary).
    pub random_intercept_sd_se: Option<f64>,
    /// Laplace log-likelihood.
    pub log_lik: Option<f64>,
    /// −2·logLik + 2k, k = p + 1.
    pub aic: Option<f64>,
    /// −2·logLik + k·ln n.
    pub bic: Option<f64>,
    /// −2·logLik.
    pub deviance: Option<f64>,
    /// n − k.
    pub df_resid: usize,
    /// Number of observations.
    pub n_obs: usize,
    /// Number of groups.
    pub n_groups: usize,
    /// Outer Newton iterations.
    pub iterations: usize,
    /// Five-number summary of the Pearson residuals at the conditional modes (lme4's
    /// "Scaled residuals"; the binomial scale is 1).
    pub scaled_residuals: Option<FiveNumbers>,
}

struct Laplace<'a> {
    prob: Problem<'a>,
    warm: Vec<f64>,
}

impl Objective for Laplace<'_> {
    fn value_grad(&mut self, theta: &DVector<f64>) -> (f64, DVector<f64>) {
        let p = theta.len() - 1;
        let beta = theta.rows(0, p).into_owned();
        let e = evaluate(self.prob, &beta, theta[p], &mut self.warm);
        (e.loglik, e.grad)
    }
}

/// Fits `y ~ x + (1 | group)`.
pub fn fit_glmm(
    design: &Design,
    grouping: &Grouping,
    response: &str,
    opts: GlmmOptions,
) -> Result<GlmmFit, ModelError> {
    let (n, p) = (design.n(), design.p());
    let k = p + 1;
    if grouping.len() < 2 {
        return Err(ModelError::TooFewGroups {
            group: grouping.column.clone(),
            groups: grouping.len(),
        });
    }
    if n <= k {
        return Err(ModelError::TooFew { n, k });
    }
    if grouping.members.iter().map(Vec::len).sum::<usize>() != n {
        return Err(ModelError::Invalid(
            "every observation needs exactly one group".into(),
        ));
    }
    let mut fit = GlmmFit {
        status: GlmmStatus::NotConverged,
        message: None,
        response: response.to_string(),
        group: grouping.column.clone(),
        terms: design.terms.clone(),
        fixed_effects: None,
        random_intercept_variance: None,
        random_intercept_sd: None,
        random_intercept_sd_se: None,
        log_lik: None,
        aic: None,
        bic: None,
        deviance: None,
        df_resid: n - k,
        n_obs: n,
        n_groups: grouping.len(),
        iterations: 0,
        scaled_residuals: None,
    };
    if let Separation::Complete { .. } | Separation::QuasiComplete { .. } =
        detect_separation(&design.x, &design.y)
    {
        fit.status = GlmmStatus::Separated;
        fit.message = Some("the fixed-effect terms separate the classes: no finite MLE".into());
        return Ok(fit);
    }
    let glm = irls(&design.x, &design.y, opts.irls);
    let prob = Problem {
        x: &design.x,
        y: &design.y,
        groups: &grouping.members,
    };
    let theta0 = glm.beta.clone().insert_row(p, 0.0);
    let mut steps: Vec<f64> = (0..p)
        .map(|j| {
            let rms = (design.x.column(j).norm_squared() / n as f64)
                .sqrt()
                .max(1e-12);
            1e-5 * (1.0 + glm.beta[j].abs() * rms) / rms
        })
        .collect();
    steps.push(1e-5);
    let mut obj = Laplace {
        prob,
        warm: vec![0.0; grouping.len()],
    };
    let (lo, hi) = (1e-4f64.ln(), 1e4f64.ln());
    let max = if glm.converged {
        Some(maximise(
            &mut obj,
            theta0,
            &steps,
            opts.max_iter,
            opts.tol,
            |t| t[p] < lo || t[p] > hi || t.iter().any(|v| v.abs() > 1e6),
        ))
    } else {
        None
    };
    match max {
        // An interior maximum below the boundary value σ = 0 (the GLM) is not the MLE.
        Some(m) if m.stop == Stop::Converged && m.value >= -0.5 * glm.deviance => {
            fit.iterations = m.iterations;
            let Some(cov) = m
                .information
                .clone()
                .try_inverse()
                .filter(|c| (0..k).all(|j| c[(j, j)] > 0.0))
            else {
                fit.message =
                    Some("the observed information at the maximum is not positive definite".into());
                return Ok(fit);
            };
            let sigma = m.theta[p].exp();
            fit.status = GlmmStatus::Converged;
            fit.fixed_effects = Some(coefficients(&design.terms, &m.theta, |j| cov[(j, j)]));
            fit.random_intercept_variance = Some(sigma * sigma);
            fit.random_intercept_sd = Some(sigma);
            fit.random_intercept_sd_se = Some(sigma * cov[(p, p)].sqrt());
            fit.scaled_residuals = residuals(
                design,
                grouping,
                &m.theta.rows(0, p).into_owned(),
                &obj.warm,
            );
            set_likelihood(&mut fit, m.value, k, n);
        }
        Some(m) if m.stop == Stop::Left && m.theta[p] > lo => {
            fit.iterations = m.iterations;
            fit.message = Some(if m.theta[p] > hi {
                "the random-intercept SD grows without bound (groups are separated)".into()
            } else {
                "a fixed effect grows without bound".into()
            });
        }
        Some(m) if matches!(m.stop, Stop::MaxIterations | Stop::NoProgress) => {
            fit.iterations = m.iterations;
            fit.message = Some(format!(
                "Newton ascent stopped: {:?} after {} iterations",
                m.stop, m.iterations
            ));
        }
        other => {
            // Boundary: σ = 0 and the model is the GLM.
            fit.iterations = other.map_or(0, |m| m.iterations);
            if !glm.converged {
                fit.message = Some("the starting logistic regression did not converge".into());
                return Ok(fit);
            }
            fit.status = GlmmStatus::Singular;
            fit.message = Some("boundary (singular) fit: random-intercept variance 0".into());
            fit.fixed_effects = Some(coefficients(&design.terms, &glm.beta, |j| glm.cov[(j, j)]));
            fit.random_intercept_variance = Some(0.0);
            fit.random_intercept_sd = Some(0.0);
            fit.scaled_residuals =
                residuals(design, grouping, &glm.beta, &vec![0.0; grouping.len()]);
            set_likelihood(&mut fit, -0.5 * glm.deviance, k, n);
        }
    }
    Ok(fit)
}

fn coefficients(
    terms: &[String],
    theta: &DVector<f64>,
    var: impl Fn(usize) -> f64,
) -> Vec<Coefficient> {
    terms
        .iter()
        .enumerate()
        .map(|(j, t)| {
            let se = var(j).sqrt();
            let z = theta[j] / se;
            Coefficient {
                term: t.clone(),
                estimate: theta[j],
                std_error: se,
                z,
                p: two_sided_p(z),
            }
        })
        .collect()
}

fn set_likelihood(fit: &mut GlmmFit, loglik: f64, k: usize, n: usize) {
    fit.log_lik = Some(loglik);
    fit.deviance = Some(-2.0 * loglik);
    fit.aic = Some(-2.0 * loglik + 2.0 * k as f64);
    fit.bic = Some(-2.0 * loglik + k as f64 * (n as f64).ln());
}

fn residuals(
    design: &Design,
    grouping: &Grouping,
    beta: &DVector<f64>,
    modes: &[f64],
) -> Option<FiveNumbers> {
    let eta = &design.x * beta;
    let mut r = Vec::with_capacity(design.n());
    for (g, rows) in grouping.members.iter().enumerate() {
        for &i in rows {
            let m = logistic(eta[i] + modes[g]).clamp(f64::EPSILON, 1.0 - f64::EPSILON);
            r.push((design.y[i] - m) / (m * (1.0 - m)).sqrt());
        }
    }
    FiveNumbers::of(r)
}

#[cfg(test)]
mod tests;
