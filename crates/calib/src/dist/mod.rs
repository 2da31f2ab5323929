//! Maximum-likelihood fits of five distribution families to a sample, with log-likelihood and
//! AIC, as R's `fitdistrplus::fitdist(x, family, method = "mle")` reports them.
//!
//! Weibull: shape by a safeguarded Newton iteration on the profile score equation, scale in
//! closed form. Gamma: shape by Newton in ln k on ln k − ψ(k) = ln x̄ − mean(ln x), rate = k/x̄.
//! Lognormal and normal: closed form (σ with divisor n). Uniform: min and max.
//! Weibull, gamma and lognormal need every value > 0; a sample that violates a family's
//! support is reported as not applicable for that family, not as an error.

mod closed;
mod gamma;
mod weibull;

use serde::Serialize;

/// A distribution family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Weibull (shape, scale).
    Weibull,
    /// Lognormal (meanlog, sdlog).
    Lognormal,
    /// Gamma (shape, rate).
    Gamma,
    /// Uniform (min, max).
    Uniform,
    /// Normal (mean, sd).
    Normal,
}

/// The five families, in the dissertation's order.
pub const FAMILIES: [Family; 5] = [
    Family::Weibull,
    Family::Lognormal,
    Family::Gamma,
    Family::Uniform,
    Family::Normal,
];

impl Family {
    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Family::Weibull => "weibull",
            Family::Lognormal => "lognormal",
            Family::Gamma => "gamma",
            Family::Uniform => "uniform",
            Family::Normal => "normal",
        }
    }
}

/// A fitted distribution with its parameters (R's parametrisations).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "family", rename_all = "snake_case")]
pub enum Dist {
    /// Weibull.
    Weibull {
        /// Shape k.
        shape: f64,
        /// Scale λ.
        scale: f64,
    },
    /// Lognormal.
    Lognormal {
        /// Mean of ln x.
        meanlog: f64,
        /// SD of ln x.
        sdlog: f64,
    },
    /// Gamma.
    Gamma {
        /// Shape k.
        shape: f64,
        /// Rate β (1/scale).
        rate: f64,
    },
    /// Uniform.
    Uniform {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// Normal.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
}

impl Dist {
    /// The family.
    pub fn family(&self) -> Family {
        match self {
            Dist::Weibull { .. } => Family::Weibull,
            Dist::Lognormal { .. } => Family::Lognormal,
            Dist::Gamma { .. } => Family::Gamma,
            Dist::Uniform { .. } => Family::Uniform,
            Dist::Normal { .. } => Family::Normal,
        }
    }

