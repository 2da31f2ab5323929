//! Gap distributions given an event (METHOD §3, Table 3.3): the families calibration may
//! choose from, their CDFs (statrs), and the probability of a small interval computed so
//! that it neither cancels nor underflows for large gaps.

use riskmerge_params::{Checker, Range};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use statrs::distribution::{Continuous, ContinuousCDF, Gamma, LogNormal, Normal, Uniform, Weibull};

use crate::error::RiskError;

/// A gap distribution: family and parameters (parameter-file group with a `family` key).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "family", rename_all = "snake_case", deny_unknown_fields)]
pub enum GapDistribution {
    /// Weibull: `F(x) = 1 − exp(−(x/scale)^shape)` for x ≥ 0.
    Weibull {
        /// Shape k > 0.
        shape: f64,
        /// Scale λ > 0, m.
        scale: f64,
    },
    /// Gamma with shape and **rate** (1/m).
    Gamma {
        /// Shape > 0.
        shape: f64,
        /// Rate > 0, 1/m.
        rate: f64,
    },
    /// Uniform on [min, max], m.
    Uniform {
        /// Lower end, m.
        min: f64,
        /// Upper end (> min), m.
        max: f64,
    },
    /// Log-normal: ln(gap) ~ Normal(mu, sigma).
    Lognormal {
        /// Mean of ln(gap).
        mu: f64,
        /// Standard deviation of ln(gap), > 0.
        sigma: f64,
    },
    /// Normal.
    Normal {
        /// Mean, m.
        mean: f64,
        /// Standard deviation > 0, m.
        std_dev: f64,
    },
}

impl GapDistribution {
    /// Check the parameters (keys relative to the distribution's group).
    pub fn validate(&self, c: &mut Checker) {
        let finite = Range::finite();
        match *self {
            GapDistribution::Weibull { shape, scale } => {
                c.range("shape", shape, Range::positive());
                c.range("scale", scale, Range::positive());
            }
            GapDistribution::Gamma { shape, rate } => {
                c.range("shape", shape, Range::positive());
                c.range("rate", rate, Range::positive());
            }
            GapDistribution::Uniform { min, max } => {
                c.range("min", min, finite);
                c.range("max", max, Range::open(min, f64::INFINITY));
            }
            GapDistribution::Lognormal { mu, sigma } => {
                c.range("mu", mu, finite);
                c.range("sigma", sigma, Range::positive());
            }
            GapDistribution::Normal { mean, std_dev } => {
                c.range("mean", mean, finite);
                c.range("std_dev", std_dev, Range::positive());
            }
        }
    }

    /// Build the evaluator (statrs objects are made once, not per evaluation).
    pub fn prepare(&self) -> Result<PreparedDistribution, RiskError> {
        let bad = |e: &dyn std::fmt::Display| RiskError::Distribution(format!("{self:?}: {e}"));
        let kind = match *self {
            GapDistribution::Weibull { shape, scale } => {
                Kind::Weibull(Weibull::new(shape, scale).map_err(|e| bad(&e))?)
            }
            GapDistribution::Gamma { shape, rate } => {
                Kind::Gamma(Gamma::new(shape, rate).map_err(|e| bad(&e))?)
            }
            GapDistribution::Uniform { min, max } => {
                Kind::Uniform(Uniform::new(min, max).map_err(|e| bad(&e))?)
            }
            GapDistribution::Lognormal { mu, sigma } => {
                Kind::LogNormal(LogNormal::new(mu, sigma).map_err(|e| bad(&e))?)
            }
            GapDistribution::Normal { mean, std_dev } => {
                Kind::Normal(Normal::new(mean, std_dev).map_err(|e| bad(&e))?)
            }
        };
        let support = match *self {
            GapDistribution::Weibull { .. }
            | GapDistribution::Gamma { .. }
            | GapDistribution::Lognormal { .. } => (0.0, f64::INFINITY),
            GapDistribution::Uniform { min, max } => (min, max),
            GapDistribution::Normal { .. } => (f64::NEG_INFINITY, f64::INFINITY),
        };
        Ok(PreparedDistribution { kind, support })
    }
}

#[derive(Debug, Clone)]
enum Kind {
    Weibull(Weibull),
    Gamma(Gamma),
    Uniform(Uniform),
    LogNormal(LogNormal),
    Normal(Normal),
}

/// A distribution ready to evaluate.
#[derive(Debug, Clone)]
pub struct PreparedDistribution {
    kind: Kind,
    support: (f64, f64),
}

impl PreparedDistribution {
    /// `F(x) = P(X ≤ x)` (0 below the support).
    pub fn cdf(&self, x: f64) -> f64 {
        if x <= self.support.0 {
            return 0.0;
        }
        match &self.kind {
            Kind::Weibull(d) => d.cdf(x),
            Kind::Gamma(d) => d.cdf(x),
            Kind::Uniform(d) => d.cdf(x),
            Kind::LogNormal(d) => d.cdf(x),
            Kind::Normal(d) => d.cdf(x),
        }
    }

    /// `1 − F(x)`, accurate in the upper tail.
    pub fn sf(&self, x: f64) -> f64 {
        if x <= self.support.0 {
            return 1.0;
        }
        match &self.kind {
            Kind::Weibull(d) => d.sf(x),
            Kind::Gamma(d) => d.sf(x),
            Kind::Uniform(d) => d.sf(x),
            Kind::LogNormal(d) => d.sf(x),
            Kind::Normal(d) => d.sf(x),
        }
    }

    /// Log density.
    pub fn ln_pdf(&self, x: f64) -> f64 {
        match &self.kind {
            Kind::Weibull(d) => d.ln_pdf(x),
            Kind::Gamma(d) => d.ln_pdf(x),
            Kind::Uniform(d) => d.ln_pdf(x),
            Kind::LogNormal(d) => d.ln_pdf(x),
            Kind::Normal(d) => d.ln_pdf(x),
        }
    }

    /// The support `(lo, hi)` outside which the density is zero.
    pub fn support(&self) -> (f64, f64) {
        self.support
    }

    /// `ln P(lo < X ≤ hi)`; `-inf` exactly when the interval misses the support (the
    /// probability is then exactly zero, never merely small).
    ///
    /// Below the median the two CDFs are subtracted, above it the two survival functions,
    /// so that the difference never cancels (at 300 m, F ≈ 1 − 1e-15). Should even that
    /// underflow (gaps of kilometres), the density at the midpoint times the width is
    /// used: positive, finite, and the right limit for the likelihood ratio.
    pub fn ln_interval(&self, lo: f64, hi: f64) -> f64 {
        let (s_lo, s_hi) = self.support;
        if !(hi > lo && hi > s_lo && lo < s_hi) {
            return f64::NEG_INFINITY;
        }
        let (lo, hi) = (lo.max(s_lo), hi.min(s_hi));
        let c_hi = self.cdf(hi);
        let p = if c_hi <= 0.5 {
            c_hi - self.cdf(lo)
        } else {
            self.sf(lo) - self.sf(hi)
        };
        if p > 0.0 {
            p.ln()
        } else {
            self.ln_pdf(0.5 * (lo + hi)) + (hi - lo).ln()
        }
    }
}

#[cfg(test)]
#[path = "distribution_tests.rs"]
mod tests;
