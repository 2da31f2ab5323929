//! Likelihood of a measured gap given the risk status (METHOD §3, Eq. 3-8):
//! `P(Gap = a | E) ≈ F(a + Δa | E) − F(a − Δa | E)`, kept in log space.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::distribution::{GapDistribution, PreparedDistribution};
use crate::error::RiskError;

/// The two gap distributions of one side (parameter group `likelihood.<side>`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SideDistributions {
    /// Gap given risk status 1 (L1).
    pub risky: GapDistribution,
    /// Gap given risk status 0 (L0).
    pub safe: GapDistribution,
}

/// Both likelihoods of one gap, as logarithms (`-inf` = exactly zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Likelihoods {
    /// ln L1 = ln P(gap | risky).
    pub ln_risky: f64,
    /// ln L0 = ln P(gap | safe).
    pub ln_safe: f64,
}

impl Likelihoods {
    /// L1 (may underflow to 0 when printed; the log does not).
    pub fn risky(&self) -> f64 {
        self.ln_risky.exp()
    }
    /// L0.
    pub fn safe(&self) -> f64 {
        self.ln_safe.exp()
    }
}

/// The likelihood evaluator of one side.
#[derive(Debug, Clone)]
pub struct GapLikelihood {
    risky: PreparedDistribution,
    safe: PreparedDistribution,
    delta: f64,
}

impl GapLikelihood {
    /// Prepare a side's distributions with half-width `delta` (Δa, m).
    pub fn new(d: &SideDistributions, delta: f64) -> Result<Self, RiskError> {
        Ok(Self {
            risky: d.risky.prepare()?,
            safe: d.safe.prepare()?,
            delta,
        })
    }

    /// Both likelihoods of the gap `a` (m). NaN input gives NaN logs.
    pub fn at(&self, a: f64) -> Likelihoods {
        let (lo, hi) = (a - self.delta, a + self.delta);
        if a.is_nan() {
            return Likelihoods {
                ln_risky: f64::NAN,
                ln_safe: f64::NAN,
            };
        }
        Likelihoods {
            ln_risky: self.risky.ln_interval(lo, hi),
            ln_safe: self.safe.ln_interval(lo, hi),
        }
    }
}