    /// The two parameters as (name, value) pairs.
    pub fn params(&self) -> [(&'static str, f64); 2] {
        match *self {
            Dist::Weibull { shape, scale } => [("shape", shape), ("scale", scale)],
            Dist::Lognormal { meanlog, sdlog } => [("meanlog", meanlog), ("sdlog", sdlog)],
            Dist::Gamma { shape, rate } => [("shape", shape), ("rate", rate)],
            Dist::Uniform { min, max } => [("min", min), ("max", max)],
            Dist::Normal { mean, sd } => [("mean", mean), ("sd", sd)],
        }
    }

    /// Log-density at `x` (−∞ outside the support).
    pub fn ln_pdf(&self, x: f64) -> f64 {
        use std::f64::consts::PI;
        match *self {
            Dist::Weibull { shape: k, scale: l } => {
                if x < 0.0 {
                    return f64::NEG_INFINITY;
                }
                let z = x / l;
                k.ln() - l.ln() + (k - 1.0) * z.ln() - z.powf(k)
            }
            Dist::Lognormal {
                meanlog: m,
                sdlog: s,
            } => {
                if x <= 0.0 {
                    return f64::NEG_INFINITY;
                }
                let z = (x.ln() - m) / s;
                -x.ln() - s.ln() - 0.5 * (2.0 * PI).ln() - 0.5 * z * z
            }
            Dist::Gamma { shape: k, rate: b } => {
                if x < 0.0 {
                    return f64::NEG_INFINITY;
                }
                k * b.ln() - statrs::function::gamma::ln_gamma(k) + (k - 1.0) * x.ln() - b * x
            }
            Dist::Uniform { min, max } => {
                if x < min || x > max {
                    f64::NEG_INFINITY
                } else {
                    -(max - min).ln()
                }
            }
            Dist::Normal { mean, sd } => {
                let z = (x - mean) / sd;
                -sd.ln() - 0.5 * (2.0 * PI).ln() - 0.5 * z * z
            }
        }
    }

    /// Log-likelihood of a sample.
    pub fn log_lik(&self, xs: &[f64]) -> f64 {
        xs.iter().map(|&x| self.ln_pdf(x)).sum()
    }
}

/// Result of fitting one family.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum FamilyFit {
    /// The MLE exists.
    Fitted {
        /// Fitted distribution.
        dist: Dist,
        /// Log-likelihood at the MLE.
        log_lik: f64,
        /// 2·2 − 2·logLik (two parameters).
        aic: f64,
    },
    /// The sample is outside the family's support or too small/degenerate.
    NotApplicable {
        /// Family tried.
        family: Family,
        /// Why it does not apply.
        reason: String,
    },
}

impl FamilyFit {
    /// The family tried.
    pub fn family(&self) -> Family {
        match self {
            FamilyFit::Fitted { dist, .. } => dist.family(),
            FamilyFit::NotApplicable { family, .. } => *family,
        }
    }

    /// AIC, if fitted.
    pub fn aic(&self) -> Option<f64> {
        match self {
            FamilyFit::Fitted { aic, .. } => Some(*aic),
            FamilyFit::NotApplicable { .. } => None,
        }
    }
}

/// Fits `family` to `xs` by maximum likelihood.
pub fn fit(family: Family, xs: &[f64]) -> FamilyFit {
    let na = |reason: String| FamilyFit::NotApplicable { family, reason };
    if xs.len() < 2 {
        return na(format!("{} value(s): at least 2 are needed", xs.len()));
    }
    if xs.iter().any(|x| !x.is_finite()) {
        return na("the sample has non-finite values".into());
    }
    if xs.iter().all(|&x| x == xs[0]) {
        return na("all values are equal: the likelihood is unbounded".into());
    }
    let positive_only = matches!(family, Family::Weibull | Family::Gamma | Family::Lognormal);
    let nonpos = xs.iter().filter(|&&x| x <= 0.0).count();
    if positive_only && nonpos > 0 {
        return na(format!("{nonpos} value(s) ≤ 0 (the support is x > 0)"));
    }
    let dist = match family {
        Family::Weibull => weibull::mle(xs),
        Family::Gamma => gamma::mle(xs),
        Family::Lognormal => Some(closed::lognormal(xs)),
        Family::Normal => Some(closed::normal(xs)),
        Family::Uniform => Some(closed::uniform(xs)),
    };
    match dist {
        Some(dist) => {
            let log_lik = dist.log_lik(xs);
            FamilyFit::Fitted {
                dist,
                log_lik,
                aic: 4.0 - 2.0 * log_lik,
            }
        }
        None => na("the likelihood equation has no finite root".into()),
    }
}

/// Fits every family in [`FAMILIES`].
pub fn fit_all(xs: &[f64]) -> Vec<FamilyFit> {
    FAMILIES.iter().map(|&f| fit(f, xs)).collect()
}

/// The fitted family with the lowest AIC.
pub fn best(fits: &[FamilyFit]) -> Option<&FamilyFit> {
    fits.iter()
        .filter(|f| f.aic().is_some_and(f64::is_finite))
        .min_by(|a, b| {
            a.aic()
                .partial_cmp(&b.aic())
                .unwrap_or(std::cmp::Ordering::Equal)
        })
}

#[cfg(test)]
mod tests;
