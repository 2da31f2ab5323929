//! Posterior crash risk (METHOD §4, Eq. 3-9 to 3-11), in log-odds so nothing is 0/0:
//! `logit P(risk | gap) = logit p + ln L1 − ln L0`.

use crate::error::RiskError;
use crate::likelihood::Likelihoods;
use crate::logistic::{Probability, logistic};

/// Which rule produced a posterior.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PosteriorRule {
    /// Bayes' theorem.
    Bayes,
    /// Both `p·L1` and `(1 − p)·L0` exactly zero and the gap < 0: an overlap, posterior 1
    /// (METHOD §4 **\[choice\]**).
    BothZeroOverlap,
    /// Both terms exactly zero and the gap ≥ 0: the posterior is the prior
    /// (METHOD §4 **\[choice\]**).
    BothZeroPrior,
    /// No vehicle seen on the side: no conflict, posterior 0 (METHOD §4 **\[choice\]**).
    NoVehicle,
}

impl PosteriorRule {
    /// Snake-case name (for CSV and logs).
    pub fn name(&self) -> &'static str {
        match self {
            PosteriorRule::Bayes => "bayes",
            PosteriorRule::BothZeroOverlap => "both_zero_overlap",
            PosteriorRule::BothZeroPrior => "both_zero_prior",
            PosteriorRule::NoVehicle => "no_vehicle",
        }
    }
}

/// A posterior probability and the rule that gave it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Posterior {
    /// P(risk = 1 | gap), in [0, 1].
    pub value: f64,
    /// How it was obtained.
    pub rule: PosteriorRule,
}

/// Bayes' rule `p·L1 / (p·L1 + (1 − p)·L0)`.
///
/// Exact zeros (`ln L = -inf`, or a prior of exactly 0 or 1) are handled explicitly: when
/// both terms of the denominator vanish the documented rule applies (gap < 0 → 1, else
/// the prior); otherwise the result is finite and in [0, 1]. NaN in the prior, the
/// likelihoods or the gap is an error, never a NaN posterior.
pub fn posterior(prior: Probability, lik: Likelihoods, gap: f64) -> Result<Posterior, RiskError> {
    if prior.log_odds.is_nan() || prior.p.is_nan() {
        return Err(RiskError::NonFinite {
            input: "prior",
            value: f64::NAN,
        });
    }
    if lik.ln_risky.is_nan() || lik.ln_safe.is_nan() || gap.is_nan() {
        return Err(RiskError::NonFinite {
            input: "gap",
            value: gap,
        });
    }
    let risky_zero = prior.log_odds == f64::NEG_INFINITY || lik.ln_risky == f64::NEG_INFINITY;
    let safe_zero = prior.log_odds == f64::INFINITY || lik.ln_safe == f64::NEG_INFINITY;
    let (value, rule) = match (risky_zero, safe_zero) {
        (true, true) if gap < 0.0 => (1.0, PosteriorRule::BothZeroOverlap),
        (true, true) => (prior.p, PosteriorRule::BothZeroPrior),
        (true, false) => (0.0, PosteriorRule::Bayes),
        (false, true) => (1.0, PosteriorRule::Bayes),
        (false, false) => (
            logistic(prior.log_odds + lik.ln_risky - lik.ln_safe),
            PosteriorRule::Bayes,
        ),
    };
    Ok(Posterior { value, rule })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lik(l1: f64, l0: f64) -> Likelihoods {
        Likelihoods {
            ln_risky: l1.ln(),
            ln_safe: l0.ln(),
        }
    }

    #[test]
    fn bayes_by_hand() {
        // p = 0.2, L1 = 0.03, L0 = 0.01: 0.006 / (0.006 + 0.008) = 3/7.
        let p = Probability {
            p: 0.2,
            log_odds: (0.2_f64 / 0.8).ln(),
        };
        let post = posterior(p, lik(0.03, 0.01), 5.0).expect("finite");
        assert!((post.value - 3.0 / 7.0).abs() < 1e-15);
        assert_eq!(post.rule, PosteriorRule::Bayes);
    }

    #[test]
    fn one_likelihood_zero() {
        let p = Probability::from_log_odds(0.3);
        assert_eq!(posterior(p, lik(0.0, 0.01), 60.0).expect("ok").value, 0.0);
        assert_eq!(posterior(p, lik(0.01, 0.0), -0.2).expect("ok").value, 1.0);
    }

    #[test]
    fn both_zero_rule() {
        let p = Probability::from_log_odds(-1.0);
        let overlap = posterior(p, lik(0.0, 0.0), -3.0).expect("ok");
        assert_eq!(
            (overlap.value, overlap.rule),
            (1.0, PosteriorRule::BothZeroOverlap)
        );
        let prior = posterior(p, lik(0.0, 0.0), 70.0).expect("ok");
        assert_eq!(
            (prior.value, prior.rule),
            (p.p, PosteriorRule::BothZeroPrior)
        );
        // A certain prior (p = 1) with L1 = 0 is also 0/0.
        let certain = Probability {
            p: 1.0,
            log_odds: f64::INFINITY,
        };
        assert_eq!(
            posterior(certain, lik(0.0, 0.5), 3.0).expect("ok").rule,
            PosteriorRule::BothZeroPrior
        );
        assert_eq!(
            posterior(certain, lik(0.2, 0.5), 3.0).expect("ok").value,
            1.0
        );
    }

    #[test]
    fn extreme_ratios_stay_in_range() {
        let p = Probability::from_log_odds(-35.0);
        let post = posterior(
            p,
            Likelihoods {
                ln_risky: -4800.0,
                ln_safe: -1300.0,
            },
            2e4,
        )
        .expect("ok");
        assert_eq!(post.value, 0.0);
        let post = posterior(
            p,
            Likelihoods {
                ln_risky: -1.0,
                ln_safe: -900.0,
            },
            1.0,
        )
        .expect("ok");
        assert_eq!(post.value, 1.0);
    }

    #[test]
    fn nan_is_an_error() {
        let p = Probability::from_log_odds(0.0);
        assert!(posterior(p, lik(0.1, 0.1), f64::NAN).is_err());
        assert!(posterior(Probability::from_log_odds(f64::NAN), lik(0.1, 0.1), 1.0).is_err());
    }
}
